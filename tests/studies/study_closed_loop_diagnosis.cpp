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
