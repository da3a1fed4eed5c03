#include "forces/ShaftSpringDamper.h"
#include "core/SimTKUsing.h"

#include <cmath>

namespace amt {

ShaftSpringDamper::ShaftSpringDamper(const MobilizedBody& a, const MobilizedBody& b, const ShaftSpringDamperParams& p)
    : a_(a), b_(b), p_(p) {}

double ShaftSpringDamper::getTwist(const State& s) const { return a_.getOneQ(s, 0) - b_.getOneQ(s, 0); }

double ShaftSpringDamper::getRelativeSpeed(const State& s) const { return a_.getOneU(s, 0) - b_.getOneU(s, 0); }

double ShaftSpringDamper::deadZone(double th) const {
    const double a = 0.5 * p_.lash, d = 0.05 * a, x = std::abs(th);
    if (x <= a - d) return 0;
    const double v = x >= a + d ? x - a : (x - a + d) * (x - a + d) / (4 * d);
    return std::copysign(v, th);
}

double ShaftSpringDamper::deadZoneSlope(double th) const {
    const double a = 0.5 * p_.lash, d = 0.05 * a, x = std::abs(th);
    if (x <= a - d) return 0;
    return x >= a + d ? 1.0 : (x - a + d) / (2 * d);
}

double ShaftSpringDamper::deadZoneEnergy(double th) const {
    const double a = 0.5 * p_.lash, d = 0.05 * a, x = std::abs(th);
    if (x <= a - d) return 0;
    if (x >= a + d) return 0.5 * (x - a) * (x - a) + d * d / 6;
    const double u = x - a + d;
    return u * u * u / (12 * d);
}

double ShaftSpringDamper::getTorque(const State& s) const {
    if (!hasPlay()) return p_.k * getTwist(s) + p_.c * getRelativeSpeed(s);  // paper eq. 2
    const double th = getTwist(s);
    return p_.k * deadZone(th) + p_.c * deadZoneSlope(th) * getRelativeSpeed(s);  // eq. 2 with free play
}

double ShaftSpringDamper::getDissipatedPower(const State& s) const {
    const double w = getRelativeSpeed(s);
    return (hasPlay() ? deadZoneSlope(getTwist(s)) : 1.0) * p_.c * w * w;
}

void ShaftSpringDamper::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    const double T = getTorque(s);
    a_.applyOneMobilityForce(s, 0, -T, mobilityForces);  // paper eq. 1: reaction on the driver
    b_.applyOneMobilityForce(s, 0, T, mobilityForces);
}

Real ShaftSpringDamper::calcPotentialEnergy(const State& s) const {
    const double th = getTwist(s);
    return hasPlay() ? p_.k * deadZoneEnergy(th) : 0.5 * p_.k * th * th;
}

}  // namespace amt
