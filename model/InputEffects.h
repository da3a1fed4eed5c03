/** @file
InputEffects: the catalogue effects that act on the imposed inputs before the
plant sees them (MODEL.md §8): the engine's torque delay (`engine_delay`),
the valves' current dead time (`valve_deadtime`) and their magnetic
hysteresis (`valve_hysteresis`). A test rig records the commanded signals
(the scenario's tables, studies/SensorModel); the plant is driven by the acting
ones returned here (the Driveline applies them to its configuration's tables,
studies/DrivelineSetup.h to a bench scenario's). Each transformation is exact
on a piecewise-linear table, so the integrator still stops at every kink, and
each returns the table unchanged (bit for bit) at its off value. */
#pragma once

#include "core/Table.h"
#include "model/Parameters.h"

namespace amt {

/** u(t − delay) [same units]: every breakpoint moved later by `delay` [s]
(>= 0); before the first one the table's clamped start value holds. */
Table1D delayTable(const Table1D& u, double delay);

/** Play (backlash) operator of total width `width` (>= 0, units of u) on a
piecewise-linear input: the output y stays put while |u − y| < width/2 and
is dragged at u ∓ width/2 beyond, starting centred (y = u at the first
breakpoint, so a steady start is unchanged). Reversals of u get a dead band
of `width`; the output is again piecewise linear (breakpoints where it
starts to follow). */
Table1D playTable(const Table1D& u, double width);

/** The engine torque Te(t) [N·m] as the engine delivers it: delayed by
e.engine_delay. */
Table1D actingEngineTorque(const Table1D& Te, const EffectsParams& e);

/** A valve current i(t) [A] as the valve's force sees it: delayed by
e.valve_deadtime, then through the play of e.valve_hysteresis_width. */
Table1D actingValveCurrent(const Table1D& i, const EffectsParams& e);

}  // namespace amt
