// The diagnosis on closed-loop records (issue 34): the truth's shift
// controller reacts to a slip-dependent clutch friction, the rig records the
// commands it gave, and the diagnosis — replaying those commands through the
// nominal plant — still names the effect. Label study: a few dozen replays.
//
// The record logs the controller's 1 ms zero-order-hold commands at its
// samples, marked held, and the replay holds them (studies/Replay.h): the
// nominal replay retraces a noise-free record to the solver's tolerance
// (test_shift_control: AClosedLoopRecordReplaysOnTheCommandsItLogged), so the
// sensor noise is the only scale the effect is measured against. (With the
// 5 ms record interpolated linearly it failed: verdict `unexplained`.)
#include "diagnosis/Diagnosis.h"
#include "support/DiagnosisTesting.h"
#include "support/PaperScenario.h"

#include <gtest/gtest.h>

using namespace amt;
using namespace amt::testing;

TEST(ClosedLoopDiagnosis, NamesASlipDependentClutchFrictionFromClosedLoopRecords) {
    const std::vector<DiagnosisFile> train{
        synthFile("upshift_1_2_closed_loop", {"clutch_mu_slip:slope=0.003"}, {}, 21)};
    const std::vector<DiagnosisFile> hold{synthFile("upshift_2_3_closed_loop", {"clutch_mu_slip:slope=0.003"}, {}, 22)};
    DiagnosisOptions o = only({"clutch_mu_slip", "engine_delay", "sync_mu"});
    o.toleranceSamples = 0;  // exact nominal parameters: the sensor noise is the only scale
    const DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2_closed_loop")), train, hold, o);
    const auto& v = r.report["verdict"];
    std::printf("verdict %s, held-out shrink %.3f\n", v["effect"].get<std::string>().c_str(),
                v["holdout_shrink"].get<double>());
    ASSERT_EQ(v["effect"], "clutch_mu_slip");
    EXPECT_NEAR(v["params"]["slope"]["value"].get<double>(), 3e-3, 0.6e-3);
    EXPECT_GE(v["holdout_shrink"].get<double>(), 0.5);
}

// Closed-loop records of a unit drawn within ±5 % (every parameter, seed 41),
// diagnosed as the CLI does by default: the whole catalogue, the tolerance
// band of 12 draws (seeds 1000–1011, none of them the unit's), default fits.
// The model shares nothing with the data but the nominal values.
namespace {

DiagnosisResult diagnosePerturbedUnit(const std::string& effect) {
    const std::vector<DiagnosisFile> train{synthFile("upshift_1_2_closed_loop", {effect}, 41, 21)};
    const std::vector<DiagnosisFile> hold{synthFile("upshift_2_3_closed_loop", {effect}, 41, 22)};
    DiagnosisOptions o;
    o.threads = 2;
    o.progress = [](const std::string& s) { std::fprintf(stderr, "%s\n", s.c_str()); };
    DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2_closed_loop")), train, hold, o);
    std::printf("%s\n", r.markdown.c_str());
    return r;
}

}  // namespace

// An engine torque delay at its typical size (15 ms): the controller's torque
// requests reach the shafts late, which no slip loop takes back.
TEST(ClosedLoopDiagnosis, NamesAnEngineDelayOnAPerturbedUnitWithTheToleranceBand) {
    const DiagnosisResult r = diagnosePerturbedUnit("engine_delay:delay=0.015");
    const auto& v = r.report["verdict"];
    ASSERT_EQ(v["effect"], "engine_delay");
    EXPECT_NEAR(v["params"]["delay"]["value"].get<double>(), 0.015, 0.005);
    EXPECT_GE(v["holdout_shrink"].get<double>(), 0.5);
}

// The slip-dependent friction of the nominal-unit case above, on the ±5 %
// unit: the slip loop closes the clutch to what the slip needs, so the records
// keep a signature below the unit's tolerance; the verdict must stay `none`
// (no alarm) and the report must say the size is not within what the files see.
TEST(ClosedLoopDiagnosis, ASlipFrictionTheSlipLoopHidesOnAPerturbedUnitIsNoneAndSaidToBeUnseen) {
    const DiagnosisResult r = diagnosePerturbedUnit("clutch_mu_slip:slope=0.003");
    EXPECT_EQ(r.report["verdict"]["effect"], "none");
    bool seen = false;
    for (const auto& c : r.report["ranking"])
        if (c["effect"] == "clutch_mu_slip") {
            seen = true;
            EXPECT_TRUE(c["detectability"]["magnitude"].is_null()) << c["detectability"].dump();
            // The truth's 1.5 × typical lies below what the files can see.
            const auto& sig = c["detectability"]["signature"];
            for (const auto& m : sig)
                if (m["magnitude"].get<double>() == 1.5)
                    EXPECT_LT(m["rms"].get<double>(), c["detectability"]["threshold"].get<double>());
        }
    EXPECT_TRUE(seen);
}
