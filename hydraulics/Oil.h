/** @file
OilModel: the hydraulic oil — density, viscosity, and a pressure-dependent
effective bulk modulus β_eff(p) that handles cavitation physically
(MODEL.md §4.2, §4.3; paper Table IV).

All pressures are gauge [Pa]. The model is written as a *compliance per unit
reference volume* κ(p) = 1/β_eff(p) = −(1/V) dV/dp of a fixed mass of oil
(liquid + entrained free air + vapour/gas released at low pressure):

    κ(p) = 1/β  +  κ_air(p)  +  κ_vap(p)

- liquid:  1/β (paper: β = 600 MPa);
- entrained free air (optional, MODEL.md §8 "entrained air", default off):
  isothermal Boyle law of a free-air volume fraction x_a at atmospheric
  pressure p_atm, x_air(p) = x_a·p_atm/(p + p_atm), so
  κ_air = x_a·p_atm/(p + p_atm)². This is the classical small-fraction
  effective-bulk-modulus law (Merritt, Hydraulic Control Systems, 1967, §2.6;
  Gholizadeh, Burton, Schoenau, "Fluid bulk modulus: a literature survey",
  Int. J. Fluid Power 12(3), 2011). x_a = 0 makes it vanish exactly.
- vapour (cavitation), a barotropic homogeneous-mixture law in the spirit of
  Delannoy & Kueny (1990) and of lumped-parameter tools' cavitation models:
  below an onset pressure p_v + Δ a vapour/released-gas volume fraction
  appears and grows without bound as p → p_v,

      x_vap(p) = x_n·(Δ − y)³/(y·Δ²),   y = p − p_v,  0 < y < Δ
      κ_vap(p) = −dx_vap/dp = x_n·(Δ/y² − 3/Δ + 2y/Δ²)      (≥ 0)

  x_vap and κ_vap vanish with their first derivative at the onset y = Δ
  (β_eff is C¹ there and equals β exactly above), and near the vapour pressure
  x_vap ≈ x_n·Δ/y (an isothermal Boyle law referred to p_v), so β_eff ≈
  y²/(x_n·Δ) → 0: a finite outflow from a closed volume drives p toward p_v
  only asymptotically (p − p_v ∝ 1/t) while the vapour volume grows — the
  pressure can never fall below p_v and no state is clamped. With the default
  x_n·Δ = 5 Pa, 10 % vapour volume sits 50 Pa above p_v.
  For y < δ0 = 1e-6·Δ (a vapour volume above 10⁵ times the oil volume, i.e.
  only reachable by a numerical overshoot) κ_vap is continued linearly (C¹),
  so β_eff stays positive and the pressure returns once the inflow resumes.

The stored (compressed-in) volume per unit reference volume is
Φ(p) = ∫₀^p κ dp′ (closed form), and the stored energy per unit volume
E(p) = ∫₀^p p′ κ dp′ (closed form): a node of volume V with ṗ = Q/(V κ(p))
conserves V·Φ(p) exactly, which is what the volume-balance tests use. */
#pragma once

#include "core/ParamSpec.h"

namespace amt {

/// Hydraulic oil (MODEL.md §4.2, §4.3, paper Table IV); lines as in core/ParamSpec.h.
#define AMT_OIL_PARAMS(X)                                                     \
    X(double, rho, 846, "kg/m^3", Paper, Positive, "oil density")             \
    X(double, nu, 51e-6, "m^2/s", Paper, Positive, "oil kinematic viscosity") \
    X(double, beta, 600e6, "Pa", Paper, Positive, "oil bulk modulus")         \
    X(double, p_vapour, -0.99e5, "Pa", Chosen, AboveVacuum, "vapour (cavitation) pressure, gauge")

/// Hydraulic oil (MODEL.md §4.2, §4.3, paper Table IV).
struct OilParams {
    AMT_OIL_PARAMS(AMT_PARAM_FIELD)
};

/** Cavitation (vapour-release) law constants (chosen, see the file comment). */
struct CavitationLaw {
    double width = 0.5e5;          ///< Δ [Pa]: vapour release starts at p_vapour + width, > 0
    double nucleiFraction = 1e-4;  ///< x_n [-]: vapour volume-fraction scale, ≥ 0 (0 = no cavitation law)
};

/** Options beyond OilParams. */
struct OilModelOptions {
    double airFraction = 0;  ///< x_a [-]: free entrained air volume fraction at p_atm, in [0, 1); 0 = off exactly
    double pAtm = 101325;    ///< atmospheric pressure [Pa, absolute]: gauge 0 ↔ p_atm
    CavitationLaw cavitation;
};

class OilModel {
public:
    /** @throws std::invalid_argument for a non-physical set (β ≤ 0, ρ ≤ 0,
    p_vapour at or below absolute vacuum, x_a ∉ [0, 1), Δ ≤ 0, x_n < 0). */
    explicit OilModel(const OilParams& p, const OilModelOptions& o = {});

    double getDensity() const { return p_.rho; }              ///< ρ [kg/m³]
    double getViscosity() const { return p_.nu; }             ///< ν [m²/s]
    double getBulkModulus() const { return p_.beta; }         ///< β of the pure liquid [Pa]
    double getVapourPressure() const { return p_.p_vapour; }  ///< p_v, gauge [Pa]
    const OilParams& getParams() const { return p_; }
    const OilModelOptions& getOptions() const { return o_; }

    /** κ(p) = 1/β_eff(p) [1/Pa]; = 1/β exactly for p ≥ p_v + Δ with x_a = 0. */
    double calcCompliance(double p) const;
    /** β_eff(p) [Pa]: → 0 as p → p_v, = β well above (x_a = 0). */
    double calcBulkModulus(double p) const { return 1.0 / calcCompliance(p); }
    /** Φ(p) = ∫₀^p κ dp′ [-]: volume stored per unit reference volume. */
    double calcStoredVolume(double p) const;
    /** E(p) = ∫₀^p p′ κ dp′ [J/m³]: compression energy per unit volume. */
    double calcStoredEnergy(double p) const;
    /** Free air + vapour volume fraction at p [-]. */
    double calcGasFraction(double p) const { return airVolume(p) + vapourVolume(p); }
    double calcVapourFraction(double p) const { return vapourVolume(p); }

private:
    double airVolume(double p) const;
    double vapourVolume(double p) const;          ///< x_vap(p)
    double vapourCompliance(double p) const;      ///< κ_vap(p)
    double vapourVolumeIntegral(double y) const;  ///< ∫_Δ^y x_vap dy′

    OilParams p_;
    OilModelOptions o_;
    double delta0_ = 0;  ///< y below which κ_vap is continued linearly [Pa]
};

}  // namespace amt
