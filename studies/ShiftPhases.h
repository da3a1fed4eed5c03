/** @file
ShiftPhases: a run (a simulated trace, or measured data carrying
`gear_state` and `clutch_state`) cut into the named phases of a gear shift,
the cells of the signal × phase gap table of the sim-to-real diagnosis
(issue 7). Measured data without the discrete states takes the phases of a
simulated run of the same manoeuvre (its boundary times).

Phases, in order, each a half-open interval [t0, t1); a phase that does not
occur in the manoeuvre is absent (e.g. a tip-in has only engaged_before):

| phase | starts at | ends at the next present boundary |
|---|---|---|
| engaged_before | the first sample (a gear engaged, clutch locked) | |
| clutch_opening | the first sample whose clutch_state is not `locked`, if that comes before the gear leaves (an unlock in neutral belongs to neutral) | |
| disengagement | the first `Disengagement k` sample | |
| neutral | the first `Neutral` sample after that | |
| synchro | the first `Synchro k` sample after that | |
| engagement | the first sample in a gear other than the initial one (Synchro k → Engaged k: dog teeth meshing) | x_p settles: the first sample from which x_p stays within 0.5 mm of its final value (no x_p: the phase is absent) |
| clutch_closing | the end of engagement (or gear in) | |
| engaged_after | the first `locked` sample after a non-locked one, after gear in (or after the opening if no gear changed) | the end of the record |

Each boundary is searched from the previous present one on (causal order);
a boundary that does not occur removes its phase, and a phase of zero length
is absent. A run that starts with the clutch not locked and changes no gear
(a launch) has clutch_closing from its start to the lock and engaged_after.
The boundary times are sample times (the first sample in the new state). */
#pragma once

#include "io/MeasuredData.h"
#include "io/Scenario.h"
#include "io/TraceCsv.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace amt {

/** One phase: name and [t0, t1) in s. */
struct ShiftPhase {
    std::string name;
    double t0 = 0, t1 = 0;  ///< [s]
};

class ShiftPhases {
public:
    /** The eight phase names of a shift, in order (a bench's are made by fromCommands). */
    static const std::vector<std::string>& names();

    /** From per-sample states: `time` [s], `gear` and `clutch` the state
    names (MODEL.md §9) at each sample, `x_p` [m] (may be empty). */
    static ShiftPhases fromStates(const std::vector<double>& time, const std::vector<std::string>& gear,
                                  const std::vector<std::string>& clutch, const std::vector<double>& x_p = {});
    /** From a trace with gear_state and clutch_state columns. @throws InputError if either is missing */
    static ShiftPhases fromTrace(const TraceTable& t);
    /** From measured data with gear_state and clutch_state. @throws InputError if either is missing */
    static ShiftPhases fromMeasured(const MeasuredData& d);
    /** A bench run's phases (a bench has no automaton): from the commanded
    inputs `commands` ({name, value at each sample of `time` [s]}), in
    order of precedence. A sample is in `<name>_rising` or `<name>_falling`
    when the first command that moves there changes by more than 0.5 % of
    its range over the five samples either side, else in `hold`; runs
    shorter than five samples join the phase before them. So a current
    triangle's up and down ramps are separate cells: a valve's hysteresis
    or the seal friction differs between them, a gain error does not. */
    static ShiftPhases fromCommands(const std::vector<double>& time,
                                    const std::vector<std::pair<std::string, std::vector<double>>>& commands);

    /** A bench run's phases from the manoeuvre as commanded: fromCommands on
    the tables of i_1, i_2, p_cp, p_1, p_2, each from the first scenario of
    `scenarios` that has it, at `time` [s]. A measured command carries the
    sensor's noise, which over five samples beats the slope threshold, so the
    scenario's own table is taken. */
    static ShiftPhases fromScenarioCommands(const std::vector<double>& time,
                                            const std::vector<const Scenario*>& scenarios);

    const std::vector<ShiftPhase>& phases() const { return phases_; }
    /** The phase called `name`, or nullptr if absent. */
    const ShiftPhase* find(const std::string& name) const;
    /** Name of the phase holding t ("" if none: before the first or after the last sample). */
    std::string phaseAt(double t) const;
    /** For each time, the index into phases() holding it (-1 if none). */
    std::vector<int> indexOf(const std::vector<double>& times) const;
    /** [{phase, t0_s, t1_s}, ...] */
    nlohmann::json toJson() const;

private:
    std::vector<ShiftPhase> phases_;
};

}  // namespace amt
