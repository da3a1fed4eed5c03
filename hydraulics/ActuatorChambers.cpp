#include "hydraulics/ActuatorChambers.h"

#include "core/SimTKUsing.h"
#include "core/StateLimit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace amt {

namespace {

// 8-point Gauss–Legendre nodes and weights on [−1, 1].
constexpr double kGx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                           0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double kGw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066858999902, 0.3626837833783620,
                           0.3626837833783620, 0.3137066858999902, 0.2223810344533745, 0.1012285362903763};

/** ∫_a^b f by composite 8-point Gauss–Legendre with n panels. */
template <class F>
double gauss(const F& f, double a, double b, int n) {
    double sum = 0;
    const double h = (b - a) / n;
    for (int k = 0; k < n; ++k) {
        const double c = a + (k + 0.5) * h, r = 0.5 * h;
        for (int i = 0; i < 8; ++i) sum += kGw[i] * f(c + r * kGx[i]) * r;
    }
    return sum;
}

}  // namespace

double ChamberOil::density(double p) const { return rho0 * std::exp(logDensity(p)); }

double ChamberOil::storedEnergy(double p) const {
    if (energyDensity) return energyDensity(p);
    return gauss([this](double x) { return x * invBulkModulus(x); }, 0.0, p, 4);
}

ChamberOil makeCavitatingOil(double beta, double pVapour, double rho0, double width) {
    if (!(beta > 0 && width > 0)) throw std::invalid_argument("makeCavitatingOil: beta and width must be > 0");
    const double knee = pVapour + 3 * width;
    ChamberOil o;
    o.rho0 = rho0;
    // I(p) = p/β − ((knee − p)₊/Δ)² (normalised so that I(0) = 0 when knee < 0).
    const double i0 = knee > 0 ? -(knee / width) * (knee / width) : 0.0;
    o.logDensity = [=](double p) {
        const double u = std::max(0.0, knee - p) / width;
        return p / beta - u * u - i0;
    };
    o.invBulkModulus = [=](double p) { return 1.0 / beta + 2.0 * std::max(0.0, knee - p) / (width * width); };
    return o;
}

ChamberOil makeChamberOil(const OilModel& oil) {
    auto m = std::make_shared<OilModel>(oil);
    ChamberOil o;
    o.rho0 = m->getDensity();
    o.logDensity = [m](double p) { return m->calcStoredVolume(p); };
    o.invBulkModulus = [m](double p) { return m->calcCompliance(p); };
    o.energyDensity = [m](double p) { return m->calcStoredEnergy(p); };
    return o;
}

ChamberOil makeTabulatedOil(const std::function<double(double)>& betaEff, double rho0, double pMin, double pMax,
                            int n) {
    if (!(pMax > pMin) || n < 2) throw std::invalid_argument("makeTabulatedOil: empty range");
    struct Table {
        std::vector<double> p, I, s;
    };
    auto t = std::make_shared<Table>();
    for (int i = 0; i < n; ++i) t->p.push_back(pMin + (pMax - pMin) * i / (n - 1));
    for (double p : t->p) {
        const double b = betaEff(p);
        if (!(b > 0)) throw std::invalid_argument("makeTabulatedOil: beta_eff must be > 0");
        t->s.push_back(1.0 / b);
    }
    t->I.assign(n, 0.0);
    for (int i = 1; i < n; ++i)
        t->I[i] = t->I[i - 1] + gauss([&](double x) { return 1.0 / betaEff(x); }, t->p[i - 1], t->p[i], 2);
    // Shift so that I(0) = 0 (evaluated through the interpolant itself below).
    auto eval = [t](double p, bool deriv) {
        const auto& P = t->p;
        const int n = int(P.size());
        if (p <= P.front()) return deriv ? t->s.front() : t->I.front() + t->s.front() * (p - P.front());
        if (p >= P.back()) return deriv ? t->s.back() : t->I.back() + t->s.back() * (p - P.back());
        const double dp = P[1] - P[0];
        const int i = std::min(n - 2, int((p - P[0]) / dp));
        const double h = P[i + 1] - P[i], u = (p - P[i]) / h;
        const double y0 = t->I[i], y1 = t->I[i + 1], m0 = t->s[i] * h, m1 = t->s[i + 1] * h;
        if (!deriv) {
            const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
            const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
            return h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1;
        }
        const double d00 = 6 * u * u - 6 * u, d10 = 3 * u * u - 4 * u + 1, d01 = -6 * u * u + 6 * u,
                     d11 = 3 * u * u - 2 * u;
        return (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) / h;
    };
    const double i0 = eval(0.0, false);
    ChamberOil o;
    o.rho0 = rho0;
    o.logDensity = [eval, i0](double p) { return eval(p, false) - i0; };
    o.invBulkModulus = [eval](double p) { return eval(p, true); };
    return o;
}

const char* ActuatorChambers::name(Chamber c) {
    static const char* n[] = {"p_1", "p_2", "p_1i", "p_2i"};
    return n[int(c)];
}

ActuatorChambers::ActuatorChambers(Plant& plant, const ActuatorChambersParams& p, ChamberOil oil,
                                   const MobilizedBody& piston, const MobilizedBody& tappet1,
                                   const MobilizedBody& tappet2, std::array<double, 4> p0)
    : plant_(plant), p_(p), oil_(std::move(oil)), bodies_{{piston, tappet1, tappet2}} {
    if (!(p_.goa >= 0)) throw std::invalid_argument("ActuatorChambers: goa must be >= 0");
    if (!oil_.logDensity || !oil_.invBulkModulus) throw std::invalid_argument("ActuatorChambers: no oil law");
    Vector init(4), scale(4, 1e6);  // pressures ~ MPa: error weight 1/1e6 Pa
    for (int j = 0; j < 4; ++j) init[j] = p0[j];
    z_ = plant.updAux().addZBlock("actuator_pressures", init, scale,
                                  [this](const State& s, VectorView zdot) { derivative(s, zdot); });
    plant.addFluidEnergy([this](const State& s) { return getFluidEnergy(s); }, "chamber_fluid");
    plant.addPower(
        EnergyChannel::Hydraulic, [this](const State& s) { return getOrificeLoss(s); }, "chamber_orifice_loss");
    plant.addPower(
        EnergyChannel::Exchange, [this](const State& s) { return getAreaMismatchPower(s); },
        "chamber_area_mismatch_work");
    plant.addPower(
        EnergyChannel::Exchange, [this](const State& s) { return getCompressibilityPower(s); }, "compressibility_work");
    // Parameters validate only the stroke between rigid stops; compliant stops
    // let a tappet or the piston go past them, and a chamber could then empty
    // (docs/verification.md "Robustness"): the run stops there with the chamber named.
    static const char* rules[] = {"V_1' = V10 + A1*x1 + beta*C/2 > 0", "V_2' = V20 - A2*x2 + beta*C/2 > 0",
                                  "V_1i = V1i0 + A1i*(xp - x1) > 0", "V_2i = V2i0 + A2i*(x2 - xp) > 0"};
    for (int j = 0; j < 4; ++j) {
        const Chamber c = Chamber(j);
        addStateLimit(plant, {std::string("effective volume of chamber ") + name(c), "m^3", rules[j],
                              [this, c](const State& s) { return getEffectiveVolume(s, c); }, 0.0,
                              [this](const State& s) {
                                  return fmt::format("x_p = {:.6g} m, x_1 = {:.6g} m, x_2 = {:.6g} m", x(s, 0), x(s, 1),
                                                     x(s, 2));
                              }});
    }
}

void ActuatorChambers::setInflow(int k, std::function<double(const State&)> q, bool external) {
    if (k != 1 && k != 2) throw std::out_of_range("ActuatorChambers::setInflow: k must be 1 or 2");
    inflow_[k - 1] = std::move(q);
    externalInflow_[k - 1] = external;
    if (external && !inflowBooked_) {  // the first external inflow opens the boundary term
        plant_.addPower(
            EnergyChannel::Input, [this](const State& s) { return getInflowPower(s, true); }, "chamber_inflow_work");
        inflowBooked_ = true;
    }
}

double ActuatorChambers::x(const State& s, int b) const { return bodies_[b].getOneQ(s, 0); }
double ActuatorChambers::v(const State& s, int b) const { return bodies_[b].getOneU(s, 0); }

double ActuatorChambers::getPressure(const State& s, Chamber c) const {
    const VectorView z = z_.get(s);
    return z[int(c)];
}

void ActuatorChambers::setPressure(State& s, Chamber c, double p) const { z_.upd(s)[int(c)] = p; }

double ActuatorChambers::getVolume(const State& s, Chamber c) const {
    const double xp = x(s, 0), x1 = x(s, 1), x2 = x(s, 2);
    switch (c) {
        case P1: return p_.V10 + p_.A1 * x1;            // V1  = V10 + A1·x1         (paper eq. 10)
        case P2: return p_.V20 - p_.A2 * x2;            // V2  = V20 − A2·x2         (paper eq. 10)
        case P1i: return p_.V1i0 + p_.A1i * (xp - x1);  // V1i = V1i0 + A1i·(xp − x1) (paper eq. 10)
        case P2i: return p_.V2i0 + p_.A2i * (x2 - xp);  // V2i = V2i0 + A2i·(x2 − xp) (MODEL.md §4.3;
    }                                                   //  the paper prints xp + x2, a typo)
    return 0;
}

double ActuatorChambers::getVolumeRate(const State& s, Chamber c) const {
    const double vp = v(s, 0), v1 = v(s, 1), v2 = v(s, 2);
    switch (c) {
        case P1: return p_.A1 * v1;
        case P2: return -p_.A2 * v2;
        case P1i: return p_.A1i * (vp - v1);
        case P2i: return p_.A2i * (v2 - vp);
    }
    return 0;
}

double ActuatorChambers::getEffectiveVolume(const State& s, Chamber c) const {
    const double V = getVolume(s, c);
    if (c == P1 || c == P2) return V + p_.beta * p_.halfLineCapacitance[int(c)];  // V′k = Vk + β·C/2
    return V;
}

double ActuatorChambers::getOilMass(const State& s, Chamber c) const {
    return oil_.density(getPressure(s, c)) * getEffectiveVolume(s, c);
}

double ActuatorChambers::getTotalOilMass(const State& s) const {
    double m = 0;
    for (int j = 0; j < 4; ++j) m += getOilMass(s, Chamber(j));
    return m;
}

double ActuatorChambers::getInflow(const State& s, int k) const {
    const auto& f = inflow_.at(k - 1);
    return f ? f(s) : 0.0;
}

double ActuatorChambers::getOrificeFlow(const State& s, int k) const {
    const Chamber o = k == 1 ? P1 : P2, i = k == 1 ? P1i : P2i;
    return p_.goa * (getPressure(s, o) - getPressure(s, i));  // qki = goa·(pk − pki)  (paper eq. 10)
}

void ActuatorChambers::derivative(const State& s, VectorView zdot) const {
    for (int j = 0; j < 4; ++j) zdot[j] = getPressureRate(s, Chamber(j));
}

double ActuatorChambers::getPressureRate(const State& s, Chamber c) const {
    const int k = (c == P1 || c == P1i) ? 1 : 2;
    const Chamber outer = k == 1 ? P1 : P2, inner = k == 1 ? P1i : P2i;
    const double po = getPressure(s, outer), pi = getPressure(s, inner);
    const double rho_o = oil_.density(po), rho_i = oil_.density(pi);
    const double mOrifice = 0.5 * (rho_o + rho_i) * getOrificeFlow(s, k);  // ṁki = ρ̄·qki
    const double p = (c == outer) ? po : pi, rho = (c == outer) ? rho_o : rho_i;
    double mIn;
    if (c == outer)
        mIn = rho_o * getInflow(s, k) - mOrifice;  // q_k − q_ki
    else
        mIn = mOrifice;  // q_ki
    // ṗ_j = β_eff(p_j)/V′_j · (ṁ_in/ρ(p_j) − V̇_j)   (paper eq. 10, mass form; β → β_eff(p))
    return (mIn / rho - getVolumeRate(s, c)) / (oil_.invBulkModulus(p) * getEffectiveVolume(s, c));
}

double ActuatorChambers::getFluidEnergy(const State& s) const {
    double e = 0;
    for (int j = 0; j < 4; ++j) e += getEffectiveVolume(s, Chamber(j)) * oil_.storedEnergy(getPressure(s, Chamber(j)));
    return e;
}

double ActuatorChambers::getOrificeLoss(const State& s) const {
    double loss = 0;
    for (int k = 1; k <= 2; ++k) {
        const double po = getPressure(s, k == 1 ? P1 : P2), pi = getPressure(s, k == 1 ? P1i : P2i);
        const double rho_o = oil_.density(po), rho_i = oil_.density(pi);
        const double m = 0.5 * (rho_o + rho_i) * getOrificeFlow(s, k);  // ṁki = ρ̄·qki, as in the ODE
        loss += m * (po / rho_o - pi / rho_i);
    }
    return loss;
}

double ActuatorChambers::getInflowPower(const State& s, bool externalOnly) const {
    double w = 0;
    for (int k = 1; k <= 2; ++k) {
        if (externalOnly && !externalInflow_[k - 1]) continue;
        const double q = getInflow(s, k);
        if (q != 0) w += getPressure(s, k == 1 ? P1 : P2) * q;
    }
    return w;
}

double ActuatorChambers::getCompressibilityPower(const State& s) const {
    double w = 0;
    for (int j = 0; j < 4; ++j) w += getVolumeRate(s, Chamber(j)) * oil_.storedEnergy(getPressure(s, Chamber(j)));
    return w;
}

double ActuatorChambers::getAreaMismatchPower(const State& s) const {
    if (!forcePower_) return 0;
    double pv = 0;
    for (int j = 0; j < 4; ++j) pv += getPressure(s, Chamber(j)) * getVolumeRate(s, Chamber(j));
    return forcePower_(s) - pv;
}

double ActuatorChambers::getWallPower(const State& s, Chamber c) const {
    const double vp = v(s, 0), v1 = v(s, 1), v2 = v(s, 2);
    double rate = 0;  // the volume laws of getVolumeRate, wall by wall, at the pressure areas
    switch (c) {
        case P1: rate = p_.At * v1; break;                 // V1  = V10 + A1·x1
        case P2: rate = -p_.At * v2; break;                // V2  = V20 − A2·x2
        case P1i: rate = p_.Ap * vp - p_.Ati * v1; break;  // V1i = V1i0 + A1i·(xp − x1)
        case P2i: rate = p_.Ati * v2 - p_.Ap * vp; break;  // V2i = V2i0 + A2i·(x2 − xp)
    }
    return getPressure(s, c) * rate;
}

}  // namespace amt
