/** @file
SubsystemReplay: one subsystem of the model run alone, driven by the measured
boundary signals of a data file (io/MeasuredData.h) and sampled at the
file's own sample times — what `amtsim identify --subsystem` fits and what a
diagnosis uses to find the subsystem that owns a gap between model and data.

A run is a Scenario whose `model:` names the plant (io/Scenario.h): the
driveline, or a rig of the registry rigs/RigRegistry.h, each its own unit in rigs/:

| subsystem | plant (`model:`) | boundary (from the data) | predicted channels |
|---|---|---|---|
| gearbox, bench data | valve_bench: valve k → line k → blocked outer chamber k (rigs/ValveBench.h), one bench per circuit with a current | i_1, i_2 | x_vk p_ck p_uk q_k p_k |
| gearbox, otherwise | gear_actuator: both circuits, chambers, piston and tappets free (rigs/GearActuatorRig.h), no automaton, no fork force | i_1, i_2 | the above, p_ki, x_p x_1 x_2 v_p |
| gearbox mechanics, bench data | gear_actuator_mechanics: piston, tappets and four chambers, each outer chamber held at its set point by a pressure-controlled supply (first-order lag kMechanicsSupplyLag, rigs/ActuatorMechanicsRig.h; no valves, no lines), no automaton, no fork force | p_1, p_2 | p_k p_ki, x_p x_1 x_2 v_p |
| clutch | clutch_actuator: the clutch actuator alone (rigs/ClutchActuatorRig.h) | p_cp | x_c1 x_c2 n_c T_cM |
| clutch friction, bench data | clutch_dyno: the clutch actuator and the friction clutch between the dyno's input and output flywheels (kDynoInputInertia, kDynoOutputInertia, rigs/ClutchDyno.h; the μ(slip) effect acts as on the driveline) | p_cp | omega_e omega_c2 x_c1 x_c2 n_c T_cM T_c |
| drivetrain | driveline without the gearbox hydraulics (model/Driveline.h); the clutch from the data's p_cp through the clutch actuator, else the scenario's T_cM / n_c; gears from the scenario's gear_schedule, else from the data's gear_state | T_e, T_w, p_cp, gear_state | omega_* T_* (and x_c1 x_c2 n_c with p_cp) |
| whole | the scenario's own model | its input channels (studies/Replay.h) | every signal |

Choices (docs/identify.md): the gearbox alone has no synchroniser or detent
load on the fork, so x_p from vehicle data is matched only while the fork is
free (the bench, or the free strokes of a shift); the gearbox uses the
blocked-chamber bench when the base scenario is a valve_bench, else the free
actuator. The drivetrain alone engages a gear as an inelastic dog-clutch
impulse at the gear_state change (no synchroniser torque). A bench starts at
rest at the tank pressure (valve_bench), at initial.gear's stop at the
steady pressures of the currents at t = 0 (gear_actuator: odd gears left,
even right, 0 centred; gear_actuator_mechanics likewise, at the supply
pressures at t = 0), or settled statically at p_cp(0) (clutch_actuator).

Rules (InputError naming the data file or the scenario, one line): the data
must hold the boundary channels the subsystem needs (the scenario may give
them instead, as in Replay); first sample at t = 0; at least two samples. */
#pragma once

#include "io/MeasuredData.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/Replay.h"
#include "studies/ScenarioRun.h"

#include <string>
#include <vector>

namespace amt {

enum class SubsystemKind { Whole, Gearbox, Clutch, Drivetrain };

/** "whole" | "gearbox" | "clutch" | "drivetrain". */
const char* subsystemName(SubsystemKind s);
/** From `--subsystem` ("" = whole). @throws InputError(origin `--subsystem`) */
SubsystemKind parseSubsystem(const std::string& name);

/** A scenario set up to run one subsystem from a data file's boundary. */
struct SubsystemSetup {
    SubsystemKind subsystem = SubsystemKind::Whole;
    Scenario scenario;                 ///< the plant (scenario.rig) with the data's boundary tables
    std::vector<double> sampleTimes;   ///< the file's sample times [s]
    std::vector<std::string> imposed;  ///< channels taken from the data as boundary
};

/** Builds the run of `sub` on `base` driven by `data`. @throws InputError */
SubsystemSetup makeSubsystemReplay(SubsystemKind sub, const Scenario& base, const MeasuredData& data);

/** The replay of a data file on its scenario's own model, as runModelScenario runs it: a
driveline scenario through makeReplay (studies/Replay.h), a bench through the whole-bench
subsystem replay. @throws InputError */
ReplaySetup makeModelReplay(const Scenario& base, const MeasuredData& data);

/** Runs any scenario form: `model: driveline` through runScenario, a bench on
its own plant, the rig of scenario.rig (trace, events and stats filled;
summary holds scenario, model, stats and samples); a bench runs on the
acting inputs (studies/DrivelineSetup.h actingInputs) and needs the inputs
its registry entry lists. Sampled at `sampleTimes` if given, else every
output interval to the duration. `p` must be validated. @throws
InputError (missing bench inputs), SimulationError */
ScenarioRunResult runModelScenario(const Parameters& p, const Scenario& sc,
                                   const std::vector<double>& sampleTimes = {});

/** runModelScenario of the setup at its sample times. */
inline ScenarioRunResult runSubsystem(const Parameters& p, const SubsystemSetup& s) {
    return runModelScenario(p, s.scenario, s.sampleTimes);
}

}  // namespace amt
