// Benchmark of the default run (the paper's 1st -> 2nd upshift): wall time,
// real-time factor, steps, right-hand-side evaluations and events for CPodes
// and RK-Merson on the same model, and each one's largest speed error against
// a tight-tolerance reference run in the same process. Prints a table; never
// asserts a time.
#include "DefaultScenario.h"
#include "model/Parameters.h"
#include "model/Scenario.h"
#include "model/ScenarioRun.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace {

const std::vector<std::string> kSpeeds = {"omega_e", "omega_c1", "omega_c2",
                                          "omega_g1", "omega_g2", "omega_w"};

double maxSpeedError(const amt::ScenarioRunResult& run, const amt::ScenarioRunResult& ref) {
    double worst = 0;
    for (const std::string& name : kSpeeds) {
        const auto& a = run.trace.getColumn(name);
        const auto& b = ref.trace.getColumn(name);
        for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
            worst = std::max(worst, std::abs(a[i] - b[i]));
    }
    return worst;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_shift: solver cost and accuracy on the default upshift"};
    std::string scenarioFile;
    int repeats = 3;
    double accuracy = 1e-6, refAccuracy = 1e-10;
    app.add_option("--scenario", scenarioFile, "Scenario file (default: the embedded upshift_1_2)");
    app.add_option("--repeats", repeats, "Runs per integrator (best wall time is reported)")
        ->check(CLI::PositiveNumber);
    app.add_option("--accuracy", accuracy, "Accuracy of the benchmarked runs");
    app.add_option("--reference-accuracy", refAccuracy, "Accuracy of the RK-Merson reference");
    CLI11_PARSE(app, argc, argv);

    const amt::Scenario sc = scenarioFile.empty()
                                 ? amt::Scenario::loadString(amt::defaultScenarioText(), "<default>")
                                 : amt::Scenario::loadFile(scenarioFile);
    amt::Parameters base = amt::Parameters::defaults();
    sc.applyParameterOverrides(base);

    auto runWith = [&](const std::string& integrator, double acc) {
        amt::Parameters p = base;
        p.solver.integrator = integrator;
        p.solver.accuracy = acc;
        return amt::runScenario(p, sc);
    };
    const amt::ScenarioRunResult ref = runWith("rkmerson", refAccuracy);

    std::cout << fmt::format("scenario {} ({} s simulated), accuracy {:g}, reference rkmerson at {:g}\n",
                             sc.name, sc.duration, accuracy, refAccuracy);
    std::cout << fmt::format("{:<10} {:>10} {:>10} {:>8} {:>9} {:>10} {:>8} {:>8} {:>14}\n", "integrator",
                             "wall [s]", "x realtime", "steps", "attempts", "rhs evals", "errfail",
                             "events", "max |dw| rad/s");
    for (const std::string integ : {"cpodes", "rkmerson"}) {
        amt::ScenarioRunResult best = runWith(integ, accuracy);
        for (int k = 1; k < repeats; ++k) {
            amt::ScenarioRunResult r = runWith(integ, accuracy);
            if (r.stats.wallSeconds < best.stats.wallSeconds) best = std::move(r);
        }
        std::cout << fmt::format("{:<10} {:>10.4f} {:>10.2f} {:>8} {:>9} {:>10} {:>8} {:>8} {:>14.3e}\n",
                                 integ, best.stats.wallSeconds, best.stats.realTimeFactor(),
                                 best.stats.steps, best.stats.attempts, best.stats.realizations,
                                 best.stats.errorTestFailures, best.events.getEvents().size(),
                                 maxSpeedError(best, ref));
    }
    std::cout << fmt::format("reference  {:>10.4f} {:>10.2f} {:>8} {:>9} {:>10} {:>8} {:>8}\n",
                             ref.stats.wallSeconds, ref.stats.realTimeFactor(), ref.stats.steps,
                             ref.stats.attempts, ref.stats.realizations, ref.stats.errorTestFailures,
                             ref.events.getEvents().size());
    return 0;
}
