/** @file
ActuatorFriction: viscous damping plus smoothed seal (Coulomb) friction on one
slider, the bc1(ẋc1) and bc2(ẋc2) terms of paper eq. 3. */
#pragma once

#include "core/SimbodyGuard.h"

namespace amt {

/** Parameters of one friction element (MODEL.md §3:
bc1(v) = 900·v + 30·tanh(v/1e-3), bc2(v) = 2000·v). */
struct ActuatorFrictionParams {
    double viscous = 0;     ///< viscous coefficient [N·s/m], >= 0
    double coulomb = 0;     ///< seal friction level [N], >= 0
    double vsmooth = 1e-3;  ///< tanh smoothing speed of the seal friction [m/s], > 0
};

/** Resisting force −b(v) with b(v) = viscous·v + coulomb·tanh(v/vsmooth) on
the slider's speed v. Both parts dissipate: viscous·v² (damping) and
coulomb·v·tanh(v/vsmooth) ≥ 0 (friction). */
class ActuatorFriction : public SimTK::Force::Custom::Implementation {
public:
    ActuatorFriction(const SimTK::MobilizedBody& body, const ActuatorFrictionParams& p);

    /** b(v) [N] (paper eq. 3: bc1 or bc2). */
    double resistance(double v) const;
    /** Applied force −b(v) [N]. */
    double getForce(const SimTK::State& s) const;
    double getViscousPower(const SimTK::State& s) const;  ///< viscous·v² [W]
    double getCoulombPower(const SimTK::State& s) const;  ///< coulomb·v·tanh(v/vs) [W]
    const ActuatorFrictionParams& getParams() const { return p_; }

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }

private:
    SimTK::MobilizedBody body_;
    ActuatorFrictionParams p_;
};

}  // namespace amt
