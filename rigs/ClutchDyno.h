/** @file
ClutchDyno: the vehicle's clutch on an inertia dynamometer (`model:
clutch_dyno`, rigs/RigRegistry.h) — the clutch actuator (model/ClutchActuator)
driven by pcp(t) closing the friction clutch between the dyno's input
flywheel, spun to an initial speed, and its output flywheel at rest. */
#pragma once

#include "core/Table.h"
#include "model/ClutchActuator.h"
#include "model/FrictionClutch.h"
#include "model/Parameters.h"
#include "model/ShaftNetwork.h"
#include "rigs/Rig.h"

#include <memory>
#include <vector>

namespace amt {

/** Flywheels of the clutch dynamometer [kg·m²]: the vehicle's clutch
(actuator, plates, friction) closes between an input flywheel spun to
initial.engine_speed_rpm and an output flywheel at rest. Bench constants,
not toleranced: a dyno's inertias are known. Near full clamp (≈ 450 N·m) a
slip of 400 rad/s closes at ≈ 340 rad/s² and locks after about 1.2 s, long
enough at 5 ms sampling to see μ change with the slip. */
constexpr double kDynoInputInertia = 4.0;
constexpr double kDynoOutputInertia = 2.0;

/** The slip falls from the input speed to the lock as the torque
TcM·(1 + slope·|Δω|) (the μ(slip) effect, as Driveline::capacity) spins the
output up and the input down; locked, the two turn together.

Signals: omega_e (the input flywheel), omega_c2 (the output), then the
actuator's p_cp x_c1 x_c2 n_c T_cM, and T_c. Initial state: the input at
omegaIn, the output at rest, the actuator settled statically at pcp(0), the
clutch's mode from its torque. A failure names the clutch's state. */
class ClutchDyno : public Rig {
public:
    /** @param pcp the actuator pressure versus time [Pa]; @param omegaIn the input flywheel's speed at t = 0 [rad/s] */
    ClutchDyno(const Parameters& p, Table1D pcp, double omegaIn);

    const ShaftNetwork& getNetwork() const { return *net_; }
    const ClutchActuator& getActuator() const { return *actuator_; }
    const FrictionClutch& getClutch() const { return *clutch_; }
    SimTK::State makeInitialState() override;
    std::string describeMode(const SimTK::State& s) const override;

private:
    std::unique_ptr<ClutchActuator> actuator_;  // built before the network, as it has always been
    std::unique_ptr<ShaftNetwork> net_;
    int in_ = -1, out_ = -1;  // the flywheels' bodies
    const FrictionClutch* clutch_ = nullptr;
    double omegaIn_;
};

}  // namespace amt
