#include "model/Parameters.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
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
ParamInfo paramInfo(const char* key, const char* unit, Src src, Rl rule, const char* doc,
                    double& (*acc)(Parameters&)) {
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
#define AMT_ENTRY(sec, type, sym, def, unit, src, rule, doc)                   \
    r.push_back(paramInfo(#sec "." #sym, unit, Src::src, Rl::rule, doc,         \
                          [](Parameters& p) -> type& { return p.sec.sym; }));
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

const std::vector<std::string>& sectionNames() {
    static const std::vector<std::string> s{"drivetrain", "clutch",  "valve",   "pipeline", "oil",
                                            "actuator",   "gearbox", "effects", "solver"};
    return s;
}

const std::vector<std::string>& allKeys() {
    static const std::vector<std::string> keys = [] {
        std::vector<std::string> k;
        for (const ParamInfo& i : Parameters::registry()) k.push_back(i.key);
        return k;
    }();
    return keys;
}

const std::vector<std::string>& integratorNames() {
    static const std::vector<std::string> n{"cpodes", "rkmerson"};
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

/// A broken rule; `row` (0-based) locates it inside a table, -1 otherwise.
struct Violation {
    std::string text;
    int row = -1;
};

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

std::optional<Violation> checkValue(const ParamInfo& info, const Parameters& p) {
    switch (info.type) {
        case Ty::Scalar:
            if (auto t = checkScalar(info.rule, scalarOf(info, p))) return Violation{*t};
            return std::nullopt;
        case Ty::Table: {
            const Table1D& t = tableOf(info, p);
            for (std::size_t i = 0; i < t.size(); ++i) {
                if (info.rule == Rl::TableNonNegative && t.y()[i] < 0)
                    return Violation{fmt::format("row {}: value {} is negative; {}", i + 1, detail::fmtNum(t.y()[i]),
                                                 ParamInfo::ruleText(info.rule)),
                                     static_cast<int>(i)};
                if (info.rule == Rl::TableIncreasing && i > 0 && !(t.y()[i] > t.y()[i - 1]))
                    return Violation{fmt::format("row {}: value {} is not greater than the previous row's {}; {}",
                                                 i + 1, detail::fmtNum(t.y()[i]), detail::fmtNum(t.y()[i - 1]),
                                                 ParamInfo::ruleText(info.rule)),
                                     static_cast<int>(i)};
            }
            return std::nullopt;
        }
        case Ty::Vector: {
            const std::vector<double>& v = vectorOf(info, p);
            if (v.empty()) return Violation{ParamInfo::ruleText(info.rule)};
            for (std::size_t i = 0; i < v.size(); ++i)
                if (!std::isfinite(v[i]))
                    return Violation{fmt::format("element {} must be finite, got {}", i + 1, detail::fmtNum(v[i])),
                                     static_cast<int>(i)};
            return std::nullopt;
        }
        case Ty::String: {
            const std::string& s = stringOf(info, p);
            if (info.rule == Rl::Integrator) {
                const auto& names = integratorNames();
                if (std::find(names.begin(), names.end(), s) == names.end())
                    return Violation{"must be one of cpodes|rkmerson, got '" + s + "'" +
                                     detail::didYouMean(s, names)};
            }
            if (info.rule == Rl::StopLaw) {
                const std::vector<std::string> names{"rigid", "compliant"};
                if (std::find(names.begin(), names.end(), s) == names.end())
                    return Violation{"must be one of rigid|compliant, got '" + s + "'" + detail::didYouMean(s, names)};
            }
            return std::nullopt;
        }
    }
    return std::nullopt;
}

// ---------------------------------------------------------------------------
// Reading one value from YAML into the member its registry entry names
// ---------------------------------------------------------------------------

/// Line to report for a value: its own mark, or the key's line for null values
/// (yaml-cpp marks an empty value at the following line).
int valueLine(const YAML::Node& v, int keyLine) {
    if (!v.IsDefined() || v.IsNull()) return keyLine;
    const int l = detail::lineOf(v);
    return l > 0 ? l : keyLine;
}

void readValue(const ParamInfo& info, const YAML::Node& v, Parameters& target, const std::string& file,
               int keyLine) {
    const int line = valueLine(v, keyLine);
    const std::string& key = info.key;
    switch (info.type) {
        case Ty::Scalar: {
            const double x = detail::toNumber(v, file, line, key);
            if (auto t = checkScalar(info.rule, x)) throw InputError(file, line, key, *t);
            info.scalar(target) = x;
            return;
        }
        case Ty::Table: {
            if (!v.IsSequence())
                throw InputError(file, line, key,
                                 "expected a table [[x, y], ...] (or [] for none), got " + detail::describe(v));
            detail::Rows rows = detail::toRows(v, file, line, key, "x");
            Table1D t;
            if (!rows.x.empty()) {
                try {
                    t = Table1D(rows.x, rows.y);
                } catch (const std::invalid_argument& e) {  // toRows has checked already; defensive
                    throw InputError(file, line, key, e.what());
                }
            }
            Parameters probe;  // check the table's own rule with row lines
            info.table(probe) = t;
            if (auto viol = checkValue(info, probe)) {
                const int rl = viol->row >= 0 ? rows.lines[static_cast<std::size_t>(viol->row)] : line;
                throw InputError(file, rl, key, viol->text);
            }
            info.table(target) = std::move(t);
            return;
        }
        case Ty::Vector: {
            if (!v.IsSequence())
                throw InputError(file, line, key, "expected a list of numbers [a, b, ...], got " + detail::describe(v));
            std::vector<double> out;
            for (std::size_t i = 0; i < v.size(); ++i)
                out.push_back(detail::toNumber(v[i], file, line, key, fmt::format("element {}", i + 1)));
            Parameters probe;
            info.vector(probe) = out;
            if (auto viol = checkValue(info, probe)) throw InputError(file, line, key, viol->text);
            info.vector(target) = std::move(out);
            return;
        }
        case Ty::String: {
            if (!v.IsDefined() || !v.IsScalar())
                throw InputError(file, line, key, "expected a name, got " + detail::describe(v));
            Parameters probe;
            info.string(probe) = v.Scalar();
            if (auto viol = checkValue(info, probe)) throw InputError(file, line, key, viol->text);
            info.string(target) = v.Scalar();
            return;
        }
    }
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
        const Pt chain[] = {{"actuator.x1_min", a.x1_min}, {"actuator.xD1", a.xD1}, {"actuator.xS1", a.xS1},
                            {nullptr, 0.0},                {"actuator.xS2", a.xS2}, {"actuator.xD2", a.xD2},
                            {"actuator.x2_max", a.x2_max}};
        for (std::size_t i = 0; i + 1 < std::size(chain); ++i) {
            const Pt& lo = chain[i];
            const Pt& hi = chain[i + 1];
            if (lo.v < hi.v) continue;
            const std::string lo_s = lo.key ? std::string(lo.key) + " = " + fmtNum(lo.v) : "0";
            const std::string hi_s = hi.key ? std::string(hi.key) + " = " + fmtNum(hi.v) : "0";
            const std::string rule = "must satisfy x1_min < xD1 < xS1 < 0 < xS2 < xD2 < x2_max, but " + lo_s +
                                     " is not less than " + hi_s;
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
        cc.fail({"valve.ps", "valve.p0"}, "supply pressure ps = " + fmtNum(v.ps) +
                                              " Pa must exceed tank pressure p0 = " + fmtNum(v.p0) + " Pa");
    if (!(p.oil.p_vapour < v.p0))
        cc.fail({"oil.p_vapour", "valve.p0"}, "vapour pressure p_vapour = " + fmtNum(p.oil.p_vapour) +
                                                  " Pa must lie below tank pressure p0 = " + fmtNum(v.p0) + " Pa");
    {
        // Sensing chamber Vc0 - Ac0*xv over the spool stroke.
        const double xv = v.Ac0 > 0 ? v.xv_max : v.xv_min;
        const double vmin = v.Vc0 - v.Ac0 * xv;
        if (!(vmin > 0))
            cc.fail({"valve.Vc0", "valve.Ac0", "valve.xv_max", "valve.xv_min"},
                    "sensing chamber volume Vc0 - Ac0*xv must stay > 0 over [xv_min, xv_max]; it is " +
                        fmtCalc(vmin) + " m^3 at xv = " + fmtNum(xv));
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
                    "diaphragm table xc1 -> fcb must span the piston stroke [0, xc1_max] = [0, " +
                        fmtNum(c.xc1_max) + "] m; it covers [" + fmtNum(t.x().front()) + ", " +
                        fmtNum(t.x().back()) + "] m");
        if (!(t(0.0) >= 0.0))
            cc.fail({"clutch.fcb_table"}, "diaphragm force at the home position fcb(0) must be >= 0 (it would "
                                          "pull the piston through its stop); it is " +
                                              fmtCalc(t(0.0)) + " N");
    }
    {
        const double crEnd = p.clutchLeverRatio(c.xc1_max);
        if (!(crEnd > 0))
            cc.fail({"clutch.cr1", "clutch.cr0", "clutch.xc1_max"},
                    "lever ratio cr(x) = cr0*(1 + cr1*x) must stay > 0 on [0, xc1_max]; cr(xc1_max) = " +
                        fmtCalc(crEnd));
    }

    // Solver.
    if (!(p.solver.min_step < p.solver.max_step))
        cc.fail({"solver.min_step", "solver.max_step"}, "min_step = " + fmtNum(p.solver.min_step) +
                                                            " s must be less than max_step = " +
                                                            fmtNum(p.solver.max_step) + " s");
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

std::string unknownKeyHint(const std::string& section, const std::string& symbol) {
    // The exact symbol in another section is the strongest hint (right name,
    // wrong section); otherwise the closest symbol of this section.
    for (const ParamInfo& i : Parameters::registry())
        if (i.symbol() == symbol) return " (did you mean '" + i.key + "'?)";
    std::vector<std::string> same;
    for (const ParamInfo& i : Parameters::registry())
        if (i.section() == section) same.push_back(i.symbol());
    const std::string near = detail::closest(symbol, same);
    if (!near.empty()) return " (did you mean '" + section + "." + near + "'?)";
    return "";
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

std::string yamlString(const std::string& s) {
    const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char ch) {
        return std::isalnum(ch) || ch == '_' || ch == '-';
    });
    return plain ? s : nlohmann::json(s).dump();  // a JSON string is a valid YAML double-quoted scalar
}

std::string yamlValue(const ParamInfo& info, const Parameters& p) {
    using detail::fmtNum;
    switch (info.type) {
        case Ty::Scalar: return fmtNum(scalarOf(info, p));
        case Ty::Table: {
            const Table1D& t = tableOf(info, p);
            std::string s = "[";
            for (std::size_t i = 0; i < t.size(); ++i)
                s += (i ? ", [" : "[") + fmtNum(t.x()[i]) + ", " + fmtNum(t.y()[i]) + "]";
            return s + "]";
        }
        case Ty::Vector: {
            const std::vector<double>& v = vectorOf(info, p);
            std::string s = "[";
            for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmtNum(v[i]);
            return s + "]";
        }
        case Ty::String: return yamlString(stringOf(info, p));
    }
    return "";
}

}  // namespace

// ---------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------

Parameters Parameters::defaults() { return Parameters{}; }

Parameters Parameters::fromOptions(const std::string& file, const std::vector<std::string>& sets) {
    Parameters p = defaults();
    if (!file.empty()) p.loadFile(file);
    for (const std::string& a : sets) p.set(a);
    p.validate();
    return p;
}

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

void Parameters::loadFile(const std::string& path) {
    const std::string text = detail::readTextFile(path);
    loadString(text, path);
}

void Parameters::loadString(const std::string& text, const std::string& origin) {
    loadNode(detail::parseYaml(text, origin), origin);
}

void Parameters::loadNode(const YAML::Node& root, const std::string& origin, bool crossCheck) {
    Parameters copy = *this;  // transactional: *this changes only on success
    std::map<std::string, int> lines;
    if (root.IsDefined() && !root.IsNull()) {
        if (!root.IsMap())
            throw InputError(origin, detail::lineOf(root), "",
                             "expected a map of sections (drivetrain, clutch, valve, pipeline, oil, actuator, "
                             "gearbox, effects, solver), got " +
                                 detail::describe(root));
        std::set<std::string> seenSections;
        // Range-for copies each (key, value) pair: yaml-cpp's iterator->first
        // refers into a temporary proxy and must not be held by reference.
        for (const auto& kv : root) {
            const YAML::Node secNode = kv.first;
            const YAML::Node body = kv.second;
            const int secLine = detail::lineOf(secNode);
            if (!secNode.IsScalar())
                throw InputError(origin, secLine, "", "a section name must be a plain word, got " +
                                                          detail::describe(secNode));
            const std::string sec = secNode.Scalar();
            const auto& secs = sectionNames();
            if (std::find(secs.begin(), secs.end(), sec) == secs.end()) {
                std::string hint = detail::didYouMean(sec, secs);
                if (hint.empty() && info(sec))
                    hint = " (keys are nested by section: write '" + sec.substr(0, sec.find('.')) + ": {" +
                           sec.substr(sec.find('.') + 1) + ": ...}')";
                throw InputError(origin, secLine, sec, "unknown section" + hint);
            }
            if (!seenSections.insert(sec).second)
                throw InputError(origin, secLine, sec, "section given twice");
            if (!body.IsDefined() || body.IsNull()) continue;
            if (!body.IsMap())
                throw InputError(origin, valueLine(body, secLine), sec,
                                 "expected a map of " + sec + " parameters, got " + detail::describe(body));
            for (const auto& pv : body) {
                const YAML::Node keyNode = pv.first;
                const YAML::Node valNode = pv.second;
                const int keyLine = detail::lineOf(keyNode);
                if (!keyNode.IsScalar())
                    throw InputError(origin, keyLine, sec, "a parameter name must be a plain word, got " +
                                                               detail::describe(keyNode));
                const std::string sym = keyNode.Scalar();
                const std::string key = sec + "." + sym;
                const ParamInfo* pi = info(key);
                if (!pi) throw InputError(origin, keyLine, key, "unknown parameter" + unknownKeyHint(sec, sym));
                if (lines.count(key)) throw InputError(origin, keyLine, key, "parameter given twice");
                readValue(*pi, valNode, copy, origin, keyLine);
                lines[key] = keyLine;
            }
        }
    }
    if (crossCheck) validateImpl(copy, origin, &lines);
    *this = std::move(copy);
}

void Parameters::set(const std::string& assignment) {
    static const std::string origin = "--set";
    const auto eq = assignment.find('=');
    if (eq == std::string::npos)
        throw InputError(origin, 0, trim(assignment), "expected section.symbol=value, found no '='");
    const std::string key = trim(assignment.substr(0, eq));
    const std::string value = trim(assignment.substr(eq + 1));
    if (key.empty()) throw InputError(origin, 0, "", "missing key before '=' in '" + assignment + "'");
    const ParamInfo* pi = info(key);
    if (!pi) {
        std::string hint = detail::didYouMean(key, allKeys());
        if (hint.empty() && key.find('.') != std::string::npos)
            hint = unknownKeyHint(key.substr(0, key.find('.')), key.substr(key.find('.') + 1));
        if (hint.empty() && key.find('.') == std::string::npos) hint = " (keys are section.symbol, e.g. drivetrain.kcg)";
        throw InputError(origin, 0, key, "unknown parameter" + hint);
    }
    YAML::Node node;
    try {
        node = YAML::Load(value);
    } catch (const YAML::Exception& e) {
        throw InputError(origin, 0, key, "YAML syntax error in value '" + value + "': " + e.msg);
    }
    Parameters copy = *this;
    try {
        readValue(*pi, node, copy, origin, 0);
    } catch (const InputError& e) {
        throw InputError(origin, 0, e.key(), e.rule());  // a line inside one value means nothing
    }
    *this = std::move(copy);
}

void Parameters::validate() const { validateImpl(*this, "", nullptr); }

double Parameters::get(const std::string& key) const {
    const ParamInfo* pi = info(key);
    if (!pi) throw InputError("", 0, key, "unknown parameter" + detail::didYouMean(key, allKeys()));
    if (pi->type != Ty::Scalar)
        throw InputError("", 0, key, pi->type == Ty::Table    ? "is a table, not a number"
                                     : pi->type == Ty::Vector ? "is a list, not a number"
                                                              : "is a name, not a number");
    return scalarOf(*pi, *this);
}

std::pair<double, double> Parameters::fitRange(const std::string& key, double x0) {
    const ParamInfo* pi = info(key);
    if (!pi) throw InputError("--fit", 0, key, "unknown parameter" + detail::didYouMean(key, allKeys()));
    if (pi->type != Ty::Scalar)
        throw InputError("--fit", 0, key, std::string(pi->type == Ty::Table    ? "is a table"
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
        case R::NonNegative:
            return {x0 / 3, 3 * x0};
        case R::AtLeastOne:
            return {std::max(1.0, x0 / 3), 3 * x0};
        case R::Negative:
            return {3 * x0, x0 / 3};
        case R::Finite:
            return {x0 - 2 * std::abs(x0), x0 + 2 * std::abs(x0)};
        default:
            throw InputError("--fit", 0, key, std::string("has the rule '") + ParamInfo::ruleText(pi->rule) +
                                                  "', which gives no fit range");
    }
}

std::string Parameters::toYaml() const {
    std::ostringstream out;
    out << "# amtsim parameter set (MODEL.md). SI units, gauge pressures.\n"
           "# Each line: value  # [unit] paper|chosen|derived: meaning\n";
    std::string section;
    for (const ParamInfo& i : registry()) {
        if (i.section() != section) {
            section = i.section();
            out << section << ":\n";
        }
        std::string line = "  " + i.symbol() + ": " + yamlValue(i, *this);
        if (line.size() < 30) line.resize(30, ' ');
        out << line << "  # [" << i.unit << "] " << ParamInfo::sourceName(i.source) << ": " << i.doc << "\n";
    }
    return out.str();
}

nlohmann::json Parameters::toJson() const {
    nlohmann::json j = nlohmann::json::object();
    for (const ParamInfo& i : registry()) {
        nlohmann::json& slot = j[i.section()][i.symbol()];
        switch (i.type) {
            case Ty::Scalar: slot = scalarOf(i, *this); break;
            case Ty::Table: {
                slot = nlohmann::json::array();
                const Table1D& t = tableOf(i, *this);
                for (std::size_t k = 0; k < t.size(); ++k) slot.push_back({t.x()[k], t.y()[k]});
                break;
            }
            case Ty::Vector: slot = vectorOf(i, *this); break;
            case Ty::String: slot = stringOf(i, *this); break;
        }
    }
    return j;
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

// ---------------------------------------------------------------------------
// detail
// ---------------------------------------------------------------------------
namespace detail {

int lineOf(const YAML::Node& n) {
    if (!n.IsDefined()) return 0;
    const int l = n.Mark().line;
    return l >= 0 ? l + 1 : 0;  // yaml-cpp marks are 0-based, -1 when not parsed
}

YAML::Node parseYaml(const std::string& text, const std::string& origin) {
    try {
        return YAML::Load(text);
    } catch (const YAML::Exception& e) {
        const int line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
        throw InputError(origin, line, "", "YAML syntax error: " + e.msg);
    }
}

std::string readTextFile(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, "", "cannot open file: no such file");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "cannot read file: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "", "cannot open file: permission denied or unreadable");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "", "cannot read file: I/O error");
    return ss.str();
}

std::string describe(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
    if (n.IsMap()) return "a map";
    if (n.IsSequence()) return "a list";
    if (n.Tag() == "!") return "the string \"" + n.Scalar() + "\"";
    return "'" + n.Scalar() + "'";
}

double toNumber(const YAML::Node& n, const std::string& file, int line, const std::string& key,
                const std::string& what) {
    const int ln = (n.IsDefined() && !n.IsNull() && lineOf(n) > 0) ? lineOf(n) : line;
    const std::string pre = what.empty() ? "" : what + ": ";
    if (!n.IsDefined() || n.IsNull() || !n.IsScalar())
        throw InputError(file, ln, key, pre + "expected a number, got " + describe(n));
    const std::string& s = n.Scalar();
    if (n.Tag() == "!")  // quoted: the user wrote a string, even if it looks like a number
        throw InputError(file, ln, key, pre + "expected a number, got the quoted string \"" + s + "\"");
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower == ".nan" || lower == ".inf" || lower == "+.inf" || lower == "-.inf")
        throw InputError(file, ln, key, pre + "must be a finite number, got " + s);
    // from_chars: locale-independent and whole-string; YAML allows a leading '+'.
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (b != e && *b == '+') ++b;
    double v = 0.0;
    const auto res = std::from_chars(b, e, v, std::chars_format::general);
    if (b == e || res.ec == std::errc::invalid_argument || res.ptr != e)
        throw InputError(file, ln, key, pre + "expected a number, got " + describe(n));
    if (res.ec == std::errc::result_out_of_range || !std::isfinite(v))
        throw InputError(file, ln, key, pre + "must be a finite number, got " + s);
    return v;
}

Rows toRows(const YAML::Node& n, const std::string& file, int line, const std::string& key,
            const std::string& xName) {
    const int ln = (n.IsDefined() && !n.IsNull() && lineOf(n) > 0) ? lineOf(n) : line;
    if (!n.IsSequence())
        throw InputError(file, ln, key, "expected a table [[" + xName + ", value], ...], got " + describe(n));
    Rows r;
    for (std::size_t i = 0; i < n.size(); ++i) {
        const YAML::Node row = n[i];
        const int rl = lineOf(row) > 0 ? lineOf(row) : ln;
        const std::string rowName = fmt::format("row {}", i + 1);
        if (!row.IsSequence() || row.size() != 2)
            throw InputError(file, rl, key,
                             rowName + ": expected a pair [" + xName + ", value], got " +
                                 (row.IsSequence() ? fmt::format("a list of {} items", row.size()) : describe(row)));
        const double x = toNumber(row[0], file, rl, key, rowName);
        const double y = toNumber(row[1], file, rl, key, rowName);
        if (!r.x.empty() && !(x > r.x.back()))
            throw InputError(file, rl, key,
                             rowName + ": " + xName + " = " + fmtNum(x) + " is not greater than the previous row's " +
                                 fmtNum(r.x.back()) + " (" + xName + " must be strictly increasing)");
        r.x.push_back(x);
        r.y.push_back(y);
        r.lines.push_back(rl);
    }
    return r;
}

int editDistance(const std::string& a, const std::string& b) {
    // Optimal string alignment: Levenshtein plus adjacent transposition, the
    // commonest typo (kgc for kcg).
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::string closest(const std::string& s, const std::vector<std::string>& candidates, int maxDist) {
    std::string best;
    int bestD = maxDist + 1;
    for (const std::string& c : candidates) {
        const int d = editDistance(s, c);
        if (d < bestD) {
            bestD = d;
            best = c;
        }
    }
    return best;
}

std::string didYouMean(const std::string& s, const std::vector<std::string>& candidates) {
    const std::string c = closest(s, candidates);
    return c.empty() ? "" : " (did you mean '" + c + "'?)";
}

std::string fmtNum(double v) { return fmt::format("{}", v); }

}  // namespace detail

}  // namespace amt
