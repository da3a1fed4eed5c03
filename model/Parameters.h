/** @file
The typed parameter set of the driveline / AMT model (MODEL.md §1–5, §10): every
value of the paper's Tables I–V and every value MODEL.md chooses where the paper
is silent, with its unit, its provenance (paper | chosen | derived) and its
validation rule. Each parameter is declared once, as a line of a list macro
(core/ParamSpec.h): the elements' own lists (oil, valve, pipeline, actuator
chambers and pressure areas) in their layers, the model's below; the structs
and the registry are both expanded from them. Files and `--set` overrides are
read and written by io/ParameterFile.h.

Keys are `section.symbol` (MODEL.md §10), e.g. `drivetrain.kcg`, `valve.kf`.
All values are SI; pressures are gauge. */
#pragma once

#include "core/InputError.h"
#include "core/ParamSpec.h"
#include "core/Table.h"
#include "forces/ChamberPressureForces.h"
#include "hydraulics/ActuatorChambers.h"
#include "hydraulics/Oil.h"
#include "hydraulics/Pipeline.h"
#include "hydraulics/PressureControlValve.h"

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace amt {

/// Transmission shafts (MODEL.md §1, paper Table I). Torsional values per radian.
#define AMT_DRIVETRAIN_PARAMS(X)                                                                           \
    X(double, Je, 0.159, "kg m^2", Paper, Positive, "engine inertia")                                      \
    X(double, Jc1, 0.0159, "kg m^2", Paper, Positive, "flywheel / primary clutch disk inertia")            \
    X(double, Jc2, 0.0159, "kg m^2", Paper, Positive, "secondary clutch disk inertia")                     \
    X(double, Jg1, 0.039, "kg m^2", Paper, Positive, "gearbox primary (main) shaft inertia")               \
    X(double, Jg2, 0.039, "kg m^2", Paper, Positive, "gearbox secondary cogwheel inertia")                 \
    X(double, Jw, 193, "kg m^2", Paper, Positive, "wheels + vehicle inertia at the secondary shaft")       \
    X(double, kec, 32000, "N m/rad", Paper, Positive, "crankshaft torsional stiffness (paper prints N/m)") \
    X(double, kcg, 3200, "N m/rad", Paper, Positive, "main shaft torsional stiffness")                     \
    X(double, kgw, 16000, "N m/rad", Paper, Positive, "secondary + axle shafts torsional stiffness")       \
    X(double, bec, 100, "N m s/rad", Paper, NonNegative, "crankshaft damping")                             \
    X(double, bcg, 4.0, "N m s/rad", Chosen, NonNegative, "main shaft damping (paper leaves it empty)")    \
    X(double, bgw, 90, "N m s/rad", Paper, NonNegative, "secondary + axle shafts damping")                 \
    X(double, bg, 0.012, "N m s/rad", Paper, NonNegative, "main shaft bearing viscous friction")

/// Transmission shafts (MODEL.md §1, paper Table I). Torsional values per radian.
struct DrivetrainParams {
    AMT_DRIVETRAIN_PARAMS(AMT_PARAM_FIELD)
};

/// Default diaphragm spring fcb(x) = c1·x + c2·x² + c3·x³ [N], x in m (chosen).
inline std::vector<double> defaultFcbCoeffs() { return {6.0e5, -6.0e7, 2.5e9}; }

/// Dry clutch friction and clutch actuator (MODEL.md §2, §3, paper Table II).
#define AMT_CLUTCH_PARAMS(X)                                                                                \
    X(double, mu_c, 0.30, "-", Chosen, Positive, "clutch friction coefficient")                             \
    X(double, ns, 2, "-", Chosen, Positive, "number of friction surfaces")                                  \
    X(double, Rm, 0.12, "m", Chosen, Positive, "mean friction radius")                                      \
    X(Table1D, TcM_table, {}, "N -> N m", Chosen, TableFromZero,                                            \
      "transmissibility table nc -> TcM, 0 at nc <= 0; empty: mu_c*ns*Rm*nc") /* optional */                \
    X(double, peak, 1.0, "-", Chosen, AtLeastOne, "static/kinetic breakaway factor")                        \
    X(double, lock_margin, 1e-3, "-", Chosen, FractionHalfOpen01,                                           \
      "lock only if |Tc_hat| <= (1 - lock_margin)*peak*TcM") /* a relative lock hysteresis */               \
    X(double, mc1, 0.75, "kg", Paper, Positive, "release bearing / piston mass")                            \
    X(double, mc2, 6, "kg", Paper, Positive, "pressure plate mass")                                         \
    X(double, Acp, 665e-6, "m^2", Paper, Positive, "clutch actuator piston area")                           \
    X(double, fc0, 8000, "N", Chosen, Positive, "clamp load with the piston home")                          \
    X(double, kc, 4.0e5, "N/m", Chosen, Positive, "pressure plate lift stiffness")                          \
    X(std::vector<double>, fcb_coeffs, defaultFcbCoeffs(), "N/m^k", Chosen, Polynomial,                     \
      "diaphragm spring fcb(x) = c1*x + c2*x^2 + c3*x^3 ...") /* fcb in N, x in m */                        \
    X(Table1D, fcb_table, {}, "m -> N", Chosen, TableIncreasing,                                            \
      "diaphragm spring table xc1 -> fcb; overrides fcb_coeffs when given")           /* optional */        \
    X(double, cr0, 4.0, "-", Chosen, Positive, "lever ratio cr(x) = cr0*(1 + cr1*x)") /* cr0: at xc1 = 0 */ \
    X(double, cr1, 20, "1/m", Chosen, Finite, "lever ratio slope")                                          \
    X(double, bc1_visc, 900, "N s/m", Chosen, NonNegative, "piston viscous damping")                        \
    X(double, bc1_coulomb, 30, "N", Chosen, NonNegative, "piston seal friction")                            \
    X(double, bc1_vsmooth, 1e-3, "m/s", Chosen, Positive, "seal friction tanh smoothing speed")             \
    X(double, bc2_visc, 2000, "N s/m", Chosen, NonNegative, "pressure plate viscous damping")               \
    X(double, xc1_max, 12e-3, "m", Chosen, Positive, "piston stroke (range of fcb)")                        \
    X(double, restitution, 0.2, "-", Chosen, Fraction01, "restitution of the plate contact") /* Newton's */ \
    X(double, capture_speed, 1e-3, "m/s", Chosen, Positive, "impact speed below which the plate sticks")

/// Dry clutch friction and clutch actuator (MODEL.md §2, §3, paper Table II).
struct ClutchParams {
    AMT_CLUTCH_PARAMS(AMT_PARAM_FIELD)
};

/// The actuator's masses and friction (MODEL.md §5, paper Table V).
#define AMT_ACTUATOR_MASS_PARAMS(X)                                              \
    X(double, mp, 0.326, "kg", Paper, Positive, "piston + fork mass")            \
    X(double, m1, 0.062, "kg", Paper, Positive, "left tappet mass")              \
    X(double, m2, 0.062, "kg", Paper, Positive, "right tappet mass")             \
    X(double, bvp, 4500, "N s/m", Paper, NonNegative, "piston viscous friction") \
    X(double, bvk, 900, "N s/m", Paper, NonNegative, "tappet viscous friction")

/// The actuator's stops, thresholds and contact law (MODEL.md §5, paper Table V).
#define AMT_ACTUATOR_STOP_PARAMS(X)                                                                                  \
    X(double, x1_min, -12.2e-3, "m", Paper, Negative, "left tappet external stop")                                   \
    X(double, x2_max, 12.2e-3, "m", Paper, Positive, "right tappet external stop")                                   \
    X(double, xD1, -6.4e-3, "m", Paper, Negative, "disengagement threshold, gear 1 side")                            \
    X(double, xS1, -4.8e-3, "m", Paper, Negative, "synchronisation threshold, gear 1 side")                          \
    X(double, xS2, 4.8e-3, "m", Paper, Positive, "synchronisation threshold, gear 2 side")                           \
    X(double, xD2, 6.4e-3, "m", Paper, Positive, "disengagement threshold, gear 2 side")                             \
    X(double, restitution, 0.2, "-", Chosen, Fraction01, "restitution of the piston/tappet contacts") /* Newton's */ \
    X(double, capture_speed, 1e-3, "m/s", Chosen, Positive, "impact speed below which a contact sticks")             \
    X(double, stop_stiffness, 1e8, "N/m", Chosen, Positive, "optional compliant stop stiffness")                     \
    X(double, stop_damping, 2e3, "N s/m", Chosen, NonNegative, "optional compliant stop damping")                    \
    X(std::string, stop_law, "rigid", "-", Chosen, StopLaw, "piston/tappet contacts: rigid | compliant")             \
    /* the six contacts: rigid (event-driven) | compliant (stop_stiffness, stop_damping) */

/** Gearbox hydraulic actuator: piston, tappets, chambers (MODEL.md §4.3, §5,
Table V), in file order: the chambers' geometry (hydraulics/ActuatorChambers.h),
the pressure areas (forces/ChamberPressureForces.h), masses and friction, the
chambers' orifice, stops and contacts. */
#define AMT_ACTUATOR_PARAMS(X)       \
    AMT_CHAMBER_GEOMETRY_PARAMS(X)   \
    AMT_CHAMBER_FORCE_AREA_PARAMS(X) \
    AMT_ACTUATOR_MASS_PARAMS(X)      \
    AMT_CHAMBER_ORIFICE_PARAMS(X)    \
    AMT_ACTUATOR_STOP_PARAMS(X)

/// Gearbox hydraulic actuator: piston, tappets, chambers (MODEL.md §4.3, §5, Table V).
struct ActuatorParams {
    AMT_ACTUATOR_PARAMS(AMT_PARAM_FIELD)
};

/// Gear ratios and engagement gains (MODEL.md §5).
#define AMT_GEARBOX_PARAMS(X)                                                                         \
    X(double, r1, 3.286, "-", Paper, Positive, "first gear ratio")                                    \
    X(double, r2, 2.158, "-", Paper, Positive, "second gear ratio")                                   \
    X(double, r3, 1.609, "-", Chosen, Positive, "third gear ratio")                                   \
    X(double, r4, 1.269, "-", Chosen, Positive, "fourth gear ratio")                                  \
    X(double, r5, 1.034, "-", Chosen, Positive, "fifth gear ratio")                                   \
    X(double, r6, 0.848, "-", Chosen, Positive, "sixth gear ratio")                                   \
    X(double, kgD, 10, "N/(N m)", Chosen, NonNegative,                                                \
      "fork force to pull a gear out per N m of Tg") /* disengagement force per transmitted torque */ \
    X(double, kgS, 0.15, "N m/N", Chosen, NonNegative, "synchroniser torque per N of fork force")

/// Gear ratios and engagement gains (MODEL.md §5).
struct GearboxParams {
    AMT_GEARBOX_PARAMS(AMT_PARAM_FIELD)
};

/** Candidate unmodelled effects (MODEL.md §8), the model extensions the
sim-to-real diagnosis fits (model/Effects.h lists them with ranges). Each
default is "off" and recovers the nominal model exactly: the extension is
then not built at all. */
#define AMT_EFFECTS_PARAMS(X)                                                                                      \
    X(double, backlash_lash, 0, "rad", Chosen, NonNegative,                                                        \
      "backlash: total free play in the secondary/axle shaft") /* 0 = off */                                       \
    X(double, tyre_stiffness, 0, "N m/rad", Chosen, NonNegative,                                                   \
      "tyre: road compliance stiffness (0 = rigid)") /* wheel side */                                              \
    X(double, tyre_damping, 0, "N m s/rad", Chosen, NonNegative, "tyre: road compliance damping")                  \
    X(double, tyre_wheel_fraction, 0.05, "-", Chosen, Fraction01, "tyre: share of Jw on the wheel side")           \
    X(double, engine_delay, 0, "s", Chosen, NonNegative,                                                           \
      "engine_delay: engine torque delay") /* Te(t) = Te,table(t - delay) */                                       \
    X(double, clutch_mu_slip_slope, 0, "s/rad", Chosen, Finite,                                                    \
      "clutch_mu_slip: mu = muc (1 + slope |dw|)") /* per rad/s of slip */                                         \
    X(double, oil_air_fraction, 0, "-", Chosen, FractionHalfOpen01,                                                \
      "oil_air: entrained free air fraction") /* at atmospheric pressure */                                        \
    X(double, valve_deadtime, 0, "s", Chosen, NonNegative,                                                         \
      "valve_deadtime: valve current dead time") /* i(t - delay) */                                                \
    X(double, valve_hysteresis_width, 0, "A", Chosen, NonNegative,                                                 \
      "valve_hysteresis: current play width") /* of both valves */                                                 \
    X(double, seal_friction_force, 0, "N", Chosen, NonNegative, "seal_friction: Coulomb force on the gear piston") \
    X(double, sync_mu_factor, 1, "-", Chosen, Positive, "sync_mu: synchroniser torque scale") /* 1 = nominal */    \
    X(double, sensor_delay, 0, "s", Chosen, NonNegative,                                                           \
      "sensor_delay: delay of the measured channels") /* applied at sampling */

/// Candidate unmodelled effects (MODEL.md §8), all off by default.
struct EffectsParams {
    AMT_EFFECTS_PARAMS(AMT_PARAM_FIELD)
};

/// Numerical settings (MODEL.md §6, §10).
#define AMT_SOLVER_PARAMS(X)                                                                               \
    X(std::string, integrator, "cpodes", "-", Chosen, Integrator, "integrator: cvode | cpodes | rkmerson") \
    X(double, accuracy, 1e-6, "-", Chosen, Accuracy, "integrator relative accuracy")                       \
    X(double, output_dt, 1e-3, "s", Chosen, Positive, "output sampling interval")                          \
    X(double, max_step, 1e-3, "s", Chosen, Positive, "maximum step size")                                  \
    X(double, event_tol, 1e-9, "s", Chosen, Positive, "minimum event time localisation")                   \
    X(double, min_step, 1e-12, "s", Chosen, Positive, "minimum step size")                                 \
    X(std::string, jacobian, "structured", "-", Chosen, JacobianKind,                                      \
      "cvode's Jacobian: structured (exact q' = u rows, grouped columns) | dense")

/// Numerical settings (MODEL.md §6, §10).
struct SolverParams {
    AMT_SOLVER_PARAMS(AMT_PARAM_FIELD)
};

struct Parameters;

/// A broken per-key rule: the text, and the 0-based row (table) or element (list) it is in, -1 otherwise.
struct ParamViolation {
    std::string text;
    int row = -1;
};

/** One registry entry: a parameter key, its unit, its meaning, where its value
    comes from and the rule it must obey, bound to its struct member through an
    accessor (exactly one accessor is non-null, matching `type`). */
struct ParamInfo {
    using Source = ParamSource;
    using Rule = ParamRule;
    enum class Type { Scalar, Table, Vector, String };

    std::string key;   ///< `section.symbol`
    std::string unit;  ///< SI unit, ASCII ("-" for dimensionless)
    std::string doc;   ///< one-line meaning
    Source source;
    Rule rule;
    Type type;
    double& (*scalar)(Parameters&) = nullptr;
    Table1D& (*table)(Parameters&) = nullptr;
    std::vector<double>& (*vector)(Parameters&) = nullptr;
    std::string& (*string)(Parameters&) = nullptr;

    std::string section() const { return key.substr(0, key.find('.')); }
    std::string symbol() const { return key.substr(key.find('.') + 1); }
    /// "paper" | "chosen" | "derived"
    static const char* sourceName(Source s) { return paramSourceName(s); }
    /// The rule in words, e.g. "must be > 0".
    static const char* ruleText(Rule r) { return paramRuleText(r); }

    /// The member's value in `p`, read-only (the accessor matching `type`).
    double scalarOf(const Parameters& p) const;
    const Table1D& tableOf(const Parameters& p) const;
    const std::vector<double>& vectorOf(const Parameters& p) const;
    const std::string& stringOf(const Parameters& p) const;

    /// The key's own rule on a scalar v (finite, then `rule`): the broken rule in words, or nothing.
    std::optional<std::string> checkScalar(double v) const;
    /// The key's own rule on its value in `p`, or nothing if it holds.
    std::optional<ParamViolation> check(const Parameters& p) const;
};

/** The complete parameter set. Default-constructed (or defaults()) it holds the
    paper's values and MODEL.md's choices. Files and `--set` assignments are
    read by io/ParameterFile.h (transactionally: an input that fails leaves the
    set unchanged). */
struct Parameters {
    DrivetrainParams drivetrain;
    ClutchParams clutch;
    ValveParams valve;
    PipelineParams pipeline;
    OilParams oil;
    ActuatorParams actuator;
    GearboxParams gearbox;
    EffectsParams effects;
    SolverParams solver;

    /// The embedded paper / MODEL.md set.
    static Parameters defaults();

    /** Re-check every per-key rule and the cross-field rules (actuator
        threshold order, valve edges and stroke, positive effective chamber
        volumes over the stroke, monotonic diaphragm spring, a diaphragm
        table spanning [0, xc1_max] with fcb(0) >= 0, positive lever ratio,
        step sizes). @throws InputError naming the first offending key */
    void validate() const;

    /** As validate(), for a set just read from `origin`: an error names
        `origin` and the line `lines` gives for its key (key -> 1-based line;
        a relation names the first of its keys the input set). */
    void validate(const std::string& origin, const std::map<std::string, int>& lines) const;

    /// Scalar value by key. @throws InputError for an unknown or non-scalar key
    double get(const std::string& key) const;

    /** Set a scalar by key, checking only its own rule (as a `--set` of a
        number does; call validate() after the last one).
        @throws InputError for an unknown or non-scalar key or a broken rule
        (object unchanged) */
    void setScalar(const std::string& key, double value);

    /** Fit bounds [lower, upper] of `key` for `amtsim identify`, from the
        key's rule and its starting value x0 (SI): Positive, NonNegative (x0 >
        0) and AtLeastOne keys [x0/3, 3·x0] (AtLeastOne clipped to ≥ 1);
        Negative [3·x0, x0/3]; Finite [x0 − 2|x0|, x0 + 2|x0|]; Fraction01
        [0, 1]; FractionHalfOpen01 [0, 0.999]. Not fittable (InputError
        `--fit: KEY: ...`): unknown keys (with "did you mean"), tables,
        vectors and strings, the solver and effects sections (effects are
        fitted by diagnosis), the gear ratios r1..r6 (exact tooth counts), and
        a zero starting value (no relative range: set one with --set).
        @throws InputError */
    static std::pair<double, double> fitRange(const std::string& key, double x0);

    /// One entry per key, in file order.
    static const std::vector<ParamInfo>& registry();
    /// Registry entry for a key; nullptr if unknown.
    static const ParamInfo* info(const std::string& key);
    /// Every key, in file order.
    static const std::vector<std::string>& keys();
    /// The sections, in file order (drivetrain, clutch, ..., solver).
    static const std::vector<std::string>& sections();

    /// Gear ratio r1..r6 [-]. @throws std::out_of_range for gear outside 1..6
    double gearRatio(int gear) const;

    /// Clutch capacity TcM(nc) [N·m] for normal force nc [N] (MODEL.md §2):
    /// TcM_table(nc) if given (validated to be 0 at nc <= 0), else mu_c·ns·Rm·max(nc, 0).
    double clutchCapacity(double nc) const;

    /// Diaphragm spring force fcb(xc1) [N] for piston position xc1 [m] (MODEL.md §3):
    /// fcb_table(xc1) if given, else the fcb_coeffs polynomial.
    double clutchSpringForce(double xc1) const;

    /// Lever ratio cr(xc1) = cr0·(1 + cr1·xc1) [-] (MODEL.md §3).
    double clutchLeverRatio(double xc1) const { return clutch.cr0 * (1.0 + clutch.cr1 * xc1); }

    /// Pipeline capacitance C = lp·Ap/beta_p [m³/Pa] (MODEL.md §4.2).
    double pipelineCapacitance() const { return pipeline.lp * pipeline.Ap / pipeline.beta_p; }
};

}  // namespace amt
