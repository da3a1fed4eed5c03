/** @file
ScenarioRun: one scenario from parameters to trace, events and summary. */
#pragma once

#include "control/Controller.h"
#include "control/Sensors.h"
#include "core/EventLog.h"
#include "core/Recorder.h"
#include "core/Simulation.h"
#include "io/Scenario.h"
#include "model/Driveline.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace amt {

/** Everything one run produces. */
struct ScenarioRunResult {
    Recorder trace{{}};
    EventLog events;
    RunStats stats;
    EnergyAccount initialEnergy, finalEnergy;
    /** What summary.json holds. Its "energy" block is the plant's account
    (core/Plant.h) from t = 0 to the end: the totals (input_work_J =
    boundary_work_J + exchange_work_J, stored_change_J, each loss), every
    labelled term ("<label>_J"; stores "<label>_initial_J"/"_final_J"), a
    "boundary" string naming the inputs, residual_J = input − Δstored −
    losses and relative_residual = |residual| / throughput_J, the throughput
    being Σ |work| over every input, exchange, loss and impulse term. */
    nlohmann::json summary;
    /** What timing.json holds: wall_time_s and real_time_factor, the only
    figures that differ between two runs of the same input (docs/verification.md
    "Robustness": every other output is byte-identical). */
    nlohmann::json timing;
};

/** The driveline's signals at a (failed) state, "name = value unit, ...",
the non-finite ones first: what a solver-failure message names. */
std::string describeSignals(const Driveline& dl, const SimTK::State& s);

/** {"wall_time_s", "real_time_factor"} of a run's statistics. */
nlohmann::json timingJson(const RunStats& stats);

/** Solver options from the `solver` parameter section. */
SolverOptions solverOptionsFrom(const Parameters& p, const Scenario& sc);

/** Builds the driveline, runs the scenario and fills the result. Parameters
must already include the scenario's overrides and be validated. Throws
SimulationError on solver failure. With `sampleTimes` (strictly increasing,
from the scenario's start t = 0; replay of measured data) the trace has one
row at exactly each of them and the run ends at the last one instead of
every output_dt up to the duration; summary.json then says
"sampling": "given" and "samples" their count. */
ScenarioRunResult runScenario(const Parameters& p, const Scenario& sc, const Simulation::Progress& progress = {},
                              const std::vector<double>& sampleTimes = {});

/** As runScenario, with `controller` in the loop at `period` [s] (control/ControlLoop.h) reading
through `sensors`, in place of the scenario's `controller:` block: a controller made by the caller
(the Python module's callback). */
ScenarioRunResult runScenarioWithController(const Parameters& p, const Scenario& sc, const Controller& controller,
                                            double period, const Simulation::Progress& progress = {},
                                            const std::vector<double>& sampleTimes = {},
                                            const ControllerSensors& sensors = {});

/** The sidecar of DIR/trace.csv (io/MeasuredData.h, the format `--inputs`
reads): every numeric signal with the unit the plant declares (SI), the
output step as sample_time unless the run sampled at given times, the
scenario (and the program version when summary.json has it) as source. */
std::string traceSidecar(const ScenarioRunResult& r);

/** Writes DIR/trace.meta.yaml, DIR/trace.csv, DIR/events.csv,
DIR/summary.json, DIR/params.yaml (the effective set `p`, loadable with
--params) and DIR/timing.json, each atomically. */
void writeScenarioOutputs(const ScenarioRunResult& r, const Parameters& p, const std::string& dir);

}  // namespace amt
