/** @file
Pipeline: the flexible line from a servovalve to its actuator chamber, by its
fundamental mode (paper eqs. 9, 10; MODEL.md §4.2), as a block of auxiliary
Simbody Z states [pu, q]. */
#pragma once

#include "core/ParamSpec.h"
#include "core/Plant.h"
#include "hydraulics/Oil.h"

#include <functional>
#include <string>

namespace amt {

/// Pipeline, one modal approximation per line (MODEL.md §4.2, paper Table IV); lines as in core/ParamSpec.h.
#define AMT_PIPELINE_PARAMS(X)                                                                                   \
    X(double, lp, 0.7, "m", Paper, Positive, "line length")                                                      \
    X(double, Ap, 3.16e-5, "m^2", Paper, Positive, "line inner area")                                            \
    X(double, rp, 3.175e-3, "m", Derived, Positive, "line inner radius (the table's 6.35e-3 m is the diameter)") \
    X(double, beta_p, 52e6, "Pa", Paper, Positive, "effective bulk modulus of the hose")                         \
    X(double, alpha_pf, 1.07, "-", Paper, Positive, "modal friction correction factor")                          \
    X(double, beta_pf, 2, "-", Paper, NonNegative, "second modal correction term (as printed)")

/// Pipeline, one modal approximation per line (MODEL.md §4.2, paper Table IV).
struct PipelineParams {
    AMT_PIPELINE_PARAMS(AMT_PARAM_FIELD)
};

/** Options of one line. */
struct PipelineOptions {
    /** Static (DC) correction, on by default. A single-mode truncation of
    the distributed line gets the first pole's frequency right (Lm = (8/π²)L,
    C/2) but its steady-state drop is Rm·q = αpf·(8/π²)·R·q = 0.867·R·q, 13 %
    short of the Hagen–Poiseuille drop R·q of the real line. The correction
    adds the missing ΔR = R − Rm in series with Rm, on the flow q it carries:
    DC drop exactly R·q, loss R·q² ≥ 0 (passive), the mode's damping ratio
    (π²/8)·ζ_linear instead of αpf·ζ_linear — still below the exact laminar
    line's (MODEL.md §4.2). An inlet feedthrough p_in = pu + ΔR·q would keep
    the poles but books ΔR·q·qu, negative when q and qu differ in sign.
    false = the bare modal model (Rm alone). */
    bool staticCorrection = true;
};

/** One line (paper eq. 9 with eq. 10's C, L, R; MODEL.md §4.2):

    c = √(βp/ρ),  C = lp·A/βp,  L = ρ·lp/A,  R = 8ρν·lp/(A·r²),
    (C/2)(pu)·ṗu = qu − q                                   (9)
    Lm q̇        = pu − pk − (Rm + ΔR) q,  Lm = (8/π²)L,  Rm = αpf(8/π²)R   (9)
    ΔR           = R − Rm  (static correction, optional; 0 when off)

Causality (paper eq. 9): inputs are the valve flow qu (setUpstreamFlow) and
the downstream chamber pressure pk (setDownstreamPressure); outputs are the
inlet pressure pu (getPu, what the valve's user port sees) and the line flow
q into the chamber. The other half capacitance C/2 belongs to the chamber
(getHalfCapacitance; part B lumps it as V′ = V + β·C/2).

Cavitation: the hose's effective modulus βp combines the oil's and the wall's
compliance, 1/βp = 1/β + 1/β_wall; the line's half capacitance is therefore

    C/2(p) = (lp·A/2)·(1/βp − 1/β + κ_oil(p))

with κ_oil the oil's pressure-dependent compliance (Oil.h): = lp·A/(2βp)
exactly in the liquid range, → ∞ at the vapour pressure, so pu never falls
below it (column separation at a closing valve, a sudden dump).

The paper's second correction βpf (printed as 2) is *not used*: the
extraction of eq. 9 does not show where it enters, and MODEL.md §4.2's test
oracle is the exact line with *linear* friction, which the modal model with
Lm above matches (pole at πc/(2lp)) without it. The value is kept in PipelineParams and reported.

Energy (registered with the plant): stores — the compression of this half
line's oil and hose wall, ∫₀^pu p′·C/2(p′) dp′ ("line_capacitive", fluid),
and the oil column's inertia ½Lm·q² ("line_inductive", kinetic); loss
(Rm + ΔR)·q² ≥ 0 ("line_loss"). Its port powers pu·qu (from the valve) and
pk·q (into the chamber) join it to elements of the same plant and are not
booked; a rig that drives the line from outside books them itself
(getInletPower, getOutletPower). */
class Pipeline : private NonCopyable {
public:
    using Flow = std::function<double(const SimTK::State&)>;      ///< [m³/s]
    using Pressure = std::function<double(const SimTK::State&)>;  ///< [Pa]

    /** Registers the Z block "<name>" [pu, q] (scales 1e6 Pa, 1e-5 m³/s);
    initial state pu = 0, q = 0. @throws std::invalid_argument */
    Pipeline(std::string name, Plant& plant, const PipelineParams& p, const OilModel& oil,
             const PipelineOptions& opt = {});

    void setUpstreamFlow(Flow qu);            ///< qu: valve → line (required before finalize)
    void setDownstreamPressure(Pressure pk);  ///< pk: chamber pressure (required before finalize)

    const std::string& getName() const { return name_; }
    const ZBlock& getZBlock() const { return z_; }  ///< [pu, q]

    // ---- states and ports ----
    /** Inlet pressure pu [Pa]: the valve's user-port pressure (the state). */
    double getPu(const SimTK::State& s) const;
    double getModalPressure(const SimTK::State& s) const;       ///< state pu [Pa]
    double getQ(const SimTK::State& s) const;                   ///< q into the chamber [m³/s]
    double getUpstreamFlow(const SimTK::State& s) const;        ///< qu [m³/s] (from the port)
    double getDownstreamPressure(const SimTK::State& s) const;  ///< pk [Pa] (from the port)
    void setState(SimTK::State& s, double pu, double q) const;

    // ---- line constants (eq. 10) ----
    double getWaveSpeed() const { return c_; }                ///< c = √(βp/ρ) [m/s]
    double getCapacitance() const { return C_; }              ///< C = lp·A/βp [m³/Pa]
    double getInductance() const { return L_; }               ///< L = ρ·lp/A [kg/m⁴]
    double getResistance() const { return R_; }               ///< R = 8ρν·lp/(A r²) [Pa·s/m³]
    double getZ0() const { return Z0_; }                      ///< ρc/A [Pa·s/m³]
    double getDn() const { return Dn_; }                      ///< ν·lp/(c r²) [-]
    double getModalInductance() const { return Lm_; }         ///< Lm = (8/π²)L
    double getModalResistance() const { return Rm_; }         ///< Rm = αpf(8/π²)R
    double getCorrectionResistance() const { return dR_; }    ///< ΔR (0 when off)
    double getBranchResistance() const { return Rm_ + dR_; }  ///< Rm + ΔR, on q [Pa·s/m³]
    /** Undamped first-mode angular frequency √(2/(C·Lm)) = πc/(2lp) [rad/s]. */
    double getModeFrequency() const;
    /** C/2 [m³/Pa] in the liquid range: the half capacitance lumped into the
    downstream chamber (V′ = V + β·C/2). */
    double getHalfCapacitance() const { return 0.5 * C_; }
    /** C/2(p) [m³/Pa] with the oil's pressure-dependent compliance. */
    double getHalfCapacitance(double p) const;
    /** Volume stored in a half line at pressure p relative to p = 0 [m³]
    (∫₀^p C/2(p′) dp′, closed form). */
    double calcHalfStoredVolume(double p) const;
    /** Compression energy of a half line at p [J]. */
    double calcHalfStoredEnergy(double p) const;
    /** Stored volume of this element's half (state pu) [m³]. */
    double getStoredVolume(const SimTK::State& s) const { return calcHalfStoredVolume(getModalPressure(s)); }
    /** Power lost in the line [W]: inlet power pu·qu − outlet power pk·q
    minus the rate of stored energy (½Lm q² + compression) = (Rm + ΔR)·q² ≥ 0. */
    double getDissipatedPower(const SimTK::State& s) const;
    double getInletPower(const SimTK::State& s) const;   ///< pu·qu [W]
    double getOutletPower(const SimTK::State& s) const;  ///< pk·q [W]
    /** Compression energy of this half line at its state pu [J]. */
    double getCapacitiveEnergy(const SimTK::State& s) const { return calcHalfStoredEnergy(getModalPressure(s)); }
    /** Kinetic energy of the oil column ½Lm·q² [J]. */
    double getInductiveEnergy(const SimTK::State& s) const;

private:
    void derivative(const SimTK::State& s, SimTK::VectorView zdot) const;

    std::string name_;
    Plant& plant_;
    PipelineParams p_;
    OilModel oil_;
    PipelineOptions opt_;
    Flow qu_;
    Pressure pk_;
    double c_ = 0, C_ = 0, L_ = 0, R_ = 0, Z0_ = 0, Dn_ = 0, Lm_ = 0, Rm_ = 0, dR_ = 0;
    double halfVolume_ = 0;  ///< lp·A/2 [m³]
    ZBlock z_;               ///< [pu, q]
};

}  // namespace amt
