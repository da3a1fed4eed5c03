#include "SweepCommand.h"

#include "DefaultScenario.h"
#include "core/InputError.h"
#include "core/Text.h"
#include "model/Parameters.h"
#include "studies/Sweep.h"
#include "studies/SweepMpi.h"

#include <iostream>

namespace amt {

SweepStudy loadSweepStudy(const std::string& gridFile, const std::string& scenarioFile, const std::string& paramsFile,
                          const std::vector<std::string>& sets) {
    const std::string text =
        scenarioFile.empty() ? std::string(defaultScenarioText()) : detail::readTextFile(scenarioFile);
    return SweepStudy(SweepSpec::loadFile(gridFile), text,
                      scenarioFile.empty() ? "<default upshift_1_2>" : scenarioFile, paramsFile, sets);
}

SweepCommand::SweepCommand(CLI::App& app) {
    cmd_ = app.add_subcommand("sweep",
                              "Run a scenario over a parameter grid or a Monte Carlo sample, on all "
                              "cores (or MPI ranks under mpirun); resumable");
    cmd_->add_option("--scenario", scenarioFile_, "Scenario file (YAML); default: embedded upshift_1_2");
    cmd_->add_option("--grid", gridFile_, "Grid or Monte Carlo file (YAML, see docs/sweep.md)")->required();
    cmd_->add_option("--out", outDir_, "Output directory (cases.csv, summary.json, plots/, journal.csv)")->required();
    cmd_->add_option("--params", paramsFile_, "Base parameter file (YAML or JSON, any subset)");
    cmd_->add_option("--set", sets_, "Override one base parameter: section.symbol=value (repeatable)");
    cmd_->add_option("--threads", threads_, "Compute threads per process (default: all cores; 1 per MPI rank)")
        ->check(CLI::Range(1, 4096));
    cmd_->add_flag("--restart", restart_, "Discard the journal in DIR (finished cases of this or another sweep)");
    cmd_->add_option("--max-new", maxNew_, "Run at most N new cases, then stop (rerun to continue)")
        ->check(CLI::Range(0LL, 1LL << 53));
    cmd_->add_flag("--no-plots", noPlots_, "Do not write DIR/plots/*.png");
    cmd_->add_flag("--quiet", quiet_, "No progress bar or summary line");
}

int SweepCommand::run() const {
    SweepOptions o;
    o.outDir = outDir_;
    o.threads = threads_;
    o.restart = restart_;
    o.quiet = quiet_;
    o.plots = !noPlots_;
    if (maxNew_ >= 0) o.maxNewCases = std::size_t(maxNew_);
    auto load = [this] { return loadSweepStudy(gridFile_, scenarioFile_, paramsFile_, sets_); };
    bool report = true;
    try {
        SweepOutcome r;
        if (sweepUseMpi())
            r = runSweepMpi(load, o, report);
        else
            r = runSweep(load(), o);
        if (report && !quiet_) std::cout << sweepReportLine(r, outDir_);
        return 0;
    } catch (const InputError& e) {
        if (report)
            for (const std::string& line : e.lines()) std::cerr << "amtsim: error: " << line << "\n";
        return 2;
    } catch (const std::exception& e) {
        if (report) std::cerr << "amtsim: error: " << e.what() << "\n";
        return 1;
    }
}

}  // namespace amt
