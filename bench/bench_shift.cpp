// Benchmark of the default run (the paper's 1st -> 2nd upshift with every
// actuator in the loop): for the project's CVODE driver (structured and dense
// Jacobian), Simbody's CPodes (BDF/Newton) and RK-Merson on the same model,
// side by side in one process: wall time, real-time factor, steps,
// realisations per step, Jacobians and their share of the realisations,
// Newton iterations, events, and each one's largest speed error and event-time
// offsets against a tight-tolerance CPodes reference. An explicit integrator
// on the stiff hydraulics may not finish: it gets a wall-time budget and is
// reported with the simulated time it reached. Prints a table; never asserts
// a time.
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
#include <map>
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

/** Largest |Δt| [s] between the k-th event of each (subsystem, from, to) in
`run` and in `ref`, over the subsystems that `pick` accepts; NaN when the two
logs do not have the same events. */
template <class Pick>
double maxEventOffset(const amt::EventLog& run, const amt::EventLog& ref, Pick pick) {
    std::map<std::string, std::vector<double>> a, b;
    auto key = [](const amt::LoggedEvent& e) { return e.subsystem + "|" + e.from + "|" + e.to; };
    for (const auto& e : run.getEvents())
        if (pick(e.subsystem)) a[key(e)].push_back(e.time);
    for (const auto& e : ref.getEvents())
        if (pick(e.subsystem)) b[key(e)].push_back(e.time);
    if (a.size() != b.size()) return std::nan("");
    double worst = 0;
    for (const auto& [k, ta] : a) {
        const auto it = b.find(k);
        if (it == b.end() || it->second.size() != ta.size()) return std::nan("");
        for (std::size_t i = 0; i < ta.size(); ++i) worst = std::max(worst, std::abs(ta[i] - it->second[i]));
    }
    return worst;
}

std::string offsetText(double s) { return std::isnan(s) ? std::string("differ") : fmt::format("{:.1f}", s * 1e6); }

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
    std::vector<std::string> integrators{"cvode", "cvode-dense", "cpodes", "rkmerson"};
    app.add_option("--integrators", integrators, "Rows to run (cvode, cvode-dense, cpodes, rkmerson)")
        ->check(CLI::IsMember({"cvode", "cvode-dense", "cpodes", "rkmerson"}));
    CLI11_PARSE(app, argc, argv);

    const amt::Scenario sc = scenarioFile.empty() ? amt::Scenario::loadString(amt::defaultScenarioText(), "<default>")
                                                  : amt::Scenario::loadFile(scenarioFile);
    amt::Parameters base = amt::Parameters::defaults();
    sc.applyParameterOverrides(base);

    // A run, or the simulated time it reached when the wall budget ran out.
    // `integrator` is a solver name, or cvode-dense (the CVODE driver with a
    // dense difference-quotient Jacobian, as CPodes forms it).
    auto runWith = [&](const std::string& integrator, double acc, double& reached) {
        amt::Parameters p = base;
        p.solver.integrator = integrator == "cvode-dense" ? "cvode" : integrator;
        if (integrator == "cvode-dense") p.solver.jacobian = "dense";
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
    std::cout << "realisations: right-hand sides of every kind; jac: Jacobians formed and their share of the "
                 "realisations (- where Simbody does not say); event offsets: largest |dt| against the reference "
                 "[us]\n";
    const std::string head =
        "{:<12} {:>8} {:>8} {:>6} {:>6} {:>7} {:>6} {:>5} {:>5} {:>6} {:>6} {:>6} {:>10} {:>8} {:>8} {:>8}\n";
    std::cout << fmt::format(head, "integrator", "wall [s]", "x rtime", "steps", "errf", "realis", "/step", "jac",
                             "jac %", "newton", "convf", "events", "max|dw|", "gearbox", "clutch", "contact");
    auto row = [&](const std::string& label, const amt::ScenarioRunResult& r, const amt::ScenarioRunResult* against) {
        const amt::RunStats& st = r.stats;
        const bool knowsJac = st.jacobianEvaluations >= 0;
        auto isContact = [](const std::string& sub) { return sub.rfind("contact:", 0) == 0; };
        std::cout << fmt::format(
            head, label, fmt::format("{:.3f}", st.wallSeconds), fmt::format("{:.3f}", st.realTimeFactor()), st.steps,
            st.errorTestFailures, st.realizations,
            fmt::format("{:.2f}", double(st.realizations) / std::max(1L, st.steps)),
            knowsJac ? std::to_string(st.jacobianEvaluations) : "-",
            knowsJac ? fmt::format("{:.0f}", 100.0 * st.jacobianRealizations / std::max(1L, st.realizations)) : "-",
            st.newtonIterations, st.convergenceFailures, r.events.getEvents().size(),
            against ? fmt::format("{:.3e}", maxSpeedError(r, *against)) : "-",
            against ? offsetText(maxEventOffset(r.events, against->events,
                                                [](const std::string& sub) { return sub == "gearbox"; }))
                    : "-",
            against ? offsetText(maxEventOffset(r.events, against->events,
                                                [](const std::string& sub) { return sub == "clutch"; }))
                    : "-",
            against ? offsetText(maxEventOffset(r.events, against->events, isContact)) : "-");
    };
    for (const std::string& integ : integrators) {
        std::optional<amt::ScenarioRunResult> best;
        for (int k = 0; k < repeats; ++k) {
            std::optional<amt::ScenarioRunResult> r = runWith(integ, accuracy, reached);
            if (!r) break;
            if (!best || r->stats.wallSeconds < best->stats.wallSeconds) best = std::move(r);
        }
        if (best)
            row(integ, *best, &*ref);
        else
            std::cout << fmt::format(
                "{:<10} did not finish within {} s of wall time: reached t = {:.4f} s of {} s "
                "(x realtime {:.2e})\n",
                integ, budget, reached, sc.duration, reached / budget);
    }
    row("reference", *ref, nullptr);
    return 0;
}
