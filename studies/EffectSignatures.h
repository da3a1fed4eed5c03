/** @file
EffectSignatures: which measured channels and shift phases each catalogue
effect moves (`amtsim effects --signatures`), computed by simulation, never
typed in. The nominal model and each effect at its typical magnitude
(model/Effects.h, a bare NAME) run the same scenario (in parallel threads);
both are recorded by studies/SensorModel without noise on the 5 ms grid
(effects.sensor_delay applied, so that effect shows too), and for every
channel × phase (studies/ShiftPhases, from the nominal run)

    score = RMS over the phase's samples of (y_effect − y_nominal) / σ

with σ the channel's total sensor σ (SensorModel: noise and quantum), so a
score of 1 is a difference as large as the sensor noise; the cells above a
threshold (default 3) are the effect's signature. Input channels (recorded
as commanded) cannot move and are left out. */
#pragma once

#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/ShiftPhases.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace amt {

/** One channel × phase cell. */
struct SignatureCell {
    std::string channel, phase;
    double score = 0;  ///< normalised RMS difference [σ]
};

/** One effect's signature. */
struct EffectSignature {
    std::string effect, spec, subsystem;
    std::string error;                 ///< non-empty if the effect's run failed
    std::vector<SignatureCell> cells;  ///< every channel × present phase
    /** Cells with score > threshold, largest first. */
    std::vector<SignatureCell> above(double threshold) const;
};

struct SignatureOptions {
    std::vector<std::string> effects;  ///< specs; empty: every catalogue effect at its typical magnitude
    double threshold = 3.0;            ///< [σ]
    int threads = 0;                   ///< 0: hardware concurrency
};

struct SignatureResult {
    ShiftPhases phases;  ///< of the nominal run
    std::vector<std::string> channels;
    std::vector<EffectSignature> effects;
    double threshold = 3.0;
    nlohmann::json toJson() const;
    /** A readable listing: per effect the cells above the threshold. */
    std::string toText() const;
};

/** Runs the nominal model and every effect. `p` includes the scenario's
overrides, validated. @throws InputError for a bad spec, SimulationError if the nominal run fails */
SignatureResult computeSignatures(const Parameters& p, const Scenario& sc, const SignatureOptions& o);

}  // namespace amt
