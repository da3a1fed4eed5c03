// Identification uncertainty on a real unit (issue 36,
// studies/IdentificationUncertainty): bench records of units whose every
// parameter is within ±5 %, fitted from nominal. The reported standard error
// (noise and the unfitted parameters' tolerance) covers the truth within 3 of
// them; the noise-only error alone does not. A record that the model cannot
// follow is flagged as a misfit with the channels and phases carrying it.
#include "support/IdentifyTesting.h"

#include <gtest/gtest.h>

using namespace amt::testing;

// Two valve-step units (the valve bench's own nuisance keys, for time): 4 fits.
TEST(IdentifyUncertainty, StandardErrorWithToleranceCoversTheTruth) {
    printCoverageHeader();
    int covered = 0, coveredByNoise = 0, n = 0;
    for (const std::uint64_t seed : {41ull, 2ull})
        for (const CoverageRow& r : fitPerturbedUnit("valve_step", {"valve.kf", "pipeline.beta_p"},
                                                     amt::SubsystemKind::Whole, seed, valveBenchNuisance())) {
            ++n;
            covered += r.covered();
            coveredByNoise += std::abs(r.value - r.truth) <= 3 * r.stdErrorNoise;
            EXPECT_GT(r.stdError, r.stdErrorNoise);
        }
    EXPECT_EQ(covered, n);             // every fit's truth within 3 reported SE
    EXPECT_LT(coveredByNoise, n / 2);  // the noise alone misses most: the tolerance matters
}

namespace {

/** valve.kf fitted (noise only) to a valve-step record at 1 kHz with noise, the truth made by `set` and `effect`. */
amt::IdentifyResult fitValveGain(const std::string& set, const std::vector<std::string>& effects) {
    const amt::Scenario sc = amt::Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/benches/valve_step.yaml");
    amt::Parameters p = amt::Parameters::defaults();
    sc.applyParameterOverrides(p);
    p.validate();
    amt::Parameters truth = p;
    truth.setScalar(set.substr(0, set.find('=')), std::stod(set.substr(set.find('=') + 1)));
    amt::SynthOptions so;
    so.effects = effects;
    so.noiseSeed = 5;
    so.sampleTime = 0.001;
    so.channels = "bench";
    so.origin = "valve_step.csv";
    const amt::MeasuredData d = amt::synthesize(truth, sc, so).data;
    amt::IdentifyOptions o;
    o.keys = {"valve.kf"};
    o.fit.threads = 2;
    o.tolerance = 0;
    return amt::identifyParameters(p, sc, {d}, o);
}

}  // namespace

// A valve dead time the model lacks leaves a residual noise does not explain:
// flagged, with the pressure channels and the current's steps carrying it,
// and the noise standard error widened; the same record without it is not.
TEST(IdentifyUncertainty, MisfitIsFlaggedWithItsChannelsAndPhases) {
    const amt::IdentifyResult clean = fitValveGain("valve.kf=9.4", {});
    EXPECT_FALSE(clean.uncertainty.misfit.flagged) << clean.uncertainty.misfit.rms;
    EXPECT_LT(clean.uncertainty.misfit.rms, amt::kMisfitRms);
    EXPECT_EQ(clean.uncertainty.misfit.widen, 1.0);
    EXPECT_TRUE(clean.identified(0));

    const amt::IdentifyResult late = fitValveGain("valve.kf=9.4", {"valve_deadtime:delay=0.004"});
    const amt::Misfit& m = late.uncertainty.misfit;
    ASSERT_TRUE(m.flagged) << m.rms;
    EXPECT_GT(m.rms, amt::kMisfitRms);
    ASSERT_FALSE(m.cells.empty());
    bool pressure = false, step = false;
    for (const amt::MisfitCell& c : m.cells) {
        pressure |= c.channel == "p_1" || c.channel == "p_u1";
        step |= c.phase.find("i_1_") == 0;  // a rising or falling current, not a hold
        EXPECT_GT(c.rms, amt::kMisfitRms);
    }
    EXPECT_TRUE(pressure);
    EXPECT_TRUE(step);
    EXPECT_GT(m.widen, 1.5);  // the residual of a dead time is correlated over many samples
    EXPECT_NEAR(late.uncertainty.stdErrorNoise[0], late.fit.stdError[0] * m.widen, 1e-12 * late.fit.stdError[0]);
    const auto j = late.toJson();
    EXPECT_TRUE(j["misfit"]["flagged"].get<bool>());
    EXPECT_NE(late.toMarkdown().find("**Misfit**"), std::string::npos);
    bool warned = false;
    for (const std::string& w : late.fit.warnings) warned |= w.rfind("misfit:", 0) == 0;
    EXPECT_TRUE(warned);
}
