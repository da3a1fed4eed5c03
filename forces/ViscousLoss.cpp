#include "forces/ViscousLoss.h"
#include "core/SimTKUsing.h"

namespace amt {

ViscousLoss::ViscousLoss(const MobilizedBody& body, double b) : body_(body), b_(b) {}

double ViscousLoss::getTorque(const State& s) const {
    return -b_ * body_.getOneU(s, 0);  // paper eq. 1: −bg·ωg1
}

double ViscousLoss::getDissipatedPower(const State& s) const {
    const double w = body_.getOneU(s, 0);
    return b_ * w * w;
}

void ViscousLoss::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    body_.applyOneMobilityForce(s, 0, getTorque(s), mobilityForces);
}

}  // namespace amt
