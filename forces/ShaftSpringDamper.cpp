#include "forces/ShaftSpringDamper.h"
#include "model/SimTKUsing.h"


namespace amt {

ShaftSpringDamper::ShaftSpringDamper(const MobilizedBody& a, const MobilizedBody& b,
                                     const ShaftSpringDamperParams& p)
    : a_(a), b_(b), p_(p) {}

double ShaftSpringDamper::getTwist(const State& s) const {
    return a_.getOneQ(s, 0) - b_.getOneQ(s, 0);
}

double ShaftSpringDamper::getRelativeSpeed(const State& s) const {
    return a_.getOneU(s, 0) - b_.getOneU(s, 0);
}

double ShaftSpringDamper::getTorque(const State& s) const {
    return p_.k * getTwist(s) + p_.c * getRelativeSpeed(s);  // paper eq. 2
}

double ShaftSpringDamper::getDissipatedPower(const State& s) const {
    const double w = getRelativeSpeed(s);
    return p_.c * w * w;
}

void ShaftSpringDamper::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&,
                                  Vector& mobilityForces) const {
    const double T = getTorque(s);
    a_.applyOneMobilityForce(s, 0, -T, mobilityForces);  // paper eq. 1: reaction on the driver
    b_.applyOneMobilityForce(s, 0, T, mobilityForces);
}

Real ShaftSpringDamper::calcPotentialEnergy(const State& s) const {
    const double th = getTwist(s);
    return 0.5 * p_.k * th * th;
}

} // namespace amt
