/** @file
`amtsim synth` and `amtsim effects`: synthetic test-rig data (studies/Synth.h)
and the effects catalogue with its computed signatures
(model/Effects.h, studies/EffectSignatures.h).

    amtsim synth [--scenario S] [--params F] [--set k=v ...] --effect NAME:param=value[,...] [--effect ...]
                 [--perturb SEED] [--perturb-spread S] [--noise SEED] [--channels vehicle|bench|all|a,b,c] [--sample-time S]
                 --out data.csv [--truth-out truth.json] [--quiet]
    amtsim effects [--signatures [--scenario S] [--threshold X] [--threads N]] [--json]

Errors are thrown to amtsim's main (InputError: exit 2, nothing written). */
#pragma once

#include "studies/Synth.h"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace amt {

struct Parameters;
struct Scenario;

/** The scenario file, or the embedded default upshift_1_2 for "". @throws InputError */
Scenario loadScenario(const std::string& file);
/** defaults -> --params `file` -> scenario overrides -> --set -> validate (as simulate). @throws InputError */
Parameters parameters(const std::string& file, const Scenario& sc, const std::vector<std::string>& sets);

class DataCommands {
public:
    /** Registers `synth` and `effects` on `app`. */
    explicit DataCommands(CLI::App& app);
    /// True if the command line chose one of them.
    bool chosen() const { return synth_->parsed() || effects_->parsed(); }
    /** Runs the chosen command; returns the exit status. */
    int run() const;

private:
    int runSynth() const;
    int runEffects() const;
    CLI::App *synth_, *effects_;
    std::string scenarioFile_, paramsFile_, outFile_, truthOut_, channels_ = "vehicle";
    std::vector<std::string> sets_, effectSpecs_;
    long long perturbSeed_ = -1, noiseSeed_ = -1;
    double perturbSpread_ = kPerturbSpread;
    double sampleTime_ = 0.005;  ///< synth --sample-time [s]
    bool quiet_ = false;
    std::string effScenario_;
    bool signatures_ = false, json_ = false;
    double threshold_ = 3.0;
    int threads_ = 0;
};

}  // namespace amt
