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
