/** @file
Effects: the catalogue of candidate unmodelled effects (MODEL.md §8) — model
extensions whose parameters live in the `effects` parameter section
(model/Parameters.h, EffectsParams) and whose "off" values recover the
nominal model exactly (the extension is then not built).

A user or the diagnosis names an effect and its parameters as
`NAME:param=value[,param=value]` (e.g. `backlash:lash=0.05`,
`tyre:stiffness=2e4,damping=200`); a bare `NAME` sets every parameter of
the effect to its typical magnitude (applyEffectSpec, io/ParameterFile.h). */
#pragma once

#include "model/Parameters.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace amt {

/** One parameter of an effect, bound to a key of the `effects` section. */
struct EffectParam {
    std::string name;  ///< short name in an effect spec (e.g. "lash")
    std::string key;   ///< parameter key (e.g. "effects.backlash_lash")
    std::string unit;  ///< SI unit, ASCII
    double off;        ///< the value that switches the effect off
    double min, max;   ///< physically sensible range (fit bounds)
    double typical;    ///< a typical magnitude (signatures, a bare NAME)
    /** Half-width around `off` that the nominal parameters' tolerance already
    covers (an effect that rescales a nominal parameter, e.g. sync_mu on
    kgS ±5 %); a diagnosis names the effect only beyond it. 0: none. */
    double toleranceBand = 0;
    /** The effect grows as the value falls toward `min` (a stiffness whose
    `off` = 0 means rigid): twice the effect is half the value. */
    bool inverse = false;
};

/** One effect of the catalogue. */
struct EffectInfo {
    std::string name;       ///< e.g. "backlash"
    std::string subsystem;  ///< drivetrain | clutch | gearbox | sensors
    std::string doc;        ///< one line: what it models and where
    std::vector<EffectParam> params;
    /** Parameters that define the effect's size; the others (e.g. tyre
    damping) only shape it. An effect is on when any of these is off-value. */
    std::vector<std::string> primary;
};

/** The value of `p` at `m` times its typical effect, clamped to the range:
off + m·(typical − off), or typical/m for an `inverse` parameter. */
double valueAtMagnitude(const EffectParam& p, double m);

/** valueAtMagnitude's inverse, unclamped: (v − off)/(typical − off), or
typical/v for an `inverse` parameter (0 at v ≤ 0, rigid). */
double magnitudeOf(const EffectParam& p, double v);

/** The clutch_mu_slip effect's factor on the kinetic capacity TcM [-]:
μ/μc = 1 + slope·|Δω| at a slip Δω [rad/s], never below 0 (1 at zero slip:
locked, and the lock and breakaway tests, see the nominal TcM). */
inline double muSlipFactor(double slope, double slip) {
    return slope == 0 ? 1.0 : std::max(0.0, 1 + slope * std::abs(slip));
}

/** The catalogue, in a fixed order. */
const std::vector<EffectInfo>& effectCatalogue();

/** The effect called `name`. @throws InputError naming `origin` and listing the effects */
const EffectInfo& findEffect(const std::string& name, const std::string& origin = "--effect");

/** Switches effect `e` off in p (every parameter to its off value). */
void setEffectOff(Parameters& p, const EffectInfo& e);

/** True if any primary parameter of `e` differs from its off value. */
bool isEffectOn(const Parameters& p, const EffectInfo& e);

/** Names of the effects that are on in p. */
std::vector<std::string> activeEffects(const Parameters& p);

}  // namespace amt
