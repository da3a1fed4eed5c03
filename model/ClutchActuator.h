/** @file
ClutchActuator: the clutch's release bearing / piston and pressure plate
(MODEL.md §3, paper eq. 3) built into a Plant — two MobilizedBody::Slider
bodies, the diaphragm spring with its lever, the plate springs, the piston and
plate friction, the pressure force, the plate-on-disks contact and the piston
stops as rigid unilateral contacts. Its clamp load nc gives the clutch
capacity TcM(nc) (MODEL.md §2). */
#pragma once

#include "core/Plant.h"
#include "forces/ActuatorFriction.h"
#include "forces/ClutchPlateSprings.h"
#include "forces/DiaphragmSpring.h"
#include "forces/PistonPressure.h"
#include "forces/UnilateralContact.h"
#include "model/Parameters.h"

#include <functional>
#include <memory>

namespace amt {

/** Paper eq. 3:

    mc1 ẍc1 = −bc1(ẋc1) − fcb(xc1) + Acp·pcp + λhome − λend
    mc2 ẍc2 = −bc2(ẋc2) + cr(xc1)·fcb(xc1) − kc·xc2 − fc0 + nc
    0 ≤ xc2 ⊥ nc ≥ 0,   0 ≤ xc1 ⊥ λhome ≥ 0,   0 ≤ xc1_max − xc1 ⊥ λend ≥ 0

Bodies: Slider `piston` (q = xc1, increasing toward disengagement) and Slider
`plate` (q = xc2, the lift; 0 = plates clamped), both on Ground along its x
axis. The three complementarity conditions are UnilateralContact's (rigid,
event-driven, restitution clutch.restitution and capture speed
clutch.capture_speed for all three) logged in the plant's EventLog as

- `contact:plate`        the plate on the clutch disks (gap xc2),
- `contact:piston_home`  the piston's home stop (gap xc1),
- `contact:piston_end`   the piston's end of stroke (gap xc1_max − xc1),

each with states `open` / `closed`. `open`→`open` is an impact that does not
close the contact: a restitution bounce, or a capture at rest under a force
pulling the bodies apart (e.g. the piston arriving home at pcp = 0, where the
stop carries zero force).

The clamp load nc is the plate contact's multiplier; the friction clutch needs
it at Dynamics stage, before multipliers exist. While the plate is in contact
ẍc2 = 0 and nothing in the plate's axial equation depends on the clutch
torque, so the multiplier is exactly (MODEL.md §3)

    nc = fc0 + kc·xc2 − cr(xc1)·fcb(xc1) + bc2(ẋc2),

which getNormalForce() evaluates from positions and speeds (0 when the plate
is lifted); tests check it against the multiplier. */
class ClutchActuator {
public:
    using Pressure = PistonPressure::Source;  ///< pcp(t), or a held command

    /** Builds the actuator into `plant` (before finalize). `pcp` is the
    clutch pressure [Pa] versus time; its kinks must be declared to the plant
    (addBreakpoints) by the caller. Parameters are those of section `clutch`
    (copied); the contacts localise their events to solver.event_tol at
    solver.accuracy. */
    ClutchActuator(Plant& plant, const Parameters& params, Pressure pcp);
    ClutchActuator(const ClutchActuator&) = delete;
    ClutchActuator& operator=(const ClutchActuator&) = delete;

    const SimTK::MobilizedBody& getPiston() const { return piston_; }
    const SimTK::MobilizedBody& getPlate() const { return plate_; }

    double getPistonPosition(const SimTK::State& s) const;  ///< xc1 [m]
    double getPistonSpeed(const SimTK::State& s) const;     ///< ẋc1 [m/s]
    double getPlateLift(const SimTK::State& s) const;       ///< xc2 [m]
    double getPlateSpeed(const SimTK::State& s) const;      ///< ẋc2 [m/s]
    double getPressure(const SimTK::State& s) const;        ///< pcp [Pa]

    /** Clamp load nc [N] from positions and speeds (Dynamics stage suffices):
    the quasi-static formula above while the plate is in contact, 0 when it is
    lifted. Between a zero crossing and its located event it may be slightly
    negative; getCapacity clips. */
    double getNormalForce(const SimTK::State& s) const;
    /** The plate contact's multiplier [N] (Acceleration stage). */
    double getContactMultiplier(const SimTK::State& s) const { return plateContact_->getForce(s); }
    /** TcM(nc) [N·m] through the transmissibility curve (MODEL.md §2). */
    double getCapacity(const SimTK::State& s) const;

    /** Static piston position for pressure p [Pa]: Acp·p = fcb(xc1), or the
    home (0) / end (xc1_max) stop when the pressure lies outside fcb's range. */
    double staticPistonPosition(double p) const;

    /** Static initial configuration at the state's time: piston at
    staticPistonPosition(pcp(t)), plate in contact if fc0 − cr·fcb > 0 there
    (lifted to its spring equilibrium otherwise), speeds zero, contact modes
    set to match (a stop is closed only if it carries a strictly positive
    force, so that a contact starting at zero force can still open). */
    void settle(SimTK::State& s) const;

    const UnilateralContact& getPlateContact() const { return *plateContact_; }
    const UnilateralContact& getHomeStop() const { return *homeStop_; }
    const UnilateralContact& getEndStop() const { return *endStop_; }
    const DiaphragmSpring& getDiaphragm() const { return *diaphragm_; }
    const ClutchPlateSprings& getPlateSprings() const { return *plateSprings_; }
    const ActuatorFriction& getPistonFriction() const { return *pistonFriction_; }
    const ActuatorFriction& getPlateFriction() const { return *plateFriction_; }
    const PistonPressure& getPressureForce() const { return *pressure_; }
    const Parameters& getParameters() const { return p_; }

private:
    Plant& plant_;
    Parameters p_;
    SimTK::MobilizedBody::Slider piston_, plate_;
    DiaphragmSpring* diaphragm_ = nullptr;  // owned by the force subsystem
    ClutchPlateSprings* plateSprings_ = nullptr;
    ActuatorFriction* pistonFriction_ = nullptr;
    ActuatorFriction* plateFriction_ = nullptr;
    PistonPressure* pressure_ = nullptr;
    std::unique_ptr<UnilateralContact> plateContact_, homeStop_, endStop_;
};

}  // namespace amt
