/** @file
ViscousLoss: bearing/churning loss of one shaft to ground (paper eq. 1, bg). */
#pragma once

#include "core/SimbodyGuard.h"

namespace amt {

/** Torque −b·ω on one Pin mobility (paper eq. 1: −bg·ωg1 on the main shaft). */
class ViscousLoss : public SimTK::Force::Custom::Implementation {
public:
    /** @param b viscous coefficient [N·m·s/rad], >= 0 */
    ViscousLoss(const SimTK::MobilizedBody& body, double b);

    double getTorque(const SimTK::State& s) const;           ///< −b·ω [N·m]
    double getDissipatedPower(const SimTK::State& s) const;  ///< b·ω² [W]

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    SimTK::MobilizedBody body_;
    double b_;
};

}  // namespace amt
