// Effect signatures: computed by simulation. An effect at its off value moves
// nothing (same code path: score exactly 0); the sensor delay, which leaves
// the model untouched, moves the channels that change fast in the phases
// where they change, and not those it cannot: a delay of a constant is the
// constant.
#include "io/Scenario.h"
#include "model/Effects.h"
#include "model/Parameters.h"
#include "studies/EffectSignatures.h"

#define AMT_CLI_SUITE "test_signatures"
#include "support/CliHarness.h"
#include "support/PaperScenario.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

using namespace amt::testing;

namespace {
double score(const amt::EffectSignature& e, const std::string& ch, const std::string& ph) {
    for (const amt::SignatureCell& c : e.cells)
        if (c.channel == ch && c.phase == ph) return c.score;
    return -1;
}
}  // namespace

TEST(Signatures, OffEffectMovesNothingAndSensorDelayMovesFastChannels) {
    const amt::Scenario sc = paperUpshift();
    const amt::Parameters p = paramsOf(sc);
    amt::SignatureOptions o;
    o.effects = {"sensor_delay:delay=0", "sensor_delay"};
    o.threads = 2;
    const amt::SignatureResult r = amt::computeSignatures(p, sc, o);
    ASSERT_EQ(r.effects.size(), 2u);
    for (const amt::EffectSignature& e : r.effects) ASSERT_TRUE(e.error.empty()) << e.error;
    ASSERT_FALSE(r.effects[0].cells.empty());
    for (const amt::SignatureCell& c : r.effects[0].cells) EXPECT_EQ(c.score, 0.0) << c.channel << " " << c.phase;
    EXPECT_TRUE(r.effects[0].above(r.threshold).empty());

    const amt::EffectSignature& d = r.effects[1];
    // The piston crosses neutral (~12 mm in ~50 ms): 10 ms late is millimetres against a 10 µm sensor.
    EXPECT_GT(score(d, "x_p", "neutral"), 50.0);
    // The engine is pulled down by the slipping clutch: tens of rad/s per 0.1 s.
    EXPECT_GT(score(d, "omega_e", "clutch_closing"), 3.0);
    // i_2 = 0 throughout: valve 2 stays at tank and its line sees only the small flow the
    // piston displaces from chamber 2, so a delay moves p_u2 by less than the sensor noise.
    EXPECT_LT(score(d, "p_u2", "engaged_before"), 1.0);
    const auto moved = d.above(r.threshold);
    ASSERT_FALSE(moved.empty());
    for (std::size_t k = 1; k < moved.size(); ++k) EXPECT_GE(moved[k - 1].score, moved[k].score);
    const nlohmann::json j = r.toJson();
    EXPECT_EQ(j["effects"][1]["effect"], "sensor_delay");
    EXPECT_EQ(j["effects"][1]["moves"].size(), moved.size());
}

// `amtsim effects` lists every catalogue effect with its keys, units and ranges.
TEST(Signatures, EffectsListing) {
    const fs::path d = scratch("list");
    const Result r = run("effects", d);
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* s : {"backlash [drivetrain]", "effects.backlash_lash", "sensor_delay [sensors]",
                          "valve_hysteresis", "seal_friction", "typical"})
        EXPECT_NE(r.out.find(s), std::string::npos) << s;
    const Result j = run("effects --json", d);
    ASSERT_EQ(j.status, 0) << j.err;
    const auto js = nlohmann::json::parse(j.out);
    EXPECT_GE(js.size(), 10u);
    EXPECT_EQ(js[0]["params"][0]["key"], "effects.backlash_lash");
}

// Every model effect at its typical size moves the channels its physics
// reaches, and not those it cannot: the clutch actuator is driven by p_cp
// alone (nothing feeds back into x_c2), the synchroniser scale cannot act
// before the first Synchro state, and a slip-dependent μ not before the
// clutch first slips.
TEST(Signatures, EachEffectMovesWhatItReachesAndNothingElse) {
    const amt::Scenario sc = paperUpshift();
    const amt::Parameters p = paramsOf(sc);
    amt::SignatureOptions o;
    for (const amt::EffectInfo& e : amt::effectCatalogue())
        if (e.name != "sensor_delay") o.effects.push_back(e.name);
    o.threads = 2;
    const amt::SignatureResult r = amt::computeSignatures(p, sc, o);
    ASSERT_EQ(r.effects.size(), o.effects.size());
    auto maxOver = [](const amt::EffectSignature& e, const std::string& ch, const std::vector<std::string>& phases) {
        double m = 0;
        for (const amt::SignatureCell& c : e.cells)
            if ((ch.empty() || c.channel == ch) &&
                (phases.empty() || std::count(phases.begin(), phases.end(), c.phase)))
                m = std::max(m, c.score);
        return m;
    };
    // What each effect must move (channel, any phase), from where it acts.
    const std::map<std::string, std::vector<std::string>> reaches{
        {"backlash", {"omega_g1"}},      {"tyre", {"omega_w"}},       {"engine_delay", {"omega_e"}},
        {"clutch_mu_slip", {"omega_e"}}, {"oil_air", {"x_p", "p_1"}}, {"valve_deadtime", {"x_p", "p_1"}},
        {"valve_hysteresis", {"x_p"}},   {"seal_friction", {"x_p"}},  {"sync_mu", {"omega_g1"}}};
    for (const amt::EffectSignature& e : r.effects) {
        ASSERT_TRUE(e.error.empty()) << e.effect << ": " << e.error;
        for (const std::string& ch : reaches.at(e.effect))
            EXPECT_GT(maxOver(e, ch, {}), r.threshold) << e.effect << " should move " << ch;
        // Numerical noise of a different step sequence only: far below the sensor σ.
        EXPECT_LT(maxOver(e, "x_c2", {}), 0.1) << e.effect << " cannot reach the clutch plate";
    }
    const std::vector<std::string> beforeSynchro{"engaged_before", "clutch_opening", "disengagement", "neutral"};
    for (const amt::EffectSignature& e : r.effects) {
        if (e.effect == "sync_mu") EXPECT_LT(maxOver(e, "", beforeSynchro), 1e-9);
        if (e.effect == "clutch_mu_slip") EXPECT_LT(maxOver(e, "", {"engaged_before", "disengagement"}), 1e-9);
    }
}

// valueAtMagnitude's "twice the effect" for a stiffness: the tyre's effect
// is its compliance, so its magnitude 2 is half the stiffness and moves the
// recorded channels more (pooled RMS over every channel × phase), while
// twice the stiffness — what "twice" gave before `inverse` — moves them less.
// (No such test across the catalogue: backlash 0.08 rad moves the pooled
// channels of this upshift less than 0.04 does, its re-timing is not monotonic.)
TEST(Signatures, HalfTheTyreStiffnessIsTheLargerEffect) {
    const amt::Scenario sc = paperUpshift();
    const amt::Parameters p = paramsOf(sc);
    const amt::EffectParam& k = amt::findEffect("tyre").params.front();
    EXPECT_DOUBLE_EQ(amt::valueAtMagnitude(k, 2), k.typical / 2);
    EXPECT_DOUBLE_EQ(amt::valueAtMagnitude(k, 100), k.min);  // clamped
    EXPECT_DOUBLE_EQ(amt::valueAtMagnitude(amt::findEffect("backlash").params.front(), 2), 0.08);
    EXPECT_DOUBLE_EQ(amt::valueAtMagnitude(amt::findEffect("sync_mu").params.front(), 4), 0.4);  // clamped
    amt::SignatureOptions o;
    for (double v : {amt::valueAtMagnitude(k, 1), amt::valueAtMagnitude(k, 2), 2 * k.typical})
        o.effects.push_back(fmt::format("tyre:stiffness={:.17g}", v));
    o.threads = 2;
    const amt::SignatureResult r = amt::computeSignatures(p, sc, o);
    ASSERT_EQ(r.effects.size(), 3u);
    auto pooled = [](const amt::EffectSignature& e) {
        EXPECT_TRUE(e.error.empty()) << e.spec << ": " << e.error;
        double s2 = 0;
        for (const amt::SignatureCell& c : e.cells) s2 += c.score * c.score;
        return std::sqrt(s2 / double(std::max<std::size_t>(e.cells.size(), 1)));
    };
    const double typical = pooled(r.effects[0]), twice = pooled(r.effects[1]), stiffer = pooled(r.effects[2]);
    EXPECT_GT(twice, 1.2 * typical);
    EXPECT_LT(stiffer, typical);
}
