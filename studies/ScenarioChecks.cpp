#include "studies/ScenarioChecks.h"

#include "core/InputError.h"
#include "core/Interpolate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace amt {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

/// The samples in [t0, t1] with the interpolated values at both ends.
void window(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1, std::vector<double>& tw,
            std::vector<double>& yw) {
    tw = {t0};
    yw = {interpolateTrace(t, y, t0)};
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] > t0 && t[i] < t1) tw.push_back(t[i]), yw.push_back(y[i]);
    if (t1 > t0) tw.push_back(t1), yw.push_back(interpolateTrace(t, y, t1));
}

std::string num(double v) { return fmt::format("{:.6g}", v); }

std::string rangeText(double lo, double hi, const std::string& unit) {
    const std::string u = unit.empty() || unit == "-" ? "" : " " + unit;
    if (std::isinf(lo) && std::isinf(hi)) return "any";
    if (std::isinf(lo)) return "<= " + num(hi) + u;
    if (std::isinf(hi)) return ">= " + num(lo) + u;
    return "in [" + num(lo) + ", " + num(hi) + "]" + u;
}

bool within(double v, double lo, double hi) { return v >= lo && v <= hi; }  // false for NaN

/// Column of a signal in the run's trace; InputError at the check's line if absent.
const std::vector<double>& column(const ScenarioRunResult& r, const Scenario& sc, const ScenarioCheck& c,
                                  const std::string& name, const std::string& field, std::string* unit) {
    const int i = r.trace.findSignal(name);
    if (i < 0) {
        std::string list;
        for (const Signal& s : r.trace.getSignals()) list += (list.empty() ? "" : " ") + s.name;
        throw InputError(
            sc.origin, c.line, c.key + "." + field,
            "signal '" + name + "' is not in this run's trace (it depends on the inputs); available: " + list);
    }
    if (unit) *unit = r.trace.getSignals()[i].unit;
    return r.trace.getColumn(name);
}

/// The check's quantity a − factor·b per trace row, and its unit.
std::vector<double> quantity(const ScenarioRunResult& r, const Scenario& sc, const Parameters& p,
                             const ScenarioCheck& c, std::string& unit) {
    const std::string field = ScenarioCheck::kindName(c.kind);
    const std::vector<double>& a = column(r, sc, c, c.a, field + (c.b.empty() ? "" : ".a"), &unit);
    if (c.b.empty()) return a;
    const std::vector<double>& b = column(r, sc, c, c.b, field + ".b", nullptr);
    const double f = c.factorKey.empty() ? c.factor : p.get(c.factorKey);
    std::vector<double> q(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) q[i] = a[i] - f * b[i];
    return q;
}

bool eventMatches(const LoggedEvent& e, const ScenarioCheck& c) {
    return e.subsystem == c.subsystem && (c.from.empty() || e.from == c.from) && (c.to.empty() || e.to == c.to);
}

std::string eventText(const ScenarioCheck& c) {
    return c.subsystem + " " + (c.from.empty() ? "*" : c.from) + " -> " + (c.to.empty() ? "*" : c.to);
}

CheckResult evaluate(const ScenarioCheck& c, const Scenario& sc, const Parameters& p, const ScenarioRunResult& r) {
    using K = ScenarioCheck::Kind;
    CheckResult out;
    out.name = c.name;
    out.kind = ScenarioCheck::kindName(c.kind);
    const std::vector<double>& t = r.trace.getTime();
    switch (c.kind) {
        case K::Event: {
            double first = kNaN, inside = kNaN;
            for (const LoggedEvent& e : r.events.getEvents()) {
                if (!eventMatches(e, c)) continue;
                if (std::isnan(first)) first = e.time;
                if (std::isnan(inside) && within(e.time, c.t0, c.t1)) inside = e.time;
            }
            out.passed = !std::isnan(inside);
            out.value = out.passed ? inside : first;
            out.limit = eventText(c) + " " + rangeText(c.t0, c.t1, "s");
            if (std::isnan(first)) out.detail = "no " + eventText(c) + " event";
            break;
        }
        case K::Count: {
            int n = 0;
            for (const LoggedEvent& e : r.events.getEvents()) n += eventMatches(e, c);
            out.value = n;
            out.passed = within(n, c.lo, c.hi);
            out.limit = eventText(c) + " count " + rangeText(c.lo, c.hi, "");
            break;
        }
        case K::Value: {
            std::string unit;
            const std::vector<double> q = quantity(r, sc, p, c, unit);
            out.value = interpolateTrace(t, q, *c.at);
            out.passed = within(out.value, c.lo, c.hi);
            out.limit = rangeText(c.lo, c.hi, unit) + " at " + num(*c.at) + " s";
            break;
        }
        case K::Max:
        case K::Min: {
            std::string unit;
            const std::vector<double> q = quantity(r, sc, p, c, unit);
            std::vector<double> tw, yw;
            window(t, q, c.t0, c.t1, tw, yw);
            out.value =
                c.kind == K::Max ? *std::max_element(yw.begin(), yw.end()) : *std::min_element(yw.begin(), yw.end());
            out.passed = within(out.value, c.lo, c.hi);
            out.limit = rangeText(c.lo, c.hi, unit) + " over [" + num(c.t0) + ", " + num(c.t1) + "] s";
            break;
        }
        case K::Difference: {
            std::string unit;
            const std::vector<double> q = quantity(r, sc, p, c, unit);
            if (c.at) {
                out.value = std::abs(interpolateTrace(t, q, *c.at));
                out.limit = "<= " + num(c.hi) + " " + unit + " at " + num(*c.at) + " s";
            } else {
                std::vector<double> tw, yw;
                window(t, q, c.t0, c.t1, tw, yw);
                out.value = 0;
                for (double v : yw) out.value = std::max(out.value, std::abs(v));
                out.limit = "<= " + num(c.hi) + " " + unit + " over [" + num(c.t0) + ", " + num(c.t1) + "] s";
            }
            out.passed = within(out.value, 0.0, c.hi);
            break;
        }
        case K::Oscillation: {
            std::string unit;
            const std::vector<double> q = quantity(r, sc, p, c, unit);
            const Oscillation o = measureOscillation(t, q, c.t0, c.t1);
            if (c.measure == "frequency")
                out.value = o.frequency, unit = "Hz";
            else if (c.measure == "damping")
                out.value = o.damping, unit = "-";
            else
                out.value = o.amplitude;
            out.passed = within(out.value, c.lo, c.hi);
            out.limit =
                c.measure + " " + rangeText(c.lo, c.hi, unit) + " over [" + num(c.t0) + ", " + num(c.t1) + "] s";
            if (std::isnan(out.value))
                out.detail = fmt::format("only {} extrema above 2 % of the largest swing (4 needed)", o.extrema);
            break;
        }
        case K::Final: {
            column(r, sc, c, c.a, "final", nullptr);  // the signal must exist in this run
            const auto& fin = r.summary.at("final");
            out.text = fin.contains(c.a) && fin.at(c.a).is_string() ? fin.at(c.a).get<std::string>() : "";
            out.value = kNaN;
            out.passed = out.text == c.equals;
            out.limit = "== " + c.equals;
            break;
        }
    }
    return out;
}

struct Extremum {
    double t, y;
    int sign;  // +1 maximum, −1 minimum
};

}  // namespace

Oscillation measureOscillation(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1) {
    Oscillation o;
    o.frequency = o.damping = kNaN;
    // Local extrema of the samples in the window, refined by a parabola.
    std::vector<Extremum> ext;
    for (std::size_t i = 1; i + 1 < t.size(); ++i) {
        if (t[i] < t0 || t[i] > t1) continue;
        const double d1 = y[i] - y[i - 1], d2 = y[i + 1] - y[i];
        const int sign = (d1 > 0 && d2 <= 0) ? 1 : (d1 < 0 && d2 >= 0) ? -1 : 0;
        if (!sign) continue;
        const double curv = y[i - 1] - 2 * y[i] + y[i + 1];
        double tx = t[i], yx = y[i];
        if (curv != 0) {
            const double h = 0.5 * (t[i + 1] - t[i - 1]);
            const double dl = std::clamp(0.5 * (y[i - 1] - y[i + 1]) / curv, -0.5, 0.5);
            tx += dl * h;
            yx -= 0.25 * (y[i - 1] - y[i + 1]) * dl;
        }
        if (!ext.empty() && ext.back().sign == sign) {  // same kind twice (a flat spot): keep the extreme one
            if (sign * (yx - ext.back().y) > 0) ext.back() = {tx, yx, sign};
            continue;
        }
        ext.push_back({tx, yx, sign});
    }
    if (ext.size() < 2) return o;
    std::vector<double> swing(ext.size() - 1);
    for (std::size_t k = 0; k + 1 < ext.size(); ++k) swing[k] = std::abs(ext[k + 1].y - ext[k].y);
    const std::size_t k0 = std::max_element(swing.begin(), swing.end()) - swing.begin();
    const double largest = swing[k0];
    o.amplitude = 0.5 * largest;
    std::size_t k1 = k0;  // last swing kept
    while (k1 + 1 < swing.size() && swing[k1 + 1] >= 0.02 * largest) ++k1;
    o.extrema = int(k1 - k0 + 2);
    if (o.extrema < 4) return o;
    // Half period from the first to the last kept extremum.
    const double half = (ext[k1 + 1].t - ext[k0].t) / double(k1 + 1 - k0);
    o.frequency = 1.0 / (2.0 * half);
    // Log decrement: least-squares slope of ln(swing) per swing (half period).
    const int n = int(k1 - k0 + 1);
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int j = 0; j < n; ++j) {
        const double ly = std::log(swing[k0 + j]);
        sx += j, sy += ly, sxx += double(j) * j, sxy += j * ly;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double lambda = -2.0 * slope;  // per full period
    o.damping = lambda / std::sqrt(4 * kPi * kPi + lambda * lambda);
    return o;
}

std::vector<CheckResult> evaluateChecks(const Scenario& sc, const Parameters& p, const ScenarioRunResult& r) {
    std::vector<CheckResult> out;
    for (const ScenarioCheck& c : sc.checks) out.push_back(evaluate(c, sc, p, r));
    return out;
}

nlohmann::json checksToJson(const std::vector<CheckResult>& results) {
    nlohmann::json a = nlohmann::json::array();
    for (const CheckResult& c : results) {
        nlohmann::json j = {{"name", c.name}, {"kind", c.kind}, {"passed", c.passed}};
        if (c.kind == "final")
            j["value"] = c.text;
        else if (std::isfinite(c.value))
            j["value"] = c.value;
        else
            j["value"] = nullptr;
        j["limit"] = c.limit;
        if (!c.detail.empty()) j["detail"] = c.detail;
        a.push_back(j);
    }
    return a;
}

int countPassed(const std::vector<CheckResult>& results) {
    return int(std::count_if(results.begin(), results.end(), [](const CheckResult& c) { return c.passed; }));
}

}  // namespace amt
