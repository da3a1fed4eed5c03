/** @file
ShaftSpringDamper: a torsionally flexible shaft between two rotating bodies
(paper eq. 2), optionally with free play (the `backlash` effect, MODEL.md §8). */
#pragma once

#include "core/SimbodyGuard.h"

namespace amt {

/** Parameters of one shaft. */
struct ShaftSpringDamperParams {
    double k = 0;  ///< torsional stiffness [N·m/rad], > 0
    double c = 0;  ///< torsional viscous coefficient [N·m·s/rad], >= 0
    /** Total free play [rad], >= 0; 0 = paper eq. 2 exactly (the dead zone is
    then not evaluated at all). */
    double lash = 0;
};

/** Torque T = k·θ + c·(ωa − ωb), θ = qa − qb (paper eq. 2: Tec, Tcg, Tgw).
It acts as −T on body a and +T on body b (a drives b when T > 0). The twist θ
is the difference of the two Pin angles, so it is a position-level quantity
and the elastic energy ½kθ² is exact.

With free play (lash ℓ > 0, half play a = ℓ/2) the shaft transmits nothing
inside |θ| < a: T = k·d(θ) + c·d′(θ)·(ωa − ωb) with the dead zone d(θ) =
sign θ·(|θ| − a) beyond a + δ, rounded C¹ over |θ| ∈ [a − δ, a + δ] by
d = sign θ·(|θ| − a + δ)²/(4δ), δ = 0.05·a. The damper acts only in contact
(weight d′ ∈ [0, 1]), so its power c·d′·Δω² ≥ 0; the elastic energy is
k·∫d dθ, exact. The rounding keeps the right-hand side C¹ for the
error-controlled integrator instead of an impact event per tooth flank. */
class ShaftSpringDamper : public SimTK::Force::Custom::Implementation {
public:
    ShaftSpringDamper(const SimTK::MobilizedBody& a, const SimTK::MobilizedBody& b, const ShaftSpringDamperParams& p);

    /** Twist θ = qa − qb [rad]. */
    double getTwist(const SimTK::State& s) const;
    /** Relative speed ωa − ωb [rad/s]. */
    double getRelativeSpeed(const SimTK::State& s) const;
    /** Transmitted torque T [N·m] (paper eq. 2). Needs Velocity stage. */
    double getTorque(const SimTK::State& s) const;
    /** Power dissipated in the damper c·d′(θ)·(ωa − ωb)² [W] (d′ = 1 without
    free play). */
    double getDissipatedPower(const SimTK::State& s) const;
    const ShaftSpringDamperParams& getParams() const { return p_; }
    /** Settling aid (ShaftNetwork::settleShafts): while set, the free play is
    ignored (eq. 2), so a Newton chord through the dead zone has a slope. */
    void setLinearised(bool on) const { linearised_ = on; }

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

private:
    SimTK::MobilizedBody a_, b_;
    ShaftSpringDamperParams p_;
    mutable bool linearised_ = false;
    bool hasPlay() const { return p_.lash > 0 && !linearised_; }
    double deadZone(double th) const;        ///< d(θ) [rad]
    double deadZoneSlope(double th) const;   ///< d′(θ) ∈ [0, 1]
    double deadZoneEnergy(double th) const;  ///< ∫₀^θ d [rad²]
};

}  // namespace amt
