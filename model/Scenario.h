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

Every error is an InputError naming file, line, key and rule. */
#pragma once

#include "model/InputError.h"
#include "model/Parameters.h"
#include "model/Table.h"

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace amt {

struct Scenario {
    std::string name;                  ///< scenario name (defaults to the file's stem)
    std::string description;           ///< free text, may be empty
    double duration = 0.0;             ///< simulated time span [s], > 0
    std::optional<double> outputDt;    ///< output interval [s]; unset: solver.output_dt
    double omegaE0 = 0.0;              ///< initial engine speed [rad/s]
    int gear0 = 0;                     ///< initial gear, 0 = neutral, 1..6
    std::string clutch0 = "locked";    ///< initial clutch state: locked | slipping | open
    bool steady = true;                ///< start from the steady state of the inputs at t = 0
    /** Input time tables by name (see knownInputs()); units: T_e, T_w, T_cM in
        N·m, n_c in N, p_cp in Pa, i_1, i_2 in A, rank dimensionless; time in s.
        Held constant after the last row. */
    std::map<std::string, Table1D> inputs;
    /// Commanded gear changes (time [s], gear 0..6), times strictly increasing, <= duration.
    std::vector<std::pair<double, int>> gearSchedule;
    /// The `parameters:` block as parsed (null if absent); marks point into the file.
    YAML::Node parameterOverrides;
    /// File path or origin label the scenario came from (for error messages).
    std::string origin;

    /// @throws InputError for a missing/unreadable file or any invalid content
    static Scenario loadFile(const std::string& path);
    /// As loadFile, from memory; `origin` names the text in error messages.
    static Scenario loadString(const std::string& text, const std::string& origin);

    /// Input names a scenario may give: T_e T_w T_cM n_c p_cp i_1 i_2 rank.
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
