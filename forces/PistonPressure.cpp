#include "forces/PistonPressure.h"
#include "core/SimTKUsing.h"

namespace amt {

PistonPressure::PistonPressure(const MobilizedBody& piston, Source pressure, const PistonPressureParams& p)
    : piston_(piston), pressure_(std::move(pressure)), p_(p) {}

double PistonPressure::getForce(const State& s) const {
    return p_.area * getPressure(s);  // paper eq. 3: +Acp·pcp on the piston
}

double PistonPressure::getPower(const State& s) const { return getForce(s) * piston_.getOneU(s, 0); }

void PistonPressure::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    piston_.applyOneMobilityForce(s, 0, getForce(s), mobilityForces);
}

}  // namespace amt
