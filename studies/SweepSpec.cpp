#include "studies/SweepSpec.h"

#include "io/ParameterFile.h"
#include "io/YamlSupport.h"
#include "model/Parameters.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace amt {

// ---------------------------------------------------------------------------
// Random numbers
// ---------------------------------------------------------------------------
namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
    std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

SweepRng::SweepRng(std::uint64_t seed, std::uint64_t caseId) {
    std::uint64_t a = seed, b = caseId ^ 0x632BE59BD9B4E019ull;
    std::uint64_t x = splitmix64(a) ^ rotl(splitmix64(b), 17);
    for (std::uint64_t& w : s_) w = splitmix64(x);
}

std::uint64_t SweepRng::next() {  // xoshiro256** (Blackman & Vigna)
    const std::uint64_t r = rotl(s_[1] * 5, 7) * 9, t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return r;
}

double SweepRng::uniform() { return double(next() >> 11) * 0x1.0p-53; }

double SweepRng::normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();  // u1 in (0, 1]
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double SweepDistribution::sample(SweepRng& rng) const {
    switch (kind) {
        case Kind::Normal: return a + b * rng.normal();
        case Kind::Uniform: return a + (b - a) * rng.uniform();
        case Kind::LogNormal: return std::exp(a + b * rng.normal());
    }
    return 0;
}

double SweepDistribution::mean() const {
    switch (kind) {
        case Kind::Normal: return a;
        case Kind::Uniform: return 0.5 * (a + b);
        case Kind::LogNormal: return std::exp(a + 0.5 * b * b);
    }
    return 0;
}

double SweepDistribution::variance() const {
    switch (kind) {
        case Kind::Normal: return b * b;
        case Kind::Uniform: return (b - a) * (b - a) / 12.0;
        case Kind::LogNormal: return std::expm1(b * b) * std::exp(2 * a + b * b);
    }
    return 0;
}

const char* SweepDistribution::kindName() const {
    switch (kind) {
        case Kind::Normal: return "normal";
        case Kind::Uniform: return "uniform";
        case Kind::LogNormal: return "lognormal";
    }
    return "?";
}

// ---------------------------------------------------------------------------
// Grid file
// ---------------------------------------------------------------------------
namespace {

constexpr std::size_t kMaxCases = 10000000;

struct Reader {
    std::string file;

    [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& rule) const {
        throw InputError(file, detail::lineOf(n), key, rule);
    }

    double number(const YAML::Node& n, const std::string& key) const {
        return detail::toNumber(n, file, detail::lineOf(n), key);
    }

    std::uint64_t integer(const YAML::Node& n, const std::string& key, double lo, double hi) const {
        const double v = number(n, key);
        if (v != std::floor(v) || v < lo || v > hi)
            fail(n, key,
                 fmt::format("must be a whole number in [{}, {}], got {}", detail::fmtNum(lo), detail::fmtNum(hi),
                             n.Scalar()));
        return std::uint64_t(v);
    }

    /** The fields of a flow/block map, each known exactly once. */
    std::map<std::string, YAML::Node> fields(const YAML::Node& m, const std::string& key,
                                             const std::vector<std::string>& allowed) const {
        std::map<std::string, YAML::Node> out;
        for (const auto& kv : m) {
            const YAML::Node k = kv.first;
            const std::string name = k.IsScalar() ? k.Scalar() : "";
            if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
                fail(k, key,
                     "unknown field '" + name + "'" + detail::didYouMean(name, allowed) + " (expected " +
                         fmt::format("{}", fmt::join(allowed, ", ")) + ")");
            if (out.count(name)) fail(k, key, "field '" + name + "' given twice");
            out[name] = kv.second;
        }
        return out;
    }

    YAML::Node need(const std::map<std::string, YAML::Node>& f, const char* name, const YAML::Node& where,
                    const std::string& key) const {
        auto it = f.find(name);
        if (it == f.end()) fail(where, key, std::string("missing field '") + name + "'");
        return it->second;
    }

    /** A registry key for a sweep: known and a number or a name. */
    const ParamInfo& keyInfo(const YAML::Node& k, bool numbersOnly) const {
        const std::string key = k.IsScalar() ? k.Scalar() : "";
        const ParamInfo* pi = Parameters::info(key);
        if (!pi) {
            std::vector<std::string> all;
            for (const ParamInfo& i : Parameters::registry()) all.push_back(i.key);
            std::string hint = detail::didYouMean(key, all);
            if (hint.empty() && key.find('.') == std::string::npos)
                hint = " (keys are section.symbol, e.g. drivetrain.kcg)";
            fail(k, key, "unknown parameter" + hint);
        }
        if (pi->type == ParamInfo::Type::Table || pi->type == ParamInfo::Type::Vector)
            fail(k, key, "is a table or list; a sweep varies numbers and names only");
        if (numbersOnly && pi->type != ParamInfo::Type::Scalar)
            fail(k, key, "is a name, not a number: give it a list of values in a grid");
        return *pi;
    }

    /** The value's own rule (as --set checks it), reported at the file's line. */
    void checkValue(const ParamInfo& pi, const std::string& text, const YAML::Node& at) const {
        Parameters p;
        try {
            setParameter(p, pi.key + "=" + text);
        } catch (const InputError& e) {
            fail(at, pi.key, e.rule());
        }
    }

    SweepAxis gridAxis(const YAML::Node& k, const YAML::Node& v) const {
        const ParamInfo& pi = keyInfo(k, false);
        SweepAxis ax;
        ax.key = pi.key;
        ax.line = detail::lineOf(k);
        ax.numeric = pi.type == ParamInfo::Type::Scalar;
        if (v.IsSequence()) {
            if (v.size() == 0) fail(v, ax.key, "empty list of values");
            for (const YAML::Node& e : v) {
                if (!e.IsScalar()) fail(e, ax.key, "expected a value, got " + detail::describe(e));
                const std::string text = ax.numeric ? detail::fmtNum(number(e, ax.key)) : e.Scalar();
                checkValue(pi, text, e);
                ax.values.push_back(text);
            }
        } else if (v.IsMap()) {
            if (!ax.numeric) fail(v, ax.key, "is a name, not a number: give a list of values");
            const auto f = fields(v, ax.key, {"from", "to", "steps", "scale"});
            const double from = number(need(f, "from", v, ax.key), ax.key);
            const double to = number(need(f, "to", v, ax.key), ax.key);
            const YAML::Node st = need(f, "steps", v, ax.key);
            const std::size_t steps = integer(st, ax.key + ".steps", 2, double(kMaxCases));
            bool log = false;
            if (f.count("scale")) {
                const YAML::Node sc = f.at("scale");
                const std::string s = sc.IsScalar() ? sc.Scalar() : "";
                if (s != "linear" && s != "log") fail(sc, ax.key, "scale must be linear or log, got '" + s + "'");
                log = ax.logScale = s == "log";
            }
            if (log && !(from > 0 && to > 0)) fail(v, ax.key, "a log scale needs from > 0 and to > 0");
            for (std::size_t i = 0; i < steps; ++i) {
                const double u = double(i) / double(steps - 1);
                double x = log ? from * std::pow(to / from, u) : from + u * (to - from);
                if (i == 0) x = from;
                if (i + 1 == steps) x = to;  // ends exact
                const std::string text = detail::fmtNum(x);
                checkValue(pi, text, v);
                ax.values.push_back(text);
            }
        } else {
            fail(v, ax.key, "expected a list of values or {from, to, steps}, got " + detail::describe(v));
        }
        return ax;
    }

    SweepAxis mcAxis(const YAML::Node& k, const YAML::Node& v) const {
        const ParamInfo& pi = keyInfo(k, true);
        SweepAxis ax;
        ax.key = pi.key;
        ax.line = detail::lineOf(k);
        if (!v.IsMap())
            fail(v, ax.key,
                 "expected a distribution {dist: normal|uniform|lognormal, ...}, got " + detail::describe(v));
        const auto f = fields(v, ax.key, {"dist", "mean", "sd", "min", "max", "mu", "sigma"});
        const YAML::Node dn = need(f, "dist", v, ax.key);
        const std::string d = dn.IsScalar() ? dn.Scalar() : "";
        SweepDistribution dist;
        std::vector<std::string> want;
        if (d == "normal")
            dist.kind = SweepDistribution::Kind::Normal, want = {"mean", "sd"};
        else if (d == "uniform")
            dist.kind = SweepDistribution::Kind::Uniform, want = {"min", "max"};
        else if (d == "lognormal")
            dist.kind = SweepDistribution::Kind::LogNormal, want = {"mu", "sigma"};
        else
            fail(dn, ax.key, "dist must be normal, uniform or lognormal, got '" + d + "'");
        for (const auto& [name, node] : f)
            if (name != "dist" && std::find(want.begin(), want.end(), name) == want.end())
                fail(node, ax.key,
                     "field '" + name + "' does not belong to a " + d + " distribution (it takes " + want[0] + ", " +
                         want[1] + ")");
        dist.a = number(need(f, want[0].c_str(), v, ax.key), ax.key + "." + want[0]);
        const YAML::Node bn = need(f, want[1].c_str(), v, ax.key);
        dist.b = number(bn, ax.key + "." + want[1]);
        if (dist.kind == SweepDistribution::Kind::Uniform && !(dist.b > dist.a))
            fail(bn, ax.key, "a uniform distribution needs max > min");
        if (dist.kind != SweepDistribution::Kind::Uniform && !(dist.b > 0)) fail(bn, ax.key, want[1] + " must be > 0");
        ax.dist = dist;
        return ax;
    }

    /** The keys of a map of axes, each once. */
    template <class F>
    std::vector<SweepAxis> axes(const YAML::Node& m, const char* what, F make) const {
        if (!m.IsMap() || m.size() == 0)
            fail(m, what,
                 std::string("expected a map of parameter keys (section.symbol: ...), got ") + detail::describe(m));
        std::vector<SweepAxis> out;
        std::set<std::string> seen;
        for (const auto& kv : m) {
            const YAML::Node k = kv.first, v = kv.second;
            SweepAxis ax = make(k, v);
            if (!seen.insert(ax.key).second) fail(k, ax.key, "parameter given twice");
            out.push_back(std::move(ax));
        }
        return out;
    }
};

}  // namespace

SweepSpec SweepSpec::loadFile(const std::string& path) { return loadString(detail::readTextFile(path), path); }

SweepSpec SweepSpec::loadString(const std::string& text, const std::string& origin) {
    const YAML::Node root = detail::parseYaml(text, origin);
    const Reader rd{origin};
    SweepSpec s;
    s.origin = origin;
    const std::vector<std::string> top{"grid", "monte_carlo"};
    if (!root.IsMap() || root.size() != 1) {
        throw InputError(origin, detail::lineOf(root), "",
                         "expected exactly one of grid: {...} (full factorial) or monte_carlo: {count, seed, "
                         "parameters} at the top level");
    }
    const YAML::Node k = root.begin()->first, body = root.begin()->second;
    const std::string kind = k.IsScalar() ? k.Scalar() : "";
    if (kind == "grid") {
        s.kind = Kind::Grid;
        s.axes = rd.axes(body, "grid", [&](const YAML::Node& a, const YAML::Node& b) { return rd.gridAxis(a, b); });
        double n = 1;
        for (const SweepAxis& ax : s.axes) n *= double(ax.values.size());
        if (n > double(kMaxCases))
            rd.fail(k, "grid", fmt::format("{:.0f} cases is more than the limit of {}", n, kMaxCases));
    } else if (kind == "monte_carlo") {
        s.kind = Kind::MonteCarlo;
        if (!body.IsMap())
            rd.fail(body, "monte_carlo", "expected {count, seed, parameters}, got " + detail::describe(body));
        const auto f = rd.fields(body, "monte_carlo", {"count", "seed", "parameters"});
        s.count = rd.integer(rd.need(f, "count", body, "monte_carlo"), "monte_carlo.count", 1, double(kMaxCases));
        s.seed = rd.integer(rd.need(f, "seed", body, "monte_carlo"), "monte_carlo.seed", 0, 9007199254740992.0);
        s.axes = rd.axes(rd.need(f, "parameters", body, "monte_carlo"), "monte_carlo.parameters",
                         [&](const YAML::Node& a, const YAML::Node& b) { return rd.mcAxis(a, b); });
    } else {
        rd.fail(k, kind, "unknown sweep kind" + detail::didYouMean(kind, top) + " (expected grid or monte_carlo)");
    }
    return s;
}

std::size_t SweepSpec::numCases() const {
    if (kind == Kind::MonteCarlo) return count;
    std::size_t n = 1;
    for (const SweepAxis& ax : axes) n *= ax.values.size();
    return n;
}

std::vector<std::string> SweepSpec::keys() const {
    std::vector<std::string> k;
    for (const SweepAxis& ax : axes) k.push_back(ax.key);
    return k;
}

std::vector<std::string> SweepSpec::caseValues(std::size_t id) const {
    if (id >= numCases()) throw std::out_of_range(fmt::format("sweep case {} of {}", id, numCases()));
    std::vector<std::string> v(axes.size());
    if (kind == Kind::MonteCarlo) {
        SweepRng rng(seed, id);
        for (std::size_t i = 0; i < axes.size(); ++i) v[i] = detail::fmtNum(axes[i].dist->sample(rng));
        return v;
    }
    for (std::size_t i = axes.size(); i-- > 0;) {  // the last key varies fastest
        const std::size_t n = axes[i].values.size();
        v[i] = axes[i].values[id % n];
        id /= n;
    }
    return v;
}

std::string SweepSpec::canonical() const {
    std::string s = std::string("kind=") + kindName() + "\n";
    if (kind == Kind::MonteCarlo) s += fmt::format("count={}\nseed={}\n", count, seed);
    for (const SweepAxis& ax : axes) {
        if (ax.dist)
            s += fmt::format("{}={}({},{})\n", ax.key, ax.dist->kindName(), detail::fmtNum(ax.dist->a),
                             detail::fmtNum(ax.dist->b));
        else
            s += fmt::format("{}=[{}]\n", ax.key, fmt::join(ax.values, ","));
    }
    return s;
}

}  // namespace amt
