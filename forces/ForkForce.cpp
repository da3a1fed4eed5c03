#include "forces/ForkForce.h"

#include "core/SimTKUsing.h"

namespace amt {

ForkForce::ForkForce(const MobilizedBody& piston, std::shared_ptr<Source> source)
    : piston_(piston), source_(std::move(source)) {}

double ForkForce::getPower(const State& s) const { return getForce(s) * piston_.getOneU(s, 0); }

void ForkForce::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    const double fg = getForce(s);  // + fg on the piston (paper eq. 9)
    if (fg != 0) piston_.applyOneMobilityForce(s, 0, fg, mobilityForces);
}

}  // namespace amt
