/** @file
ScenarioChecks: evaluates a scenario's `checks:` block (io/Scenario.h) on
the trace, events and final state of a run, and measures damped oscillations
(frequency, damping ratio, amplitude) in a trace window. */
#pragma once

#include "studies/ScenarioRun.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace amt {

/** Outcome of one check. */
struct CheckResult {
    std::string name;  ///< the check's name
    std::string kind;  ///< ScenarioCheck::kindName
    bool passed = false;
    /** Measured value in SI units (event: time [s], count: number, oscillation:
    Hz, ratio or signal units); NaN when there is none (no matching event, too
    few extrema). */
    double value = 0.0;
    std::string text;    ///< Final: the state reached (value unused)
    std::string limit;   ///< the accepted values in words, e.g. "in [0.085, 0.115] s", "<= 1", "== Engaged2"
    std::string detail;  ///< why a check could not measure (empty otherwise)
};

/** Evaluates every check of `sc` on the run `r` of `sc` with parameters `p`
(for parameter-key factors). Signals are looked up in the run's trace.
@throws InputError naming the scenario file, the check's line and key for a
signal the trace does not have */
std::vector<CheckResult> evaluateChecks(const Scenario& sc, const Parameters& p, const ScenarioRunResult& r);

/** [{name, kind, passed, value, limit}, ...] for summary.json (value: number,
the state name for a final check, or null when not measured; plus `detail`
when set). */
nlohmann::json checksToJson(const std::vector<CheckResult>& results);

/// Number of passed checks.
int countPassed(const std::vector<CheckResult>& results);

/** Damped oscillation of samples y(t) in [t0, t1]. The extrema (refined by a
parabola through the sample and its neighbours) from the largest swing on,
while the swing |y(k+1) − y(k)| between successive extrema stays above 2 % of
the largest, give: the damped frequency 1/(2·mean half period) [Hz], the
damping ratio from the log decrement of the swings (least squares over the
swings, ζ = Λ/√(4π² + Λ²), Λ per full period) and the amplitude, half the
largest swing. The quantity should be free of a trend (a ramp adds to every
other swing): use a relative speed such as ωe − r·ωw. */
struct Oscillation {
    double frequency = 0.0;  ///< damped frequency [Hz]; NaN if fewer than 4 extrema
    double damping = 0.0;    ///< damping ratio ζ [-]; NaN if fewer than 4 extrema
    double amplitude = 0.0;  ///< half the largest swing [units of y]; 0 if no extremum pair
    int extrema = 0;         ///< extrema used
};
Oscillation measureOscillation(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1);

}  // namespace amt
