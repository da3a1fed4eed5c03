/** @file
Soak benchmark: the 120 s drive cycle (examples/scenarios/drive_cycle_120s.yaml,
twelve shifts through all six gears, every actuator in the loop) in one run,
with wall time and memory recorded at every checkpoint of simulated time
(default every 10 s). Prints, per segment and cumulative: the horizon [s],
wall time [s], cost per simulated second [s wall / s simulated], events in the
segment, VmRSS and peak RSS [MB]; then the solver's totals (steps, attempts,
convergence failures), the relative energy residual, the number of shifts
(gearbox transitions into an Engaged state), the gears visited and the event
count, and the scenario checks. A flat cost per simulated second and a flat
VmRSS (beyond the trace's own ~50 doubles per sample) say that nothing grows
with the horizon. Prints figures; never asserts a time.

Step counts exist only for the whole run: the progress callback of
amt::runScenario reports the simulated time, not the integrator's counters.

    bench_soak [--scenario FILE] [--every S] [--json FILE]
*/
#include "core/ProcessMemory.h"
#include "core/SimulationError.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/ScenarioChecks.h"
#include "studies/ScenarioRun.h"

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

namespace {

/** The drive cycle next to this source file (bench/ → examples/scenarios/). */
std::string defaultScenario() {
    return (std::filesystem::path(__FILE__).parent_path().parent_path() / "examples" / "scenarios" /
            "drive_cycle_120s.yaml")
        .string();
}

struct Checkpoint {
    double t = 0, wall = 0, vmRss = 0, peakRss = 0;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_soak: cost and memory of the 120 s drive cycle, per segment of simulated time"};
    std::string scenarioFile = defaultScenario(), jsonFile;
    double every = 10;
    app.add_option("--scenario", scenarioFile, "Scenario file")->capture_default_str();
    app.add_option("--every", every, "Checkpoint interval of simulated time [s]")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--json", jsonFile, "Also write the figures to this JSON file");
    CLI11_PARSE(app, argc, argv);

    amt::Scenario sc;
    amt::Parameters p = amt::Parameters::defaults();
    try {
        sc = amt::Scenario::loadFile(scenarioFile);
        // As apps/amtsim.cpp effectiveParameters: defaults, scenario overrides, validate.
        sc.applyParameterOverrides(p);
        p.validate();
    } catch (const std::exception& e) {
        std::cerr << "bench_soak: " << e.what() << "\n";
        return 2;
    }

    std::vector<Checkpoint> cps{{0, 0, amt::residentSetMB(), amt::peakResidentSetMB()}};
    const auto wall0 = std::chrono::steady_clock::now();
    double next = every;
    // Called after every output sample: record the checkpoint the first time
    // the run is at or past it (output_dt divides the interval in practice).
    auto progress = [&](double t, double) {
        if (t < next - 1e-9) return;
        cps.push_back({t, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(),
                       amt::residentSetMB(), amt::peakResidentSetMB()});
        while (next <= t + 1e-9) next += every;
    };
    amt::ScenarioRunResult r;
    try {
        r = amt::runScenario(p, sc, progress);
    } catch (const amt::SimulationError& e) {
        std::cerr << "bench_soak: solver failure after " << cps.back().t << " s checkpoint: " << e.what() << "\n";
        return 3;
    }
    if (cps.back().t < sc.duration - 1e-9)  // the final sample, when `every` does not divide the duration
        cps.push_back({sc.duration, r.stats.wallSeconds, amt::residentSetMB(), amt::peakResidentSetMB()});

    const auto& events = r.events.getEvents();
    std::cout << fmt::format("scenario {} ({} s simulated, output_dt {} s, {} samples), {} {:g}\n", sc.name,
                             sc.duration, amt::solverOptionsFrom(p, sc).outputDt, r.trace.getNumRows(),
                             p.solver.integrator, p.solver.accuracy);
    std::cout << fmt::format("{:>9} {:>9} {:>14} {:>14} {:>7} {:>10} {:>10}\n", "horizon", "wall [s]", "seg [s/s]",
                             "cumul [s/s]", "events", "VmRSS MB", "peak MB");
    nlohmann::json jcp = nlohmann::json::array();
    for (std::size_t k = 0; k < cps.size(); ++k) {
        const Checkpoint& c = cps[k];
        std::string seg = "-", cum = "-";
        int n = 0;
        if (k > 0) {
            const Checkpoint& b = cps[k - 1];
            seg = fmt::format("{:.3f}", (c.wall - b.wall) / (c.t - b.t));
            cum = fmt::format("{:.3f}", c.wall / c.t);
            for (const auto& e : events) n += e.time > b.t && e.time <= c.t;
        }
        std::cout << fmt::format("{:>9.2f} {:>9.2f} {:>14} {:>14} {:>7} {:>10.1f} {:>10.1f}\n", c.t, c.wall, seg, cum,
                                 k ? std::to_string(n) : "-", c.vmRss, c.peakRss);
        jcp.push_back(
            {{"t_s", c.t}, {"wall_s", c.wall}, {"events", n}, {"vmrss_MB", c.vmRss}, {"peak_rss_MB", c.peakRss}});
    }

    // Shifts: gearbox transitions into Engaged* from a synchroniser (a
    // disengagement bouncing back to its own gear is not a shift).
    int shifts = 0, bounces = 0, gearboxEvents = 0;
    std::set<std::string> visited;
    for (const auto& e : events) {
        if (e.subsystem != "gearbox") continue;
        ++gearboxEvents;
        if (e.to.rfind("Engaged", 0) == 0) {
            visited.insert(e.to);
            if (e.from.rfind("Synchro", 0) == 0)
                ++shifts;
            else
                ++bounces;
        }
    }
    std::string gears;
    for (const auto& g : visited) gears += (gears.empty() ? "" : " ") + g;
    const double residual = r.summary["energy"]["relative_residual"].get<double>();
    const std::vector<amt::CheckResult> checks = amt::evaluateChecks(sc, p, r);
    std::cout << fmt::format(
        "total: {:.2f} s wall ({:.3f} s per simulated s), {} steps, {} attempts, {} convergence failures, "
        "{} error-test failures\n",
        r.stats.wallSeconds, r.stats.wallSeconds / sc.duration, r.stats.steps, r.stats.attempts,
        r.stats.convergenceFailures, r.stats.errorTestFailures);
    std::cout << fmt::format("energy relative residual {:.3e}\n", residual);
    std::cout << fmt::format("shifts {} (into Engaged from Synchro; {} back from Disengagement), gears visited: {}\n",
                             shifts, bounces, gears);
    std::cout << fmt::format("events {} ({} gearbox)\n", events.size(), gearboxEvents);
    std::cout << fmt::format("checks passed {} of {}\n", amt::countPassed(checks), checks.size());
    for (const auto& c : checks)
        if (!c.passed) std::cout << fmt::format("  FAILED {}: {} (limit {}) {}\n", c.name, c.value, c.limit, c.detail);

    if (!jsonFile.empty()) {
        nlohmann::json j{{"scenario", sc.name},
                         {"duration_s", sc.duration},
                         {"checkpoints", jcp},
                         {"wall_s", r.stats.wallSeconds},
                         {"wall_per_simulated_s", r.stats.wallSeconds / sc.duration},
                         {"stats", r.summary["stats"]},
                         {"relative_residual", residual},
                         {"shifts", shifts},
                         {"gears_visited", std::vector<std::string>(visited.begin(), visited.end())},
                         {"events", events.size()},
                         {"gearbox_events", gearboxEvents},
                         {"checks", amt::checksToJson(checks)}};
        std::ofstream f(jsonFile);
        f << j.dump(2) << "\n";
        if (!f) {
            std::cerr << "bench_soak: cannot write " << jsonFile << "\n";
            return 1;
        }
    }
    return 0;
}
