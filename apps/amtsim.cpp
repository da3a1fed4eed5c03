// amtsim: command-line front end. Parses arguments, calls the library, maps
// errors to exit codes (0 ok, 1 internal, 2 bad input, 3 solver failure).
#include "DefaultScenario.h"
#include "model/InputError.h"
#include "model/Parameters.h"
#include "model/Scenario.h"
#include "model/ScenarioRun.h"
#include "model/SimulationError.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <unistd.h>
#include <iostream>
#include <string>
#include <vector>

namespace {

struct CommonOptions {
    std::string paramsFile;
    std::vector<std::string> sets;
};

void addParameterOptions(CLI::App* cmd, CommonOptions& o) {
    cmd->add_option("--params", o.paramsFile, "Parameter file (YAML or JSON, any subset)");
    cmd->add_option("--set", o.sets, "Override one parameter: section.symbol=value (repeatable)");
}

/** defaults -> --params -> scenario overrides -> --set -> validate. */
amt::Parameters effectiveParameters(const CommonOptions& o, const amt::Scenario* sc) {
    amt::Parameters p = amt::Parameters::defaults();
    if (!o.paramsFile.empty()) p.loadFile(o.paramsFile);
    if (sc) sc->applyParameterOverrides(p);
    for (const std::string& a : o.sets) p.set(a);
    p.validate();
    return p;
}

int runSimulate(const CommonOptions& common, const std::string& scenarioFile,
                const std::string& integrator, double accuracy, const std::string& outDir,
                bool quiet) {
    const amt::Scenario sc = scenarioFile.empty()
                                 ? amt::Scenario::loadString(amt::defaultScenarioText(),
                                                             "<default upshift_1_2>")
                                 : amt::Scenario::loadFile(scenarioFile);
    CommonOptions o = common;
    if (!integrator.empty()) o.sets.push_back("solver.integrator=" + integrator);
    if (accuracy > 0) o.sets.push_back(fmt::format("solver.accuracy={:.17g}", accuracy));
    const amt::Parameters p = effectiveParameters(o, &sc);
    // Progress on stderr: a live line on a terminal; in a log, one line per
    // 10 % but only once the run has taken more than 2 s of wall time.
    int lastDecile = -1;
    const bool tty = ::isatty(STDERR_FILENO);
    const auto wall0 = std::chrono::steady_clock::now();
    auto progress = [&](double t, double tEnd) {
        const int decile = int(10 * t / tEnd + 1e-9);
        if (quiet || decile == lastDecile) return;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        if (!tty && wall < 2.0) return;
        lastDecile = decile;
        std::fprintf(stderr, tty ? "\ramtsim: %s t = %.3f / %.3f s (%3d%%)" : "amtsim: %s t = %.3f / %.3f s (%3d%%)\n",
                     sc.name.c_str(), t, tEnd, 10 * decile);
        if (tty && decile >= 10) std::fprintf(stderr, "\n");
    };
    const amt::ScenarioRunResult r = amt::runScenario(p, sc, progress);
    amt::writeScenarioOutputs(r, outDir);
    if (!quiet)
        std::cout << fmt::format(
            "{}: {} samples, {} events, {} steps, {:.3f} s wall ({:.1f}x real time), "
            "energy residual {:.2e} (relative)\nwrote {}/trace.csv, events.csv, summary.json\n",
            sc.name, r.trace.getNumRows(), r.events.getEvents().size(), r.stats.steps,
            r.stats.wallSeconds, r.stats.realTimeFactor(),
            r.summary["energy"]["relative_residual"].get<double>(), outDir);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"amtsim: car driveline / AMT gear-shift simulator (Lucente, Montanari, Rossi model)"};
    app.require_subcommand(1);

    CommonOptions simCommon, parCommon;
    std::string scenarioFile, integrator, outDir, format = "yaml";
    double accuracy = 0;
    bool quiet = false;

    CLI::App* sim = app.add_subcommand("simulate", "Run a scenario (default: the paper's 1st->2nd upshift)");
    sim->add_option("--scenario", scenarioFile, "Scenario file (YAML); default: embedded upshift_1_2");
    addParameterOptions(sim, simCommon);
    sim->add_option("--integrator", integrator, "cpodes (BDF/Newton, default) or rkmerson")
        ->check(CLI::IsMember({"cpodes", "rkmerson"}));
    sim->add_option("--accuracy", accuracy, "Integrator relative accuracy (default solver.accuracy)")
        ->check(CLI::Range(1e-14, 0.1));
    sim->add_option("--out", outDir, "Output directory (trace.csv, events.csv, summary.json)")->required();
    sim->add_flag("--quiet", quiet, "No progress or summary line");

    CLI::App* par = app.add_subcommand("params", "Print the effective parameter set");
    addParameterOptions(par, parCommon);
    par->add_option("--format", format, "yaml (default, with units and provenance) or json")
        ->check(CLI::IsMember({"yaml", "json"}));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }

    try {
        if (*sim) return runSimulate(simCommon, scenarioFile, integrator, accuracy, outDir, quiet);
        if (*par) {
            const amt::Parameters p = effectiveParameters(parCommon, nullptr);
            std::cout << (format == "json" ? p.toJson().dump(2) + "\n" : p.toYaml());
            return 0;
        }
    } catch (const amt::InputError& e) {
        std::cerr << "amtsim: error: " << e.what() << "\n";
        return 2;
    } catch (const amt::SimulationError& e) {
        std::cerr << "\namtsim: " << e.what() << "\n";
        return 3;
    } catch (const std::exception& e) {
        std::cerr << "amtsim: error: " << e.what() << "\n";
        return 1;
    }
    return 1;
}
