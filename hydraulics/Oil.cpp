#include "hydraulics/Oil.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace amt {

OilModel::OilModel(const OilParams& p, const OilModelOptions& o) : p_(p), o_(o) {
    auto bad = [](const std::string& what) { throw std::invalid_argument("OilModel: " + what); };
    if (!(p_.rho > 0)) bad("density rho must be > 0");
    if (!(p_.nu > 0)) bad("viscosity nu must be > 0");
    if (!(p_.beta > 0)) bad("bulk modulus beta must be > 0");
    if (!(o_.pAtm > 0)) bad("atmospheric pressure must be > 0");
    if (!(p_.p_vapour + o_.pAtm > 0)) bad("vapour pressure must lie above absolute vacuum");
    if (!(o_.airFraction >= 0 && o_.airFraction < 1)) bad("air fraction must be in [0, 1)");
    if (!(o_.cavitation.width > 0)) bad("cavitation width must be > 0");
    if (!(o_.cavitation.nucleiFraction >= 0)) bad("cavitation nuclei fraction must be >= 0");
    delta0_ = 1e-6 * o_.cavitation.width;
}

// ---- entrained air: isothermal Boyle law, x_air = x_a·p_atm/(p + p_atm) ------
double OilModel::airVolume(double p) const {
    if (o_.airFraction == 0) return 0;
    return o_.airFraction * o_.pAtm / std::max(p + o_.pAtm, 1e-3 * o_.pAtm);
}

// ---- vapour: x_vap = x_n (Δ − y)³/(y Δ²), y = p − p_v, 0 < y < Δ ------------
double OilModel::vapourVolume(double p) const {
    const double xn = o_.cavitation.nucleiFraction, D = o_.cavitation.width;
    const double y = p - p_.p_vapour;
    if (xn == 0 || y >= D) return 0;
    if (y >= delta0_) return xn * std::pow(D - y, 3) / (y * D * D);
    // C¹ linear continuation of κ_vap below δ0 (numerical overshoot only).
    const double d = delta0_, h = y - d;
    const double x0 = xn * std::pow(D - d, 3) / (d * D * D);
    const double k0 = xn * (D / (d * d) - 3 / D + 2 * d / (D * D));
    const double k1 = xn * (-2 * D / (d * d * d) + 2 / (D * D));
    return x0 - k0 * h - 0.5 * k1 * h * h;
}

double OilModel::vapourCompliance(double p) const {
    const double xn = o_.cavitation.nucleiFraction, D = o_.cavitation.width;
    const double y = p - p_.p_vapour;
    if (xn == 0 || y >= D) return 0;
    if (y >= delta0_) return xn * (D / (y * y) - 3 / D + 2 * y / (D * D));
    const double d = delta0_;
    const double k0 = xn * (D / (d * d) - 3 / D + 2 * d / (D * D));
    const double k1 = xn * (-2 * D / (d * d * d) + 2 / (D * D));
    return k0 + k1 * (y - d);
}

double OilModel::vapourVolumeIntegral(double y) const {
    const double xn = o_.cavitation.nucleiFraction, D = o_.cavitation.width;
    if (xn == 0 || y >= D) return 0;
    // F(y) = ∫ x_vap dy = (x_n/Δ²)(Δ³ ln y − 3Δ² y + 1.5 Δ y² − y³/3)
    auto F = [&](double u) {
        return xn / (D * D) * (D * D * D * std::log(u) - 3 * D * D * u + 1.5 * D * u * u - u * u * u / 3);
    };
    if (y >= delta0_) return F(y) - F(D);
    const double d = delta0_, h = y - d;
    const double x0 = xn * std::pow(D - d, 3) / (d * D * D);
    const double k0 = xn * (D / (d * d) - 3 / D + 2 * d / (D * D));
    const double k1 = xn * (-2 * D / (d * d * d) + 2 / (D * D));
    return F(d) - F(D) + x0 * h - 0.5 * k0 * h * h - k1 * h * h * h / 6;
}

double OilModel::calcCompliance(double p) const {
    double k = 1.0 / p_.beta;  // liquid
    if (o_.airFraction > 0) {
        const double pa = std::max(p + o_.pAtm, 1e-3 * o_.pAtm);
        k += o_.airFraction * o_.pAtm / (pa * pa);  // −d x_air/dp
    }
    return k + vapourCompliance(p);
}

double OilModel::calcStoredVolume(double p) const {
    // Φ(p) = p/β + [x_air(0) − x_air(p)] + [x_vap(0) − x_vap(p)]
    return p / p_.beta + (airVolume(0) - airVolume(p)) + (vapourVolume(0) - vapourVolume(p));
}

double OilModel::calcStoredEnergy(double p) const {
    double e = p * p / (2 * p_.beta);
    if (o_.airFraction > 0) {
        const double pa = o_.pAtm, pabs = std::max(p + pa, 1e-3 * pa);
        e += o_.airFraction * pa * (std::log(pabs / pa) + pa / pabs - 1);
    }
    // ∫₀^p p′ κ_vap dp′ = −p x_vap(p) + ∫₀^p x_vap dp′ (by parts; x_vap(0)·0 = 0)
    const double pv = p_.p_vapour;
    e += -p * vapourVolume(p) + (vapourVolumeIntegral(p - pv) - vapourVolumeIntegral(0 - pv));
    return e;
}

}  // namespace amt
