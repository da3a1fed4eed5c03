/** @file
`amtsim calibrate`: a unit calibrated bench by bench in the paper's order
(studies/Campaign.h, docs/identify.md "A bench campaign").

    amtsim calibrate --campaign FILE.yaml [--threads N] [--quiet] --out DIR

Writes DIR/params.yaml (the identified keys), DIR/covariance.json (their
covariance, for `diagnose --tolerance-from`), DIR/campaign.json and
DIR/campaign.md, each atomically, after every step has run. A bad campaign
file is one line FILE:LINE: KEY: RULE before anything runs (exit 2). */
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace amt {

class CalibrateCommand {
public:
    explicit CalibrateCommand(CLI::App& app);
    bool chosen() const { return cmd_->parsed(); }
    int run() const;

private:
    CLI::App* cmd_;
    std::string campaign_, outDir_;
    int threads_ = 0;
    bool quiet_ = false;
};

}  // namespace amt
