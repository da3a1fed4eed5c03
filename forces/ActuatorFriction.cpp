#include "forces/ActuatorFriction.h"
#include "core/SimTKUsing.h"

#include <cmath>

namespace amt {

ActuatorFriction::ActuatorFriction(const MobilizedBody& body, const ActuatorFrictionParams& p) : body_(body), p_(p) {}

double ActuatorFriction::resistance(double v) const {
    return p_.viscous * v + p_.coulomb * std::tanh(v / p_.vsmooth);  // paper eq. 3: bc1(v), bc2(v)
}

double ActuatorFriction::getForce(const State& s) const { return -resistance(body_.getOneU(s, 0)); }

double ActuatorFriction::getViscousPower(const State& s) const {
    const double v = body_.getOneU(s, 0);
    return p_.viscous * v * v;
}

double ActuatorFriction::getCoulombPower(const State& s) const {
    const double v = body_.getOneU(s, 0);
    return p_.coulomb * v * std::tanh(v / p_.vsmooth);
}

void ActuatorFriction::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    body_.applyOneMobilityForce(s, 0, getForce(s), mobilityForces);
}

}  // namespace amt
