// The project's CVODE driver on the whole plant (the default 1st -> 2nd
// upshift) against Simbody's CPodes at a 100x tighter accuracy: the gearbox
// and clutch events at the same times (0.5 ms, issue 33's bound), the shaft
// speeds within 0.1 rad/s, the energy account closed to 1e-6 of its
// throughput, and every contact ending in the reference's mode.
#include "studies/ScenarioRun.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using namespace amt;

namespace {

ScenarioRunResult runDefault(const std::string& integrator, double accuracy) {
    const Scenario sc = Scenario::loadFile(AMT_SOURCE_DIR "/examples/scenarios/upshift_1_2.yaml");
    Parameters p = Parameters::defaults();
    sc.applyParameterOverrides(p);
    p.solver.integrator = integrator;
    p.solver.accuracy = accuracy;
    p.validate();
    return runScenario(p, sc);
}

/** Times of each (subsystem, from, to) kind of event, in order. */
std::map<std::string, std::vector<double>> eventsOf(const EventLog& log, const std::string& prefix) {
    std::map<std::string, std::vector<double>> m;
    for (const LoggedEvent& e : log.getEvents())
        if (e.subsystem.rfind(prefix, 0) == 0) m[e.subsystem + ":" + e.from + "->" + e.to].push_back(e.time);
    return m;
}

/** The mode each contact is left in (its last logged transition's target). */
std::map<std::string, std::string> finalContactModes(const EventLog& log) {
    std::map<std::string, std::string> m;
    for (const LoggedEvent& e : log.getEvents())
        if (e.subsystem.rfind("contact:", 0) == 0 && e.to != "impact") m[e.subsystem] = e.to;
    return m;
}

}  // namespace

TEST(CvodePlant, DefaultShiftMatchesTightCpodes) {
    const ScenarioRunResult run = runDefault("cvode", 1e-6);
    const ScenarioRunResult ref = runDefault("cpodes", 1e-8);
    std::printf("cvode: %ld steps, %ld realisations (%ld for %ld Jacobians); cpodes 1e-8: %ld steps, %ld\n",
                run.stats.steps, run.stats.realizations, run.stats.jacobianRealizations, run.stats.jacobianEvaluations,
                ref.stats.steps, ref.stats.realizations);
    for (const char* sub : {"gearbox", "clutch"}) {
        const auto a = eventsOf(run.events, sub), b = eventsOf(ref.events, sub);
        ASSERT_EQ(a.size(), b.size()) << sub;
        for (const auto& [kind, times] : b) {
            ASSERT_EQ(a.count(kind), 1u) << kind;
            ASSERT_EQ(a.at(kind).size(), times.size()) << kind;
            for (std::size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(a.at(kind)[i], times[i], 0.5e-3) << kind;
        }
    }
    double worst = 0;
    for (const char* w : {"omega_e", "omega_c1", "omega_c2", "omega_g1", "omega_g2", "omega_w"}) {
        const auto& x = run.trace.getColumn(w);
        const auto& y = ref.trace.getColumn(w);
        ASSERT_EQ(x.size(), y.size());
        for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(x[i] - y[i]));
    }
    std::printf("max speed difference %.3g rad/s\n", worst);
    EXPECT_LT(worst, 0.1);
    EXPECT_LE(run.finalEnergy.relativeResidual(run.initialEnergy), 1e-6);
    EXPECT_EQ(finalContactModes(run.events), finalContactModes(ref.events));
}
