/** @file
The typed parameter set of the driveline / AMT model (MODEL.md §1–5, §10): every
value of the paper's Tables I–V and every value MODEL.md chooses where the paper
is silent, with its unit, its provenance (paper | chosen | derived) and its
validation rule, plus YAML/JSON file I/O and `--set key=value` overrides.

Keys are `section.symbol` (MODEL.md §10), e.g. `drivetrain.kcg`, `valve.kf`.
All values are SI; pressures are gauge. */
#pragma once

#include "core/InputError.h"
#include "core/Table.h"

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace amt {

/// Transmission shafts (MODEL.md §1, paper Table I). Torsional values per radian.
struct DrivetrainParams {
    double Je = 0.159;    ///< engine inertia [kg·m²]
    double Jc1 = 0.0159;  ///< flywheel / primary clutch disk inertia [kg·m²]
    double Jc2 = 0.0159;  ///< secondary clutch disk inertia [kg·m²]
    double Jg1 = 0.039;   ///< gearbox primary (main) shaft inertia [kg·m²]
    double Jg2 = 0.039;   ///< gearbox secondary cogwheel inertia [kg·m²]
    double Jw = 193;      ///< wheels + vehicle inertia referred to the secondary shaft [kg·m²]
    double kec = 32000;   ///< crankshaft stiffness [N·m/rad] (paper prints N/m; torsional)
    double kcg = 3200;    ///< main shaft stiffness [N·m/rad]
    double kgw = 16000;   ///< secondary + axle shafts stiffness [N·m/rad]
    double bec = 100;     ///< crankshaft damping [N·m·s/rad]
    double bcg = 4.0;     ///< main shaft damping [N·m·s/rad] (paper empty; chosen)
    double bgw = 90;      ///< secondary + axle shafts damping [N·m·s/rad]
    double bg = 0.012;    ///< main shaft bearing viscous friction [N·m·s/rad]
};

/// Dry clutch friction and clutch actuator (MODEL.md §2, §3, paper Table II).
struct ClutchParams {
    double mu_c = 0.30;  ///< friction coefficient [-] (chosen)
    double ns = 2;       ///< number of friction surfaces [-] (chosen)
    double Rm = 0.12;    ///< mean friction radius [m] (chosen)
    /// Optional transmissibility curve nc [N] -> TcM [N·m]; empty = mu_c·ns·Rm·nc.
    Table1D TcM_table;
    double peak = 1.0;         ///< static/kinetic breakaway factor [-], >= 1
    double lock_margin = 1e-3; ///< relative lock hysteresis [-]: lock iff |T̂c| <= (1-m)·peak·TcM
    double mc1 = 0.75;         ///< release bearing / piston mass [kg]
    double mc2 = 6;            ///< pressure plate mass [kg]
    double Acp = 665e-6;       ///< clutch piston area [m²]
    double fc0 = 8000;         ///< clamp load with the piston home [N] (chosen)
    double kc = 4.0e5;         ///< plate lift stiffness [N/m] (chosen)
    /// Diaphragm spring fcb(x) = c1·x + c2·x² + c3·x³ … [N], x in m (chosen).
    std::vector<double> fcb_coeffs{6.0e5, -6.0e7, 2.5e9};
    /// Optional diaphragm curve xc1 [m] -> fcb [N], overrides fcb_coeffs when non-empty.
    Table1D fcb_table;
    double cr0 = 4.0;           ///< lever ratio at xc1 = 0 [-]: cr(x) = cr0·(1 + cr1·x)
    double cr1 = 20;            ///< lever ratio slope [1/m]
    double bc1_visc = 900;      ///< piston viscous damping [N·s/m]
    double bc1_coulomb = 30;    ///< piston seal friction [N]
    double bc1_vsmooth = 1e-3;  ///< seal friction tanh smoothing speed [m/s]
    double bc2_visc = 2000;     ///< plate viscous damping [N·s/m]
    double xc1_max = 12e-3;     ///< piston stroke, range of fcb [m]
    double restitution = 0.2;   ///< Newton restitution of the plate contact [-]
    double capture_speed = 1e-3;  ///< impact speed below which the contact sticks [m/s]
};

/// Pressure-control servovalve (MODEL.md §4.1, paper Table III).
struct ValveParams {
    double mv = 0.021;      ///< spool mass [kg]
    double kv = 2700;       ///< spool spring stiffness [N/m]
    double fv0 = -3.33;     ///< spring preload [N]
    double ps = 50e5;       ///< supply pressure [Pa]
    double p0 = 0;          ///< tank pressure [Pa]
    double kf = 9;          ///< solenoid force gain [N/A]
    double xvd = 8.5e-4;    ///< dumping edge [m]
    double xvf = 9.0e-4;    ///< filling edge [m]
    double cd = 0.6;        ///< port discharge coefficient [-]
    double cdb = 0.32;      ///< flow-force coefficient [-]
    double no = 2;          ///< number of ports [-]
    double Ac = 2.63e-6;    ///< spool feedback area [m²]
    double Ac0 = 2.99e-6;   ///< sensing chamber area [m²]
    double Vc0 = 1.66e-4;   ///< sensing chamber volume [m³] (as printed)
    double Aoc = 7.85e-7;   ///< sensing orifice area [m²]
    double noc = 4;         ///< number of sensing orifices [-]
    double cdoc = 0.6;      ///< sensing orifice discharge coefficient [-]
    double w = 3e-3;        ///< port area gradient [m] (chosen)
    double bv = 30;         ///< spool viscous damping [N·s/m] (chosen)
    double xv_min = -1.5e-3;  ///< spool stroke lower limit [m] (chosen)
    double xv_max = 1.5e-3;   ///< spool stroke upper limit [m] (chosen)
};

/// Pipeline, one modal approximation per line (MODEL.md §4.2, paper Table IV).
struct PipelineParams {
    double lp = 0.7;          ///< line length [m]
    double Ap = 3.16e-5;      ///< inner area [m²]
    double rp = 3.175e-3;     ///< inner radius [m] (derived: the table's 6.35e-3 m is the diameter)
    double beta_p = 52e6;     ///< effective bulk modulus of the hose [Pa]
    double alpha_pf = 1.07;   ///< friction correction factor [-]
    double beta_pf = 2;       ///< second correction term [-] (as printed)
};

/// Hydraulic oil (MODEL.md §4.2, §4.3, paper Table IV).
struct OilParams {
    double rho = 846;          ///< density [kg/m³]
    double nu = 51e-6;         ///< kinematic viscosity [m²/s]
    double beta = 600e6;       ///< bulk modulus [Pa]
    double p_vapour = -0.99e5; ///< vapour (cavitation) pressure, gauge [Pa]
};

/// Gearbox hydraulic actuator: piston, tappets, chambers (MODEL.md §4.3, §5, Table V).
struct ActuatorParams {
    double V10 = 6.45e-6;   ///< outer chamber 1 volume at x1 = 0 [m³]
    double V20 = 6.45e-6;   ///< outer chamber 2 volume at x2 = 0 [m³]
    double V1i0 = 1.86e-6;  ///< inner chamber 1 volume at xp = x1 [m³]
    double V2i0 = 1.86e-6;  ///< inner chamber 2 volume at xp = x2 [m³]
    double A1 = 5.54e-4;    ///< outer chamber 1 area [m²]
    double A2 = 5.54e-4;    ///< outer chamber 2 area [m²]
    double A1i = 2.1e-4;    ///< inner chamber 1 area [m²]
    double A2i = 2.1e-4;    ///< inner chamber 2 area [m²]
    double Ap = 2.1e-4;     ///< piston area [m²]
    double At = 4.76e-4;    ///< tappet outer area [m²]
    double Ati = 1.32e-4;   ///< tappet inner area [m²]
    double mp = 0.326;      ///< piston + fork mass [kg]
    double m1 = 0.062;      ///< left tappet mass [kg]
    double m2 = 0.062;      ///< right tappet mass [kg]
    double bvp = 4500;      ///< piston viscous friction [N·s/m]
    double bvk = 900;       ///< tappet viscous friction [N·s/m]
    double goa = 3.6e-7;    ///< outer/inner laminar orifice conductance [m³/(s·Pa)] (as printed)
    double x1_min = -12.2e-3;  ///< left tappet external stop [m]
    double x2_max = 12.2e-3;   ///< right tappet external stop [m]
    double xD1 = -6.4e-3;   ///< disengagement threshold, gear 1 side [m]
    double xS1 = -4.8e-3;   ///< synchro threshold, gear 1 side [m]
    double xS2 = 4.8e-3;    ///< synchro threshold, gear 2 side [m]
    double xD2 = 6.4e-3;    ///< disengagement threshold, gear 2 side [m]
    double restitution = 0.2;     ///< Newton restitution of the contacts [-] (chosen)
    double capture_speed = 1e-3;  ///< impact speed below which a contact sticks [m/s] (chosen)
    double stop_stiffness = 1e8;  ///< optional compliant stop stiffness [N/m] (chosen)
    double stop_damping = 2e3;    ///< optional compliant stop damping [N·s/m] (chosen)
    /// law of the six piston/tappet contacts: rigid (event-driven) | compliant (stop_stiffness, stop_damping)
    std::string stop_law = "rigid";
};

/// Gear ratios and engagement gains (MODEL.md §5).
struct GearboxParams {
    double r1 = 3.286;  ///< first gear ratio [-]
    double r2 = 2.158;  ///< second gear ratio [-]
    double r3 = 1.609;  ///< third gear ratio [-] (chosen)
    double r4 = 1.269;  ///< fourth gear ratio [-] (chosen)
    double r5 = 1.034;  ///< fifth gear ratio [-] (chosen)
    double r6 = 0.848;  ///< sixth gear ratio [-] (chosen)
    double kgD = 10;    ///< disengagement force per transmitted torque [N/(N·m)] (chosen)
    double kgS = 0.15;  ///< synchroniser torque per fork force [N·m/N] (chosen)
};

/** Candidate unmodelled effects (MODEL.md §8), the model extensions the
sim-to-real diagnosis fits (model/Effects.h lists them with ranges). Each
default is "off" and recovers the nominal model exactly: the extension is
then not built at all. */
struct EffectsParams {
    double backlash_lash = 0;         ///< total free play in the secondary/axle shaft gw [rad] (0 = off)
    double tyre_stiffness = 0;        ///< tyre/road torsional stiffness, wheel side [N·m/rad] (0 = off: rigid)
    double tyre_damping = 0;          ///< tyre/road damping [N·m·s/rad]
    double tyre_wheel_fraction = 0.05;  ///< share of Jw on the wheel side of the tyre compliance [-] (chosen)
    double engine_delay = 0;          ///< engine torque delay: Te(t) = Te,table(t − delay) [s]
    double clutch_mu_slip_slope = 0;  ///< μ = μc·(1 + slope·|Δω|) [s/rad] (per rad/s of slip)
    double oil_air_fraction = 0;      ///< entrained free air at atmospheric pressure [-], in [0, 1)
    double valve_deadtime = 0;        ///< valve current dead time: i(t − delay) [s]
    double valve_hysteresis_width = 0;  ///< current hysteresis (play) width of both valves [A]
    double seal_friction_force = 0;   ///< Coulomb seal friction on the gear piston [N]
    double sync_mu_factor = 1;        ///< synchroniser cone torque scale [-] (1 = nominal)
    double sensor_delay = 0;          ///< delay of every measured channel [s] (applied at sampling)
};

/// Numerical settings (MODEL.md §6, §10).
struct SolverParams {
    std::string integrator = "cpodes";  ///< cpodes | rkmerson
    double accuracy = 1e-6;   ///< integrator relative accuracy [-], in (0, 0.1)
    double output_dt = 1e-3;  ///< output sampling interval [s]
    double max_step = 1e-3;   ///< maximum step size [s]
    double event_tol = 1e-9;  ///< event time localisation [s]
    double min_step = 1e-12;  ///< minimum step size [s]
};

struct Parameters;

/** One registry entry: a parameter key, its unit, its meaning, where its value
    comes from and the rule it must obey, bound to its struct member through an
    accessor (exactly one accessor is non-null, matching `type`). */
struct ParamInfo {
    enum class Source { Paper, Chosen, Derived };
    enum class Rule {
        Positive,          ///< > 0
        NonNegative,       ///< >= 0
        Negative,          ///< < 0
        Finite,            ///< any finite number
        AtLeastOne,        ///< >= 1
        Fraction01,        ///< in [0, 1]
        FractionHalfOpen01,///< in [0, 1)
        Accuracy,          ///< in (0, 0.1)
        AboveVacuum,       ///< > -101325 Pa (gauge pressure above absolute vacuum)
        Integrator,        ///< one of cpodes | rkmerson
        StopLaw,           ///< one of rigid | compliant
        Polynomial,        ///< non-empty list of finite coefficients
        TableNonNegative,  ///< table (may be empty) with y >= 0
        TableIncreasing,   ///< table (may be empty) with y strictly increasing
    };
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
    static const char* sourceName(Source s);
    /// The rule in words, e.g. "must be > 0".
    static const char* ruleText(Rule r);
};

/** The complete parameter set. Default-constructed (or defaults()) it holds the
    paper's values and MODEL.md's choices. Loading is transactional: a file or
    assignment that fails leaves the object unchanged. */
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

    /** The defaults, then `file` (if not empty), then each `--set` assignment,
        then validate(): what every program's --params/--set options mean.
        @throws InputError */
    static Parameters fromOptions(const std::string& file, const std::vector<std::string>& sets);

    /** Merge a YAML or JSON file (any subset, nested by section). Each value is
        checked against its rule as it is read, then the cross-field rules are
        checked on the merged set, so errors name the file and line.
        @throws InputError (object unchanged) */
    void loadFile(const std::string& path);

    /// As loadFile, from memory; `origin` names the text in error messages.
    void loadString(const std::string& text, const std::string& origin);

    /** As loadString, from an already parsed node (e.g. a scenario's
        `parameters:` block, whose marks still point into its file).
        @param crossCheck false: check each value's own rule only */
    void loadNode(const YAML::Node& root, const std::string& origin, bool crossCheck = true);

    /** Apply one `--set` assignment `section.symbol=value`; the value is YAML
        (a number, a string, or a flow sequence for tables and vectors, e.g.
        `clutch.fcb_coeffs=[1,2,3]`, `clutch.TcM_table=[[0,0],[8000,576]]`).
        Only the value's own rule is checked here, so that several --set may
        move related values together; call validate() after the last one.
        @throws InputError with file `--set` (object unchanged) */
    void set(const std::string& assignment);

    /** Re-check every per-key rule and the cross-field rules (actuator
        threshold order, valve edges and stroke, positive effective chamber
        volumes over the stroke, monotonic diaphragm spring, a diaphragm
        table spanning [0, xc1_max] with fcb(0) >= 0, positive lever ratio,
        step sizes). @throws InputError naming the first offending key */
    void validate() const;

    /// Scalar value by key. @throws InputError for an unknown or non-scalar key
    double get(const std::string& key) const;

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

    /// The effective set as YAML, nested by section, each line commented with
    /// its unit and source; loadString(toYaml()) reproduces the set exactly.
    std::string toYaml() const;
    /// The effective set as JSON, nested by section (tables as [[x, y], ...]).
    nlohmann::json toJson() const;

    /// One entry per key, in file order.
    static const std::vector<ParamInfo>& registry();
    /// Registry entry for a key; nullptr if unknown.
    static const ParamInfo* info(const std::string& key);

    /// Gear ratio r1..r6 [-]. @throws std::out_of_range for gear outside 1..6
    double gearRatio(int gear) const;

    /// Clutch capacity TcM(nc) [N·m] for normal force nc [N] (MODEL.md §2):
    /// TcM_table(nc) if given, else mu_c·ns·Rm·max(nc, 0).
    double clutchCapacity(double nc) const;

    /// Diaphragm spring force fcb(xc1) [N] for piston position xc1 [m] (MODEL.md §3):
    /// fcb_table(xc1) if given, else the fcb_coeffs polynomial.
    double clutchSpringForce(double xc1) const;

    /// Lever ratio cr(xc1) = cr0·(1 + cr1·xc1) [-] (MODEL.md §3).
    double clutchLeverRatio(double xc1) const { return clutch.cr0 * (1.0 + clutch.cr1 * xc1); }

    /// Pipeline capacitance C = lp·Ap/beta_p [m³/Pa] (MODEL.md §4.2).
    double pipelineCapacitance() const { return pipeline.lp * pipeline.Ap / pipeline.beta_p; }
};

/// Helpers shared by the parameter and scenario readers (not a stable API).
namespace detail {

/// 1-based line of a parsed node; 0 if unknown.
int lineOf(const YAML::Node& n);
/// Parse YAML/JSON text. @throws InputError(origin, line, "", "YAML syntax error: ...")
YAML::Node parseYaml(const std::string& text, const std::string& origin);
/// Whole file as text. @throws InputError(path, 0, "", ...) if missing/unreadable
std::string readTextFile(const std::string& path);
/// "a map" / "a sequence" / "a scalar" / "nothing (null)"
std::string describe(const YAML::Node& n);
/** A finite number from a plain scalar. @throws InputError(file, line, key,
    "expected a number, got ...") or (..., "must be finite, got ...") */
double toNumber(const YAML::Node& n, const std::string& file, int line, const std::string& key,
                const std::string& what = "");

/// Rows of a table given as [[x, y], ...], with each row's line.
struct Rows {
    std::vector<double> x, y;
    std::vector<int> lines;
};
/** Parse [[x, y], ...] with finite numbers and strictly increasing x;
    `xName` names the first column in messages ("t", "nc", ...). */
Rows toRows(const YAML::Node& n, const std::string& file, int line, const std::string& key,
            const std::string& xName);

/// Edit distance (Levenshtein with adjacent transpositions).
int editDistance(const std::string& a, const std::string& b);
/// Closest candidate within maxDist, or "" (ties: first candidate).
std::string closest(const std::string& s, const std::vector<std::string>& candidates, int maxDist = 2);
/// " (did you mean 'X'?)" or "".
std::string didYouMean(const std::string& s, const std::vector<std::string>& candidates);

/// A double formatted for messages and files: shortest text that reads back exactly.
std::string fmtNum(double v);

}  // namespace detail

}  // namespace amt
