/** @file
ClutchPlateSprings: the pressure plate's preload and lift springs (paper
eq. 3, the terms −kc·xc2 − fc0). */
#pragma once

#include "core/SimbodyGuard.h"

namespace amt {

/** Parameters of the plate springs (MODEL.md §3). */
struct ClutchPlateSpringsParams {
    double kc = 4.0e5;  ///< lift stiffness [N/m], > 0
    double fc0 = 8000;  ///< preload (clamp load with the piston home) [N], > 0
};

/** Force −kc·xc2 − fc0 on the plate slider (toward the disks); conservative,
potential ½·kc·xc2² + fc0·xc2. */
class ClutchPlateSprings : public SimTK::Force::Custom::Implementation {
public:
    ClutchPlateSprings(const SimTK::MobilizedBody& plate, const ClutchPlateSpringsParams& p);

    /** Force on the plate [N] (negative: pushes it onto the disks). */
    double getForce(const SimTK::State& s) const;
    const ClutchPlateSpringsParams& getParams() const { return p_; }

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

private:
    SimTK::MobilizedBody plate_;
    ClutchPlateSpringsParams p_;
};

}  // namespace amt
