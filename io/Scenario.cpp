#include "io/Scenario.h"

#include "io/ParameterFile.h"
#include "io/YamlSupport.h"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <tuple>

namespace amt {

namespace {

using detail::describe;
using detail::fmtNum;
using detail::lineOf;

/// A key/value pair of a YAML map together with the key's line.
struct Entry {
    YAML::Node value;
    int line = 0;
};

/** The independent errors of one scenario file, in the order they are found: each
    section is read on its own, so one bad key does not hide the next (the first stays
    the error a reader stopping at the first would report). */
struct Errors {
    std::vector<InputError> found;
    /** Runs f; an InputError is recorded. @return false if f threw one */
    template <class F>
    bool attempt(F&& f) {
        try {
            f();
            return true;
        } catch (const InputError& e) {
            found.push_back(e);
            return false;
        }
    }
    /// The first error with the others as further(); nothing if none.
    void throwIfAny() const {
        if (found.empty()) return;
        InputError first = found.front();
        throw first.withFurther(std::vector<InputError>(found.begin() + 1, found.end()));
    }
};

/** Collect a map's entries, rejecting unknown and repeated keys (recorded in `errors`,
    when given, and left out; else thrown).
    @param where  dotted prefix for error keys ("" at top level, "initial", ...) */
std::map<std::string, Entry> entries(const YAML::Node& map, const std::vector<std::string>& allowed,
                                     const std::string& file, const std::string& where, const std::string& what,
                                     Errors* errors = nullptr) {
    std::map<std::string, Entry> out;
    // Copy each pair: yaml-cpp's iterator->first lives in a temporary proxy.
    for (const auto& kv : map) {
        const YAML::Node keyNode = kv.first;
        auto check = [&] {
            const int line = lineOf(keyNode);
            if (!keyNode.IsScalar())
                throw InputError(file, line, where, "a key must be a plain word, got " + describe(keyNode));
            const std::string k = keyNode.Scalar();
            const std::string full = where.empty() ? k : where + "." + k;
            if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
                std::string list;
                for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
                throw InputError(file, line, full,
                                 "unknown " + what + detail::didYouMean(k, allowed) + "; known: " + list);
            }
            if (out.count(k)) throw InputError(file, line, full, "given twice");
            out[k] = Entry{kv.second, line};
        };
        if (errors)
            errors->attempt(check);
        else
            check();
    }
    return out;
}

/// Line for a value: its own mark, or its key's line when it is null.
int valueLine(const Entry& e) {
    if (!e.value.IsDefined() || e.value.IsNull()) return e.line;
    const int l = lineOf(e.value);
    return l > 0 ? l : e.line;
}

std::string toText(const Entry& e, const std::string& file, const std::string& key) {
    if (!e.value.IsDefined() || e.value.IsNull()) return "";
    if (!e.value.IsScalar()) throw InputError(file, valueLine(e), key, "expected text, got " + describe(e.value));
    return e.value.Scalar();
}

double positive(const Entry& e, const std::string& file, const std::string& key, const std::string& unit) {
    const double v = detail::toNumber(e.value, file, valueLine(e), key);
    if (!(v > 0)) throw InputError(file, valueLine(e), key, "must be > 0 " + unit + ", got " + fmtNum(v));
    return v;
}

bool toBool(const Entry& e, const std::string& file, const std::string& key) {
    bool b = true;
    if (!e.value.IsDefined() || !e.value.IsScalar() || e.value.Tag() == "!" || !YAML::convert<bool>::decode(e.value, b))
        throw InputError(file, valueLine(e), key, "expected true or false, got " + describe(e.value));
    return b;
}

/// An integer gear 0..6 from an already parsed number.
int gearOf(double v, const std::string& file, int line, const std::string& key, const std::string& pre) {
    if (!(v == std::floor(v)) || v < 0 || v > 6)
        throw InputError(file, line, key, pre + "gear must be an integer 0..6 (0 = neutral), got " + fmtNum(v));
    return static_cast<int>(v);
}

void parseInitial(const Entry& e, const std::string& file, Scenario& s) {
    const YAML::Node& n = e.value;
    if (!n.IsDefined() || n.IsNull())
        throw InputError(file, e.line, "initial",
                         "expected a map {engine_speed_rpm | omega_e, gear, clutch}, got nothing");
    if (!n.IsMap()) throw InputError(file, valueLine(e), "initial", "expected a map, got " + describe(n));
    // The engine's speed (the clutch dyno's: its input flywheel's) as rpm or rad/s, exactly one.
    auto parseEngineSpeed = [&](const auto& m) {
        const bool rpm = m.count("engine_speed_rpm") != 0;
        const bool rad = m.count("omega_e") != 0;
        if (rpm && rad)
            throw InputError(file, std::max(m.at("engine_speed_rpm").line, m.at("omega_e").line), "initial.omega_e",
                             "give exactly one of engine_speed_rpm (rpm) and omega_e (rad/s), not both");
        if (!rpm && !rad)
            throw InputError(file, e.line, "initial.engine_speed_rpm",
                             "missing: give exactly one of engine_speed_rpm (rpm) and omega_e (rad/s)");
        const std::string key = rpm ? "initial.engine_speed_rpm" : "initial.omega_e";
        const Entry& se = m.at(rpm ? "engine_speed_rpm" : "omega_e");
        const double v = detail::toNumber(se.value, file, valueLine(se), key);
        if (v < 0) throw InputError(file, valueLine(se), key, "engine speed must be >= 0, got " + fmtNum(v));
        constexpr double kPi = 3.14159265358979323846;
        s.omegaE0 = rpm ? v * kPi / 30.0 : v;  // rpm -> rad/s
    };
    if (s.rig == RigKind::ClutchDyno) {  // the input flywheel's speed; the output starts at rest
        parseEngineSpeed(entries(n, {"engine_speed_rpm", "omega_e"}, file, "initial",
                                 "initial-state key of the clutch dyno (the input flywheel's speed)"));
        return;
    }
    if (s.rig) {  // a bench: only the gear actuator's starting stop
        const auto m = entries(n, {"gear"}, file, "initial",
                               std::string("initial-state key of a bench (model: ") + s.modelName() + ")");
        if (m.count("gear"))
            s.gear0 = gearOf(detail::toNumber(m.at("gear").value, file, valueLine(m.at("gear")), "initial.gear"), file,
                             valueLine(m.at("gear")), "initial.gear", "");
        return;
    }
    static const std::vector<std::string> allowed{"engine_speed_rpm", "omega_e", "omega_w", "gear", "clutch", "steady"};
    const auto m = entries(n, allowed, file, "initial", "initial-state key");

    parseEngineSpeed(m);

    if (!m.count("gear"))
        throw InputError(file, e.line, "initial.gear", "missing: the initial gear 0..6 (0 = neutral)");
    {
        const Entry& ge = m.at("gear");
        const double v = detail::toNumber(ge.value, file, valueLine(ge), "initial.gear");
        s.gear0 = gearOf(v, file, valueLine(ge), "initial.gear", "");
    }

    if (!m.count("clutch"))
        throw InputError(file, e.line, "initial.clutch", "missing: the initial clutch state locked | slipping | open");
    {
        const Entry& ce = m.at("clutch");
        static const std::vector<std::string> states{"locked", "slipping", "open"};
        if (!ce.value.IsDefined() || !ce.value.IsScalar())
            throw InputError(file, valueLine(ce), "initial.clutch",
                             "expected locked | slipping | open, got " + describe(ce.value));
        const std::string st = ce.value.Scalar();
        if (std::find(states.begin(), states.end(), st) == states.end())
            throw InputError(file, valueLine(ce), "initial.clutch",
                             "unknown clutch state '" + st + "'" + detail::didYouMean(st, states) +
                                 "; expected locked | slipping | open");
        s.clutch0 = st;
    }

    if (m.count("omega_w")) {
        const Entry& we = m.at("omega_w");
        const double v = detail::toNumber(we.value, file, valueLine(we), "initial.omega_w");
        if (v < 0)
            throw InputError(file, valueLine(we), "initial.omega_w",
                             "vehicle speed must be >= 0 rad/s, got " + fmtNum(v));
        // Locked clutch and an engaged gear tie every speed to ωe (MODEL.md §1).
        if (s.clutch0 == "locked" && s.gear0 != 0)
            throw InputError(file, valueLine(we), "initial.omega_w",
                             "with the clutch locked and a gear engaged omega_w = omega_e/r_gear is implied; "
                             "give omega_w only for a slipping or open clutch or in neutral");
        s.omegaW0 = v;
    }

    if (m.count("steady")) s.steady = toBool(m.at("steady"), file, "initial.steady");
}

/// One input: a number (constant) or [[t, value], ...] with t >= 0 strictly increasing.
Table1D parseInput(const std::string& name, const Entry& e, const std::string& file) {
    const std::string key = "inputs." + name;
    const bool nonNegative = (name == "T_cM" || name == "n_c");                // a capacity / normal force
    const bool pressure = (name == "p_cp" || name == "p_1" || name == "p_2");  // gauge pressure, above vacuum
    const int line = valueLine(e);
    if (e.value.IsDefined() && e.value.IsScalar()) {
        const double v = detail::toNumber(e.value, file, line, key);
        if (nonNegative && v < 0) throw InputError(file, line, key, "must be >= 0, got " + fmtNum(v));
        if (pressure && !(v > -101325))
            throw InputError(file, line, key, "gauge pressure must be > -101325 Pa (above vacuum), got " + fmtNum(v));
        return Table1D::constant(v);
    }
    if (!e.value.IsDefined() || !e.value.IsSequence())
        throw InputError(file, line, key,
                         "expected a number or a time table [[t, value], ...], got " + describe(e.value));
    const detail::Rows r = detail::toRows(e.value, file, line, key, "t");
    if (r.x.empty()) throw InputError(file, line, key, "time table is empty: give at least one row [t, value]");
    for (std::size_t i = 0; i < r.x.size(); ++i) {
        if (r.x[i] < 0)
            throw InputError(file, r.lines[i], key,
                             fmt::format("row {}: time t = {} must be >= 0 s", i + 1, fmtNum(r.x[i])));
        if (nonNegative && r.y[i] < 0)
            throw InputError(file, r.lines[i], key,
                             fmt::format("row {}: value {} must be >= 0", i + 1, fmtNum(r.y[i])));
        if (pressure && !(r.y[i] > -101325))
            throw InputError(
                file, r.lines[i], key,
                fmt::format("row {}: gauge pressure {} Pa must be > -101325 Pa (above vacuum)", i + 1, fmtNum(r.y[i])));
    }
    return Table1D(r.x, r.y);
}

/// A string scalar (a name or a state), non-empty.
std::string word(const YAML::Node& n, const std::string& file, int line, const std::string& key) {
    if (!n.IsDefined() || n.IsNull() || !n.IsScalar() || n.Scalar().empty())
        throw InputError(file, n.IsDefined() && lineOf(n) > 0 ? lineOf(n) : line, key,
                         "expected a name, got " + describe(n));
    return n.Scalar();
}

/// [t0, t1] with 0 <= t0 <= t1 <= duration.
std::pair<double, double> timeWindow(const Entry& e, const std::string& file, const std::string& key, double duration) {
    const int line = valueLine(e);
    if (!e.value.IsDefined() || !e.value.IsSequence() || e.value.size() != 2)
        throw InputError(file, line, key, "expected a time window [t0, t1] in s, got " + describe(e.value));
    const double t0 = detail::toNumber(e.value[0], file, line, key, "t0");
    const double t1 = detail::toNumber(e.value[1], file, line, key, "t1");
    if (!(0 <= t0 && t0 <= t1 && t1 <= duration))
        throw InputError(file, line, key,
                         fmt::format("window [{}, {}] s must satisfy 0 <= t0 <= t1 <= duration = {} s", fmtNum(t0),
                                     fmtNum(t1), fmtNum(duration)));
    return {t0, t1};
}

/// {subsystem, from?, to?} of an event or count check.
void eventPattern(const Entry& e, const std::string& file, const std::string& key, ScenarioCheck& c) {
    if (!e.value.IsDefined() || !e.value.IsMap())
        throw InputError(file, valueLine(e), key, "expected a map {subsystem, from, to}, got " + describe(e.value));
    const auto m = entries(e.value, {"subsystem", "from", "to"}, file, key, "event key");
    if (!m.count("subsystem"))
        throw InputError(file, valueLine(e), key + ".subsystem",
                         "missing: the event subsystem (clutch, gearbox or contact:<name>)");
    c.subsystem = word(m.at("subsystem").value, file, valueLine(m.at("subsystem")), key + ".subsystem");
    if (m.count("from")) c.from = word(m.at("from").value, file, valueLine(m.at("from")), key + ".from");
    if (m.count("to")) c.to = word(m.at("to").value, file, valueLine(m.at("to")), key + ".to");
}

/// A quantity: a signal name, or {a, b, factor} for a − factor·b.
void quantity(const Entry& e, const std::string& file, const std::string& key, bool needsB, ScenarioCheck& c) {
    if (!needsB && e.value.IsDefined() && e.value.IsScalar()) {
        c.a = word(e.value, file, valueLine(e), key);
        return;
    }
    if (!e.value.IsDefined() || !e.value.IsMap())
        throw InputError(
            file, valueLine(e), key,
            std::string(needsB ? "expected a map {a, b, factor}" : "expected a signal name or {a, b, factor}") +
                ", got " + describe(e.value));
    const auto m = entries(e.value, {"a", "b", "factor"}, file, key, "quantity key");
    for (const char* k : {"a", "b"})
        if (!m.count(k) && (needsB || std::string(k) == "a"))
            throw InputError(file, valueLine(e), key + "." + k, "missing: a signal name (MODEL.md §9)");
    c.a = word(m.at("a").value, file, valueLine(m.at("a")), key + ".a");
    if (m.count("b")) c.b = word(m.at("b").value, file, valueLine(m.at("b")), key + ".b");
    if (m.count("factor")) {
        const Entry& f = m.at("factor");
        if (c.b.empty()) throw InputError(file, valueLine(f), key + ".factor", "a factor needs a signal b to multiply");
        const std::string k = f.value.IsDefined() && f.value.IsScalar() ? f.value.Scalar() : "";
        if (!k.empty() && std::isalpha(static_cast<unsigned char>(k[0]))) {  // a parameter key, e.g. gearbox.r2
            const ParamInfo* pi = Parameters::info(k);
            std::vector<std::string> known;
            for (const ParamInfo& q : Parameters::registry())
                if (q.type == ParamInfo::Type::Scalar) known.push_back(q.key);
            if (!pi || pi->type != ParamInfo::Type::Scalar)
                throw InputError(file, valueLine(f), key + ".factor",
                                 (pi ? "parameter '" + k + "' is not a number" : "unknown parameter key '" + k + "'") +
                                     detail::didYouMean(k, known) + "; give a number or a scalar parameter key");
            c.factorKey = k;
        } else {
            c.factor = detail::toNumber(f.value, file, valueLine(f), key + ".factor");
        }
    }
}

/// range: [lo, hi], or below: / above:.
void bounds(const std::map<std::string, Entry>& m, const std::string& file, const std::string& key, int line,
            ScenarioCheck& c) {
    const bool range = m.count("range"), below = m.count("below"), above = m.count("above");
    if (!range && !below && !above)
        throw InputError(file, line, key + ".range",
                         "missing: the accepted values, range: [lo, hi] or below: / above:");
    if (range && (below || above))
        throw InputError(file, m.at(below ? "below" : "above").line, key + (below ? ".below" : ".above"),
                         "give either range or below/above, not both");
    if (range) {
        const Entry& r = m.at("range");
        const int l = valueLine(r);
        if (!r.value.IsDefined() || !r.value.IsSequence() || r.value.size() != 2)
            throw InputError(file, l, key + ".range", "expected [lo, hi], got " + describe(r.value));
        c.lo = detail::toNumber(r.value[0], file, l, key + ".range", "lo");
        c.hi = detail::toNumber(r.value[1], file, l, key + ".range", "hi");
        if (!(c.lo <= c.hi))
            throw InputError(file, l, key + ".range", "lo = " + fmtNum(c.lo) + " must not exceed hi = " + fmtNum(c.hi));
    }
    if (below) c.hi = detail::toNumber(m.at("below").value, file, valueLine(m.at("below")), key + ".below");
    if (above) c.lo = detail::toNumber(m.at("above").value, file, valueLine(m.at("above")), key + ".above");
    if (below && above && !(c.lo <= c.hi))
        throw InputError(file, m.at("below").line, key + ".below",
                         "above = " + fmtNum(c.lo) + " must not exceed below = " + fmtNum(c.hi));
}

ScenarioCheck parseCheck(const YAML::Node& n, int index, const std::string& file, double duration) {
    ScenarioCheck c;
    c.key = fmt::format("checks[{}]", index);
    c.line = lineOf(n);
    const std::string& key = c.key;
    if (!n.IsMap()) throw InputError(file, c.line, key, "expected a map with one check kind, got " + describe(n));
    static const std::vector<std::string> kinds = [] {
        std::vector<std::string> k;
        for (int i = 0; i <= int(ScenarioCheck::Kind::Final); ++i)
            k.push_back(ScenarioCheck::kindName(ScenarioCheck::Kind(i)));
        return k;
    }();
    static const std::vector<std::string> allowed{"name",       "event",       "count",   "value",  "max", "min",
                                                  "difference", "oscillation", "final",   "window", "at",  "range",
                                                  "below",      "above",       "measure", "equals"};
    const auto m = entries(n, allowed, file, key, "check key");
    std::string kind;
    for (const std::string& k : kinds)
        if (m.count(k)) {
            if (!kind.empty())
                throw InputError(file, m.at(k).line, key + "." + k,
                                 "one kind per check, got both " + kind + " and " + k);
            kind = k;
        }
    if (kind.empty())
        throw InputError(file, c.line, key,
                         "missing: the check kind, one of event, count, value, max, min, "
                         "difference, oscillation, final");
    c.kind = ScenarioCheck::Kind(std::find(kinds.begin(), kinds.end(), kind) - kinds.begin());
    c.name = m.count("name") ? toText(m.at("name"), file, key + ".name") : "";
    if (c.name.empty()) c.name = fmt::format("{} {}", kind, index);

    // Keys each kind needs and accepts besides name and the kind itself.
    using K = ScenarioCheck::Kind;
    std::vector<std::string> needs, takes;
    switch (c.kind) {
        case K::Event: needs = {"window"}; break;
        case K::Count: takes = {"range", "below", "above"}; break;
        case K::Value:
            needs = {"at"};
            takes = {"range", "below", "above"};
            break;
        case K::Max:
        case K::Min:
            needs = {"window"};
            takes = {"range", "below", "above"};
            break;
        case K::Difference:
            needs = {"below"};
            takes = {"at", "window"};
            break;
        case K::Oscillation:
            needs = {"window", "measure"};
            takes = {"range", "below", "above"};
            break;
        case K::Final: needs = {"equals"}; break;
    }
    for (const auto& [k, e] : m) {
        if (k == "name" || k == kind) continue;
        if (std::find(needs.begin(), needs.end(), k) == needs.end() &&
            std::find(takes.begin(), takes.end(), k) == takes.end())
            throw InputError(file, e.line, key + "." + k, "does not apply to a check of kind " + kind);
    }
    for (const std::string& k : needs)
        if (!m.count(k)) throw InputError(file, c.line, key + "." + k, "missing: a " + kind + " check needs " + k);

    const Entry& body = m.at(kind);
    const std::string bodyKey = key + "." + kind;
    switch (c.kind) {
        case K::Event:
        case K::Count: eventPattern(body, file, bodyKey, c); break;
        case K::Final: {
            c.a = word(body.value, file, valueLine(body), bodyKey);
            if (c.a != "gear_state" && c.a != "clutch_state")
                throw InputError(
                    file, valueLine(body), bodyKey,
                    "a final check compares a discrete signal: gear_state or clutch_state, got '" + c.a + "'");
            c.equals = word(m.at("equals").value, file, valueLine(m.at("equals")), key + ".equals");
            break;
        }
        default: quantity(body, file, bodyKey, c.kind == K::Difference, c); break;
    }
    if (m.count("window")) std::tie(c.t0, c.t1) = timeWindow(m.at("window"), file, key + ".window", duration);
    if (m.count("at")) {
        const Entry& e = m.at("at");
        const double t = detail::toNumber(e.value, file, valueLine(e), key + ".at");
        if (!(0 <= t && t <= duration))
            throw InputError(file, valueLine(e), key + ".at",
                             "time " + fmtNum(t) + " s must lie in [0, duration = " + fmtNum(duration) + "] s");
        c.at = t;
    }
    if (c.kind == K::Difference && m.count("at") == m.count("window"))
        throw InputError(file, c.line, key + ".at", "a difference check needs exactly one of at (a time) and window");
    if (c.kind == K::Event) {
        c.lo = c.t0;
        c.hi = c.t1;
    } else if (c.kind == K::Difference) {
        c.hi = detail::toNumber(m.at("below").value, file, valueLine(m.at("below")), key + ".below");
        if (!(c.hi > 0)) throw InputError(file, valueLine(m.at("below")), key + ".below", "bound must be > 0");
    } else if (c.kind != K::Final) {
        bounds(m, file, key, c.line, c);
    }
    if (c.kind == K::Oscillation) {
        static const std::vector<std::string> measures{"frequency", "damping", "amplitude"};
        c.measure = word(m.at("measure").value, file, valueLine(m.at("measure")), key + ".measure");
        if (std::find(measures.begin(), measures.end(), c.measure) == measures.end())
            throw InputError(file, valueLine(m.at("measure")), key + ".measure",
                             "unknown measure '" + c.measure + "'" + detail::didYouMean(c.measure, measures) +
                                 "; expected frequency, damping or amplitude");
    }
    return c;
}

/** initial and inputs, read by the rules of the scenario's model (s.rig); each input on its own. */
void parseModelSections(const std::map<std::string, Entry>& m, const std::string& file, Scenario& s, Errors& errors) {
    // A bench (a rig of rigs/RigRegistry.h) has no shafts: initial is optional; the clutch dyno
    // needs its input flywheel's speed.
    errors.attempt([&] {
        if (!m.count("initial") && !s.rig)
            throw InputError(file, 0, "initial",
                             "missing: the initial state {engine_speed_rpm | omega_e, gear, clutch}");
        if (!m.count("initial") && s.rig == RigKind::ClutchDyno)  // else the input flywheel would start at rest
            throw InputError(file, 0, "initial", "missing: the clutch dyno's input speed {engine_speed_rpm | omega_e}");
        if (m.count("initial")) parseInitial(m.at("initial"), file, s);
    });

    if (!m.count("inputs")) return;
    const Entry& ie = m.at("inputs");
    if (!ie.value.IsDefined() || ie.value.IsNull()) return;
    if (!ie.value.IsMap()) {
        errors.found.emplace_back(file, valueLine(ie), "inputs",
                                  "expected a map of input tables, got " + describe(ie.value));
        return;
    }
    const auto im = entries(ie.value, Scenario::knownInputs(), file, "inputs", "input", &errors);
    if (im.count("T_cM") && im.count("n_c"))
        errors.found.emplace_back(file, std::max(im.at("T_cM").line, im.at("n_c").line),
                                  im.at("T_cM").line > im.at("n_c").line ? "inputs.T_cM" : "inputs.n_c",
                                  "give the clutch as either T_cM (capacity) or n_c (normal force), not both");
    for (const auto& [name, entry] : im)
        errors.attempt([&, &name = name, &entry = entry] {
            // The supply pressures drive only the actuator-mechanics bench; elsewhere the
            // chamber pressures are the model's own.
            const bool supply = name == "p_1" || name == "p_2";
            const char* mechanics = rigInfo(RigKind::GearActuatorMechanics).name;
            if (supply != (s.rig == RigKind::GearActuatorMechanics))
                throw InputError(
                    file, entry.line, "inputs." + name,
                    supply ? fmt::format("a supply pressure drives model: {} only, not {}", mechanics, s.modelName())
                           : fmt::format("model: {} is driven by the supply pressures p_1 and p_2 only", mechanics));
            s.inputs[name] = parseInput(name, entry, file);
        });
}

/** controller.sensors: {delay (s, >= 0), quantise (bool), noise_seed (an integer >= 0: noise on)}. */
ControllerSensors parseControllerSensors(const Entry& e, const std::string& file) {
    if (!e.value.IsMap())
        throw InputError(file, valueLine(e), "controller.sensors",
                         "expected a map {delay, quantise, noise_seed}, got " + describe(e.value));
    const auto m = entries(e.value, {"delay", "quantise", "noise_seed"}, file, "controller.sensors", "sensors key");
    ControllerSensors c;
    if (m.count("delay")) {
        const Entry& d = m.at("delay");
        c.delay = detail::toNumber(d.value, file, valueLine(d), "controller.sensors.delay");
        if (!(c.delay >= 0) || !std::isfinite(c.delay))
            throw InputError(file, valueLine(d), "controller.sensors.delay", "must be >= 0 s, got " + fmtNum(c.delay));
    }
    if (m.count("quantise")) c.quantise = toBool(m.at("quantise"), file, "controller.sensors.quantise");
    if (m.count("noise_seed")) {
        const Entry& n = m.at("noise_seed");
        const double v = detail::toNumber(n.value, file, valueLine(n), "controller.sensors.noise_seed");
        if (!(v >= 0 && v == std::floor(v) && v < 9007199254740992.0))
            throw InputError(file, valueLine(n), "controller.sensors.noise_seed",
                             "must be an integer >= 0, got " + fmtNum(v));
        c.noise = true;
        c.seed = std::uint64_t(v);
    }
    return c;
}

/** The `controller:` block (see Scenario.h): types, numbers and lines here;
each controller's own parameter rules where it is made (control/). */
ControllerSpec parseController(const Entry& e, const std::string& file, double duration) {
    ControllerSpec c;
    c.origin = file;
    c.line = e.line;
    if (!e.value.IsMap())
        throw InputError(
            file, valueLine(e), "controller",
            "expected a map {type | plugin, period, shifts, parameters, sensors}, got " + describe(e.value));
    const auto m = entries(e.value, {"type", "plugin", "period", "shifts", "parameters", "sensors"}, file, "controller",
                           "controller key");
    if (m.count("plugin")) {
        const Entry& pe = m.at("plugin");
        c.pluginLine = valueLine(pe);
        const std::string path = toText(pe, file, "controller.plugin");
        if (path.empty())
            throw InputError(file, c.pluginLine, "controller.plugin", "expected the path of a shared library");
        std::filesystem::path full(path);
        if (full.is_relative()) full = std::filesystem::path(file).parent_path() / full;
        std::error_code ec;  // a path the system refuses (too long, no access) is no file either
        if (!std::filesystem::is_regular_file(full, ec))
            throw InputError(file, c.pluginLine, "controller.plugin", "no such file: " + full.string());
        c.plugin = full.string();
        c.type = "plugin";
    }
    if (m.count("type")) {
        const Entry& te = m.at("type");
        c.typeLine = valueLine(te);
        const std::string type = toText(te, file, "controller.type");
        const auto& known = controllerTypes();
        if (std::find(known.begin(), known.end(), type) == known.end()) {
            std::string list;
            for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
            throw InputError(
                file, c.typeLine, "controller.type",
                "unknown controller type '" + type + "'" + detail::didYouMean(type, known) + "; known: " + list);
        }
        if (type == "plugin" && c.plugin.empty())
            throw InputError(file, c.typeLine, "controller.plugin", "missing: type plugin needs the library's path");
        if (type != "plugin" && !c.plugin.empty())
            throw InputError(file, c.pluginLine, "controller.plugin", "a plugin is type plugin, not " + type);
        c.type = type;
    }
    if (c.type.empty()) throw InputError(file, e.line, "controller.type", "missing: give type (amt_shift) or plugin");
    if (m.count("period")) c.period = positive(m.at("period"), file, "controller.period", "s");
    if (m.count("sensors")) c.sensors = parseControllerSensors(m.at("sensors"), file);
    if (m.count("parameters")) {
        const Entry& pe = m.at("parameters");
        if (!pe.value.IsMap())
            throw InputError(file, valueLine(pe), "controller.parameters",
                             "expected a map of numbers, got " + describe(pe.value));
        for (const auto& kv : pe.value) {
            const YAML::Node keyNode = kv.first;
            if (!keyNode.IsScalar())
                throw InputError(file, lineOf(keyNode), "controller.parameters",
                                 "a key must be a plain word, got " + describe(keyNode));
            const std::string key = "controller.parameters." + keyNode.Scalar();
            const int line = lineOf(keyNode);
            for (const ControllerSetting& other : c.parameters)
                if (other.key == keyNode.Scalar()) throw InputError(file, line, key, "given twice");
            c.parameters.push_back({keyNode.Scalar(), detail::toNumber(kv.second, file, line, key), line});
        }
    }
    if (m.count("shifts")) {
        const Entry& se = m.at("shifts");
        const detail::Rows r = detail::toRows(se.value, file, valueLine(se), "controller.shifts", "t");
        for (std::size_t i = 0; i < r.x.size(); ++i) {
            const std::string pre = fmt::format("row {}: ", i + 1);
            if (r.x[i] < 0 || r.x[i] > duration)
                throw InputError(file, r.lines[i], "controller.shifts",
                                 pre + "time t = " + fmtNum(r.x[i]) + " s must lie in [0, duration]");
            c.shifts.push_back({r.x[i], gearOf(r.y[i], file, r.lines[i], "controller.shifts", pre), r.lines[i]});
        }
    }
    return c;
}

Scenario parse(const YAML::Node& root, const std::string& file) {
    Scenario s;
    s.origin = file;
    if (!root.IsDefined() || root.IsNull())
        throw InputError(file, 0, "", "scenario is empty: it needs at least duration and initial");
    if (!root.IsMap())
        throw InputError(file, lineOf(root), "", "expected a map of scenario keys, got " + describe(root));

    static const std::vector<std::string> allowed{"name",    "description", "duration",      "output_dt",
                                                  "initial", "inputs",      "gear_schedule", "parameters",
                                                  "checks",  "model",       "controller"};
    Errors errors;
    const auto m = entries(root, allowed, file, "", "scenario key", &errors);

    // initial and inputs are read by the model's rules: skipped when the model is unknown.
    const bool modelKnown = errors.attempt([&] {
        if (!m.count("model")) return;
        const std::string model = toText(m.at("model"), file, "model");
        const auto& models = Scenario::knownModels();
        if (std::find(models.begin(), models.end(), model) == models.end()) {
            std::string list;
            for (const std::string& k : models) list += (list.empty() ? "" : ", ") + k;
            throw InputError(file, valueLine(m.at("model")), "model",
                             "unknown model '" + model + "'" + detail::didYouMean(model, models) + "; known: " + list);
        }
        if (const RigInfo* r = findRig(model)) s.rig = r->kind;  // else the driveline
    });

    errors.attempt([&] {
        if (m.count("name")) s.name = toText(m.at("name"), file, "name");
    });
    if (s.name.empty()) {
        s.name = std::filesystem::path(file).stem().string();
        if (s.name.empty()) s.name = "scenario";
    }
    errors.attempt([&] {
        if (m.count("description")) s.description = toText(m.at("description"), file, "description");
    });

    // Without a valid duration, the rules that compare a time with it are left out.
    const bool durationKnown = errors.attempt([&] {
        if (!m.count("duration")) throw InputError(file, 0, "duration", "missing: the simulated time span in s (> 0)");
        s.duration = positive(m.at("duration"), file, "duration", "s");
    });
    if (!durationKnown) s.duration = std::numeric_limits<double>::infinity();
    errors.attempt([&] {
        if (m.count("output_dt")) s.outputDt = positive(m.at("output_dt"), file, "output_dt", "s");
    });
    if (modelKnown) parseModelSections(m, file, s, errors);

    errors.attempt([&] {
        if (!m.count("gear_schedule")) return;
        const Entry& ge = m.at("gear_schedule");
        if (ge.value.IsDefined() && !ge.value.IsNull()) {
            const detail::Rows r = detail::toRows(ge.value, file, valueLine(ge), "gear_schedule", "t");
            for (std::size_t i = 0; i < r.x.size(); ++i) {
                const std::string pre = fmt::format("row {}: ", i + 1);
                if (r.x[i] < 0)
                    throw InputError(file, r.lines[i], "gear_schedule",
                                     pre + "time t = " + fmtNum(r.x[i]) + " must be >= 0 s");
                if (r.x[i] > s.duration)
                    throw InputError(
                        file, r.lines[i], "gear_schedule",
                        pre + "time t = " + fmtNum(r.x[i]) + " s is beyond the duration " + fmtNum(s.duration) + " s");
                s.gearSchedule.emplace_back(r.x[i], gearOf(r.y[i], file, r.lines[i], "gear_schedule", pre));
            }
        }
    });

    errors.attempt([&] {
        if (!m.count("parameters")) return;
        const Entry& pe = m.at("parameters");
        if (pe.value.IsDefined() && !pe.value.IsNull()) {
            if (!pe.value.IsMap())
                throw InputError(file, valueLine(pe), "parameters",
                                 "expected a map of parameter sections, got " + describe(pe.value));
            // Check names, types and each value's own rule now, so errors point
            // here; the cross-field rules need the final set (applyParameterOverrides).
            Parameters probe;
            loadParameterNode(probe, pe.value, file, false);
            s.parameterOverrides = pe.value;
        }
    });

    errors.attempt([&] {
        if (!m.count("controller")) return;
        if (s.rig)
            throw InputError(file, m.at("controller").line, "controller",
                             std::string("a controller drives the driveline, not model: ") + s.modelName());
        s.controller = parseController(m.at("controller"), file, s.duration);
    });

    if (m.count("checks")) {
        const Entry& ce = m.at("checks");
        if (ce.value.IsDefined() && !ce.value.IsNull()) {
            if (!ce.value.IsSequence())
                errors.found.emplace_back(file, valueLine(ce), "checks",
                                          "expected a list of checks, got " + describe(ce.value));
            else
                for (std::size_t i = 0; i < ce.value.size(); ++i)
                    errors.attempt([&] { s.checks.push_back(parseCheck(ce.value[i], int(i) + 1, file, s.duration)); });
        }
    }
    errors.throwIfAny();
    return s;
}

}  // namespace

const char* ScenarioCheck::kindName(Kind k) {
    static const char* names[] = {"event", "count", "value", "max", "min", "difference", "oscillation", "final"};
    return names[int(k)];
}

const std::vector<std::string>& Scenario::knownModels() { return modelNames(); }

const std::vector<std::string>& Scenario::knownInputs() {
    static const std::vector<std::string> n{"T_e", "T_w", "T_cM", "n_c", "p_cp", "i_1", "i_2", "rank", "p_1", "p_2"};
    return n;
}

Scenario Scenario::loadFile(const std::string& path) { return loadString(detail::readTextFile(path), path); }

Scenario Scenario::loadString(const std::string& text, const std::string& origin) {
    return parse(detail::parseYaml(text, origin), origin);
}

double Scenario::input(const std::string& inputName, double t) const {
    auto it = inputs.find(inputName);
    if (it == inputs.end()) {
        const auto& known = knownInputs();
        const bool isKnown = std::find(known.begin(), known.end(), inputName) != known.end();
        throw InputError(
            origin, 0, "inputs." + inputName,
            isKnown ? "input is not given in this scenario" : "unknown input" + detail::didYouMean(inputName, known));
    }
    return it->second(t);
}

double Scenario::nextBreakpointAfter(double t) const {
    double next = std::numeric_limits<double>::infinity();
    for (const auto& entry : inputs) next = std::min(next, entry.second.nextBreakpointAfter(t));
    for (const auto& change : gearSchedule)
        if (change.first > t) {
            next = std::min(next, change.first);
            break;  // times are increasing
        }
    return next;
}

void Scenario::applyParameterOverrides(Parameters& p) const {
    if (!parameterOverrides.IsDefined() || parameterOverrides.IsNull()) return;
    loadParameterNode(p, parameterOverrides, origin, true);
}

}  // namespace amt
