#include "forces/DiaphragmSpring.h"
#include "core/SimTKUsing.h"

namespace amt {

DiaphragmSpring::DiaphragmSpring(const MobilizedBody& piston, const MobilizedBody& plate,
                                 const DiaphragmSpringParams& p)
    : piston_(piston), plate_(plate), p_(p) {}

double DiaphragmSpring::springForce(double x) const {
    if (!p_.table.empty()) return p_.table(x);
    double acc = 0;  // Horner: fcb = x·(c1 + x·(c2 + x·c3 …))
    for (auto it = p_.coeffs.rbegin(); it != p_.coeffs.rend(); ++it) acc = acc * x + *it;
    return acc * x;
}

namespace {
/** ∫_{x0}^{x} of the clamped piecewise-linear table, x0 = first breakpoint. */
double tableIntegral(const Table1D& t, double x) {
    const auto& X = t.x();
    const auto& Y = t.y();
    if (x <= X.front()) return Y.front() * (x - X.front());
    double acc = 0;
    for (std::size_t i = 0; i + 1 < X.size(); ++i) {
        if (x <= X[i + 1]) {
            const double yx = Y[i] + (Y[i + 1] - Y[i]) * (x - X[i]) / (X[i + 1] - X[i]);
            return acc + 0.5 * (Y[i] + yx) * (x - X[i]);
        }
        acc += 0.5 * (Y[i] + Y[i + 1]) * (X[i + 1] - X[i]);
    }
    return acc + Y.back() * (x - X.back());
}
}  // namespace

double DiaphragmSpring::springEnergy(double x) const {
    if (!p_.table.empty()) return tableIntegral(p_.table, x) - tableIntegral(p_.table, 0.0);
    double acc = 0;  // Σ c_k x^{k+1}/(k+1)
    for (std::size_t k = p_.coeffs.size(); k-- > 0;) acc = acc * x + p_.coeffs[k] / double(k + 2);
    return acc * x * x;
}

double DiaphragmSpring::getPlateForce(const State& s) const {
    const double x = piston_.getOneQ(s, 0);
    return leverRatio(x) * springForce(x);  // paper eq. 3: +cr(xc1)·fcb(xc1) on the plate
}

double DiaphragmSpring::getPistonForce(const State& s) const {
    return -springForce(piston_.getOneQ(s, 0));  // paper eq. 3: −fcb(xc1) on the piston
}

double DiaphragmSpring::getLeverPower(const State& s) const { return getPlateForce(s) * plate_.getOneU(s, 0); }

void DiaphragmSpring::calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mobilityForces) const {
    piston_.applyOneMobilityForce(s, 0, getPistonForce(s), mobilityForces);
    plate_.applyOneMobilityForce(s, 0, getPlateForce(s), mobilityForces);
}

Real DiaphragmSpring::calcPotentialEnergy(const State& s) const { return springEnergy(piston_.getOneQ(s, 0)); }

}  // namespace amt
