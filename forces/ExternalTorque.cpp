#include "forces/ExternalTorque.h"
#include "core/SimTKUsing.h"

namespace amt {

ExternalTorque::ExternalTorque(const MobilizedBody& body, Source torque, double sign)
    : body_(body), torque_(std::move(torque)), sign_(sign) {}

double ExternalTorque::getAppliedTorque(const State& s) const { return sign_ * torque_(s); }

double ExternalTorque::getPower(const State& s) const { return getAppliedTorque(s) * body_.getOneU(s, 0); }

void ExternalTorque::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    body_.applyOneMobilityForce(s, 0, getAppliedTorque(s), mobilityForces);
}

}  // namespace amt
