/** @file
Synth: synthetic test-rig data from a truth model (`amtsim synth`). The
truth is the nominal model plus the given effects (model/Effects.h specs),
optionally with the nominal physical parameters perturbed, run through
runScenario and recorded by studies/SensorModel (5 ms, noise, quantisation,
effects.sensor_delay). The data file holds only what a rig records; the
truth (scenario, effects, perturbed values, seeds) goes to a separate JSON.

Perturbation (--perturb SEED): every scalar parameter of the sections
drivetrain, clutch, valve, pipeline, oil, actuator and gearbox is multiplied
by an independent factor uniform in [1 − s, 1 + s] (s = --perturb-spread,
default kPerturbSpread = 0.05, the documented tolerance), except the gear ratios
r1..r6 (exact tooth counts) and the integer-like/fraction rules (breakaway
factor peak ≥ 1, fractions in [0, 1]); tables, vectors, solver and effects
are not touched. A draw that breaks a cross-field rule (Parameters::validate)
is drawn again from the same stream, up to 50 times. */
#pragma once

#include "io/MeasuredData.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/SensorModel.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace amt {

/** Spread of the perturbation: factors uniform in [1 − s, 1 + s]. */
constexpr double kPerturbSpread = 0.05;

struct SynthOptions {
    std::vector<std::string> effects;          ///< effect specs NAME[:param=value,...]
    std::optional<std::uint64_t> perturbSeed;  ///< perturb the nominal parameters (±perturbSpread)
    double perturbSpread = kPerturbSpread;     ///< relative half-width of the perturbation [-]
    std::optional<std::uint64_t> noiseSeed;    ///< add sensor noise and quantisation
    std::string channels = "vehicle";          ///< --channels (SensorModel parseChannelSet)
    double sampleTime = 0.005;                 ///< [s]; a closed-loop scenario: at most its controller's period
    std::string origin = "synth";              ///< names the data in messages
};

struct SynthResult {
    MeasuredData data;
    nlohmann::json truth;  ///< what --truth-out writes
    Parameters truthParameters;
};

/** Largest spread accepted: beyond ±50 % a draw is no longer "the nominal vehicle within tolerance". */
constexpr double kMaxPerturbSpread = 0.5;

/** @throws InputError naming `field` unless 0 < spread ≤ kMaxPerturbSpread (NaN fails). */
void checkPerturbSpread(double spread, const std::string& field);

/** The keys perturbParameters draws, in registry order: a unit's
parameters within tolerance (every one not fitted is a nuisance of an
identification, studies/Identification.h). */
const std::vector<std::string>& perturbableKeys();

/** q passes Parameters::validate (a tolerance draw that does not is drawn again). */
bool passesValidation(const Parameters& q);

/** Multiplies the perturbable parameters of p by seeded factors uniform in
[1 − spread, 1 + spread] (see the file comment). The stream of uniforms does
not depend on the spread: a draw at spread s is the draw at kPerturbSpread with
every relative change scaled by s / kPerturbSpread (unless a cross-field rule
forced a redraw at one of the two). Returns {key: value} of the perturbed values.
@throws InputError if spread is not in (0, kMaxPerturbSpread]; std::runtime_error if no valid draw */
nlohmann::json perturbParameters(Parameters& p, std::uint64_t seed, double spread = kPerturbSpread);

/** Runs the truth and records it. `p` must include the scenario's overrides
and be validated. @throws InputError (effects, channels), SimulationError */
SynthResult synthesize(const Parameters& p, const Scenario& sc, const SynthOptions& o);

}  // namespace amt
