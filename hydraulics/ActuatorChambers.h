/** @file
ActuatorChambers: the four oil chambers of the gearbox actuator (paper eq. 10,
MODEL.md §4.3) — outer chambers 1, 2 (fed by the pipelines) and inner
chambers 1i, 2i (fed from the outer ones through the laminar orifice goa) —
with their pressures p1, p2, p1i, p2i as one Z block of the plant.

Mass form of paper eq. 10. Each chamber j holds oil of mass m_j = ρ(p_j)·V′_j
with V′_k = V_k + β·C/2 for the outer chambers (half the line capacitance
lumped in, MODEL.md §4.2) and V′_ki = V_ki. Writing the balance dm_j/dt = Σ ṁ
with ρ′/ρ = 1/β_eff(p) gives

    ṗ_j = β_eff(p_j)/V′_j · (Σ ṁ_in/ρ(p_j) − V̇_j)

which is paper eq. 10 (ṗ = β/V′·(q − q_ki − A ẋ)) with β → β_eff(p) and the
orifice flow qki = goa·(pk − pki) carried at the mean density of its two
sides, ṁ_ki = ρ̄·qki: the outer chamber loses exactly the mass the inner one
gains, so the oil mass of a closed set is an exact invariant of the ODE (the
paper's purely volumetric form is not, by O(Δp/β)). The two forms differ by
(ρ(p_k) − ρ(p_ki))/ρ ≈ (pk − pki)/β, < 1e-6 here.

Cavitation (MODEL.md §4.3): handled by the oil's law, not by clamping a
state. The chamber sees the oil through its log-density I(p) = ln(ρ(p)/ρ(0))
and its slope I′(p) = 1/β_eff(p); as p approaches the vapour pressure β_eff
collapses, so an expanding closed chamber fills with vapour at a pressure
pinned near p_v while its mass is conserved.

goa (MODEL.md §6) — decision: the full model at the printed goa = 3.6e-7
m³/(s·Pa) with CPodes (BDF/Newton); no chamber merging. The orifice mode has
λ = β·goa·(1/V′k + 1/Vki) ≈ 1.2e8 s⁻¹ (τ ≈ 9 ns), which an explicit method
could only follow with steps ≲ 3e-8 s (~2e7 steps for one shift), but BDF
steps over it on the slow manifold pk ≈ pki: the left → neutral → right →
neutral → left sequence (0.65 s, 17 impacts) takes ≈ 1.8e3 steps and 2–6 s
wall (tests/test_gear_actuator.cpp, examples/stop_study.cpp); the wired
circuit (valves + lines) 0.45 s in ≈ 3.6e3 steps, 3 s. */
#pragma once

#include "core/ParamSpec.h"
#include "core/Plant.h"
#include "hydraulics/Oil.h"

#include <array>
#include <functional>

namespace amt {

/** The oil as seen by a chamber: log-density I(p) [-] and its exact derivative
1/β_eff(p) [1/Pa] (they must be consistent for the mass invariant), the
density ρ0 at p = 0 [kg/m³], and breakpoints [Pa] where I″ jumps (for
quadratures of the stored energy). */
struct ChamberOil {
    std::function<double(double)> logDensity;
    std::function<double(double)> invBulkModulus;
    /** Compression energy per unit volume E(p) = ∫₀ᵖ p′/β_eff dp′ [J/m³]
    (optional; by quadrature of invBulkModulus when empty). */
    std::function<double(double)> energyDensity;
    double rho0 = 846;
    double betaEff(double p) const { return 1.0 / invBulkModulus(p); }
    double density(double p) const;       ///< ρ(p) = ρ0·exp(I(p)) [kg/m³]
    double storedEnergy(double p) const;  ///< E(p) [J/m³]
};

/* Energy account, exact for the mass form above. With the stored energy
Σ V′_j·E(p_j) ("chamber_fluid") and ṁ_ki = ρ̄·q_ki,

    d/dt Σ V′_j E(p_j) = Σ_k p_k q_k − Σ_k ṁ_ki (p_k/ρ_k − p_ki/ρ_ki)
                         − Σ_j p_j V̇_j + Σ_j V̇_j E(p_j)

so the chambers book: the orifice loss ṁ_ki·(p_k/ρ_k − p_ki/ρ_ki) ≥ 0 (p/ρ(p)
increases with p; = goa·Δp²·(1 + O(p/β))) as "chamber_orifice_loss"; the area
mismatch P_F − Σ p_j V̇_j (getAreaMismatchPower) and the small-strain term
Σ V̇_j E(p_j) (a moving wall of a node storing V·E(p), O(p/2β) of its piston
work) as exchange work ("chamber_area_mismatch_work", "compressibility_work");
the inflow power p_k·q_k as a boundary input ("chamber_inflow_work") only for
an inflow set as external — a line of the same plant books the other side of
that port itself. */

/** Default cavitating oil (chosen, MODEL.md §4.3 leaves the law open):
I(p) = p/β − ((p_knee − p)₊/Δ)², p_knee = p_v + 3Δ, i.e.
1/β_eff = 1/β + 2(p_knee − p)₊/Δ². Liquid with bulk modulus β above p_knee;
below it released gas/vapour make the oil ever softer and lighter: at p_v
the density is e^(−9) ≈ 1.2e-4 of the liquid's, so a closed chamber can grow
8000-fold before its pressure passes p_v. C¹ at the knee, no singularity.
@param beta bulk modulus β [Pa]; @param pVapour p_v (gauge) [Pa];
@param width Δ [Pa] (default 1e4). */
ChamberOil makeCavitatingOil(double beta, double pVapour, double rho0, double width = 1e4);

/** The project's oil model (hydraulics/Oil.h): I(p) = Φ(p) = ∫₀ᵖ κ dp′ and
1/β_eff = κ(p) in closed form (ρ(p) = ρ0·e^Φ(p), since κ = d ln ρ/dp for a
fixed mass) and E(p) from the model. The default of the actuator. */
ChamberOil makeChamberOil(const OilModel& oil);

/** A ChamberOil from any effective bulk modulus β_eff(p) (e.g. the pipeline
oil model): I(p) = ∫₀ᵖ dp/β_eff, tabulated on [pMin, pMax] with `n` nodes and
interpolated by cubic Hermite with slopes 1/β_eff at the nodes; the
returned 1/β_eff is the interpolant's exact derivative, so the chambers'
mass invariant holds exactly. Outside the range the end slopes continue. */
ChamberOil makeTabulatedOil(const std::function<double(double)>& betaEff, double rho0, double pMin, double pMax,
                            int n = 4000);

/// Chamber geometry (MODEL.md §4.3, paper Table V); lines as in core/ParamSpec.h.
#define AMT_CHAMBER_GEOMETRY_PARAMS(X)                                                    \
    X(double, V10, 6.45e-6, "m^3", Paper, Positive, "outer chamber 1 volume at x1 = 0")   \
    X(double, V20, 6.45e-6, "m^3", Paper, Positive, "outer chamber 2 volume at x2 = 0")   \
    X(double, V1i0, 1.86e-6, "m^3", Paper, Positive, "inner chamber 1 volume at xp = x1") \
    X(double, V2i0, 1.86e-6, "m^3", Paper, Positive, "inner chamber 2 volume at xp = x2") \
    X(double, A1, 5.54e-4, "m^2", Paper, Positive, "outer chamber 1 area")                \
    X(double, A2, 5.54e-4, "m^2", Paper, Positive, "outer chamber 2 area")                \
    X(double, A1i, 2.1e-4, "m^2", Paper, Positive, "inner chamber 1 area")                \
    X(double, A2i, 2.1e-4, "m^2", Paper, Positive, "inner chamber 2 area")

/// The outer/inner orifice (MODEL.md §4.3, §6, paper Table V); lines as in core/ParamSpec.h.
#define AMT_CHAMBER_ORIFICE_PARAMS(X)                        \
    X(double, goa, 3.6e-7, "m^3/(s Pa)", Paper, NonNegative, \
      "outer/inner chamber orifice conductance") /* laminar; as printed */

/** Geometry and orifice of the chambers (MODEL.md §4.3, paper Table V). */
struct ActuatorChambersParams {
    AMT_CHAMBER_GEOMETRY_PARAMS(AMT_PARAM_FIELD)
    AMT_CHAMBER_ORIFICE_PARAMS(AMT_PARAM_FIELD)
    double beta = OilParams{}.beta;  ///< nominal oil bulk modulus for V′ = V + β·C/2 [Pa]
    /** Half line capacitance C/2 lumped into each outer chamber [m³/Pa]
    (0: a chamber with no line, e.g. a blocked bench). */
    std::array<double, 2> halfLineCapacitance{{0, 0}};
    /** Pressure areas of the walls [m²]: the tappets' outer faces (At), the
    piston's faces (Ap) and the tappets' inner faces (Ati) — the paper's force
    areas, which differ from its volume areas A_k, A_ki. Used only by the
    coupling check (getWallPower). */
    double At = 4.76e-4, Ap = 2.1e-4, Ati = 1.32e-4;
};

class ActuatorChambers : private NonCopyable {
public:
    enum Chamber { P1 = 0, P2 = 1, P1i = 2, P2i = 3 };
    static const char* name(Chamber c);  ///< "p_1", "p_2", "p_1i", "p_2i" (MODEL.md §9)

    /** @param piston, tappet1, tappet2 the Slider bodies (x_p, x_1, x_2).
    @param p0 initial pressures {p1, p2, p1i, p2i} [Pa]. Registers the Z
    block, the fluid energy, the throttling loss and the boundary power. */
    ActuatorChambers(Plant& plant, const ActuatorChambersParams& p, ChamberOil oil, const SimTK::MobilizedBody& piston,
                     const SimTK::MobilizedBody& tappet1, const SimTK::MobilizedBody& tappet2,
                     std::array<double, 4> p0 = {{0, 0, 0, 0}});

    /** Line flow q_k [m³/s] into outer chamber k ∈ {1, 2} (default none:
    a closed chamber). Set before simulating; read at Acceleration stage.
    `external`: the source lies outside the plant, so p_k·q_k is booked as
    boundary input; false when it is an element of the plant (a Pipeline)
    whose own account holds the port. An external inflow must be set before
    Plant::finalize (it registers the boundary term). */
    void setInflow(int k, std::function<double(const SimTK::State&)> q, bool external = true);
    /** Mechanical power of the hydraulic forces on the piston and tappets
    [W] (ChamberPressureForces), for the energy account of the paper's area
    set (see getAreaMismatchPower). */
    void setForcePower(std::function<double(const SimTK::State&)> power) { forcePower_ = std::move(power); }

    double getPressure(const SimTK::State& s, Chamber c) const;  ///< [Pa]
    void setPressure(SimTK::State& s, Chamber c, double p) const;
    double getVolume(const SimTK::State& s, Chamber c) const;           ///< geometric V_j [m³]
    double getVolumeRate(const SimTK::State& s, Chamber c) const;       ///< V̇_j [m³/s]
    double getEffectiveVolume(const SimTK::State& s, Chamber c) const;  ///< V′_j [m³]
    double getOilMass(const SimTK::State& s, Chamber c) const;          ///< ρ(p_j)·V′_j [kg]
    double getTotalOilMass(const SimTK::State& s) const;                ///< Σ_j m_j [kg]
    double getInflow(const SimTK::State& s, int k) const;               ///< q_k [m³/s]
    double getOrificeFlow(const SimTK::State& s, int k) const;          ///< q_ki [m³/s]
    /** Pressure derivative ṗ_j [Pa/s] (paper eq. 10, mass form). */
    double getPressureRate(const SimTK::State& s, Chamber c) const;
    /** Energy stored in oil compression Σ V′_j·E(p_j) [J]. */
    double getFluidEnergy(const SimTK::State& s) const;
    /** Throttling dissipation in the two orifices Σ ṁ_ki·(p_k/ρ_k − p_ki/ρ_ki)
    ≥ 0 [W] (≈ Σ goa·(pk − pki)²). */
    double getOrificeLoss(const SimTK::State& s) const;
    /** Hydraulic power Σ p_k·q_k into the outer chambers [W]; with
    `externalOnly` only the inflows set as external. */
    double getInflowPower(const SimTK::State& s, bool externalOnly = false) const;
    /** Σ V̇_j·E(p_j) [W]: the small-strain exchange term (see above). */
    double getCompressibilityPower(const SimTK::State& s) const;
    /** P_F − Σ p_j V̇_j [W]: the paper's force areas (At, Ati) differ from its
    volume areas (A_k, A_ki), so its eqs. 9–10 exchange different powers with
    the oil and the mechanics; the difference is booked as input so the
    plant's energy account closes. Zero with consistent areas. */
    double getAreaMismatchPower(const SimTK::State& s) const;
    /** p_j·V̇_j at the walls' pressure areas [W]: the work rate chamber c's
    oil does on its walls, from its pressure and its own volume law (each wall
    moving with the sign it has in V_j) with the areas At, Ap, Ati — the
    hydraulic side of the coupling check, independent of the force element. */
    double getWallPower(const SimTK::State& s, Chamber c) const;

    const ActuatorChambersParams& getParams() const { return p_; }
    const ChamberOil& getOil() const { return oil_; }
    const ZBlock& getZBlock() const { return z_; }  ///< [p1, p2, p1i, p2i]

private:
    void derivative(const SimTK::State& s, SimTK::VectorView zdot) const;
    double x(const SimTK::State& s, int b) const;
    double v(const SimTK::State& s, int b) const;

    Plant& plant_;
    ActuatorChambersParams p_;
    ChamberOil oil_;
    std::array<SimTK::MobilizedBody, 3> bodies_;  // piston, tappet 1, tappet 2
    std::array<std::function<double(const SimTK::State&)>, 2> inflow_;
    std::array<bool, 2> externalInflow_{{true, true}};
    bool inflowBooked_ = false;
    std::function<double(const SimTK::State&)> forcePower_;
    ZBlock z_;  ///< [p1, p2, p1i, p2i]
};

}  // namespace amt
