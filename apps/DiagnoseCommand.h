/** @file
`amtsim diagnose`: the sim-to-real gap of measured files (diagnosis/Diagnosis.h,
docs/diagnosis.md).

    amtsim diagnose --train A.csv[@S.yaml] [B.csv ...] --holdout C.csv [D.csv ...]
                    [--exclude EFFECT ...] [--scenario S] [--params F] [--set k=v ...]
                    [--threads N] [--tolerance-samples N] [--tolerance-window W] [--tolerance-spread S] [--screen-sizes 1,4] [--refine K] [--max-evals N]
                    [--calibrate] [--nuisance KEY ...] [--nuisance-prior S]
                    [--no-plot] [--quiet] --out DIR

A file may name its manoeuvre as FILE.csv@SCENARIO.yaml (initial state, and
inputs the file lacks); otherwise --scenario (default: the embedded
upshift_1_2) applies. Writes DIR/report.json, DIR/report.md, DIR/gap_map.png
and DIR/trace_<signal>.png, each atomically, after the diagnosis; progress on
stderr. Errors are thrown to amtsim's main (InputError: exit 2, nothing written). */
#pragma once

#include "diagnosis/Diagnosis.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace amt {

/** A `--train`/`--holdout` file, FILE.csv or FILE.csv@SCENARIO.yaml (`fallback` without @). @throws InputError */
DiagnosisFile loadDiagnosisFile(const std::string& spec, const Scenario& fallback);

class DiagnoseCommand {
public:
    explicit DiagnoseCommand(CLI::App& app);
    bool chosen() const { return cmd_->parsed(); }
    int run() const;

private:
    CLI::App* cmd_;
    std::vector<std::string> train_, holdout_, exclude_, evaluate_, sets_, nuisance_;
    std::string scenarioFile_, paramsFile_, outDir_, toleranceFrom_;
    int threads_ = 0, tolSamples_ = 12, tolWindow_ = 2, refine_ = 3, maxEvals_ = 10, calIters_ = 6;
    double nuisancePrior_ = -1, tolSpread_ = kPerturbSpread;
    std::vector<double> screenSizes_ = DiagnosisOptions{}.screenSizes;
    bool quiet_ = false, noPlot_ = false, calibrate_ = false, calRefresh_ = true;
    std::string rankBy_ = "tolerance";
    double tolNullSds_ = 1.0;
    double evidenceAlpha_ = 1e-3;
};

}  // namespace amt
