/** @file
GearActuatorRig: the gearbox actuator on a bench (`model: gear_actuator`,
rigs/RigRegistry.h) — both circuits (valve k → line k → outer chamber k,
MODEL.md §4) and the free piston and tappets (model/GearboxHydraulics), no
automaton and no fork force, driven by the valve currents i1(t), i2(t). */
#pragma once

#include "core/Table.h"
#include "model/GearboxHydraulics.h"
#include "model/Parameters.h"
#include "rigs/Rig.h"

#include <array>
#include <memory>
#include <vector>

namespace amt {

/** The actuator's stop for a gear as (xp, x1, x2) [m]: odd gears at the left
stop (x1_min), even ones at the right (x2_max), 0 centred — the driveline's
engaged positions (MODEL.md §4.3, §5). */
std::array<double, 3> gearStopPosition(const ActuatorParams& a, int gear);

/** The actuator's chamber and body signals (MODEL.md §9 names: p_1 p_2 p_1i
p_2i, x_p x_1 x_2 v_p), appended to `sig`. */
void appendActuatorSignals(std::vector<Signal>& sig, const GearActuator* act);

/** Signals: the circuits' i_k x_vk p_ck p_uk q_k (k = 1, 2), then the
actuator's. Initial state: the piston and tappets at the stop of `gear`
(gearStopPosition), the pressures at the steady state of the currents at
t = 0. A failure names the actuator's contacts. */
class GearActuatorRig : public Rig {
public:
    /** @param i1, i2 valve currents versus time [A] (the acting ones) */
    GearActuatorRig(const Parameters& p, Table1D i1, Table1D i2, int gear);

    const GearboxHydraulics& getHydraulics() const { return *hydraulics_; }
    SimTK::State makeInitialState() override;
    std::string describeMode(const SimTK::State& s) const override;

private:
    ActuatorParams actuatorParams_;  // its stops (gearStopPosition)
    int gear_;
    std::unique_ptr<GearboxHydraulics> hydraulics_;
};

}  // namespace amt
