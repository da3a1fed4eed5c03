#include "forces/CompliantStop.h"

#include "core/SimTKUsing.h"

#include <algorithm>
#include <stdexcept>

namespace amt {

CompliantStop::CompliantStop(std::vector<MobilizedBody> bodies, std::vector<double> coef, double offset,
                             const CompliantStopParams& p)
    : gap_(std::move(bodies), std::move(coef), offset), p_(p) {}

double CompliantStop::getGap(const State& s) const { return gap_.value(s); }

double CompliantStop::getGapRate(const State& s) const { return gap_.rate(s); }

double CompliantStop::getForce(const State& s) const {
    const double g = getGap(s);
    if (g >= 0) return 0;
    return std::max(0.0, p_.stiffness * (-g) + p_.damping * (-getGapRate(s)));
}

double CompliantStop::getDissipatedPower(const State& s) const {
    const double g = getGap(s);
    if (g >= 0) return 0;
    const double F = getForce(s);
    // Power taken out of the mechanics is F·(−ġ); the conservative part kδ·δ̇
    // is the rate of ½kδ², the rest is dissipated (including the clip).
    return F * (-getGapRate(s)) - p_.stiffness * (-g) * (-getGapRate(s));
}

void CompliantStop::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    const double F = getForce(s);
    if (F == 0) return;
    gap_.applyForce(s, F, mobilityForces);
}

Real CompliantStop::calcPotentialEnergy(const State& s) const {
    const double g = getGap(s);
    return g < 0 ? 0.5 * p_.stiffness * g * g : 0.0;
}

}  // namespace amt
