/** @file
Soak study (label `study`, several minutes of wall time): the 120 s drive
cycle examples/scenarios/drive_cycle_120s.yaml, twelve shifts
1-2-3-4-5-6-5-4-3-2-1-2-3 with every actuator in the loop, run once. Asserts
that the solver never fails, that there are at least twelve shifts (gearbox
transitions Synchro k → Engaged k) reaching each of Engaged1..Engaged6, that
the energy balance closes to 1e-3 relative, that every scenario check passes,
and that memory is flat: the resident set (VmRSS, MB) grows from the 30 s to
the 120 s checkpoint by no more than the trace's own storage plus 20 MB.
Wall time is printed, never asserted (bench/bench_soak.cpp measures it).
*/
#include "core/ProcessMemory.h"
#include "core/SimulationError.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/ScenarioChecks.h"
#include "studies/ScenarioRun.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>

namespace {

/** Smallest power of two >= n (a std::vector grown by push_back doubles). */
double capacity(double n) { return std::exp2(std::ceil(std::log2(std::max(n, 1.0)))); }

}  // namespace

TEST(SoakStudy, DriveCycle120sTwelveShiftsFlatMemoryClosedEnergy) {
    const amt::Scenario sc =
        amt::Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/drive_cycle_120s.yaml");
    ASSERT_GE(sc.duration, 120.0);
    amt::Parameters p = amt::Parameters::defaults();  // as amtsim: defaults, scenario overrides, validate
    sc.applyParameterOverrides(p);
    p.validate();

    double rss30 = NAN, rss120 = NAN;
    std::size_t rows30 = 0;
    std::size_t samples = 0;
    auto progress = [&](double t, double) {
        ++samples;
        if (std::isnan(rss30) && t >= 30.0 - 1e-9)
            rss30 = amt::residentSetMB(), rows30 = samples + 1;  // + the t = 0 row
        if (t >= 120.0 - 1e-9) rss120 = amt::residentSetMB();
    };
    amt::ScenarioRunResult r;
    ASSERT_NO_THROW(r = amt::runScenario(p, sc, progress)) << "solver failure in the drive cycle";

    int shifts = 0;
    std::set<std::string> engaged;
    for (const auto& e : r.events.getEvents())
        if (e.subsystem == "gearbox" && e.to.rfind("Engaged", 0) == 0) {
            engaged.insert(e.to);
            shifts += e.from.rfind("Synchro", 0) == 0;
        }
    EXPECT_GE(shifts, 12);
    for (int k = 1; k <= 6; ++k) EXPECT_EQ(engaged.count("Engaged" + std::to_string(k)), 1u) << "gear " << k;

    const double residual = r.summary["energy"]["relative_residual"].get<double>();
    EXPECT_LT(residual, 1e-3);

    for (const amt::CheckResult& c : amt::evaluateChecks(sc, p, r))
        EXPECT_TRUE(c.passed) << c.name << ": " << c.value << " " << c.text << " (limit " << c.limit << ") "
                              << c.detail;

    // Memory: the only thing that should grow is the recorded trace, one
    // double per numeric signal and one std::string (32 B, names fit the
    // small-string buffer) per discrete signal per row, in vectors whose
    // capacity doubles. Its growth from 30 s to 120 s is bounded by the
    // capacity at 120 s; 20 MB on top absorbs allocator slack (glibc keeps
    // freed arenas) and the event log. A leak per step (~1e5 steps) or per
    // event (~1e3) of even a few hundred bytes would exceed it.
    ASSERT_FALSE(std::isnan(rss30));
    ASSERT_FALSE(std::isnan(rss120));
    const double rows = double(r.trace.getNumRows());
    double bytesPerRow = 8;  // time
    for (const amt::Signal& s : r.trace.getSignals()) bytesPerRow += s.text ? 32 : 8;
    const double traceMB = bytesPerRow * capacity(rows) / (1024.0 * 1024.0);
    std::printf(
        "soak: %zu samples (%zu at 30 s), %d shifts, residual %.3e, VmRSS %.1f MB at 30 s, %.1f MB at 120 s "
        "(growth %.1f MB, bound %.1f MB), %.1f s wall (%.3f s per simulated s)\n",
        std::size_t(rows), rows30, shifts, residual, rss30, rss120, rss120 - rss30, traceMB + 20.0, r.stats.wallSeconds,
        r.stats.wallSeconds / sc.duration);
    EXPECT_LT(rss120 - rss30, traceMB + 20.0);
}
