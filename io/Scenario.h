/** @file
A manoeuvre: duration, initial state and the imposed inputs as time tables
(MODEL.md §7: engine torque, load torque, clutch capacity or pressure, valve
currents), read from a YAML file:

    name: upshift_1_2
    duration: 0.6                      # s
    initial: {engine_speed_rpm: 4020, gear: 1, clutch: locked, steady: true}
    inputs:
      T_e: [[0, 200], [0.01, 200], [0.05, 90]]   # [[t (s), value], ...]
      T_w: 20                                    # a number is a constant
    gear_schedule: [[0.1, 0], [0.2, 2]]          # (t, gear) while no automaton exists
    parameters: {drivetrain: {kcg: 3000}}        # overrides, parameter-file format
    checks: [...]                                # acceptance, see below

`initial:` keys: engine_speed_rpm (rpm) or omega_e (rad/s), one of them;
gear 0..6; clutch locked | slipping | open; steady (default true); and
optionally omega_w (rad/s, the vehicle speed referred to the secondary shaft,
MODEL.md §1; default ωe/r_gear, or ωe/r1 in neutral) for a clutch that is not
locked or a box in neutral, e.g. a standing start `omega_w: 0`. With the
clutch locked and a gear engaged the speeds are tied and omega_w is an error.

`controller:` puts a sampled controller in the loop (control/ControlLoop.h):

    controller:
      type: amt_shift              # the built-in shift controller, or plugin
      plugin: my_controller.so     # type plugin (implied by this key): a shared
                                   #   library of the C ABI control/amt_controller.h,
                                   #   relative to the scenario's folder
      period: 1.0e-3               # s, > 0 (default 1 ms): zero-order hold
      shifts: [[0.01, 2]]          # amt_shift: shift requests [[t (s), target gear]]
      parameters: {kp_x: 400}      # numbers in SI, the controller's own keys
      sensors: {delay: 2.0e-3, quantise: true, noise_seed: 3}
                                   # optional: the controller reads the sensor
                                   #   model's channels (control/Sensors.h) t - delay
                                   #   (s, >= 0) late, rounded to their quanta,
                                   #   with their noise (seeded) if noise_seed is given

The commands the controller writes (T_e, p_cp, i_1, i_2, rank) replace their
tables; a table given for one of them is what the controller may read as
`table:<name>` (amt_shift: T_e is the driver's torque demand).

`checks:` is a list of acceptance checks that `amtsim simulate` evaluates on
the run (studies/ScenarioChecks) and reports in summary.json. Each check is a
map with an optional `name` and exactly one kind key:

    - name: first gear out                      # default: "<kind> <n>"
      event: {subsystem: gearbox, from: Disengagement1, to: Neutral}
      window: [0.085, 0.115]       # s: a matching event lies in [t0, t1]
    - count: {subsystem: clutch}   # from/to optional, as for event
      range: [1, 4]                # number of matching events in the run
    - value: omega_e               # a signal (MODEL.md §9 name) ...
      at: 0.6                      # s, linear between samples
      range: [300, 330]            # accepted [lo, hi]; or below: / above:
    - max: x_p                     # max / min over a window
      window: [0.2, 0.6]
      below: 0.0125
    - difference: {a: omega_e, b: omega_w, factor: gearbox.r2}
      at: 0.6                      # |a − factor·b| at a time, or its max
      below: 1.0                   #   over window: [t0, t1]
    - oscillation: {a: omega_e, b: omega_w, factor: gearbox.r2}
      measure: frequency           # frequency [Hz] | damping [-] | amplitude
      window: [0.05, 0.4]          #   (half the largest swing, signal units)
      range: [8, 12]
    - final: gear_state            # gear_state | clutch_state at the end
      equals: Engaged2

A quantity (value, max, min, oscillation) is a signal name or a map
{a, b, factor} meaning a − factor·b; factor is a number or a parameter key
(default 1). Bounds are inclusive: `range: [lo, hi]`, or `below:` and/or
`above:`. Times lie in [0, duration]. Signal names are checked against the
run's trace when the checks are evaluated (which signals exist depends on
the inputs), all else when the file is read.

Every error is an InputError naming file, line, key and rule. */
#pragma once

#include "control/ControllerSpec.h"
#include "core/InputError.h"
#include "core/Table.h"
#include "model/Parameters.h"
#include "rigs/RigRegistry.h"

#include <yaml-cpp/yaml.h>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace amt {

/** One entry of a scenario's `checks:` block, as parsed (see the file
comment for the format); studies/ScenarioChecks evaluates it on a run. */
struct ScenarioCheck {
    enum class Kind { Event, Count, Value, Max, Min, Difference, Oscillation, Final };
    Kind kind = Kind::Value;
    std::string name;  ///< label in summary.json (default "<kind> <n>")
    std::string key;   ///< "checks[n]" (1-based), for messages
    int line = 0;      ///< line of the check in the file; 0 if unknown
    /// Event, Count: subsystem (`clutch`, `gearbox`, `contact:<name>`); from/to empty match any state.
    std::string subsystem, from, to;
    /// Value, Max, Min, Difference, Oscillation: the quantity a − factor·b (b empty: a alone).
    std::string a, b;
    double factor = 1.0;        ///< [-] multiplies b, unless factorKey is set
    std::string factorKey;      ///< parameter key whose value is the factor (e.g. gearbox.r2)
    std::optional<double> at;   ///< evaluation time [s] (Value; Difference without window)
    double t0 = 0.0, t1 = 0.0;  ///< window [s] (Event, Max, Min, Oscillation; Difference with window)
    /// Oscillation: `frequency` [Hz], `damping` (ratio ζ [-]) or `amplitude` (units of the quantity).
    std::string measure;
    double lo = -HUGE_VAL, hi = HUGE_VAL;  ///< accepted values, inclusive (event: the window)
    std::string equals;                    ///< Final: the expected discrete state name

    /// "event", "count", "value", "max", "min", "difference", "oscillation" or "final".
    static const char* kindName(Kind k);
};

struct Scenario {
    /** What the scenario drives (key `model:`, a name of the registry
        rigs/RigRegistry.h, default driveline): unset, the whole driveline; else a
        bench of one subsystem (studies/SubsystemReplay.h): valve_bench
        (valve k → line k → blocked outer chamber k, inputs i_1 and/or i_2),
        gear_actuator (both circuits and the free piston and tappets, no
        automaton; inputs i_1, i_2; start from initial.gear's stop),
        gear_actuator_mechanics (the piston, tappets and four chambers with
        each outer chamber fed by a pressure-controlled supply; inputs p_1,
        p_2 in Pa, the only model that takes them; start from initial.gear's
        stop), clutch_actuator (the clutch actuator alone, input p_cp) or
        clutch_dyno (the clutch between two flywheels, input p_cp; initial:
        the input flywheel's speed, required).
        The other benches need no `initial:` block. */
    std::optional<RigKind> rig;
    std::string name;                ///< scenario name (defaults to the file's stem)
    std::string description;         ///< free text, may be empty
    double duration = 0.0;           ///< simulated time span [s], > 0
    std::optional<double> outputDt;  ///< output interval [s]; unset: solver.output_dt
    double omegaE0 = 0.0;            ///< initial engine speed [rad/s]
    int gear0 = 0;                   ///< initial gear, 0 = neutral, 1..6
    std::string clutch0 = "locked";  ///< initial clutch state: locked | slipping | open
    bool steady = true;              ///< start from the steady state of the inputs at t = 0
    /// Initial vehicle speed referred to the secondary shaft [rad/s]; unset: ωe/r (see the file comment).
    std::optional<double> omegaW0;
    /** Input time tables by name (see knownInputs()); units: T_e, T_w, T_cM in
        N·m, n_c in N, p_cp, p_1, p_2 in Pa, i_1, i_2 in A, rank dimensionless;
        time in s.
        Held constant after the last row. */
    std::map<std::string, Table1D> inputs;
    /// Commanded gear changes (time [s], gear 0..6), times strictly increasing, <= duration.
    std::vector<std::pair<double, int>> gearSchedule;
    /// The `parameters:` block as parsed (null if absent); marks point into the file.
    YAML::Node parameterOverrides;
    /// The `controller:` block, if any (the controller is made when the run is built).
    std::optional<ControllerSpec> controller;
    /// The `checks:` block, in file order (empty if absent).
    std::vector<ScenarioCheck> checks;
    /// File path or origin label the scenario came from (for error messages).
    std::string origin;

    /// @throws InputError for a missing/unreadable file or any invalid content
    static Scenario loadFile(const std::string& path);
    /// As loadFile, from memory; `origin` names the text in error messages.
    static Scenario loadString(const std::string& text, const std::string& origin);

    /// Values of `model:`: driveline, then the rigs' names (rigs/RigRegistry.h modelNames()).
    static const std::vector<std::string>& knownModels();
    /// The value of `model:`: "driveline" or the rig's name.
    const char* modelName() const { return amt::modelName(rig); }
    /// Input names a scenario may give: T_e T_w T_cM n_c p_cp i_1 i_2 rank p_1 p_2.
    static const std::vector<std::string>& knownInputs();

    bool hasInput(const std::string& inputName) const { return inputs.count(inputName) != 0; }

    /// Value of input `inputName` at time t [s]. @throws InputError if the scenario does not give it
    double input(const std::string& inputName, double t) const;

    /// Earliest input-table breakpoint or gear-schedule time strictly after t [s];
    /// +inf if none. The solver stops there so that kinks are not smeared.
    double nextBreakpointAfter(double t) const;

    /// outputDt if given, else p.solver.output_dt [s].
    double effectiveOutputDt(const Parameters& p) const { return outputDt ? *outputDt : p.solver.output_dt; }

    /** Merge the `parameters:` block into p (checked against p's full rule set,
        errors point at the scenario file). @throws InputError (p unchanged) */
    void applyParameterOverrides(Parameters& p) const;
};

}  // namespace amt
