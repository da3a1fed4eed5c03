/** @file
ClutchFriction: the slipping branch of the dry clutch (paper eq. 4). */
#pragma once

#include "core/AuxStateSubsystem.h"
#include "core/SimbodyGuard.h"

#include <functional>

namespace amt {

/** Clutch mode values stored in the AuxStateSubsystem. */
enum class ClutchMode : int {
    SlipBackward = -1,  ///< ωa < ωb: friction Tc = −TcM
    Locked = 0,         ///< ωa = ωb by a speed constraint; Tc is its multiplier (eq. 5)
    SlipForward = 1     ///< ωa > ωb: friction Tc = +TcM
};

/** While slipping, Tc = TcM·dir with dir = sign(ωa − ωb) held in the mode (paper
eq. 4, second branch). Tc acts as −Tc on a and +Tc on b. Keeping the sign in
the discrete mode rather than evaluating sign(ω) keeps the right-hand side
smooth between events; the slip-reversal event flips it exactly at ω = 0. When
locked this force is zero and the lock constraint carries the torque. */
class ClutchFriction : public SimTK::Force::Custom::Implementation {
public:
    /** Kinetic capacity TcM [N·m] ≥ 0 as a function of the state (time,
    positions or velocities only: it is evaluated at Dynamics stage). */
    using Capacity = std::function<double(const SimTK::State&)>;

    ClutchFriction(const SimTK::MobilizedBody& a, const SimTK::MobilizedBody& b, Mode<ClutchMode> mode,
                   Capacity capacity);

    ClutchMode getMode(const SimTK::State& s) const;
    /** TcM(state) [N·m], clipped at 0. */
    double getCapacity(const SimTK::State& s) const;
    /** Friction torque applied while slipping [N·m] (0 when locked). */
    double getSlipTorque(const SimTK::State& s) const;
    /** Slip speed ωa − ωb [rad/s]. */
    double getSlip(const SimTK::State& s) const;

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    SimTK::MobilizedBody a_, b_;
    Mode<ClutchMode> mode_;
    Capacity capacity_;
};

}  // namespace amt
