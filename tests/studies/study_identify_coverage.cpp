// Coverage of the identification's reported uncertainty (issue 36, label
// `study`, about 30 min on 2 cores): the three fits — valve.kf and
// pipeline.beta_p on the valve step bench, actuator.bvp on the free gear
// actuator stroke — on the bench records of unit 41 and units 1-20, each
// fitted from nominal values with every other parameter of the unit off
// nominal by up to ±5 %. The truth must lie within 3 reported standard
// errors in at least 95 % of the fits. Prints the table of
// docs/verification.md. AMT_COVERAGE_SEEDS="6-13" (or "6,9,12") runs those
// units only, so the study can be split across sessions or machines.
#include "support/IdentifyTesting.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <string>

namespace {

std::vector<std::uint64_t> seedsFromEnv(std::vector<std::uint64_t> all) {
    const char* e = std::getenv("AMT_COVERAGE_SEEDS");
    if (!e || !*e) return all;
    std::vector<std::uint64_t> out;
    std::stringstream ss(e);
    for (std::string item; std::getline(ss, item, ',');) {
        const std::size_t dash = item.find('-');
        const std::uint64_t a = std::stoull(item.substr(0, dash));
        const std::uint64_t b = dash == std::string::npos ? a : std::stoull(item.substr(dash + 1));
        for (std::uint64_t s = a; s <= b; ++s) out.push_back(s);
    }
    return out;
}

}  // namespace

TEST(IdentifyCoverageStudy, TruthWithinThreeStandardErrorsOnTwentyOneUnits) {
    std::vector<amt::testing::CoverageRow> rows;
    amt::testing::printCoverageHeader();
    std::vector<std::uint64_t> seeds{41};
    for (std::uint64_t s = 1; s <= 20; ++s) seeds.push_back(s);
    seeds = seedsFromEnv(seeds);
    for (const std::uint64_t seed : seeds) {
        for (const auto& r : amt::testing::fitPerturbedUnit("valve_step", {"valve.kf", "pipeline.beta_p"},
                                                            amt::SubsystemKind::Whole, seed))
            rows.push_back(r);
        for (const auto& r : amt::testing::fitPerturbedUnit("gear_actuator_stroke", {"actuator.bvp"},
                                                            amt::SubsystemKind::Gearbox, seed))
            rows.push_back(r);
    }
    int covered = 0, determined = 0, determinedCovered = 0;
    for (const auto& r : rows) {
        covered += r.covered();
        determined += r.determined;
        determinedCovered += r.determined && r.covered();
    }
    std::printf("covered %d / %zu fits (%.1f %%); identified %d, of them covered %d\n", covered, rows.size(),
                100.0 * covered / double(rows.size()), determined, determinedCovered);
    EXPECT_GE(double(covered), 0.95 * double(rows.size()));
}
