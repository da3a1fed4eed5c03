/** @file
ScenarioRun: one scenario from parameters to trace, events and summary. */
#pragma once

#include "model/Driveline.h"
#include "model/EventLog.h"
#include "model/Recorder.h"
#include "model/Simulation.h"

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
    nlohmann::json summary;  ///< what summary.json holds
};

/** Solver options from the `solver` parameter section. */
SolverOptions solverOptionsFrom(const Parameters& p, const Scenario& sc);

/** Builds the driveline, runs the scenario and fills the result. Parameters
must already include the scenario's overrides and be validated. Throws
SimulationError on solver failure. */
ScenarioRunResult runScenario(const Parameters& p, const Scenario& sc,
                              const Simulation::Progress& progress = {});

/** Writes DIR/trace.csv, DIR/events.csv and DIR/summary.json, each atomically. */
void writeScenarioOutputs(const ScenarioRunResult& r, const std::string& dir);

} // namespace amt
