/** @file
`amtsim sweep`: the batch-study subcommand (studies/Sweep.h, docs/sweep.md).

    amtsim sweep [--scenario FILE] --grid GRID.yaml --out DIR [--params FILE]
                 [--set key=value ...] [--threads N] [--restart] [--max-new N]
                 [--no-plots] [--quiet]

Under `mpirun -np N` (a build with -DAMT_WITH_MPI=ON) the cases are spread
over the ranks (studies/SweepMpi.h). Exit status: 0 when the sweep finished or
stopped at --max-new (failed cases are rows, not errors), 2 bad input (grid,
scenario, parameters, a journal of another sweep), 1 anything else. */
#pragma once

#include "studies/Sweep.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace amt {

/** The study of `--grid`, `--scenario` ("": the embedded default), `--params` and `--set`. @throws InputError */
SweepStudy loadSweepStudy(const std::string& gridFile, const std::string& scenarioFile, const std::string& paramsFile,
                          const std::vector<std::string>& sets);

/** The options of `amtsim sweep`, bound to its CLI11 subcommand. */
class SweepCommand {
public:
    /** Registers the `sweep` subcommand on `app`. */
    explicit SweepCommand(CLI::App& app);
    /// True if the command line chose `sweep`.
    bool chosen() const { return cmd_->parsed(); }
    /** Runs the sweep; errors are reported on stderr and mapped to the exit status. */
    int run() const;

private:
    CLI::App* cmd_;
    std::string scenarioFile_, gridFile_, outDir_, paramsFile_;
    std::vector<std::string> sets_;
    int threads_ = 0;
    long long maxNew_ = -1;
    bool restart_ = false, quiet_ = false, noPlots_ = false;
};

}  // namespace amt
