// Benchmark of the default run (the paper's 1st -> 2nd upshift with every
// actuator in the loop): wall time, real-time factor, steps, right-hand-side
// evaluations, Newton iterations and events for CPodes (BDF/Newton) and
// RK-Merson on the same model, side by side in one process, and each one's
// largest speed error against a tight-tolerance CPodes reference. An explicit
// integrator on the stiff hydraulics may not finish: it gets a wall-time
// budget and is reported with the simulated time it reached. Prints a table;
// never asserts a time.
#include "DefaultScenario.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/ScenarioRun.h"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

const std::vector<std::string> kSpeeds = {"omega_e", "omega_c1", "omega_c2", "omega_g1", "omega_g2", "omega_w"};

/** Largest |Δω| over all shaft speeds and output samples [rad/s]. */
double maxSpeedError(const amt::ScenarioRunResult& run, const amt::ScenarioRunResult& ref) {
    double worst = 0;
    for (const std::string& name : kSpeeds) {
        const auto& a = run.trace.getColumn(name);
        const auto& b = ref.trace.getColumn(name);
        for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
    }
    return worst;
}

struct OutOfBudget {
    double t;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_shift: solver cost and accuracy on the default upshift"};
    std::string scenarioFile;
    int repeats = 3;
    double accuracy = 1e-6, refAccuracy = 1e-9, budget = 60;
    app.add_option("--scenario", scenarioFile, "Scenario file (default: the embedded upshift_1_2)");
    app.add_option("--repeats", repeats, "Runs per integrator (best wall time is reported)")
        ->check(CLI::PositiveNumber);
    app.add_option("--accuracy", accuracy, "Accuracy of the benchmarked runs");
    app.add_option("--reference-accuracy", refAccuracy, "Accuracy of the CPodes reference");
    app.add_option("--budget", budget,
                   "Wall-time budget per run [s] (an explicit integrator on stiff "
                   "hydraulics may need far more)");
    CLI11_PARSE(app, argc, argv);

    const amt::Scenario sc = scenarioFile.empty() ? amt::Scenario::loadString(amt::defaultScenarioText(), "<default>")
                                                  : amt::Scenario::loadFile(scenarioFile);
    amt::Parameters base = amt::Parameters::defaults();
    sc.applyParameterOverrides(base);

    // A run, or the simulated time it reached when the wall budget ran out.
    auto runWith = [&](const std::string& integrator, double acc, double& reached) {
        amt::Parameters p = base;
        p.solver.integrator = integrator;
        p.solver.accuracy = acc;
        const auto wall0 = std::chrono::steady_clock::now();
        try {
            return std::optional<amt::ScenarioRunResult>(amt::runScenario(p, sc, [&](double t, double) {
                if (std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() > budget)
                    throw OutOfBudget{t};
            }));
        } catch (const OutOfBudget& o) {
            reached = o.t;
            return std::optional<amt::ScenarioRunResult>();
        }
    };
    double reached = 0;
    const std::optional<amt::ScenarioRunResult> ref = runWith("cpodes", refAccuracy, reached);
    if (!ref) {
        std::cerr << fmt::format("bench_shift: the reference did not finish in {} s (t = {} s)\n", budget, reached);
        return 1;
    }

    std::cout << fmt::format("scenario {} ({} s simulated), accuracy {:g}, reference cpodes at {:g}\n", sc.name,
                             sc.duration, accuracy, refAccuracy);
    const std::string head = "{:<10} {:>9} {:>10} {:>7} {:>8} {:>9} {:>8} {:>7} {:>7} {:>7} {:>14}\n";
    std::cout << fmt::format(head, "integrator", "wall [s]", "x realtime", "steps", "attempts", "rhs evals", "newton",
                             "errfail", "convfail", "events", "max |dw| rad/s");
    auto row = [&](const std::string& label, const amt::ScenarioRunResult& r, const std::string& err) {
        std::cout << fmt::format("{:<10} {:>9.3f} {:>10.3f} {:>7} {:>8} {:>9} {:>8} {:>7} {:>7} {:>7} {:>14}\n", label,
                                 r.stats.wallSeconds, r.stats.realTimeFactor(), r.stats.steps, r.stats.attempts,
                                 r.stats.realizations, r.stats.newtonIterations, r.stats.errorTestFailures,
                                 r.stats.convergenceFailures, r.events.getEvents().size(), err);
    };
    for (const std::string integ : {"cpodes", "rkmerson"}) {
        std::optional<amt::ScenarioRunResult> best;
        for (int k = 0; k < repeats; ++k) {
            std::optional<amt::ScenarioRunResult> r = runWith(integ, accuracy, reached);
            if (!r) break;
            if (!best || r->stats.wallSeconds < best->stats.wallSeconds) best = std::move(r);
        }
        if (best)
            row(integ, *best, fmt::format("{:.3e}", maxSpeedError(*best, *ref)));
        else
            std::cout << fmt::format(
                "{:<10} did not finish within {} s of wall time: reached t = {:.4f} s of {} s "
                "(x realtime {:.2e})\n",
                integ, budget, reached, sc.duration, reached / budget);
    }
    row("reference", *ref, "-");
    return 0;
}
