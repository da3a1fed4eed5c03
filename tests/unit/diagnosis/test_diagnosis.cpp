// Sim-to-real diagnosis on synthetic rig data whose truth the diagnoser is
// not told (the default-suite subset; the blind harness over the whole
// catalogue is study_diagnosis). Each case restricts the candidates so that
// a case costs a few dozen replays.
#include "core/Interpolate.h"
#include "diagnosis/Diagnosis.h"
#include "diagnosis/Diagnosis_internal.h"
#include "io/ParameterFile.h"
#include "model/Effects.h"
#include "studies/Synth.h"

#define AMT_CLI_SUITE "test_diagnosis"
#include "support/CliHarness.h"
#include "support/DiagnosisTesting.h"
#include "support/PaperScenario.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>

using namespace amt;
using namespace amt::testing;

TEST(Diagnosis, FindsASlipDependentClutchFrictionAndShrinksTheHeldOutGap) {
    // Truth: μ rising 3e-3 per rad/s of slip. Train on the paper's upshift,
    // hold out the 260 N·m one; the diagnoser sees three candidates.
    const std::vector<DiagnosisFile> train{synthFile("upshift_1_2", {"clutch_mu_slip:slope=0.003"}, {}, 11)};
    const std::vector<DiagnosisFile> hold{synthFile("upshift_1_2_high", {"clutch_mu_slip:slope=0.003"}, {}, 12)};
    DiagnosisOptions o = only({"clutch_mu_slip", "engine_delay", "sync_mu"});
    o.toleranceSamples = 0;  // exact nominal parameters: the sensor noise is the only scale
    o.evaluate = {"clutch_mu_slip:slope=0.003", "engine_delay:delay=0.015"};  // the truth and a wrong guess, as given
    const DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2")), train, hold, o);
    const auto& v = r.report["verdict"];
    const auto& top = r.report["where"]["top"];
    std::printf("verdict %s, slope %.4g +- %.2g, held-out shrink %.3f; top gap %s in %s (%s) %.3g\n",
                v["effect"].get<std::string>().c_str(),
                v["params"].contains("slope") ? v["params"]["slope"]["value"].get<double>() : NAN,
                v["params"].contains("slope") ? v["params"]["slope"]["std_error"].get<double>() : NAN,
                v["holdout_shrink"].get<double>(), top["signal"].get<std::string>().c_str(),
                top["phase"].get<std::string>().c_str(), top["subsystem"].get<std::string>().c_str(),
                top["gap"].get<double>());
    ASSERT_EQ(v["effect"], "clutch_mu_slip");
    EXPECT_NEAR(v["params"]["slope"]["value"].get<double>(), 3e-3, 0.3e-3);
    EXPECT_GE(v["holdout_shrink"].get<double>(), 0.7);
    // The clutch slips while it closes: that is where the engine speed parts from the model.
    EXPECT_EQ(top["signal"], "omega_e");
    EXPECT_EQ(top["phase"], "clutch_closing");
    EXPECT_FALSE(r.report["how_far"]["cells"].empty());
    EXPECT_FALSE(r.markdown.empty());
    // Shrink of the gap beyond the floor of 1 (noise): 1 − √(a² − 1)/√(b² − 1).
    const double b = r.report["how_far"]["holdout_gap_before"], a = r.report["how_far"]["holdout_gap_after"];
    EXPECT_NEAR(v["holdout_excess_shrink"].get<double>(),
                1 - std::sqrt(std::max(a * a - 1, 0.0)) / std::sqrt(b * b - 1), 1e-12);
    EXPECT_GE(v["holdout_excess_shrink"].get<double>(), v["holdout_shrink"].get<double>());
    // More than one cell: with the held-out cell that gains most left out,
    // the rest of the rows still loses half of its gap beyond the noise.
    const auto& lo = v["left_out_cell"]["holdout"];
    std::printf("left-out cell %s\n", v["left_out_cell"].dump().c_str());
    EXPECT_EQ(lo["file"], "upshift_1_2_high.csv");
    EXPECT_GT(lo["share"].get<double>(), 0.0);
    EXPECT_LT(lo["gap_before"].get<double>(), b);  // the cell left out held more than the average
    EXPECT_GE(lo["excess_shrink"].get<double>(), o.minShrink);
    EXPECT_NEAR(lo["excess_shrink"].get<double>(), excessShrinkOf(lo["gap_before"], lo["gap_after"]), 1e-12);
    EXPECT_FALSE(v.contains("rests_on_one_cell"));  // only an unnamed verdict carries it
    // engine_delay and sync_mu do not pass the tests: nothing stands beside the truth.
    ASSERT_TRUE(v["ambiguous_with"].is_array());
    EXPECT_TRUE(v["ambiguous_with"].empty()) << v["ambiguous_with"].dump();
    // The truth given as a hypothesis leaves the sensor noise (gap ≈ 1 on
    // both files); the wrong guess removes nothing of the held-out gap.
    const auto& ev = r.report["evaluated"];
    ASSERT_EQ(ev.size(), 2u);
    std::printf("evaluated truth: training %.3g, held-out %.3g -> %.3g (excess shrink %.3f); engine delay: %.3g\n",
                ev[0]["training_gap"].get<double>(), ev[0]["holdout_gap_before"].get<double>(),
                ev[0]["holdout_gap_after"].get<double>(), ev[0]["excess_shrink"].get<double>(),
                ev[1]["holdout_gap_after"].get<double>());
    EXPECT_NEAR(ev[0]["training_gap"].get<double>(), 1.0, 0.1);
    EXPECT_NEAR(ev[0]["holdout_gap_after"].get<double>(), 1.0, 0.1);
    EXPECT_GE(ev[0]["excess_shrink"].get<double>(), 0.9);
    EXPECT_LT(ev[1]["excess_shrink"].get<double>(), 0.2);
    EXPECT_GE(ev[0]["training_excess_shrink"].get<double>(), 0.9);
    EXPECT_TRUE(ev[0]["passes_verdict_tests"].get<bool>());
    EXPECT_FALSE(ev[1]["passes_verdict_tests"].get<bool>());
    EXPECT_NE(r.markdown.find("| clutch_mu_slip:slope=0.003 |"), std::string::npos) << r.markdown;
    // What the training file can see: the truth (3e-3) is the screen's far
    // size clamped to the range (1.5 × typical), so its signature is the part
    // of the training gap the truth removes, √(g_nominal² − g_truth²) but for
    // the noise × signature cross term; its smallest visible size lies below.
    const nlohmann::json* mu = nullptr;
    for (const nlohmann::json& c : r.report["ranking"])
        if (c["effect"] == "clutch_mu_slip") mu = &c;
    ASSERT_NE(mu, nullptr);
    const nlohmann::json& det = (*mu)["detectability"];
    EXPECT_EQ(r.report["settings"]["screen_sizes"], nlohmann::json({1.0, 4.0}));
    // Its range lies on both sides of off: screened at +1, +1.5 (4 clamped) and at −1, −1.5.
    ASSERT_EQ(det["signature"].size(), 4u) << det.dump();
    EXPECT_DOUBLE_EQ(det["signature"][1]["magnitude"].get<double>(), 1.5);
    EXPECT_DOUBLE_EQ(det["signature"][2]["magnitude"].get<double>(), -1.0);
    EXPECT_DOUBLE_EQ(det["signature"][3]["magnitude"].get<double>(), -1.5);
    EXPECT_LT(det["magnitude_negative"].get<double>(), 0);
    const double sig = det["signature"][1]["rms"], g0 = ev[0]["training_gap_before"], gt = ev[0]["training_gap"];
    std::printf("signature at 1.5 x typical %.3g, truth removes sqrt(%.3g^2 - %.3g^2) = %.3g; visible from %s\n", sig,
                g0, gt, std::sqrt(g0 * g0 - gt * gt), det["magnitude"].dump().c_str());
    EXPECT_NEAR(sig, std::sqrt(g0 * g0 - gt * gt), 0.1 * sig);
    EXPECT_NEAR(det["threshold"].get<double>(), std::sqrt(3.0), 1e-12);  // noneGap 2
    ASSERT_TRUE(det["magnitude"].is_number());
    EXPECT_LT(det["magnitude"].get<double>(), 1.5);
    EXPECT_NEAR(det["values"]["slope"].get<double>(), 2e-3 * det["magnitude"].get<double>(), 1e-12);
    EXPECT_NE(r.markdown.find("## What the training files can see"), std::string::npos);
}

namespace {
/** A record of the valve bench (examples/benches/NAME.yaml) on the vehicle `perturb`, with noise. */
DiagnosisFile benchFile(const std::string& name, const std::vector<std::string>& effects, std::uint64_t perturb,
                        std::uint64_t noise, double duration = 0) {
    Scenario sc = Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/benches/" + name + ".yaml");
    if (duration > 0) sc.duration = duration;  // the first part only: keeps the test fast
    SynthOptions o;
    o.effects = effects;
    o.perturbSeed = perturb;
    o.noiseSeed = noise;
    o.channels = "bench";
    o.origin = name + ".csv";
    SynthResult r = synthesize(paramsOf(sc), sc, o);
    return DiagnosisFile{name + ".csv", std::move(r.data), sc};
}

/** A diagnosis of one unit (±5 %, seed 13) on a bench: `name` to train, `name`_b held out. */
DiagnosisResult benchDiagnosis(const std::string& name, const std::vector<std::string>& truth,
                               const DiagnosisOptions& o, double duration = 0) {
    return diagnose(paramsOf(library("upshift_1_2")), {benchFile(name, truth, 13, 1, duration)},
                    {benchFile(name + "_b", truth, 13, 2, duration)}, o);
}

/** The verdict, the top cell and every fitted candidate's held-out gaps, on stdout. */
void printRanking(const DiagnosisResult& r) {
    std::printf("verdict %s; top gap %s in %s\n", r.report["verdict"]["effect"].get<std::string>().c_str(),
                r.report["where"]["top"]["signal"].get<std::string>().c_str(),
                r.report["where"]["top"]["phase"].get<std::string>().c_str());
    for (const auto& c : r.report["ranking"])
        if (c.contains("holdout_gap_after"))
            std::printf(
                "  %-14s %s held-out gap %.3g -> %.3g, shrink %.3g, tolerance-corrected %.3g (null gain %.3g +- "
                "%.3g)\n",
                c["effect"].get<std::string>().c_str(), c["params"].dump().c_str(),
                c["holdout_gap_before"].get<double>(), c["holdout_gap_after"].get<double>(), c["shrink"].get<double>(),
                c["tolerance_null"]["shrink"].get<double>(), c["tolerance_null"]["gain_mean"].get<double>(),
                c["tolerance_null"]["gain_sd"].get<double>());
}

/** By default the fitted candidates are ranked by their tolerance-corrected
shrink (DiagnosisOptions::rankBy): it never exceeds the plain one, and the
ranking's fitted head is in its order, not necessarily in the plain one's. */
void expectRankedByTheToleranceNull(const DiagnosisResult& r) {
    EXPECT_EQ(r.report["settings"]["rank_by"], "tolerance_corrected");
    double previous = INFINITY;
    for (const auto& c : r.report["ranking"]) {
        if (!c["fitted"].get<bool>()) continue;
        ASSERT_TRUE(c.contains("tolerance_null")) << c["effect"];  // the tests draw tolerance
        const double corrected = c["tolerance_null"]["shrink"];
        EXPECT_LE(corrected, c["shrink"].get<double>() + 1e-12) << c["effect"];
        EXPECT_LE(corrected, previous) << c["effect"] << " ranked after a lower corrected shrink";
        previous = corrected;
    }
}
}  // namespace

// A bench record tells a valve's current play from a delay, which a ramp alone
// cannot (on a ramp a play acts as a delay): the valve bench's step, ramps and
// reversals (examples/benches/valve_reversals*.yaml) on a ±5 % unit. A play of
// 0.2 A heads the ranking, fitted within 15 %; a 16 ms dead time on the same
// unit puts the delays ahead of the play. The gap lies in the bench's own
// phases (the commanded ramps), on the gearbox; nothing is named wrongly.
TEST(Diagnosis, ABenchRecordTellsAValvePlayFromADelay) {
    DiagnosisOptions o = only({"valve_hysteresis", "valve_deadtime", "sensor_delay"});
    o.refine = 3;
    o.toleranceSamples = 4;
    auto run = [&](const std::string& truth) { return benchDiagnosis("valve_reversals", {truth}, o); };
    auto fitted = [](const nlohmann::json& c) {
        const auto& ps = c["params"];
        return ps.empty() ? NAN : ps.begin().value()["value"].get<double>();
    };
    const DiagnosisResult play = run("valve_hysteresis:width=0.2");
    const DiagnosisResult dead = run("valve_deadtime:delay=0.016");
    for (const DiagnosisResult* r : {&play, &dead}) {
        std::printf("verdict %s; top gap %s in %s (%s)\n", r->report["verdict"]["effect"].get<std::string>().c_str(),
                    r->report["where"]["top"]["signal"].get<std::string>().c_str(),
                    r->report["where"]["top"]["phase"].get<std::string>().c_str(),
                    r->report["where"]["top"]["subsystem"].get<std::string>().c_str());
        for (const auto& c : r->report["ranking"])
            if (c.contains("holdout_gap_after"))
                std::printf("  %-16s %.4g  held-out gap %.3g -> %.3g\n", c["effect"].get<std::string>().c_str(),
                            fitted(c), c["holdout_gap_before"].get<double>(), c["holdout_gap_after"].get<double>());
    }
    const auto& pr = play.report["ranking"];
    ASSERT_EQ(pr[0]["effect"], "valve_hysteresis");
    EXPECT_NEAR(fitted(pr[0]), 0.2, 0.03);
    EXPECT_LT(pr[0]["holdout_gap_after"].get<double>(), 0.6 * pr[1]["holdout_gap_after"].get<double>());
    const auto& dr = dead.report["ranking"];
    ASSERT_NE(dr[0]["effect"], "valve_hysteresis");
    EXPECT_NEAR(fitted(dr[0]), 0.016, 0.002);
    const std::set<std::string> playOk{"none", "unexplained", "valve_hysteresis"},
        deadOk{"none", "unexplained", "valve_deadtime", "sensor_delay"};
    EXPECT_TRUE(playOk.count(play.report["verdict"]["effect"])) << play.report["verdict"].dump();
    EXPECT_TRUE(deadOk.count(dead.report["verdict"]["effect"])) << dead.report["verdict"].dump();
    for (const DiagnosisResult* r : {&play, &dead}) {
        const auto& top = r->report["where"]["top"];
        EXPECT_EQ(top["subsystem"], "gearbox");
        const std::string ph = top["phase"];
        EXPECT_TRUE(ph == "hold" || ph.rfind("i_1_", 0) == 0) << ph;
        EXPECT_EQ(r->report["files"][0]["phases"][1]["phase"], "i_1_rising");
    }
}

// A seal friction the shifts cannot see (the viscous bvp·v dominates the fast
// strokes, and a ±5 % unit's areas and dampers move x_p by more) shows on the
// actuator mechanics fed by pressure supplies (examples/benches/
// actuator_mechanics*.yaml): the replay is driven by the measured chamber
// pressures, so the valves' tolerance does not enter, and the slow strokes
// of the piston alone lose a large share of their force to the seal. On a ±5 %
// unit (the records' first 1.4 s: a stroke each way on the training record, the
// fast one and the slow one's start held out) a 20 N seal heads the ranking
// and is named, fitted within 15 %; the
// same unit without it is `none`. The pressures are the replay's inputs, so
// x_p is the record's only output.
TEST(Diagnosis, TheMechanicsBenchSeesASealFriction) {
    DiagnosisOptions o = only({"seal_friction", "sensor_delay"});
    o.refine = 2;
    o.toleranceSamples = 4;
    const DiagnosisResult seal = benchDiagnosis("actuator_mechanics", {"seal_friction:force=20"}, o, 1.4);
    const DiagnosisResult null = benchDiagnosis("actuator_mechanics", {}, o, 1.4);
    for (const DiagnosisResult* r : {&seal, &null}) {
        printRanking(*r);
        expectRankedByTheToleranceNull(*r);
    }
    EXPECT_EQ(seal.report["files"][0]["outputs"], nlohmann::json::array({"x_p"}));
    const auto& top = seal.report["ranking"][0];
    ASSERT_EQ(top["effect"], "seal_friction");
    const double force = top["params"]["force"]["value"];
    std::printf("seal fitted %.2f N\n", force);
    EXPECT_NEAR(force, 20.0, 3.0);
    EXPECT_EQ(seal.report["verdict"]["effect"], "seal_friction") << seal.report["verdict"].dump();
    EXPECT_LT(top["holdout_gap_after"].get<double>(), 0.5 * top["holdout_gap_before"].get<double>());
    EXPECT_EQ(seal.report["where"]["top"]["subsystem"], "gearbox");
    EXPECT_EQ(null.report["verdict"]["effect"], "none") << null.report["verdict"].dump();

    // The tolerance null of the seal's held-out gain (toleranceNullGain): the
    // four draws, each a unit with no seal, let the fitted seal win a few
    // per cent of what it wins on the seal's unit (measured 1.8 %), but a
    // large part of what a seal fitted to the null unit's own tolerance wins
    // there (27 %).
    auto sealShare = [](const DiagnosisResult& r) -> double {
        double rows = 0;
        for (const auto& f : r.report["files"])
            if (f["role"] == "holdout") rows += f["samples"].get<double>() * double(f["outputs"].size());
        for (const auto& c : r.report["ranking"])
            if (c["effect"] == "seal_friction") {
                EXPECT_EQ(c["tolerance_null"]["draws"], 4);
                const double b = c["holdout_gap_before"], a = c["holdout_gap_after"];
                const double share = c["tolerance_null"]["gain_mean"].get<double>() / (rows * (b * b - a * a));
                std::printf("seal: null gain %.3g of its held-out gain\n", share);
                return share;
            }
        ADD_FAILURE() << "seal friction not fitted";
        return NAN;
    };
    EXPECT_LT(sealShare(seal), 0.05);
    EXPECT_GT(sealShare(null), 0.1);
    EXPECT_GT(seal.report["ranking"][0]["tolerance_null"]["shrink"].get<double>(), 0.9 * top["shrink"].get<double>());
}

// A clutch on an inertia dyno (examples/benches/clutch_dyno*.yaml) sweeps the
// slip from 157 (209) rad/s to the lock: a friction coefficient that grows
// with the slip bends the flywheels' speed traces, where a ±5 % unit's μc,
// clamp load and areas mostly scale them. μ(slip) 2e-3 — on the shifts never
// visible (design F, case 6: rank 9) — heads the ranking (fitted 2.41e-3: the
// unit's tolerance takes its share, the null unit fits 0.22e-3) and is named,
// held-out gap 3.34 -> 0.60; the same unit without it is `none`.
TEST(Diagnosis, TheClutchDynoSeesAFrictionThatChangesWithTheSlip) {
    DiagnosisOptions o = only({"clutch_mu_slip", "sensor_delay"});
    o.refine = 2;
    o.toleranceSamples = 4;
    const DiagnosisResult mu = benchDiagnosis("clutch_dyno", {"clutch_mu_slip:slope=0.002"}, o);
    const DiagnosisResult null = benchDiagnosis("clutch_dyno", {}, o);
    for (const DiagnosisResult* r : {&mu, &null}) {
        printRanking(*r);
        expectRankedByTheToleranceNull(*r);
    }
    EXPECT_EQ(mu.report["files"][0]["outputs"], nlohmann::json::array({"omega_e", "omega_c2", "x_c2"}));
    const auto& top = mu.report["ranking"][0];
    ASSERT_EQ(top["effect"], "clutch_mu_slip");
    EXPECT_NEAR(top["params"]["slope"]["value"].get<double>(), 0.002, 5e-4);  // the unit's ±5 % μc: measured +21 %
    EXPECT_EQ(mu.report["verdict"]["effect"], "clutch_mu_slip") << mu.report["verdict"].dump();
    EXPECT_EQ(mu.report["where"]["top"]["subsystem"], "clutch");
    EXPECT_EQ(null.report["verdict"]["effect"], "none") << null.report["verdict"].dump();
}

TEST(Diagnosis, DetectableSizeIsWhereTheSignatureReachesTheThreshold) {
    const double thr = std::sqrt(3.0);
    // A signature linear in the size, s = 0.5 m: seen from m = thr / 0.5.
    EXPECT_NEAR(detectableMagnitude({{1, 0.5}, {4, 2}}, thr, 10), thr / 0.5, 1e-12);
    // Reached before the typical size: along the line from (0, 0).
    EXPECT_NEAR(detectableMagnitude({{1, 2}, {4, 8}}, thr, 10), thr / 2, 1e-12);
    // Between two screens that bend: on the segment joining them.
    EXPECT_NEAR(detectableMagnitude({{1, 1}, {4, 2.5}}, 2, 10), 1 + 3 * (2 - 1) / 1.5, 1e-12);
    // Beyond the last screen along its segment, up to the range's end.
    EXPECT_NEAR(detectableMagnitude({{1, 0.1}, {4, 0.4}}, thr, 20), thr / 0.1, 1e-12);
    EXPECT_TRUE(std::isnan(detectableMagnitude({{1, 0.1}, {4, 0.4}}, thr, 10)));
    // A signature that falls off with size is never seen beyond its screens.
    EXPECT_TRUE(std::isnan(detectableMagnitude({{1, 0.5}, {4, 0.3}}, thr, 100)));
    EXPECT_TRUE(std::isnan(detectableMagnitude({}, thr, 100)));
    // A failed (NaN) screen is skipped; no threshold: seen at once.
    EXPECT_NEAR(detectableMagnitude({{1, NAN}, {4, 2}}, 1, 10), 2, 1e-12);
    EXPECT_EQ(detectableMagnitude({{1, 0.5}}, 0, 10), 0);
}

TEST(Diagnosis, CandidatesThatPassAndComeWithinTheMarginAreNotToldApart) {
    // The calibrated 1 % entrained-air vehicle (harness case 8): dead time
    // named at 0.366, the air 0.363 and hysteresis 0.341 pass too; a fourth
    // within the margin fails a test; a fifth passes but far below.
    const std::vector<VerdictStanding> c{{0.366, true}, {0.363, true}, {0.341, true}, {0.35, false}, {0.10, true}};
    EXPECT_EQ(notToldApart(c, 0, 0.2), (std::vector<std::size_t>{1, 2}));
    // As for the confidence, a shrink exactly `margin` below is told apart.
    EXPECT_EQ(notToldApart({{0.75, true}, {0.5, true}}, 0, 0.25), std::vector<std::size_t>{});
    EXPECT_EQ(notToldApart({{0.75, true}, {0.5000001, true}}, 0, 0.25), std::vector<std::size_t>{1});
    // The named one need not head the list; it is never its own alternative.
    EXPECT_EQ(notToldApart(c, 2, 0.05), (std::vector<std::size_t>{0, 1}));
    EXPECT_EQ(notToldApart({{0.5, true}}, 0, 0.2), std::vector<std::size_t>{});
}

TEST(Diagnosis, ToleranceNullGainIsWhatTheFittedChangeWinsOnTheDraws) {
    // A fitted change δ_tr = (1, 0, 0) on training and δ_h = (0, 2) held out.
    // Draw 0 lies along the change on both sets (training a·δ_tr plus an
    // orthogonal part, held out b·δ_h): β = −a and g = (2ab − a²)|δ_h|².
    // Draw 1 is orthogonal to the change on training: β = 0, g = 0, whatever
    // it does held out. Draw 2 failed on the held-out file (wrong size).
    const Eigen::VectorXd dTr = (Eigen::VectorXd(3) << 1, 0, 0).finished();
    const Eigen::VectorXd dH = (Eigen::VectorXd(2) << 0, 2).finished();
    const double a = 0.6, b = 0.5;
    const std::vector<Eigen::VectorXd> train{(Eigen::VectorXd(3) << a, 0.3, -0.2).finished(),
                                             (Eigen::VectorXd(3) << 0, 1, 1).finished(),
                                             (Eigen::VectorXd(3) << 1, 1, 1).finished()};
    const std::vector<Eigen::VectorXd> hold{(Eigen::VectorXd(2) << 0.7, b * 2).finished(),
                                            (Eigen::VectorXd(2) << 3, -3).finished(), Eigen::VectorXd(1)};
    const ToleranceNullGain g = toleranceNullGain(dTr, dH, train, hold);
    EXPECT_EQ(g.draws, 2);
    const double g0 = (2 * a * b - a * a) * 4.0;
    EXPECT_NEAR(g.mean, g0 / 2, 1e-12);
    EXPECT_NEAR(g.sd, std::abs(g0) / std::sqrt(2.0), 1e-12);
    // Brute force for draw 0: the held-out gain of the scaled change.
    const double beta = -a;
    EXPECT_NEAR(hold[0].squaredNorm() - (hold[0] + beta * dH).squaredNorm(), g0, 1e-12);

    // Judged on training: the projection's gain (δ·D)²/|δ|², never negative.
    const ToleranceNullGain t = toleranceNullGain(dTr, Eigen::VectorXd(), train, {});
    EXPECT_EQ(t.draws, 3);
    EXPECT_NEAR(t.mean, (a * a + 0 + 1) / 3, 1e-12);
    // No change, nothing won; unequal draw lists are an error.
    EXPECT_EQ(toleranceNullGain(Eigen::VectorXd::Zero(3), dH, train, hold).draws, 0);
    EXPECT_THROW(toleranceNullGain(dTr, dH, train, {hold[0]}), std::invalid_argument);
}

TEST(Diagnosis, LocalToleranceBandWidensWhereTheDrawsDeviateAndStaysInItsPhase) {
    // One output, samples 0-4 in phase 0 (cell σ 1), 5-8 in phase 1 (cell σ 2),
    // sample 9 outside every phase. Of two draws one deviates by 10 at sample
    // 4 only (a lift-off just before a phase boundary); a third has the wrong
    // size (a failed draw) and is skipped.
    const std::vector<std::vector<double>> cell{{1.0, 2.0}};
    const std::vector<int> phaseOf{0, 0, 0, 0, 0, 1, 1, 1, 1, -1};
    Eigen::VectorXd spike = Eigen::VectorXd::Zero(10), flat = Eigen::VectorXd::Zero(10);
    spike[4] = 10;
    const std::vector<Eigen::VectorXd> draws{spike, flat, Eigen::VectorXd::Constant(3, 99.0)};
    const std::vector<double> cellOnly = localToleranceBand(cell, phaseOf, draws, 0);
    EXPECT_EQ(cellOnly, (std::vector<double>{1, 1, 1, 1, 1, 2, 2, 2, 2, 0}));
    const std::vector<double> w1 = localToleranceBand(cell, phaseOf, draws, 1);
    EXPECT_DOUBLE_EQ(w1[2], 1.0);                     // no deviation within one sample: the cell's σ
    EXPECT_DOUBLE_EQ(w1[3], std::sqrt(100.0 / 6.0));  // samples 2-4, two draws
    EXPECT_DOUBLE_EQ(w1[4], std::sqrt(100.0 / 4.0));  // samples 3-4: sample 5 is in the next phase
    EXPECT_DOUBLE_EQ(w1[5], 2.0);                     // the spike does not cross the boundary
    EXPECT_DOUBLE_EQ(w1[9], 0.0);
    // Never narrower than the cell's RMS.
    for (std::size_t i = 0; i < 10; ++i) EXPECT_GE(w1[i], cellOnly[i]);
}

TEST(Diagnosis, AnEffectNamedForOneCellItHappensToFitIsRefused) {
    // Design D's seal-friction vehicles: one downshift's clutch travel after
    // the lock (19 σ_tot) carried a 5.9 ms sensor delay's whole shrink. Here:
    // cell 0 a gap of 5 that the hypothesis removes, cell 1 a gap of 2, and
    // rows outside any phase at the floor (10 rows each).
    Eigen::VectorXd before(30), after(30);
    std::vector<int> cellOf(30);
    for (int r = 0; r < 30; ++r) {
        cellOf[std::size_t(r)] = r < 10 ? 0 : r < 20 ? 1 : -1;
        before[r] = r < 10 ? 5 : r < 20 ? 2 : 1;
        after[r] = r < 10 ? 1 : before[r];
    }
    LeftOutCell one = leaveOneCellOut(before, after, cellOf);
    EXPECT_EQ(one.cell, 0);
    EXPECT_DOUBLE_EQ(one.reduction, 1.0);             // all of Σ(b² − a²) = 240 is cell 0's
    EXPECT_DOUBLE_EQ(one.gapBefore, std::sqrt(2.5));  // (10·4 + 10·1)/20
    EXPECT_DOUBLE_EQ(one.gapAfter, std::sqrt(2.5));
    // The whole gap √10 → √2 passes (excess shrink 1 − 1/3); the rest does not.
    DiagnosisOptions o;
    NamingEvidence e;
    e.bicPass = e.beyondTolerance = true;
    e.trainingGapBefore = e.holdoutGapBefore = std::sqrt(10.0);
    e.trainingGapAfter = e.holdoutGapAfter = std::sqrt(2.0);
    EXPECT_NEAR(excessShrinkOf(e.holdoutGapBefore, e.holdoutGapAfter), 2.0 / 3.0, 1e-12);
    EXPECT_TRUE(passesVerdictTests(e, o));  // unchecked rest (NaN)
    e.holdoutRestBefore = one.gapBefore;
    e.holdoutRestAfter = one.gapAfter;
    EXPECT_FALSE(passesVerdictTests(e, o));
    // The same hypothesis on the held-out files alone is not enough: the
    // training rest is checked too.
    NamingEvidence t = e;
    t.holdoutRestBefore = t.holdoutRestAfter = NAN;
    t.trainingRestBefore = one.gapBefore;
    t.trainingRestAfter = one.gapAfter;
    EXPECT_FALSE(passesVerdictTests(t, o));

    // A signature: cell 1 is removed as well. Cell 0 still gains most
    // (240 of 270), and the rest (cell 1 and the floor rows) falls to 1.
    for (int r = 10; r < 20; ++r) after[r] = 1;
    LeftOutCell spread = leaveOneCellOut(before, after, cellOf);
    EXPECT_EQ(spread.cell, 0);
    EXPECT_NEAR(spread.reduction, 240.0 / 270.0, 1e-12);
    EXPECT_DOUBLE_EQ(spread.gapAfter, 1.0);
    EXPECT_DOUBLE_EQ(excessShrinkOf(spread.gapBefore, spread.gapAfter), 1.0);
    e.holdoutRestBefore = spread.gapBefore;
    e.holdoutRestAfter = spread.gapAfter;
    EXPECT_TRUE(passesVerdictTests(e, o));

    // Nothing reduces: no cell is left out, the rest is the whole.
    LeftOutCell none = leaveOneCellOut(before, before, cellOf);
    EXPECT_EQ(none.cell, -1);
    EXPECT_DOUBLE_EQ(none.reduction, 0.0);
    EXPECT_DOUBLE_EQ(none.gapBefore, std::sqrt(10.0));
    EXPECT_THROW(leaveOneCellOut(before, after.head(29), cellOf), std::invalid_argument);
}

namespace {
/** `f` with its clutch plate x_c2 recorded `lag` [s] late from the start of
its final travel on (where x_c2 first falls below half its maximum after it):
a gap in that one signal × phase, which a sensor delay can shift into place. */
DiagnosisFile withLateFinalClutchTravel(DiagnosisFile f, double lag) {
    const std::vector<double>& t = f.data.time();
    std::vector<MeasuredChannel> ch = f.data.channels();
    for (MeasuredChannel& c : ch) {
        if (c.name != "x_c2") continue;
        const std::vector<double> x = c.values;
        const std::size_t peak = std::size_t(std::max_element(x.begin(), x.end()) - x.begin());
        std::size_t from = peak;
        while (from < x.size() && x[from] > 0.5 * x[peak]) ++from;
        from = from > 2 ? from - 2 : 0;  // the travel's start, a sample or two before half way
        for (std::size_t i = from; i < x.size(); ++i) c.values[i] = interpolateTrace(t, x, t[i] - lag);
    }
    f.data = MeasuredData(f.data.origin(), t, ch, f.data.source(), f.data.getSampleTime());
    return f;
}
}  // namespace

TEST(Diagnosis, ADelayThatFitsOneCellOnlyIsNotNamed) {
    // A right vehicle whose clutch plate alone reads late in its final travel
    // after the downshift's engagement: a sensor delay fitted to it removes
    // that cell's gap, but the rest of the rows has nothing for it to remove.
    std::vector<DiagnosisFile> train{withLateFinalClutchTravel(synthFile("downshift_2_1", {}, {}, 31), 0.01)};
    std::vector<DiagnosisFile> hold{withLateFinalClutchTravel(synthFile("downshift_2_1_low", {}, {}, 32), 0.01)};
    DiagnosisOptions o = only({"sensor_delay"});
    o.toleranceSamples = 2;
    const DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2")), train, hold, o);
    const auto& v = r.report["verdict"];
    std::printf("verdict %s\n", v.dump().c_str());
    // The delay fits the lag (10 ms) and passes every test on the whole...
    const auto& best = r.report["ranking"][0];
    ASSERT_EQ(best["effect"], "sensor_delay");
    ASSERT_TRUE(best["fitted"].get<bool>());
    EXPECT_NEAR(best["params"]["delay"]["value"].get<double>(), 0.01, 1e-3);
    EXPECT_TRUE(best["bic_pass"].get<bool>());
    EXPECT_GE(best["excess_shrink"].get<double>(), o.minShrink);
    EXPECT_GE(best["training_excess_shrink"].get<double>(), o.minShrink);
    // ...but all of its reduction is x_c2 after the engagement, and the rest
    // of the rows gets worse with it: not named.
    EXPECT_EQ(v["effect"], "unexplained");
    EXPECT_EQ(v["best_candidate"], "sensor_delay");
    EXPECT_TRUE(v["rests_on_one_cell"].get<bool>());
    for (const char* set : {"training", "holdout"}) {
        const auto& lo = v["left_out_cell"][set];
        EXPECT_EQ(lo["signal"], "x_c2") << set;
        EXPECT_EQ(lo["phase"], "engaged_after") << set;
        EXPECT_GT(lo["share"].get<double>(), 0.9) << set;
        EXPECT_LT(lo["excess_shrink"].get<double>(), o.minShrink) << set;
    }
    EXPECT_EQ(v["left_out_cell"]["holdout"]["file"], "downshift_2_1_low.csv");
    EXPECT_NE(v["reason"].get<std::string>().find("rests on one cell"), std::string::npos) << v["reason"];
}

TEST(Diagnosis, VerdictAsksTheFitToExplainItsOwnTrainingFilesToo) {
    // Blind-harness case 13 (hysteresis 0.2 A on a ±5 % vehicle): a 8.45 ms
    // sensor delay fitted on training removed 73 % of the held-out excess gap
    // but only 2 % of the training one — the held-out gap was the vehicle's
    // timing, not the effect. Case 19 (sensor delay 20 ms): both shrink.
    DiagnosisOptions o;
    NamingEvidence e;
    e.bicPass = true;
    e.beyondTolerance = true;
    e.trainingGapBefore = 6.83;
    e.trainingGapAfter = 6.76;
    e.holdoutGapBefore = 9.22;
    e.holdoutGapAfter = 2.65;
    EXPECT_NEAR(excessShrinkOf(e.holdoutGapBefore, e.holdoutGapAfter), 0.73, 0.01);
    EXPECT_FALSE(passesVerdictTests(e, o));
    e.trainingGapBefore = 2.60;
    e.trainingGapAfter = 0.97;  // below the floor: all of the excess removed
    EXPECT_DOUBLE_EQ(excessShrinkOf(e.trainingGapBefore, e.trainingGapAfter), 1.0);
    EXPECT_TRUE(passesVerdictTests(e, o));
    // Each of the other tests alone refuses it.
    NamingEvidence f = e;
    f.holdoutGapBefore = 1.9;  // noise and tolerance explain the held-out files
    f.holdoutGapAfter = 1.0;
    EXPECT_FALSE(passesVerdictTests(f, o));
    f.judgedAgainstNull = true;  // calibrated: gaps are the null's, the nominal-gap test does not apply
    EXPECT_TRUE(passesVerdictTests(f, o));
    f = e;
    f.bicPass = false;
    EXPECT_FALSE(passesVerdictTests(f, o));
    f = e;
    f.beyondTolerance = false;
    EXPECT_FALSE(passesVerdictTests(f, o));
    f = e;
    f.holdoutPass = false;
    EXPECT_FALSE(passesVerdictTests(f, o));
    f = e;
    f.holdoutGapAfter = 0.8 * f.holdoutGapBefore;  // 20 % raw, 20.5 % of the excess
    EXPECT_FALSE(passesVerdictTests(f, o));
    o.minShrink = 0.2;
    EXPECT_TRUE(passesVerdictTests(f, o));
}

TEST(Diagnosis, AFitAtAnEdgeOfTheCatalogueRangeIsFlagged) {
    // Blind-harness case 29 (4 % entrained air on a ±5 % vehicle): the data
    // were fitted by a valve dead time of 29.996 ms, its range ending at 30 ms —
    // named with high confidence before this test existed.
    const EffectInfo& dead = findEffect("valve_deadtime");
    const std::vector<const EffectParam*> d{&dead.params.front()};
    EXPECT_EQ(paramsAtRangeEdge(d, {0.029996}), std::vector<std::string>{"delay"});
    EXPECT_TRUE(paramsAtRangeEdge(d, {0.0299}).empty());  // 1e-4 s inside: 3.3e-3 of the range
    EXPECT_TRUE(paramsAtRangeEdge(d, {0.0}).empty());     // the off value is not an edge the data push against
    // An edge on the other side of off: the synchroniser scale at its 0.4 floor.
    const EffectInfo& sync = findEffect("sync_mu");
    const std::vector<const EffectParam*> s{&sync.params.front()};
    EXPECT_EQ(paramsAtRangeEdge(s, {0.4006}), std::vector<std::string>{"factor"});
    EXPECT_TRUE(paramsAtRangeEdge(s, {0.41}).empty());
    EXPECT_EQ(paramsAtRangeEdge(s, {1.6}), std::vector<std::string>{"factor"});
}

TEST(Diagnosis, AFarScreenPredictsOnlyBetweenRunsItHasSeen) {
    // Nominal z0 = (1, 0); the typical run (1, 1); the far run (−1, 0). The
    // line from nominal through the far run passes the origin: it promises a
    // cost of 0 that no run supports (the effect turned away between the two
    // sizes). Between the two runs the least ½|z|² is at t = 3/5,
    // z = (−0.2, 0.4): 0.1.
    const Eigen::Vector2d z0(1, 0), z1(1, 1), z4(-1, 0);
    const LinePrediction chord = predictAlong(z0, z4 - z0, false);
    EXPECT_NEAR(chord.t, 0.5, 1e-15);
    EXPECT_NEAR(chord.cost, 0.0, 1e-15);
    const LinePrediction seg = predictAlong(z1, z4 - z1, true);
    EXPECT_NEAR(seg.t, 0.6, 1e-15);
    EXPECT_NEAR(seg.cost, 0.1, 1e-15);
    // Between runs t stays in [0, 1]: a far run that moves away from the
    // optimum is predicted at the nearer run, never extrapolated behind it.
    const LinePrediction past = predictAlong(Eigen::Vector2d(3, 0), Eigen::Vector2d(1, 0), true);
    EXPECT_EQ(past.t, 0.0);
    EXPECT_NEAR(past.cost, 4.5, 1e-15);
    // The typical size's screen is the classic free line search, and no
    // prediction is above the run's own cost (an effect that does nothing: d = 0).
    const LinePrediction free = predictAlong(Eigen::Vector2d(3, 0), Eigen::Vector2d(1, 0), false);
    EXPECT_NEAR(free.t, -3.0, 1e-15);
    EXPECT_NEAR(free.cost, 0.0, 1e-15);
    const LinePrediction still = predictAlong(Eigen::Vector2d(2, 0), Eigen::Vector2d::Zero(), false);
    EXPECT_EQ(still.t, 0.0);
    EXPECT_NEAR(still.cost, 2.0, 1e-15);
}

TEST(Diagnosis, ShiftEventsBeyondTheToleranceDrawsAreFlagged) {
    // Four draws moved the synchro end by ±2 ms RMS and the lock by 10 ms;
    // samples 1 ms apart, so the band is 3·σ + 2 ms.
    const std::map<std::string, double> nominal{{"gear_out", 0.100}, {"synchro_end", 0.210}, {"clutch_lock", 0.410}};
    const std::map<std::string, std::vector<double>> draws{{"gear_out", {0.001, -0.001, 0.001, -0.001}},
                                                           {"synchro_end", {0.002, -0.002, 0.002, -0.002}},
                                                           {"clutch_lock", {0.010, -0.010, 0.010, -0.010}}};
    auto kindOf = [](const std::vector<EventCheck>& v, const std::string& e) {
        for (const EventCheck& c : v)
            if (c.event == e) return c.kind;
        return std::string("(absent)");
    };
    // Within: synchro end 7.9 ms late (band 8 ms), lock 31 ms early (band 32 ms).
    std::vector<EventCheck> v =
        checkEvents({{"gear_out", 0.1049}, {"synchro_end", 0.2179}, {"clutch_lock", 0.379}}, nominal, draws, 1e-3);
    ASSERT_EQ(v.size(), 3u);
    for (const EventCheck& c : v) EXPECT_EQ(c.kind, "") << c.event;
    EXPECT_NEAR(v[0].tolerance, 0.010, 1e-12);  // map order: clutch_lock, gear_out, synchro_end
    EXPECT_EQ(v[0].event, "clutch_lock");
    // Beyond: synchro end 8.5 ms late; the lock 100 ms early.
    v = checkEvents({{"gear_out", 0.100}, {"synchro_end", 0.2185}, {"clutch_lock", 0.310}}, nominal, draws, 1e-3);
    EXPECT_EQ(kindOf(v, "synchro_end"), "beyond_tolerance");
    EXPECT_EQ(kindOf(v, "clutch_lock"), "beyond_tolerance");
    EXPECT_EQ(kindOf(v, "gear_out"), "");
    // A synchro that never ends is a failed shift, unless a draw lost it too;
    // an event only the record has is extra.
    v = checkEvents({{"gear_out", 0.100}, {"clutch_lock", 0.410}, {"synchro_start", 0.16}}, nominal, draws, 1e-3);
    EXPECT_EQ(kindOf(v, "synchro_end"), "missing");
    EXPECT_EQ(kindOf(v, "synchro_start"), "extra");
    auto lost = draws;
    lost["synchro_end"][3] = NAN;
    v = checkEvents({{"gear_out", 0.100}, {"clutch_lock", 0.410}}, nominal, lost, 1e-3);
    EXPECT_EQ(kindOf(v, "synchro_end"), "");
    EXPECT_EQ(v[2].drawsMissing, 1);
    // Without tolerance draws only the sampling band is left.
    v = checkEvents({{"gear_out", 0.1025}}, {{"gear_out", 0.100}}, {}, 1e-3);
    EXPECT_EQ(v[0].kind, "beyond_tolerance");
}

TEST(Diagnosis, NullCaseWithToleranceIsNoneAndAnExcludedCauseIsNotNamed) {
    // Truth: the nominal model with its parameters drawn within ±5 % and no
    // effect. The gap, measured against noise and parameter tolerance, is "none".
    const std::vector<DiagnosisFile> train{synthFile("upshift_1_2", {}, 5, 21)};
    const std::vector<DiagnosisFile> hold{synthFile("upshift_1_2_high", {}, 5, 22)};
    DiagnosisOptions o = only({"engine_delay", "sync_mu"});
    o.toleranceSamples = 2;
    o.screenSizes = {1.0, 2.0, 4.0};
    o.cache = std::make_shared<ReplayCache>();
    const DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2")), train, hold, o);
    std::printf("null: held-out gap %.3g, verdict %s\n", r.report["how_far"]["holdout_gap_before"].get<double>(),
                r.report["verdict"].dump().c_str());
    EXPECT_EQ(r.report["verdict"]["effect"], "none");
    EXPECT_TRUE(r.report["where"]["event_flags"].empty()) << r.report["where"]["event_flags"].dump();
    // The same commanded manoeuvres on another vehicle: the replays that do
    // not depend on the measurements (nominal 2, tolerance draws 2 × 2,
    // screening 1 training file at engine_delay's three sizes and sync_mu's
    // four: two below off (four times the typical effect is clamped to twice's
    // value and not run again) and, its range lying on both sides of off, two
    // above it (×−1 and ×−2; ×−4 clamps to ×−2's)) come from the cache, the fit
    // does not, and the report is what a diagnosis without the cache gives.
    const long missesFirst = o.cache->getMisses();
    EXPECT_EQ(o.cache->getHits(), 0);
    EXPECT_EQ(missesFirst, 2 + 4 + 7);
    const std::vector<DiagnosisFile> trainB{synthFile("upshift_1_2", {}, 6, 23)};
    const std::vector<DiagnosisFile> holdB{synthFile("upshift_1_2_high", {}, 6, 24)};
    const DiagnosisResult cached = diagnose(paramsOf(library("upshift_1_2")), trainB, holdB, o);
    EXPECT_EQ(o.cache->getHits(), 13);
    EXPECT_EQ(o.cache->getMisses(), missesFirst);
    DiagnosisOptions plain = o;
    plain.cache = nullptr;
    EXPECT_EQ(cached.report.dump(), diagnose(paramsOf(library("upshift_1_2")), trainB, holdB, plain).report.dump());

    // Truth: a slip-dependent μ; the diagnoser may not consider it.
    const std::vector<DiagnosisFile> t2{synthFile("upshift_1_2", {"clutch_mu_slip:slope=0.003"}, {}, 31)};
    const std::vector<DiagnosisFile> h2{synthFile("upshift_1_2_high", {"clutch_mu_slip:slope=0.003"}, {}, 32)};
    DiagnosisOptions x = only({"sync_mu", "valve_deadtime"});
    x.toleranceSamples = 0;
    const DiagnosisResult u = diagnose(paramsOf(library("upshift_1_2")), t2, h2, x);
    std::printf("excluded cause: verdict %s (%s)\n", u.report["verdict"]["effect"].get<std::string>().c_str(),
                u.report["verdict"].value("confidence", "").c_str());
    const std::string verdict = u.report["verdict"]["effect"];
    EXPECT_TRUE(verdict == "unexplained" || u.report["verdict"].value("confidence", "") == "low") << verdict;
}

// The tolerance band follows the spread it is told: a draw at ±2 % is the
// ±5 % draw with every relative change scaled by 0.4 (perturbParameters), and
// for changes this small the record responds linearly, so each cell's σ_tol
// shrinks by 0.4 (the median over the cells; a few cells near a switching
// event respond non-linearly). The spread is reported in the settings.
TEST(Diagnosis, ToleranceBandScalesWithTheToleranceSpread) {
    const std::vector<DiagnosisFile> train{synthFile("upshift_1_2", {}, {}, 41)};
    DiagnosisOptions o = only({});
    o.toleranceSamples = 3;
    o.toleranceWindow = 0;
    o.cache = std::make_shared<ReplayCache>();
    const Parameters p = paramsOf(library("upshift_1_2"));
    const DiagnosisResult wide = diagnose(p, train, {}, o);
    o.toleranceSpread = 0.02;
    const DiagnosisResult narrow = diagnose(p, train, {}, o);
    EXPECT_EQ(narrow.report["settings"]["tolerance_spread"].get<double>(), 0.02);
    std::map<std::pair<std::string, std::string>, double> sw;
    for (const auto& c : wide.report["where"]["table"]) sw[{c["signal"], c["phase"]}] = c["sigma_tolerance"];
    std::vector<double> ratio;
    for (const auto& c : narrow.report["where"]["table"]) {
        const double w = sw.at({c["signal"], c["phase"]});
        if (w > 0) ratio.push_back(c["sigma_tolerance"].get<double>() / w);
    }
    ASSERT_GT(ratio.size(), 20u);
    std::sort(ratio.begin(), ratio.end());
    const double median = ratio[ratio.size() / 2];
    std::printf("sigma_tol(2 %%) / sigma_tol(5 %%): median %.3f over %zu cells (%.3f .. %.3f)\n", median, ratio.size(),
                ratio.front(), ratio.back());
    EXPECT_NEAR(median, 0.4, 0.04);
    // A vehicle known better has smaller gaps to explain away: the same
    // record's nominal gap is larger against the narrower band.
    EXPECT_GT(narrow.report["verdict"]["training_gap"].get<double>(),
              wide.report["verdict"]["training_gap"].get<double>());
}

// Entrained air and a valve dead time both delay the gear actuator. With the
// air excluded, the dead time stands in for it and is fitted and named, but
// the verdict may not be confident: the excluded air, screened on the same
// training files, predicts as much of the gap away (verdict.excluded_stand_ins).
TEST(Diagnosis, AnEffectStandingInForAnExcludedCauseIsNotConfident) {
    const std::vector<DiagnosisFile> train{synthFile("upshift_2_3", {"oil_air:fraction=0.02"}, {}, 51)};
    const std::vector<DiagnosisFile> hold{synthFile("downshift_2_1", {"oil_air:fraction=0.02"}, {}, 52)};
    DiagnosisOptions o = only({"valve_deadtime"});
    o.toleranceSamples = 0;
    const DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2")), train, hold, o);
    const auto& v = r.report["verdict"];
    std::printf("air excluded: verdict %s (%s), stand-ins %s\n", v["effect"].get<std::string>().c_str(),
                v.value("confidence", "").c_str(), v.value("excluded_stand_ins", nlohmann::json()).dump().c_str());
    ASSERT_EQ(v["effect"], "valve_deadtime") << v.dump();  // the stand-in is named: else this proves nothing
    EXPECT_EQ(v["confidence"], "low");
    bool air = false;
    for (const auto& a : v["excluded_stand_ins"])
        if (a["effect"] == "oil_air") {
            air = true;
            EXPECT_GE(a["screen_gain"].get<double>(), 0.8 * a["named_screen_gain"].get<double>());
        }
    EXPECT_TRUE(air) << v["excluded_stand_ins"].dump();
    // Effects that do not touch the gearbox timing are not stand-ins.
    for (const auto& a : v["excluded_stand_ins"]) EXPECT_NE(a["effect"], "tyre");
}

TEST(Diagnosis, ReplayCacheRunsEachReplayOnceWhenThreadsAskForItTogether) {
    // Three files with the same commanded manoeuvre and sample times (one
    // record under three names) share every replay key; the nominal replays
    // run in parallel, so two threads ask for the same key at once. Each key
    // must be replayed once and every other request served as a hit: keys
    // nominal 1 and screening 2 (engine_delay at its typical size and four
    // times it, on the two training files); requests 3 + 4. Before, both
    // threads replayed and neither counted a hit.
    const DiagnosisFile a = synthFile("upshift_1_2", {}, {}, 41);
    DiagnosisFile b = a, c = a;
    b.path = "b.csv";
    c.path = "c.csv";
    DiagnosisOptions o = only({"engine_delay"});
    o.toleranceSamples = 0;
    o.refine = 0;  // no fits (never cached)
    o.cache = std::make_shared<ReplayCache>();
    const DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2")), {a, b}, {c}, o);
    EXPECT_EQ(o.cache->getMisses(), 3);
    EXPECT_EQ(o.cache->getHits(), 4);
    EXPECT_EQ(o.cache->size(), 3u);
    EXPECT_EQ(r.report["verdict"]["effect"], "none");  // the nominal model made the record
}

TEST(Diagnosis, EventTimesOfARightModelAgreeWithTheAutomaton) {
    // The nominal model's own record (noise on, exact parameters): each event
    // detected in the measured channels lies within two samples of the same
    // event in the replay, and the synchro starts where the automaton enters
    // Synchro2 (the paper's window), not where the piston passes the first
    // gear's synchro position on its way out (which a 5 ms sampling may or
    // may not catch).
    const std::vector<DiagnosisFile> train{synthFile("upshift_1_2", {}, {}, 51)};
    DiagnosisOptions o = only({"sync_mu"});
    o.toleranceSamples = 0;
    o.refine = 0;
    const DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2")), train, {}, o);
    const auto& ev = r.report["where"]["events"].at(0)["events"];
    std::printf("events: %s\n", ev.dump().c_str());
    for (const char* e : {"gear_out", "synchro_start", "synchro_end", "clutch_lock"}) {
        ASSERT_TRUE(ev.contains(e)) << e;
        EXPECT_LE(std::abs(ev[e]["offset_s"].get<double>()), 0.0101) << e;
    }
    const double ts = ev["synchro_start"]["nominal_s"];
    EXPECT_GE(ts, 0.125);
    EXPECT_LE(ts, 0.170);
    EXPECT_GT(ev["synchro_end"]["nominal_s"].get<double>(), ts + 0.02);
}

TEST(Diagnosis, CliRejectsBadInputsWithOneLineAndWritesNothing) {
    const fs::path d = scratch("bad");
    const Result a = run("diagnose --train " + (d / "missing.csv").string() + " --out " + (d / "out").string(), d);
    EXPECT_EQ(a.status, 2) << a.err;
    EXPECT_NE(a.err.find("missing.csv"), std::string::npos) << a.err;
    EXPECT_EQ(std::count(a.err.begin(), a.err.end(), '\n'), 1) << a.err;
    // A real file, but an unknown effect to exclude.
    const Result s = run("synth --quiet --out " + (d / "a.csv").string(), d);
    ASSERT_EQ(s.status, 0) << s.err;
    const Result b =
        run("diagnose --train " + (d / "a.csv").string() + " --exclude backlashh --out " + (d / "out").string(), d);
    EXPECT_EQ(b.status, 2);
    EXPECT_NE(b.err.find("backlashh"), std::string::npos) << b.err;
    EXPECT_NE(b.err.find("unknown effect"), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(d / "out" / "report.json"));
    // A non-physical hypothesis (negative free play) is refused before any replay.
    const Result e = run("diagnose --train " + (d / "a.csv").string() +
                             " --evaluate backlash:lash=-0.01 --no-plot --out " + (d / "out").string(),
                         d);
    EXPECT_EQ(e.status, 2) << e.err;
    EXPECT_NE(e.err.find("--evaluate"), std::string::npos) << e.err;
    EXPECT_NE(e.err.find("lash"), std::string::npos) << e.err;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << e.err;
    EXPECT_FALSE(fs::exists(d / "out" / "report.json"));
    // A numeric option out of its range: one line naming the option and the rule.
    const Result n = run("diagnose --train " + (d / "a.csv").string() +
                             " --calibrate --calibration-iterations 0 --out " + (d / "out").string(),
                         d);
    EXPECT_EQ(n.status, 2) << n.err;
    EXPECT_NE(n.err.find("--calibration-iterations: must be a number > 0, got '0'"), std::string::npos) << n.err;
    EXPECT_EQ(std::count(n.err.begin(), n.err.end(), '\n'), 1) << n.err;
    EXPECT_FALSE(fs::exists(d / "out" / "report.json"));
    // Refused before any replay: a tolerance spread that is not a tolerance
    // (NaN, zero, beyond ±50 %); screening sizes that do not start at the
    // typical one, are not strictly ascending or finite, or are more than six;
    // a ranking rule that is not one of the two.
    const std::vector<std::pair<std::string, std::string>> badOptions{
        {"--tolerance-spread", "nan"}, {"--tolerance-spread", "0"}, {"--tolerance-spread", "0.7"},
        {"--screen-sizes", "2,4"},     {"--screen-sizes", "1,4,2"}, {"--screen-sizes", "1,1"},
        {"--screen-sizes", "1,nan"},   {"--screen-sizes", "1,inf"}, {"--screen-sizes", "1,2,3,4,5,6,7"},
        {"--rank-by", "shrinkage"},    {"--evidence-alpha", "0"},   {"--evidence-alpha", "0.9"},
        {"--evidence-alpha", "nan"}};
    for (const auto& [option, bad] : badOptions) {
        const Result t = run("diagnose --train " + (d / "a.csv").string() + " " + option + " " + bad +
                                 " --no-plot --out " + (d / "out").string(),
                             d);
        EXPECT_EQ(t.status, 2) << option << " " << bad << ": " << t.err;
        EXPECT_NE(t.err.find(option), std::string::npos) << t.err;
        EXPECT_EQ(std::count(t.err.begin(), t.err.end(), '\n'), 1) << t.err;
        EXPECT_FALSE(fs::exists(d / "out" / "report.json"));
    }
}
