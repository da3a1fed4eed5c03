#include "forces/Synchroniser.h"

#include "core/SimTKUsing.h"

#include <cmath>

namespace amt {

Synchroniser::Synchroniser(const MobilizedBody& g1, const MobilizedBody& g2, const SynchroniserParams& p,
                           StateFunction ratio, StateFunction forkForce, StateFunction direction)
    : g1_(g1),
      g2_(g2),
      p_(p),
      ratio_(std::move(ratio)),
      forkForce_(std::move(forkForce)),
      direction_(std::move(direction)) {}

double Synchroniser::getSlip(const State& s) const {
    const double r = ratio_(s);
    return r > 0 ? g1_.getOneU(s, 0) - r * g2_.getOneU(s, 0) : 0.0;
}

double Synchroniser::getPrimaryTorque(const State& s) const {
    const double r = ratio_(s);
    if (r <= 0) return 0;
    double sign;
    if (direction_) {
        sign = direction_(s) >= 0 ? 1.0 : -1.0;
    } else {
        const double slip = getSlip(s);
        if (slip == 0) return 0;
        sign = slip > 0 ? 1.0 : -1.0;
    }
    return p_.kgS * std::abs(forkForce_(s)) * sign;  // paper Fig. 5: Tg1 = kgS|fg|sign(ωg1 − rωg2)
}

double Synchroniser::getSecondaryTorque(const State& s) const {
    return ratio_(s) * getPrimaryTorque(s);  // paper Fig. 5: Tg2 = rk·Tg1
}

double Synchroniser::getDissipatedPower(const State& s) const {
    return getPrimaryTorque(s) * getSlip(s);  // ≥ 0 while the frozen sign matches the slip
}

void Synchroniser::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    const double T1 = getPrimaryTorque(s);
    if (T1 == 0) return;
    g1_.applyOneMobilityForce(s, 0, -T1, mobilityForces);             // −Tg1 on the main shaft
    g2_.applyOneMobilityForce(s, 0, ratio_(s) * T1, mobilityForces);  // +Tg2 = r·Tg1
}

}  // namespace amt
