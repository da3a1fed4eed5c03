// Nuisance calibration (DiagnosisOptions::calibrate, default off): the effect
// size recovered on a unit with one parameter off nominal, fitted jointly with
// that parameter. A study (label `study`): one case takes 6-8 min on 2 cores,
// more than a default-suite test should (docs/verification.md).
#include "diagnosis/Diagnosis.h"
#include "io/ParameterFile.h"
#include "support/DiagnosisTesting.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace amt;
using namespace amt::testing;

TEST(Diagnosis, NuisanceCalibrationRecoversTheEffectSizeUnderAPerturbedParameter) {
    // Truth: μ rising 2e-3 per rad/s of slip on a vehicle whose clutch
    // friction coefficient is 5 % above nominal (one nuisance parameter off).
    // Fitted alone, the slope absorbs the larger μ_c; fitted jointly with μ_c
    // (prior: the ±5 % tolerance) both are recovered.
    const Parameters nominal = paramsOf(library("upshift_1_2"));
    const std::string muc = fmt::format("clutch.mu_c={:.17g}", 1.05 * nominal.get("clutch.mu_c"));
    const std::vector<DiagnosisFile> train{synthFile("upshift_1_2", {"clutch_mu_slip:slope=0.002"}, {}, 41, {muc})};
    const std::vector<DiagnosisFile> hold{synthFile("upshift_1_2_high", {"clutch_mu_slip:slope=0.002"}, {}, 42, {muc})};
    DiagnosisOptions o = only({"clutch_mu_slip"});
    o.toleranceSamples = 0;
    const DiagnosisResult plain = diagnose(nominal, train, hold, o);
    o.calibrate = true;
    o.nuisance = {"clutch.mu_c"};
    const DiagnosisResult cal = diagnose(nominal, train, hold, o);
    auto slopeOf = [](const DiagnosisResult& r) {
        for (const auto& j : r.report["ranking"])
            if (j["effect"] == "clutch_mu_slip" && j["fitted"].get<bool>())
                return j["params"]["slope"]["value"].get<double>();
        return double(NAN);
    };
    const double s0 = slopeOf(plain), s1 = slopeOf(cal);
    const auto& c = cal.report["ranking"][0]["calibrated"];
    const double u = c["nuisance"]["clutch.mu_c"];
    std::printf("slope alone %.4g, calibrated %.4g (mu_c %+.4f), verdict %s, shrink vs null %.3f, vs nominal %.3f\n",
                s0, s1, u, cal.report["verdict"]["effect"].get<std::string>().c_str(),
                cal.report["ranking"][0]["shrink"].get<double>(), c["shrink_vs_nominal"].get<double>());
    // Measured: alone 2.78e-3 (+39 %), calibrated 2.02e-3 (+1 %), μ_c +4.9 %:
    // the fit from the null's point (μ_c at +5 %, where the null put it) wins
    // over the one from the nominal point (slope 3e-3, μ_c −1.5 %, 2 × the cost).
    // With Je and kcg as decoys the fit stops at their bounds (Je −5 %, kcg
    // +5 %, slope 1.44e-3) at a cost 1.5 × the truth's: a local minimum of the
    // box, not a better explanation (docs/diagnosis.md §5).
    EXPECT_NEAR(s1, 0.002, 0.0002);
    EXPECT_NEAR(u, 0.05, 0.005);
    EXPECT_GT(std::abs(s0 - 0.002), 3 * std::abs(s1 - 0.002));
    EXPECT_EQ(cal.report["verdict"]["effect"], "clutch_mu_slip");
    EXPECT_TRUE(cal.report.contains("calibration"));
}
