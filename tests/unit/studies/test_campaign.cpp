// A bench campaign (studies/Campaign, `amtsim calibrate`, issue 36) and the
// tolerance band drawn from its covariance (studies/ParameterCovariance,
// `diagnose --tolerance-from`): a unit whose every parameter is drawn within
// ±1 % is calibrated from its clutch actuator and clutch dyno records; each
// identified value's truth lies within 3 reported standard errors, the
// clamp load found first enters the dyno step with its own uncertainty, and a
// campaign out of the paper's order is refused before anything runs.
#include "studies/Campaign.h"
#include "studies/ParameterCovariance.h"
#include "studies/Synth.h"

#define AMT_CLI_SUITE "test_campaign"
#include "support/CliHarness.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace amt::testing;

namespace {

const std::string kBenches = std::string(AMT_SOURCE_DIR) + "/examples/benches/";
// A unit made to ±1 % (and the campaign told so): at ±5 % a single key per bench
// is not determined (3 SE of fc0 ≈ 22 %, of mu_c ≈ 17 %: the campaign says so).
constexpr double kSpread = 0.01;

/** Records of unit `seed` on the clutch actuator and the clutch dyno, and the campaign file fitting them. */
amt::Parameters writeCampaign(const fs::path& d, std::uint64_t seed, bool reversed) {
    amt::Parameters truth;
    for (const auto& [bench, noise] : {std::pair<std::string, int>{"clutch_stroke", 3}, {"clutch_dyno", 4}}) {
        const amt::Scenario sc = amt::Scenario::loadFile(kBenches + bench + ".yaml");
        amt::Parameters p = amt::Parameters::defaults();
        sc.applyParameterOverrides(p);
        p.validate();
        amt::SynthOptions so;
        so.perturbSeed = seed;
        so.perturbSpread = kSpread;
        so.noiseSeed = std::uint64_t(noise);
        so.channels = "bench";
        so.sampleTime = 0.002;
        so.origin = bench + ".csv";
        const amt::SynthResult r = amt::synthesize(p, sc, so);
        r.data.writeFiles((d / (bench + ".csv")).string());
        truth = r.truthParameters;
    }
    const std::string actuator = "  - scenario: " + kBenches +
                                 "clutch_stroke.yaml\n"
                                 "    data: [clutch_stroke.csv]\n"
                                 "    fit: [clutch.fc0]\n";
    const std::string dyno = "  - scenario: " + kBenches +
                             "clutch_dyno.yaml\n"
                             "    data: [clutch_dyno.csv]\n"
                             "    fit: [clutch.mu_c]\n";
    write(d / "campaign.yaml",
          "name: unit\ntolerance: 0.01\nsteps:\n" + (reversed ? dyno + actuator : actuator + dyno));
    return truth;
}

}  // namespace

TEST(Campaign, RecoversAUnitWithinItsReportedIntervals) {
    const fs::path d = scratch("recover");
    const amt::Parameters truth = writeCampaign(d, 7, false);
    const amt::Campaign c = amt::Campaign::loadFile((d / "campaign.yaml").string());
    ASSERT_EQ(c.steps.size(), 2u);
    EXPECT_EQ(c.steps[0].stage, 2);  // clutch actuator
    EXPECT_EQ(c.steps[1].stage, 3);  // clutch dyno
    const amt::CampaignResult r = amt::runCampaign(c, 2, {});
    ASSERT_FALSE(r.covariance.keys.empty());
    for (std::size_t i = 0; i < r.covariance.keys.size(); ++i) {
        const std::string& k = r.covariance.keys[i];
        const double se = std::sqrt(r.covariance.covariance(Eigen::Index(i), Eigen::Index(i)));
        const double err = r.calibrated.get(k) - truth.get(k);
        std::printf("%s: truth %.6g, calibrated %.6g +- %.3g (%+.2f SE); nominal off by %+.2f %%\n", k.c_str(),
                    truth.get(k), r.calibrated.get(k), se, err / se,
                    100 * (amt::Parameters::defaults().get(k) / truth.get(k) - 1));
        EXPECT_LE(std::abs(err), 3 * se) << k;
        EXPECT_LE(3 * se, 0.1 * std::abs(r.calibrated.get(k))) << k;  // identified: determined to 10 %
    }
    // The dyno step saw the clamp load with the actuator step's uncertainty, not ±5 %.
    const amt::IdentifyResult& dyno = r.steps[1];
    if (r.covariance.indexOf("clutch.fc0") >= 0) {
        const auto& keys = dyno.uncertainty.nuisanceKeys;
        const auto it = std::find(keys.begin(), keys.end(), "clutch.fc0");
        ASSERT_NE(it, keys.end());
        const double sd = dyno.uncertainty.nuisanceSd[std::size_t(it - keys.begin())];
        EXPECT_NEAR(sd, std::sqrt(r.covariance.covariance(0, 0)), 1e-12 * sd);
        EXPECT_LT(sd, kSpread / std::sqrt(3.0) * truth.clutch.fc0);
    }
    // The covariance reads back and is one (symmetric, semi-definite).
    const amt::ParameterCovariance back = amt::ParameterCovariance::fromJson(r.covarianceJson(), "covariance.json");
    EXPECT_EQ(back.keys, r.covariance.keys);
}

TEST(Campaign, CliRefusesACampaignOutOfThePapersOrderAndWritesNothing) {
    const fs::path d = scratch("order");
    writeCampaign(d, 7, true);
    Result r = run("calibrate --campaign " + (d / "campaign.yaml").string() + " --out " + (d / "out").string(), d);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("campaign.yaml:7: steps[2]: a clutch actuator step after a clutch dyno step"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(d / "out"));
    write(d / "bad.yaml", "steps:\n  - scenario: " + kBenches +
                              "clutch_stroke.yaml\n    data: [clutch_stroke.csv]\n    fitt: [clutch.fc0]\n");
    r = run("calibrate --campaign " + (d / "bad.yaml").string() + " --out " + (d / "out").string(), d);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("bad.yaml:4: steps[1].fitt: unknown key (did you mean 'fit'?)"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "out"));
}

// The band from a covariance: a key the campaign pinned spreads as its
// covariance says, around its calibrated value, and correlated as it says;
// every other key keeps its ±5 % draw, unchanged.
TEST(ToleranceFromCovariance, ATightCovarianceNarrowsExactlyItsKeys) {
    const amt::Parameters p = amt::Parameters::defaults();
    amt::ParameterCovariance cov;
    cov.keys = {"valve.kf", "pipeline.beta_p"};
    const double sk = 1e-3 * p.valve.kf, sb = 2e-3 * p.pipeline.beta_p;
    cov.covariance.resize(2, 2);
    cov.covariance << sk * sk, 0.8 * sk * sb, 0.8 * sk * sb, sb * sb;
    const int n = 400;
    double mk = 0, mb = 0, vk = 0, vb = 0, ckb = 0, maxOther = 0, maxOtherUnchanged = 0;
    for (int s = 0; s < n; ++s) {
        amt::Parameters a = p, b = p;
        amt::perturbWithCovariance(a, 1000 + std::uint64_t(s), 0.05, cov);
        amt::perturbParameters(b, 1000 + std::uint64_t(s), 0.05);
        const double dk = a.valve.kf - p.valve.kf, db = a.pipeline.beta_p - p.pipeline.beta_p;
        mk += dk / n, mb += db / n, vk += dk * dk / n, vb += db * db / n, ckb += dk * db / n;
        maxOther = std::max(maxOther, std::abs(a.get("valve.Ac") / p.get("valve.Ac") - 1));
        maxOtherUnchanged = std::max(maxOtherUnchanged, std::abs(a.get("valve.Ac") - b.get("valve.Ac")));
    }
    EXPECT_NEAR(std::sqrt(vk), sk, 0.15 * sk);
    EXPECT_NEAR(std::sqrt(vb), sb, 0.15 * sb);
    EXPECT_NEAR(mk, 0, 0.2 * sk);
    EXPECT_NEAR(ckb / std::sqrt(vk * vb), 0.8, 0.06);
    EXPECT_GT(maxOther, 0.04);          // an uncalibrated key still spans ±5 %
    EXPECT_EQ(maxOtherUnchanged, 0.0);  // with the same draw as without a covariance
}
