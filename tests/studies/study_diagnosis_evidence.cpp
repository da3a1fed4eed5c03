// The diagnosis's evidence beside the global gap, end to end (issue 38; label `study`,
// minutes each): a valve dead time whose evidence lies in the shift events and one
// cell, the same unit without it (no false alarm), and a falling μ(slip) that only the
// training manoeuvres can see.
#include "diagnosis/Diagnosis.h"
#include "io/ParameterFile.h"
#include "studies/Synth.h"

#include "support/DiagnosisTesting.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>

using namespace amt;
using namespace amt::testing;

namespace {

/** A record of the whole manoeuvre (synthFile cuts at 0.45 s, before a launch has locked). */
DiagnosisFile wholeFile(const std::string& scenario, const std::vector<std::string>& effects, std::uint64_t perturb,
                        std::uint64_t noise) {
    const Scenario sc = library(scenario);
    SynthOptions o;
    o.effects = effects;
    o.perturbSeed = perturb;
    o.noiseSeed = noise;
    o.origin = scenario + ".csv";
    SynthResult r = synthesize(paramsOf(sc), sc, o);
    return DiagnosisFile{scenario + ".csv", std::move(r.data), sc};
}

DiagnosisOptions candidates(const std::vector<std::string>& allowed) {
    DiagnosisOptions o = only(allowed);
    o.refine = 2;
    o.maxEvaluations = 10;
    return o;  // 12 tolerance draws, as by default: the evidence's null is estimated from them
}

void print(const char* name, const DiagnosisResult& r) {
    const nlohmann::json& ev = r.report["where"]["evidence"];
    std::printf(
        "%s: verdict %s\n  training: global %.3g, events RMS %.3g sigma (p %.2g), cell p %.2g\n"
        "  held out: global %.3g, events RMS %.3g sigma (p %.2g), cell p %.2g\n",
        name, r.report["verdict"].dump().c_str(), ev["training"]["global_gap"].get<double>(),
        ev["training"]["event_gap"].get<double>(), ev["training"]["event_p"].get<double>(),
        ev["training"]["local_p"].get<double>(), ev["holdout"]["global_gap"].get<double>(),
        ev["holdout"]["event_gap"].get<double>(), ev["holdout"]["event_p"].get<double>(),
        ev["holdout"]["local_p"].get<double>());
}

}  // namespace

// The unit: a 16 ms valve dead time on a ±5 % unit, trained on the 1→2
// upshift at 200 and 260 N·m, held out at 120 N·m. Its global gaps stay near 1.2
// (the verdict was `none`), while gear out and synchro start are 2–5 σ late in
// every file and x_p in neutral is 4 σ_tot.
TEST(DiagnosisEvidence, ADeadTimeSeenInTheEventsIsNamedAndItsUnitAloneIsNone) {
    const Parameters p = paramsOf(library("upshift_1_2"));
    const std::vector<std::string> dt{"valve_deadtime:delay=0.016"};
    const DiagnosisOptions o = candidates({"valve_deadtime", "engine_delay", "sync_mu"});
    const DiagnosisResult r =
        diagnose(p, {wholeFile("upshift_1_2", dt, 7, 11), wholeFile("upshift_1_2_high", dt, 7, 12)},
                 {wholeFile("upshift_1_2_low", dt, 7, 13)}, o);
    print("dead time", r);
    const nlohmann::json& v = r.report["verdict"];
    EXPECT_EQ(v["effect"], "valve_deadtime");
    EXPECT_LT(r.report["where"]["evidence"]["holdout"]["global_gap"].get<double>(), 2.0);  // not the global gap
    if (v["effect"] == "valve_deadtime") {
        const nlohmann::json& d = v["params"]["delay"];
        EXPECT_LT(std::abs(d["value"].get<double>() - 0.016), 3 * d["std_error"].get<double>()) << d.dump();
    }
    // The same unit without the dead time: nothing beyond noise and tolerance.
    const DiagnosisResult n =
        diagnose(p, {wholeFile("upshift_1_2", {}, 7, 11), wholeFile("upshift_1_2_high", {}, 7, 12)},
                 {wholeFile("upshift_1_2_low", {}, 7, 13)}, o);
    print("its unit alone", n);
    EXPECT_EQ(n.report["verdict"]["effect"], "none");
}

// A falling μ(slip) (−1.5e-3 s/rad, the judder case) trained on an upshift and a
// launch, held out on a downshift and a tip-in that hardly slip: the screen sees
// the negative slope, and the held-out files, which cannot test it, are no
// contradiction: named with low confidence, the manoeuvre that would test it said.
TEST(DiagnosisEvidence, AFallingFrictionTheHeldOutFilesCannotSeeIsNamedWithLowConfidence) {
    const Parameters p = paramsOf(library("upshift_1_2"));
    const std::vector<std::string> mu{"clutch_mu_slip:slope=-0.0015"};
    const DiagnosisOptions o = candidates({"clutch_mu_slip", "engine_delay", "sync_mu"});
    const DiagnosisResult r = diagnose(p, {wholeFile("upshift_1_2", mu, 9, 21), wholeFile("launch_1", mu, 9, 22)},
                                       {wholeFile("downshift_2_1", mu, 9, 23), wholeFile("tipin_2", mu, 9, 24)}, o);
    print("falling mu(slip)", r);
    const nlohmann::json& v = r.report["verdict"];
    EXPECT_EQ(v["effect"], "clutch_mu_slip");
    EXPECT_EQ(v.value("confidence", ""), "low");
    ASSERT_TRUE(v.contains("holdout_could_not_test")) << v.dump();
    EXPECT_EQ(v["holdout_could_not_test"]["files"].size(), 2u);
    if (v["effect"] == "clutch_mu_slip") EXPECT_LT(v["params"]["slope"]["value"].get<double>(), 0);
    // Its detectable size is said for both signs.
    for (const nlohmann::json& c : r.report["ranking"])
        if (c["effect"] == "clutch_mu_slip") {
            EXPECT_TRUE(c["detectability"].contains("magnitude_negative"));
            EXPECT_FALSE(c["detectability"]["magnitude_negative"].is_null()) << c["detectability"].dump();
        }
}
