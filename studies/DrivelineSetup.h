/** @file
DrivelineSetup: a scenario (io/Scenario.h) as the plant configuration of the
model layer — the driveline's topology, tables and initial state
(model/DrivelineConfig.h) from the inputs a `model: driveline` scenario
gives, and the scenario's inputs as the plant sees them (model/InputEffects).
Here, not in io/: the rules are checked when a run is built, on the scenario
as a replay or a subsystem run has changed it, as before the split. */
#pragma once

#include "control/Controller.h"
#include "io/Scenario.h"
#include "model/DrivelineConfig.h"
#include "model/Parameters.h"

namespace amt {

/** The driveline of a scenario. Clutch: T_cM (capacity table), else n_c
(normal-force table), else p_cp (the clutch actuator), else the full clamp.
Gearbox: i_1 and i_2 (the hydraulics and the automaton, with the optional
rank table), else the gear_schedule if any, else the initial gear. Te and Tw
from T_e, T_w (absent: 0); the initial state from `initial:`; the origin is
the scenario's. @throws InputError (the scenario's origin, line 0): p_cp
together with T_cM or n_c; only one of i_1, i_2; rank without the currents;
the currents together with a gear_schedule */
DrivelineConfig drivelineConfig(const Scenario& sc);

/** The scenario with a controller's commands (control/Controller.h): each
command the controller writes that the scenario gives no table for gets the
constant table of its initial output u0, so that the topology that reads it
is built (p_cp: the clutch actuator; a current or the rank: the gearbox
hydraulics and automaton, the other current 0 if absent). */
Scenario withControllerCommands(const Scenario& sc, const Controller& c);

/** The scenario's inputs as the plant sees them with the effects e: T_e
delayed by e.engine_delay; i_1, i_2 delayed by e.valve_deadtime and then
passed through the play of e.valve_hysteresis_width (model/InputEffects.h).
Other inputs and fields are copied. A bench runs on these; the Driveline
applies the same to its configuration itself. */
Scenario actingInputs(const Scenario& sc, const EffectsParams& e);

}  // namespace amt
