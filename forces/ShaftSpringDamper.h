/** @file
ShaftSpringDamper: a torsionally flexible shaft between two rotating bodies
(paper eq. 2). */
#pragma once

#include "model/SimbodyGuard.h"

namespace amt {

/** Parameters of one shaft. */
struct ShaftSpringDamperParams {
    double k = 0;  ///< torsional stiffness [N·m/rad], > 0
    double c = 0;  ///< torsional viscous coefficient [N·m·s/rad], >= 0
};

/** Torque T = k·θ + c·(ωa − ωb), θ = qa − qb (paper eq. 2: Tec, Tcg, Tgw).
It acts as −T on body a and +T on body b (a drives b when T > 0). The twist θ
is the difference of the two Pin angles, so it is a position-level quantity
and the elastic energy ½kθ² is exact. */
class ShaftSpringDamper : public SimTK::Force::Custom::Implementation {
public:
    ShaftSpringDamper(const SimTK::MobilizedBody& a, const SimTK::MobilizedBody& b,
                      const ShaftSpringDamperParams& p);

    /** Twist θ = qa − qb [rad]. */
    double getTwist(const SimTK::State& s) const;
    /** Relative speed ωa − ωb [rad/s]. */
    double getRelativeSpeed(const SimTK::State& s) const;
    /** Transmitted torque T [N·m] (paper eq. 2). Needs Velocity stage. */
    double getTorque(const SimTK::State& s) const;
    /** Power dissipated in the damper c·(ωa − ωb)² [W]. */
    double getDissipatedPower(const SimTK::State& s) const;
    const ShaftSpringDamperParams& getParams() const { return p_; }

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

private:
    SimTK::MobilizedBody a_, b_;
    ShaftSpringDamperParams p_;
};

} // namespace amt
