/** @file
`amtsim identify`: parameters fitted to measured data (studies/Identification.h,
docs/identify.md).

    amtsim identify --data A.csv [B.csv ...] --fit key1,key2,... [--subsystem gearbox|clutch|drivetrain]
                    [--scenario S] [--params F] [--set k=v ...] [--threads N] [--max-evals N]
                    [--loss huber|linear|cauchy] [--tolerance S] [--nuisance key,...] [--no-plot] [--quiet] --out DIR

Writes DIR/params.yaml, DIR/identify.json, DIR/identify.md and one PNG
overlay per fitted channel and file (measured, before, after), each
atomically, after the fit. Errors are thrown to amtsim's main (InputError:
exit 2, nothing written). */
#pragma once

#include "studies/Identification.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace amt {

/** The options of an identification (the `--subsystem`, `--fit`, `--tolerance`, `--nuisance`,
`--loss`, `--max-evals` and `--threads` values), every key checked against the starting set
before any data file is read. @throws InputError */
IdentifyOptions identifyOptions(const Parameters& start, const std::string& subsystem,
                                const std::vector<std::string>& fit, double tolerance,
                                const std::vector<std::string>& nuisance, const std::string& loss, int maxEvals,
                                int threads);

class IdentifyCommand {
public:
    /** Registers `identify` on `app`. */
    explicit IdentifyCommand(CLI::App& app);
    bool chosen() const { return cmd_->parsed(); }
    /** Runs the fit and writes the outputs; returns the exit status. */
    int run() const;

private:
    CLI::App* cmd_;
    std::vector<std::string> data_, fit_, sets_, nuisance_;
    std::string subsystem_, scenarioFile_, paramsFile_, outDir_, loss_ = "huber";
    int threads_ = 0, maxEvals_ = 60;
    double tolerance_ = 0.05;
    bool quiet_ = false, noPlot_ = false;
};

}  // namespace amt
