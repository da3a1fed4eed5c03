// amtsim: command-line front end (amtsimMain; main() is apps/main.cpp). Parses arguments, calls the library, maps
// errors to exit codes (0 ok, 1 internal, 2 bad input, 3 solver failure,
// 4 a failed scenario check with --strict).
#include "Amtsim.h"
#include "AmtVersion.h"
#include "CalibrateCommand.h"
#include "DataCommands.h"
#include "DefaultScenario.h"
#include "DiagnoseCommand.h"
#include "IdentifyCommand.h"
#include "SimulateRun.h"
#include "SweepCommand.h"
#include "core/InputError.h"
#include "core/SimulationError.h"
#include "core/Text.h"
#include "io/Fig8Plot.h"
#include "io/GnuplotPng.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "io/TraceCsv.h"
#include "io/TracePlot.h"
#include "model/Parameters.h"
#include "studies/ScenarioChecks.h"
#include "studies/ScenarioRun.h"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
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
    if (!o.paramsFile.empty()) amt::loadParameterFile(p, o.paramsFile);
    if (sc) sc->applyParameterOverrides(p);
    for (const std::string& a : o.sets) amt::setParameter(p, a);
    p.validate();
    return p;
}

/** DIR/fig8.png (the paper's Fig. 8) from the trace just written, when the
run has the actuators' signals. The trace and summary stand without the
plot, so a missing gnuplot is a warning, not a failure. Returns the note for
the "wrote" line. */
std::string writeFig8(const std::string& outDir, const amt::Parameters& p, const amt::Scenario& sc) {
    const amt::TraceTable t = amt::TraceTable::readFile(outDir + "/trace.csv");
    if (!amt::fig8MissingSignals(t).empty()) return "";  // a drivetrain-level run: no actuator panels
    if (!amt::gnuplotAvailable()) {
        std::cerr << "amtsim: warning: fig8.png not written: gnuplot is not installed "
                     "(apt-get install gnuplot-nox)\n";
        return "";
    }
    amt::plotFig8(t, p.gearbox.r2, outDir + "/fig8.png", sc.name + ": " + sc.description);
    return ", fig8.png";
}

int runSimulate(const CommonOptions& common, const std::string& scenarioFile, const std::string& integrator,
                double accuracy, const std::string& outDir, bool quiet, bool plot, bool strict,
                const std::string& inputsFile, bool checkOnly) {
    amt::SimulateRequest rq;
    rq.scenarioFile = scenarioFile;
    rq.paramsFile = common.paramsFile;
    rq.sets = common.sets;
    rq.integrator = integrator;
    rq.accuracy = accuracy;
    rq.inputsFile = inputsFile;
    const amt::PreparedSimulation ps = amt::prepareSimulation(rq);
    const amt::Scenario& sc = ps.replay.scenario;
    const amt::Parameters& p = ps.params;
    const bool bench = ps.bench;
    if (checkOnly) {  // every input read and checked; nothing simulated or written
        if (!quiet)
            std::cout << fmt::format(
                "{}: scenario, parameters{} checked: {} model, {} s, {} input table(s), {} check(s)\n", sc.name,
                inputsFile.empty() ? "" : " and inputs", sc.modelName(), sc.duration, sc.inputs.size(),
                sc.checks.size());
        return 0;
    }
    if (outDir.empty())  // --check writes nothing, so only a run needs the directory
        throw amt::InputError("--out", 0, "", "required: the output directory to write (not needed with --check)");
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
    std::vector<amt::CheckResult> checks;
    const amt::ScenarioRunResult r = amt::runSimulation(ps, rq, checks, progress);
    amt::writeScenarioOutputs(r, p, outDir);
    const std::string figNote = plot ? writeFig8(outDir, p, sc) : std::string();
    if (!quiet)
        std::cout << fmt::format(
            "{}: {} samples, {} events, {} steps, {:.3f} s wall ({:.1f}x real time){}\nwrote {}/trace.csv, "
            "events.csv, summary.json{}\n",
            sc.name, r.trace.getNumRows(), r.events.getEvents().size(), r.stats.steps, r.stats.wallSeconds,
            r.stats.realTimeFactor(),
            bench ? std::string(", model ") + sc.modelName()
                  : fmt::format(", energy residual {:.2e} (relative)",
                                r.summary["energy"]["relative_residual"].get<double>()),
            outDir, figNote);
    const int passed = amt::countPassed(checks);
    if (!quiet && !checks.empty()) {
        std::cout << fmt::format("checks: {}/{} passed\n", passed, checks.size());
        for (const amt::CheckResult& c : checks)
            if (!c.passed)
                std::cout << fmt::format("  FAILED {}: {} {}{}\n", c.name,
                                         c.kind == "final" ? c.text : fmt::format("{:.6g}", c.value), c.limit,
                                         c.detail.empty() ? "" : " (" + c.detail + ")");
    }
    return strict && passed < int(checks.size()) ? 4 : 0;
}

/** `amtsim plot`: everything is checked (every trace, signals, labels, output
path) before gnuplot writes the image atomically, so an error leaves nothing behind. */
int runPlot(const std::vector<std::string>& traceFiles, const std::vector<std::string>& signals,
            const std::vector<std::string>& labels, const std::vector<std::string>& units, const std::string& layout,
            const std::string& title, const std::string& outPng, bool quiet) {
    namespace fs = std::filesystem;
    std::vector<amt::TraceTable> ts;
    for (const std::string& f : traceFiles) ts.push_back(amt::TraceTable::readFile(f));
    amt::TracePlotOptions o;
    o.units = amt::parseDisplayUnits(units);
    o.layout = layout == "overlay" ? amt::TracePlotOptions::Layout::Overlay : amt::TracePlotOptions::Layout::Stacked;
    o.title = title;
    o.labels = labels;
    (void)amt::tracePlotCommands(ts, signals, o);  // validates the signals before anything is written
    std::error_code ec;
    if (fs::is_directory(outPng, ec))
        throw amt::InputError("--out", 0, outPng, "is a directory; give the image file to write");
    if (amt::imageFormatOf(outPng).empty())
        throw amt::InputError("--out", 0, outPng, "unknown image type: give a .png, .svg or .pdf file");
    if (!amt::gnuplotAvailable())  // before creating any directory
        throw std::runtime_error("cannot write " + outPng +
                                 ": gnuplot is not installed (install it, e.g. apt-get install gnuplot-nox)");
    const fs::path parent = fs::path(outPng).parent_path();
    if (!parent.empty()) amt::ensureDirectory(parent.string());
    amt::plotTraces(ts, signals, outPng, o);
    if (quiet) return 0;
    const int panels = amt::tracePlotPanels(ts, signals, o);
    if (ts.size() == 1)
        std::cout << fmt::format("wrote {} ({} panel(s), {} samples)\n", outPng, panels, ts.front().numRows());
    else
        std::cout << fmt::format("wrote {} ({} panel(s), {} traces)\n", outPng, panels, ts.size());
    return 0;
}

}  // namespace

int amtsimMain(int argc, char** argv) {
    CLI::App app{"amtsim: car driveline / AMT gear-shift simulator (Lucente, Montanari, Rossi model)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("amtsim ") + amt::programVersion(), "Print the version and exit");
    // Bad input is one line on stderr (the rule for every input error).
    app.failure_message([](const CLI::App*, const CLI::Error& e) { return std::string(e.what()) + " (see --help)\n"; });

    CommonOptions simCommon, parCommon;
    std::string scenarioFile, integrator, outDir, format = "yaml";
    double accuracy = 0;
    bool quiet = false, noPlot = false, strict = false;

    CLI::App* sim = app.add_subcommand("simulate", "Run a scenario (default: the paper's 1st->2nd upshift)");
    sim->add_option("--scenario", scenarioFile, "Scenario file (YAML); default: embedded upshift_1_2");
    addParameterOptions(sim, simCommon);
    sim->add_option("--integrator", integrator,
                    "cpodes (Simbody's BDF/Newton, default), cvode (the project's CVODE driver) or rkmerson")
        ->check(CLI::IsMember({"cvode", "cpodes", "rkmerson"}));
    sim->add_option("--accuracy", accuracy, "Integrator relative accuracy (default solver.accuracy)")
        ->check(CLI::Range(1e-14, 0.1));
    sim->add_option("--out", outDir,
                    "Output directory (trace.csv, events.csv, summary.json, fig8.png); required unless --check");
    std::string inputsFile;
    sim->add_option("--inputs", inputsFile,
                    "Measured data CSV (+ .meta.yaml): replay its T_e, p_cp, i_1, i_2, T_w and sample at its times");
    sim->add_flag("--quiet", quiet, "No progress or summary line");
    sim->add_flag("--no-plot", noPlot, "Do not write fig8.png (the paper's Fig. 8 panels)");
    sim->add_flag("--strict", strict, "Exit 4 if a check of the scenario's checks: block fails (outputs are written)");
    bool checkOnly = false;
    sim->add_flag("--check", checkOnly,
                  "Read and check the scenario, parameters and inputs, then exit without simulating (0: all valid)");

    CLI::App* par = app.add_subcommand("params", "Print the effective parameter set");
    addParameterOptions(par, parCommon);
    par->add_option("--format", format, "yaml (default, with units and provenance) or json")
        ->check(CLI::IsMember({"yaml", "json"}));

    std::string plotOut, layout = "stacked", plotTitle;
    std::vector<std::string> traceFiles, plotSignals, plotLabels, plotUnits;
    bool plotQuiet = false;
    CLI::App* plt = app.add_subcommand(
        "plot",
        "Plot signals of one or more trace CSVs against time as a PNG, SVG or PDF (gnuplot), several files in the same "
        "panels; discrete columns (gear_state, clutch_state) as steps of their states in order of first "
        "appearance");
    plt->add_option("trace", traceFiles, "Trace CSV(s), header time,<signals> (e.g. DIR/trace.csv, a measured record)")
        ->required();
    plt->add_option("--labels", plotLabels, "Curve labels, one per trace file, comma-separated (default: the paths)")
        ->delimiter(',');
    plt->add_option("--signals", plotSignals, "Signals to plot, comma-separated (MODEL.md section 9 names)")
        ->delimiter(',');
    plt->add_option("--units", plotUnits,
                    "Display units by quantity prefix, comma-separated, e.g. omega=rpm,p=bar,x=mm (default: SI)")
        ->delimiter(',');
    plt->add_option("--layout", layout, "stacked (one panel per signal, default) or overlay (one panel per unit)")
        ->check(CLI::IsMember({"stacked", "overlay"}));
    plt->add_option("--title", plotTitle, "Plot title (default: the trace file name)");
    plt->add_option("--out", plotOut, "Image to write: .png, .svg or .pdf (the extension chooses)")->required();
    plt->add_flag("--quiet", plotQuiet, "No summary line");

    const amt::SweepCommand sweep(app);          // apps/SweepCommand: batch studies
    const amt::DataCommands data(app);           // apps/DataCommands: synth, effects
    const amt::IdentifyCommand identify(app);    // apps/IdentifyCommand: parameter identification
    const amt::CalibrateCommand calibrate(app);  // apps/CalibrateCommand: bench-by-bench campaign
    const amt::DiagnoseCommand diagnose(app);    // apps/DiagnoseCommand: sim-to-real gap diagnosis

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }

    try {
        if (*sim)
            return runSimulate(simCommon, scenarioFile, integrator, accuracy, outDir, quiet, !noPlot, strict,
                               inputsFile, checkOnly);
        if (data.chosen()) return data.run();
        if (identify.chosen()) return identify.run();
        if (calibrate.chosen()) return calibrate.run();
        if (diagnose.chosen()) return diagnose.run();
        if (sweep.chosen()) return sweep.run();
        if (*plt) return runPlot(traceFiles, plotSignals, plotLabels, plotUnits, layout, plotTitle, plotOut, plotQuiet);
        if (*par) {
            const amt::Parameters p = effectiveParameters(parCommon, nullptr);
            std::cout << (format == "json" ? amt::parametersToJson(p).dump(2) + "\n" : amt::parametersToYaml(p));
            return 0;
        }
    } catch (const amt::InputError& e) {
        for (const std::string& line : e.lines()) std::cerr << "amtsim: error: " << line << "\n";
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
