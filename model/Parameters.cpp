#include "model/Parameters.h"

#include "core/Text.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iterator>
#include <stdexcept>

namespace amt {

// ---------------------------------------------------------------------------
// Registry
// ---------------------------------------------------------------------------
namespace {

using Src = ParamInfo::Source;
using Rl = ParamInfo::Rule;
using Ty = ParamInfo::Type;

// The entry's type follows from its accessor's.
ParamInfo paramInfo(const char* key, const char* unit, Src src, Rl rule, const char* doc, double& (*acc)(Parameters&)) {
    ParamInfo i{key, unit, doc, src, rule, Ty::Scalar};
    i.scalar = acc;
    return i;
}
ParamInfo paramInfo(const char* key, const char* unit, Src src, Rl rule, const char* doc,
                    Table1D& (*acc)(Parameters&)) {
    ParamInfo i{key, unit, doc, src, rule, Ty::Table};
    i.table = acc;
    return i;
}
ParamInfo paramInfo(const char* key, const char* unit, Src src, Rl rule, const char* doc,
                    std::vector<double>& (*acc)(Parameters&)) {
    ParamInfo i{key, unit, doc, src, rule, Ty::Vector};
    i.vector = acc;
    return i;
}
ParamInfo paramInfo(const char* key, const char* unit, Src src, Rl rule, const char* doc,
                    std::string& (*acc)(Parameters&)) {
    ParamInfo i{key, unit, doc, src, rule, Ty::String};
    i.string = acc;
    return i;
}

// One entry per line of a section's list: the key and the accessor are built
// from the tokens that declare the member, so a key and its member cannot
// drift apart.
#define AMT_ENTRY(sec, type, sym, def, unit, src, rule, doc) \
    r.push_back(                                             \
        paramInfo(#sec "." #sym, unit, Src::src, Rl::rule, doc, [](Parameters& p) -> type& { return p.sec.sym; }));
#define AMT_IN_DRIVETRAIN(...) AMT_ENTRY(drivetrain, __VA_ARGS__)
#define AMT_IN_CLUTCH(...) AMT_ENTRY(clutch, __VA_ARGS__)
#define AMT_IN_VALVE(...) AMT_ENTRY(valve, __VA_ARGS__)
#define AMT_IN_PIPELINE(...) AMT_ENTRY(pipeline, __VA_ARGS__)
#define AMT_IN_OIL(...) AMT_ENTRY(oil, __VA_ARGS__)
#define AMT_IN_ACTUATOR(...) AMT_ENTRY(actuator, __VA_ARGS__)
#define AMT_IN_GEARBOX(...) AMT_ENTRY(gearbox, __VA_ARGS__)
#define AMT_IN_EFFECTS(...) AMT_ENTRY(effects, __VA_ARGS__)
#define AMT_IN_SOLVER(...) AMT_ENTRY(solver, __VA_ARGS__)

std::vector<ParamInfo> buildRegistry() {
    std::vector<ParamInfo> r;
    AMT_DRIVETRAIN_PARAMS(AMT_IN_DRIVETRAIN)
    AMT_CLUTCH_PARAMS(AMT_IN_CLUTCH)
    AMT_VALVE_PARAMS(AMT_IN_VALVE)
    AMT_PIPELINE_PARAMS(AMT_IN_PIPELINE)
    AMT_OIL_PARAMS(AMT_IN_OIL)
    AMT_ACTUATOR_PARAMS(AMT_IN_ACTUATOR)
    AMT_GEARBOX_PARAMS(AMT_IN_GEARBOX)
    AMT_EFFECTS_PARAMS(AMT_IN_EFFECTS)
    AMT_SOLVER_PARAMS(AMT_IN_SOLVER)
    return r;
}

#undef AMT_ENTRY
#undef AMT_IN_DRIVETRAIN
#undef AMT_IN_CLUTCH
#undef AMT_IN_VALVE
#undef AMT_IN_PIPELINE
#undef AMT_IN_OIL
#undef AMT_IN_ACTUATOR
#undef AMT_IN_GEARBOX
#undef AMT_IN_EFFECTS
#undef AMT_IN_SOLVER

const std::vector<std::string>& integratorNames() {
    static const std::vector<std::string> n{"cpodes", "cvode",
                                            "rkmerson"};  // the default first: it wins a tie of "did you mean"
    return n;
}

// Read-only access through the (non-const) accessors: they only form a reference.
double scalarOf(const ParamInfo& i, const Parameters& p) { return i.scalar(const_cast<Parameters&>(p)); }
const Table1D& tableOf(const ParamInfo& i, const Parameters& p) { return i.table(const_cast<Parameters&>(p)); }
const std::vector<double>& vectorOf(const ParamInfo& i, const Parameters& p) {
    return i.vector(const_cast<Parameters&>(p));
}
const std::string& stringOf(const ParamInfo& i, const Parameters& p) { return i.string(const_cast<Parameters&>(p)); }

// ---------------------------------------------------------------------------
// Per-key rules
// ---------------------------------------------------------------------------

std::optional<std::string> checkScalar(Rl rule, double v) {
    if (!std::isfinite(v)) return "must be finite, got " + detail::fmtNum(v);
    bool ok = true;
    switch (rule) {
        case Rl::Positive: ok = v > 0; break;
        case Rl::NonNegative: ok = v >= 0; break;
        case Rl::Negative: ok = v < 0; break;
        case Rl::Finite: ok = true; break;
        case Rl::AtLeastOne: ok = v >= 1; break;
        case Rl::Fraction01: ok = v >= 0 && v <= 1; break;
        case Rl::FractionHalfOpen01: ok = v >= 0 && v < 1; break;
        case Rl::Accuracy: ok = v > 0 && v < 0.1; break;
        case Rl::AboveVacuum: ok = v > -101325.0; break;
        default: ok = true; break;  // non-scalar rules do not apply
    }
    if (ok) return std::nullopt;
    return std::string(ParamInfo::ruleText(rule)) + ", got " + detail::fmtNum(v);
}

std::optional<ParamViolation> checkValue(const ParamInfo& info, const Parameters& p) {
    switch (info.type) {
        case Ty::Scalar:
            if (auto t = checkScalar(info.rule, scalarOf(info, p))) return ParamViolation{*t};
            return std::nullopt;
        case Ty::Table: {
            const Table1D& t = tableOf(info, p);
            for (std::size_t i = 0; i < t.size(); ++i) {
                if ((info.rule == Rl::TableNonNegative || info.rule == Rl::TableFromZero) && t.y()[i] < 0)
                    return ParamViolation{fmt::format("row {}: value {} is negative; {}", i + 1,
                                                      detail::fmtNum(t.y()[i]), ParamInfo::ruleText(info.rule)),
                                          static_cast<int>(i)};
                if (info.rule == Rl::TableIncreasing && i > 0 && !(t.y()[i] > t.y()[i - 1]))
                    return ParamViolation{fmt::format("row {}: value {} is not greater than the previous row's {}; {}",
                                                      i + 1, detail::fmtNum(t.y()[i]), detail::fmtNum(t.y()[i - 1]),
                                                      ParamInfo::ruleText(info.rule)),
                                          static_cast<int>(i)};
            }
            // A lifted plate (nc <= 0) transmits nothing (MODEL.md §2): the
            // table, held constant before its first row, must be 0 there.
            if (info.rule == Rl::TableFromZero && !t.empty() && t(0.0) != 0) {
                std::size_t i = 0;
                while (i + 1 < t.size() && t.x()[i] <= 0 && t.y()[i] == 0) ++i;
                return ParamViolation{
                    fmt::format("row {}: [{}, {}] gives {} at x = 0; {}", i + 1, detail::fmtNum(t.x()[i]),
                                detail::fmtNum(t.y()[i]), detail::fmtNum(t(0.0)), ParamInfo::ruleText(info.rule)),
                    static_cast<int>(i)};
            }
            return std::nullopt;
        }
        case Ty::Vector: {
            const std::vector<double>& v = vectorOf(info, p);
            if (v.empty()) return ParamViolation{ParamInfo::ruleText(info.rule)};
            for (std::size_t i = 0; i < v.size(); ++i)
                if (!std::isfinite(v[i]))
                    return ParamViolation{fmt::format("element {} must be finite, got {}", i + 1, detail::fmtNum(v[i])),
                                          static_cast<int>(i)};
            return std::nullopt;
        }
        case Ty::String: {
            const std::string& s = stringOf(info, p);
            if (info.rule == Rl::Integrator) {
                const auto& names = integratorNames();
                if (std::find(names.begin(), names.end(), s) == names.end())
                    return ParamViolation{"must be one of cvode|cpodes|rkmerson, got '" + s + "'" +
                                          detail::didYouMean(s, names)};
            }
            if (info.rule == Rl::JacobianKind) {
                const std::vector<std::string> names{"structured", "dense"};
                if (std::find(names.begin(), names.end(), s) == names.end())
                    return ParamViolation{"must be one of structured|dense, got '" + s + "'" +
                                          detail::didYouMean(s, names)};
            }
            if (info.rule == Rl::StopLaw) {
                const std::vector<std::string> names{"rigid", "compliant"};
                if (std::find(names.begin(), names.end(), s) == names.end())
                    return ParamViolation{"must be one of rigid|compliant, got '" + s + "'" +
                                          detail::didYouMean(s, names)};
            }
            return std::nullopt;
        }
    }
    return std::nullopt;
}

// ---------------------------------------------------------------------------
// Cross-field rules
// ---------------------------------------------------------------------------

class CrossCheck {
public:
    CrossCheck(const std::string& file, const std::map<std::string, int>* lines) : file_(file), lines_(lines) {}

    /// Fail naming the first key of the relation that the current input set
    /// (so the error points at a line the user wrote), else the relation's first key.
    [[noreturn]] void fail(std::initializer_list<const char*> keys, const std::string& rule) const {
        std::string key = *keys.begin();
        int line = 0;
        if (lines_) {
            for (const char* k : keys) {
                auto it = lines_->find(k);
                if (it != lines_->end()) {
                    key = k;
                    line = it->second;
                    break;
                }
            }
        }
        throw InputError(file_, line, key, rule);
    }

private:
    const std::string& file_;
    const std::map<std::string, int>* lines_;
};

/// A computed quantity for a message (6 significant digits; user inputs use fmtNum).
std::string fmtCalc(double v) { return fmt::format("{:.6g}", v); }

void crossChecks(const Parameters& p, const CrossCheck& cc) {
    using detail::fmtNum;
    const ActuatorParams& a = p.actuator;

    // Piston thresholds and stops (MODEL.md §5): x1_min < xD1 < xS1 < 0 < xS2 < xD2 < x2_max.
    {
        struct Pt {
            const char* key;
            double v;
        };
        const Pt chain[] = {
            {"actuator.x1_min", a.x1_min}, {"actuator.xD1", a.xD1}, {"actuator.xS1", a.xS1},      {nullptr, 0.0},
            {"actuator.xS2", a.xS2},       {"actuator.xD2", a.xD2}, {"actuator.x2_max", a.x2_max}};
        for (std::size_t i = 0; i + 1 < std::size(chain); ++i) {
            const Pt& lo = chain[i];
            const Pt& hi = chain[i + 1];
            if (lo.v < hi.v) continue;
            const std::string lo_s = lo.key ? std::string(lo.key) + " = " + fmtNum(lo.v) : "0";
            const std::string hi_s = hi.key ? std::string(hi.key) + " = " + fmtNum(hi.v) : "0";
            const std::string rule =
                "must satisfy x1_min < xD1 < xS1 < 0 < xS2 < xD2 < x2_max, but " + lo_s + " is not less than " + hi_s;
            if (!lo.key) cc.fail({hi.key}, rule);
            if (!hi.key) cc.fail({lo.key}, rule);
            cc.fail({lo.key, hi.key}, rule);
        }
    }

    // Valve (MODEL.md §4.1).
    const ValveParams& v = p.valve;
    if (!(v.xvd < v.xvf))
        cc.fail({"valve.xvd", "valve.xvf"}, "dumping edge must lie below the filling edge: xvd = " + fmtNum(v.xvd) +
                                                " is not less than xvf = " + fmtNum(v.xvf));
    if (!(v.xv_min < v.xv_max))
        cc.fail({"valve.xv_min", "valve.xv_max"},
                "spool stroke must satisfy xv_min < xv_max, got " + fmtNum(v.xv_min) + " and " + fmtNum(v.xv_max));
    if (!(v.p0 < v.ps))
        cc.fail({"valve.ps", "valve.p0"},
                "supply pressure ps = " + fmtNum(v.ps) + " Pa must exceed tank pressure p0 = " + fmtNum(v.p0) + " Pa");
    if (!(p.oil.p_vapour < v.p0))
        cc.fail({"oil.p_vapour", "valve.p0"}, "vapour pressure p_vapour = " + fmtNum(p.oil.p_vapour) +
                                                  " Pa must lie below tank pressure p0 = " + fmtNum(v.p0) + " Pa");
    {
        // Sensing chamber Vc0 - Ac0*xv over the spool stroke.
        const double xv = v.Ac0 > 0 ? v.xv_max : v.xv_min;
        const double vmin = v.Vc0 - v.Ac0 * xv;
        if (!(vmin > 0))
            cc.fail({"valve.Vc0", "valve.Ac0", "valve.xv_max", "valve.xv_min"},
                    "sensing chamber volume Vc0 - Ac0*xv must stay > 0 over [xv_min, xv_max]; it is " + fmtCalc(vmin) +
                        " m^3 at xv = " + fmtNum(xv));
    }

    // Effective actuator chamber volumes over the whole stroke (MODEL.md §4.3):
    // outer chambers carry half the line capacitance, Vk' = Vk + beta*C/2.
    {
        const double halfLine = p.oil.beta * p.pipelineCapacitance() / 2.0;
        const double v1 = a.V10 + a.A1 * a.x1_min + halfLine;
        if (!(v1 > 0))
            cc.fail({"actuator.V10", "actuator.A1", "actuator.x1_min", "oil.beta", "pipeline.lp", "pipeline.Ap",
                     "pipeline.beta_p"},
                    "effective outer chamber 1 volume V10 + A1*x1_min + beta*C/2 (C = lp*Ap/beta_p) must be > 0 "
                    "over the stroke; it is " +
                        fmtCalc(v1) + " m^3 at x1 = x1_min");
        const double v2 = a.V20 - a.A2 * a.x2_max + halfLine;
        if (!(v2 > 0))
            cc.fail({"actuator.V20", "actuator.A2", "actuator.x2_max", "oil.beta", "pipeline.lp", "pipeline.Ap",
                     "pipeline.beta_p"},
                    "effective outer chamber 2 volume V20 - A2*x2_max + beta*C/2 (C = lp*Ap/beta_p) must be > 0 "
                    "over the stroke; it is " +
                        fmtCalc(v2) + " m^3 at x2 = x2_max");
        // Inner chambers: the piston-tappet gap runs from 0 (contact) to the full stop span.
        const double gapMax = a.x2_max - a.x1_min;
        const double v1i = a.V1i0 + std::min(0.0, a.A1i * gapMax);
        if (!(v1i > 0))
            cc.fail({"actuator.V1i0", "actuator.A1i"},
                    "inner chamber 1 volume V1i0 + A1i*(xp - x1) must be > 0 over the reachable range; it is " +
                        fmtCalc(v1i) + " m^3");
        const double v2i = a.V2i0 + std::min(0.0, a.A2i * gapMax);
        if (!(v2i > 0))
            cc.fail({"actuator.V2i0", "actuator.A2i"},
                    "inner chamber 2 volume V2i0 + A2i*(x2 - xp) must be > 0 over the reachable range; it is " +
                        fmtCalc(v2i) + " m^3");
    }

    // Clutch (MODEL.md §3).
    const ClutchParams& c = p.clutch;
    if (c.fcb_table.empty()) {
        // A regressive diaphragm may flatten but must not fold back, or the
        // piston position would not be a function of the pressure; sampled
        // densely, since the coefficient list may have any length.
        constexpr int N = 4000;
        double prev = p.clutchSpringForce(0.0);
        for (int k = 1; k <= N; ++k) {
            const double x = c.xc1_max * k / N;
            const double f = p.clutchSpringForce(x);
            if (!(f > prev))
                cc.fail({"clutch.fcb_coeffs", "clutch.xc1_max"},
                        "fcb(x) = c1*x + c2*x^2 + ... must be strictly increasing on [0, xc1_max]; it stops "
                        "increasing at x = " +
                            fmtCalc(x) + " m (fcb = " + fmtCalc(f) + " N)");
            prev = f;
        }
    } else {
        // A table is held constant outside its range: it must cover the whole
        // stroke, or the piston would float with no spring beyond its end.
        const Table1D& t = c.fcb_table;
        if (!(t.x().front() <= 0.0 && t.x().back() >= c.xc1_max))
            cc.fail({"clutch.fcb_table", "clutch.xc1_max"},
                    "diaphragm table xc1 -> fcb must span the piston stroke [0, xc1_max] = [0, " + fmtNum(c.xc1_max) +
                        "] m; it covers [" + fmtNum(t.x().front()) + ", " + fmtNum(t.x().back()) + "] m");
        if (!(t(0.0) >= 0.0))
            cc.fail({"clutch.fcb_table"},
                    "diaphragm force at the home position fcb(0) must be >= 0 (it would "
                    "pull the piston through its stop); it is " +
                        fmtCalc(t(0.0)) + " N");
    }
    {
        const double crEnd = p.clutchLeverRatio(c.xc1_max);
        if (!(crEnd > 0))
            cc.fail(
                {"clutch.cr1", "clutch.cr0", "clutch.xc1_max"},
                "lever ratio cr(x) = cr0*(1 + cr1*x) must stay > 0 on [0, xc1_max]; cr(xc1_max) = " + fmtCalc(crEnd));
    }

    // Solver.
    if (!(p.solver.min_step < p.solver.max_step))
        cc.fail({"solver.min_step", "solver.max_step"},
                "min_step = " + fmtNum(p.solver.min_step) +
                    " s must be less than max_step = " + fmtNum(p.solver.max_step) + " s");
}

/// Every per-key rule, then the cross-field rules.
void validateImpl(const Parameters& p, const std::string& file, const std::map<std::string, int>* lines) {
    for (const ParamInfo& info : Parameters::registry()) {
        if (auto viol = checkValue(info, p)) {
            int line = 0;
            if (lines) {
                auto it = lines->find(info.key);
                if (it != lines->end()) line = it->second;
            }
            throw InputError(file, line, info.key, viol->text);
        }
    }
    crossChecks(p, CrossCheck(file, lines));
}

/// The registry entry of a scalar key, for get() and setScalar().
const ParamInfo& scalarInfo(const std::string& key) {
    const ParamInfo* pi = Parameters::info(key);
    if (!pi) throw InputError("", 0, key, "unknown parameter" + detail::didYouMean(key, Parameters::keys()));
    if (pi->type != Ty::Scalar)
        throw InputError("", 0, key,
                         pi->type == Ty::Table    ? "is a table, not a number"
                         : pi->type == Ty::Vector ? "is a list, not a number"
                                                  : "is a name, not a number");
    return *pi;
}

}  // namespace

// ---------------------------------------------------------------------------
// ParamInfo
// ---------------------------------------------------------------------------

double ParamInfo::scalarOf(const Parameters& p) const { return amt::scalarOf(*this, p); }
const Table1D& ParamInfo::tableOf(const Parameters& p) const { return amt::tableOf(*this, p); }
const std::vector<double>& ParamInfo::vectorOf(const Parameters& p) const { return amt::vectorOf(*this, p); }
const std::string& ParamInfo::stringOf(const Parameters& p) const { return amt::stringOf(*this, p); }

std::optional<std::string> ParamInfo::checkScalar(double v) const { return amt::checkScalar(rule, v); }
std::optional<ParamViolation> ParamInfo::check(const Parameters& p) const { return checkValue(*this, p); }

// ---------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------

Parameters Parameters::defaults() { return Parameters{}; }

const std::vector<ParamInfo>& Parameters::registry() {
    static const std::vector<ParamInfo> r = buildRegistry();
    return r;
}

const ParamInfo* Parameters::info(const std::string& key) {
    static const std::map<std::string, const ParamInfo*> index = [] {
        std::map<std::string, const ParamInfo*> m;
        for (const ParamInfo& i : registry()) m.emplace(i.key, &i);
        return m;
    }();
    auto it = index.find(key);
    return it == index.end() ? nullptr : it->second;
}

const std::vector<std::string>& Parameters::keys() {
    static const std::vector<std::string> keys = [] {
        std::vector<std::string> k;
        for (const ParamInfo& i : registry()) k.push_back(i.key);
        return k;
    }();
    return keys;
}

const std::vector<std::string>& Parameters::sections() {
    static const std::vector<std::string> s = [] {
        std::vector<std::string> v;
        for (const ParamInfo& i : registry())
            if (v.empty() || v.back() != i.section()) v.push_back(i.section());
        return v;
    }();
    return s;
}

void Parameters::validate() const { validateImpl(*this, "", nullptr); }

void Parameters::validate(const std::string& origin, const std::map<std::string, int>& lines) const {
    validateImpl(*this, origin, &lines);
}

double Parameters::get(const std::string& key) const { return scalarOf(scalarInfo(key), *this); }

void Parameters::setScalar(const std::string& key, double value) {
    const ParamInfo& pi = scalarInfo(key);
    if (auto t = pi.checkScalar(value)) throw InputError("", 0, key, *t);
    pi.scalar(*this) = value;
}

std::pair<double, double> Parameters::fitRange(const std::string& key, double x0) {
    const ParamInfo* pi = info(key);
    if (!pi) throw InputError("--fit", 0, key, "unknown parameter" + detail::didYouMean(key, keys()));
    if (pi->type != Ty::Scalar)
        throw InputError("--fit", 0, key,
                         std::string(pi->type == Ty::Table    ? "is a table"
                                     : pi->type == Ty::Vector ? "is a list"
                                                              : "is a name") +
                             "; only scalar parameters can be fitted");
    const std::string sec = pi->section(), sym = pi->symbol();
    if (sec == "solver") throw InputError("--fit", 0, key, "is a solver setting, not a physical parameter");
    if (sec == "effects")
        throw InputError("--fit", 0, key, "is an effect parameter (MODEL.md §8); effects are fitted by diagnosis");
    if (sec == "gearbox" && sym.size() == 2 && sym[0] == 'r')
        throw InputError("--fit", 0, key, "is a gear ratio (exact tooth counts), not fittable");
    using R = ParamInfo::Rule;
    if (pi->rule == R::Fraction01) return {0.0, 1.0};
    if (pi->rule == R::FractionHalfOpen01) return {0.0, 0.999};
    if (x0 == 0)
        throw InputError("--fit", 0, key,
                         "starts at 0, which gives no relative fit range [x0/3, 3*x0]; start it elsewhere with --set");
    switch (pi->rule) {
        case R::Positive:
        case R::NonNegative: return {x0 / 3, 3 * x0};
        case R::AtLeastOne: return {std::max(1.0, x0 / 3), 3 * x0};
        case R::Negative: return {3 * x0, x0 / 3};
        case R::Finite: return {x0 - 2 * std::abs(x0), x0 + 2 * std::abs(x0)};
        default:
            throw InputError(
                "--fit", 0, key,
                std::string("has the rule '") + ParamInfo::ruleText(pi->rule) + "', which gives no fit range");
    }
}

double Parameters::gearRatio(int gear) const {
    switch (gear) {
        case 1: return gearbox.r1;
        case 2: return gearbox.r2;
        case 3: return gearbox.r3;
        case 4: return gearbox.r4;
        case 5: return gearbox.r5;
        case 6: return gearbox.r6;
        default: throw std::out_of_range("gearRatio: gear " + std::to_string(gear) + " is not in 1..6");
    }
}

double Parameters::clutchCapacity(double nc) const {
    if (!clutch.TcM_table.empty()) return clutch.TcM_table(nc);
    // A negative normal force would mean the plate pulls the disks: no capacity.
    return clutch.mu_c * clutch.ns * clutch.Rm * std::max(nc, 0.0);
}

double Parameters::clutchSpringForce(double xc1) const {
    if (!clutch.fcb_table.empty()) return clutch.fcb_table(xc1);
    // Horner on c1*x + c2*x^2 + ... = x*(c1 + x*(c2 + ...)).
    double acc = 0.0;
    for (auto it = clutch.fcb_coeffs.rbegin(); it != clutch.fcb_coeffs.rend(); ++it) acc = acc * xc1 + *it;
    return acc * xc1;
}

}  // namespace amt
