#include "forces/ClutchPlateSprings.h"
#include "core/SimTKUsing.h"

namespace amt {

ClutchPlateSprings::ClutchPlateSprings(const MobilizedBody& plate, const ClutchPlateSpringsParams& p)
    : plate_(plate), p_(p) {}

double ClutchPlateSprings::getForce(const State& s) const {
    return -p_.kc * plate_.getOneQ(s, 0) - p_.fc0;  // paper eq. 3: −kc·xc2 − fc0
}

void ClutchPlateSprings::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    plate_.applyOneMobilityForce(s, 0, getForce(s), mobilityForces);
}

Real ClutchPlateSprings::calcPotentialEnergy(const State& s) const {
    const double x = plate_.getOneQ(s, 0);
    return 0.5 * p_.kc * x * x + p_.fc0 * x;
}

}  // namespace amt
