/** @file
ActuatorMechanicsRig: the gearbox actuator's mechanics on a bench (`model:
gear_actuator_mechanics`, rigs/RigRegistry.h) — the piston, tappets and four
chambers (model/GearActuator), each outer chamber k held at its set point
p_k(t) by a pressure-controlled supply: no valves, no lines (the hoses' C/2
stays lumped in V′_k), no automaton, no fork force. */
#pragma once

#include "core/Table.h"
#include "model/GearActuator.h"
#include "model/Parameters.h"
#include "rigs/Rig.h"

#include <memory>
#include <vector>

namespace amt {

/** Time constant of the mechanics bench's pressure-controlled supplies [s]:
each outer chamber follows its set point as a first-order lag, whatever its
volume change (the supply feeds that flow forward). 0.5 ms: 0.6 kPa behind
a 1.25 MPa/s ramp (0.35 N on the 554 mm² side), and a replay driven by a
measured pressure sampled every 5 ms integrates a smooth chamber pressure
instead of following every sample's kink. */
constexpr double kMechanicsSupplyLag = 5e-4;

/** The supply delivers the flow the chamber's volume change and orifice take
plus the compliance flow that brings p_k to the set point as a first-order
lag, ṗ_k = (p_set − p_k)/kMechanicsSupplyLag (paper eq. 10 solved for the
inflow), so the chamber pressure does not sag with the piston's speed. Seal
friction and entrained air act as on the vehicle.

Signals: p_1 p_2 p_1i p_2i, x_p x_1 x_2 v_p. Initial state: the piston and
tappets at the stop of `gear` (gearStopPosition, rigs/GearActuatorRig.h),
every chamber at its side's set pressure at t = 0. A failure names the
actuator's contacts. */
class ActuatorMechanicsRig : public Rig {
public:
    /** @param p1, p2 the supplies' set pressures versus time [Pa] */
    ActuatorMechanicsRig(const Parameters& p, Table1D p1, Table1D p2, int gear);

    const GearActuator& getActuator() const { return *actuator_; }
    SimTK::State makeInitialState() override;
    std::string describeMode(const SimTK::State& s) const override;

private:
    ActuatorParams actuatorParams_;  // its stops (gearStopPosition)
    Table1D supply1_, supply2_;
    int gear_;
    std::unique_ptr<GearActuator> actuator_;
};

}  // namespace amt
