#include "forces/ClutchFriction.h"
#include "core/SimTKUsing.h"

#include <algorithm>

namespace amt {

ClutchFriction::ClutchFriction(const MobilizedBody& a, const MobilizedBody& b, Mode<ClutchMode> mode, Capacity capacity)
    : a_(a), b_(b), mode_(mode), capacity_(std::move(capacity)) {}

ClutchMode ClutchFriction::getMode(const State& s) const { return mode_.get(s); }

double ClutchFriction::getCapacity(const State& s) const { return std::max(0.0, capacity_(s)); }

double ClutchFriction::getSlip(const State& s) const { return a_.getOneU(s, 0) - b_.getOneU(s, 0); }

double ClutchFriction::getSlipTorque(const State& s) const {
    const ClutchMode m = getMode(s);
    if (m == ClutchMode::Locked) return 0;
    return getCapacity(s) * static_cast<int>(m);  // paper eq. 4: TcM·sign(ωc1 − ωc2)
}

void ClutchFriction::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    const double T = getSlipTorque(s);
    if (T == 0) return;
    a_.applyOneMobilityForce(s, 0, -T, mobilityForces);  // paper eq. 1: Jc1 ω̇c1 = Tec − Tc
    b_.applyOneMobilityForce(s, 0, T, mobilityForces);   //              Jc2 ω̇c2 = Tc − Tcg
}

}  // namespace amt
