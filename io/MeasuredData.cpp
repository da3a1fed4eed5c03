#include "io/MeasuredData.h"

#include "core/InputError.h"
#include "io/OutputFiles.h"
#include "io/Units.h"
#include "io/YamlSupport.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace amt {

namespace {

double finiteNumber(const YAML::Node& n, const std::string& origin, const std::string& key) {
    double v = 0;
    try {
        v = n.as<double>();
    } catch (const YAML::Exception&) {
        throw InputError(origin, detail::lineOf(n), key, "must be a number");
    }
    if (!std::isfinite(v)) throw InputError(origin, detail::lineOf(n), key, "must be finite (no NaN or inf)");
    return v;
}

/** A plain scalar as text (a key or a value such as a unit). */
std::string text(const YAML::Node& n, const std::string& origin, const std::string& key) {
    if (!n.IsDefined() || !n.IsScalar())
        throw InputError(origin, detail::lineOf(n), key, "expected text, got " + detail::describe(n));
    return n.Scalar();
}

}  // namespace

const std::vector<std::string>& MeasuredData::knownChannels() {
    static const std::vector<std::string> k{
        "omega_e", "omega_c1", "omega_c2", "omega_g1", "omega_g2", "omega_w", "T_e",        "T_w",
        "T_ec",    "T_c",      "T_cM",     "T_cg",     "T_g1",     "T_g2",    "T_gw",       "p_cp",
        "x_c1",    "x_c2",     "n_c",      "i_1",      "i_2",      "x_v1",    "x_v2",       "p_c1",
        "p_c2",    "p_u1",     "p_u2",     "q_1",      "q_2",      "p_1",     "p_2",        "p_1i",
        "p_2i",    "x_p",      "x_1",      "x_2",      "v_p",      "f_g",     "gear_state", "clutch_state"};
    return k;
}

const std::vector<std::string>& MeasuredData::inputChannels() {
    static const std::vector<std::string> k{"T_e", "T_w", "p_cp", "i_1", "i_2"};
    return k;
}

bool MeasuredData::isInputChannel(const std::string& name) {
    const auto& in = inputChannels();
    return std::find(in.begin(), in.end(), name) != in.end();
}

std::vector<std::string> MeasuredData::acceptedUnits(const std::string& channel) {
    std::vector<std::string> u;
    for (const UnitFactor& f : unitsOf(signalUnit(channel))) u.push_back(f.name);
    return u;
}

std::string MeasuredData::sidecarPath(const std::string& csvPath) {
    std::filesystem::path p(csvPath);
    p.replace_extension(".meta.yaml");
    return p.string();
}

MeasuredData MeasuredData::readFile(const std::string& csvPath) {
    const std::string side = sidecarPath(csvPath);
    std::error_code ec;
    const std::string sideText = std::filesystem::exists(side, ec) ? detail::readTextFile(side) : "";
    return fromTable(TraceTable::readFile(csvPath), sideText, side);
}

MeasuredData MeasuredData::readString(const std::string& csv, const std::string& origin, const std::string& sidecar,
                                      const std::string& sidecarOrigin) {
    return fromTable(TraceTable::readString(csv, origin), sidecar, sidecarOrigin);
}

MeasuredData MeasuredData::fromTable(const TraceTable& t, const std::string& sidecar,
                                     const std::string& sidecarOrigin) {
    const std::string& origin = t.origin();
    const std::vector<std::string>& known = knownChannels();
    for (const TraceColumn& c : t.columns())
        if (std::find(known.begin(), known.end(), c.name) == known.end())
            throw InputError(origin, 1, c.name, "unknown channel (use the MODEL.md §9 names, e.g. omega_e, x_p, p_cp)");
    MeasuredData d;
    d.origin_ = origin;
    d.time_ = t.time();
    for (const TraceColumn& c : t.columns())
        d.channels_.push_back(MeasuredChannel{c.name, "", 0.0, c.discrete, c.values, c.levels});

    if (sidecar.empty()) return d;
    const std::string so = sidecarOrigin.empty() ? origin + " (sidecar)" : sidecarOrigin;
    const YAML::Node root = detail::parseYaml(sidecar, so);
    if (!root.IsMap())
        throw InputError(so, detail::lineOf(root), "", "the sidecar must be a map (source, sample_time, channels)");
    double timeFactor = 1;
    for (const auto& kv : root) {
        const std::string key = text(kv.first, so, "");
        if (key == "source") {
            d.source_ = text(kv.second, so, key);
        } else if (key == "sample_time") {
            const double ts = finiteNumber(kv.second, so, key);
            if (!(ts > 0)) throw InputError(so, detail::lineOf(kv.second), key, "must be > 0 [s]");
            d.sampleTime_ = ts;
        } else if (key == "time_unit") {
            const std::string u = text(kv.second, so, key);
            bool ok = false;
            for (const UnitFactor& f : unitsOf("s"))
                if (u == f.name) timeFactor = f.toSI, ok = true;
            if (!ok) throw InputError(so, detail::lineOf(kv.second), key, "unknown unit '" + u + "' (accepted: s, ms)");
        } else if (key == "channels") {
            if (!kv.second.IsMap())
                throw InputError(so, detail::lineOf(kv.second), key, "must be a map channel: {unit, sigma}");
            for (const auto& ch : kv.second) {
                const std::string name = text(ch.first, so, "channels");
                auto it = std::find_if(d.channels_.begin(), d.channels_.end(),
                                       [&](const MeasuredChannel& c) { return c.name == name; });
                if (it == d.channels_.end())
                    throw InputError(so, detail::lineOf(ch.first), "channels." + name, "channel not in " + origin);
                if (!ch.second.IsMap())
                    throw InputError(so, detail::lineOf(ch.second), "channels." + name, "must be a map {unit, sigma}");
                double factor = 1;
                for (const auto& f : ch.second) {
                    const std::string fk = text(f.first, so, "channels." + name);
                    const std::string field = "channels." + name + "." + fk;
                    if (fk == "unit") {
                        const std::string u = text(f.second, so, field);
                        const std::vector<std::string> acc = acceptedUnits(name);
                        bool ok = false;
                        for (const UnitFactor& uf : unitsOf(signalUnit(name)))
                            if (u == uf.name) factor = uf.toSI, ok = true;
                        if (!ok) {
                            std::string list;
                            for (const std::string& a : acc) list += (list.empty() ? "" : ", ") + a;
                            throw InputError(so, detail::lineOf(f.second), field,
                                             "unknown unit '" + u + "' for this channel (accepted: " +
                                                 (list.empty() ? std::string("none, it is a state") : list) + ")");
                        }
                        it->fileUnit = u;
                    } else if (fk == "sigma") {
                        it->sigma = finiteNumber(f.second, so, field);
                        if (it->sigma < 0) throw InputError(so, detail::lineOf(f.second), field, "must be >= 0");
                    } else if (fk == "hold") {
                        const std::string h = text(f.second, so, field);
                        if (h != "true" && h != "false")
                            throw InputError(so, detail::lineOf(f.second), field,
                                             "must be true or false (zero-order hold between samples)");
                        it->held = h == "true";
                    } else {
                        throw InputError(so, detail::lineOf(f.first), field,
                                         "unknown key (expected unit, sigma, hold)");
                    }
                }
                it->sigma *= factor;
                if (!it->discrete)
                    for (double& v : it->values) v *= factor;
            }
        } else {
            throw InputError(so, detail::lineOf(kv.first), key,
                             "unknown key (expected source, sample_time, time_unit, channels)");
        }
    }
    for (double& tt : d.time_) tt *= timeFactor;
    return d;
}

MeasuredData::MeasuredData(std::string origin, std::vector<double> time, std::vector<MeasuredChannel> channels,
                           std::string source, std::optional<double> sampleTime)
    : origin_(std::move(origin)),
      source_(std::move(source)),
      sampleTime_(sampleTime),
      time_(std::move(time)),
      channels_(std::move(channels)) {
    const std::vector<std::string>& known = knownChannels();
    for (const MeasuredChannel& c : channels_) {
        if (std::find(known.begin(), known.end(), c.name) == known.end())
            throw std::invalid_argument("MeasuredData: unknown channel " + c.name);
        if (c.values.size() != time_.size())
            throw std::invalid_argument("MeasuredData: channel " + c.name + " has the wrong length");
    }
}

const MeasuredChannel* MeasuredData::find(const std::string& name) const {
    for (const MeasuredChannel& c : channels_)
        if (c.name == name) return &c;
    return nullptr;
}

const MeasuredChannel& MeasuredData::channel(const std::string& name) const {
    if (const MeasuredChannel* c = find(name)) return *c;
    std::string list;
    for (const MeasuredChannel& c : channels_) list += (list.empty() ? "" : ", ") + c.name;
    throw InputError(origin_, 1, name, "missing channel (the file has: " + list + ")");
}

std::string MeasuredData::toCsv(int digits) const {
    std::string s = "time";
    for (const MeasuredChannel& c : channels_) s += "," + c.name;
    s += "\n";
    for (std::size_t r = 0; r < time_.size(); ++r) {
        s += fmt::format("{:.{}g}", time_[r], digits);
        for (const MeasuredChannel& c : channels_)
            s +=
                c.discrete ? "," + c.levels.at(std::size_t(c.values[r])) : fmt::format(",{:.{}g}", c.values[r], digits);
        s += "\n";
    }
    return s;
}

std::string sidecarYaml(const std::vector<SidecarChannel>& channels, const std::string& source,
                        std::optional<double> sampleTime) {
    YAML::Emitter e;
    e << YAML::BeginMap;
    if (!source.empty()) e << YAML::Key << "source" << YAML::Value << source;
    if (sampleTime) e << YAML::Key << "sample_time" << YAML::Value << *sampleTime;
    e << YAML::Key << "channels" << YAML::Value << YAML::BeginMap;
    for (const SidecarChannel& c : channels) {
        e << YAML::Key << c.name << YAML::Value << YAML::Flow << YAML::BeginMap;
        e << YAML::Key << "unit" << YAML::Value << c.unit;
        if (c.sigma) e << YAML::Key << "sigma" << YAML::Value << *c.sigma;
        if (c.hold) e << YAML::Key << "hold" << YAML::Value << true;
        e << YAML::EndMap;
    }
    e << YAML::EndMap << YAML::EndMap;
    return std::string(e.c_str()) + "\n";
}

std::string MeasuredData::toSidecar() const {
    std::vector<SidecarChannel> list;
    for (const MeasuredChannel& c : channels_)
        if (!c.discrete) list.push_back({c.name, signalUnit(c.name), c.sigma, c.held});
    return sidecarYaml(list, source_, sampleTime_);
}

void MeasuredData::writeFiles(const std::string& csvPath) const {
    // Sidecar first: a reader that finds the CSV finds its units too.
    writeFileAtomically(sidecarPath(csvPath), toSidecar());
    writeFileAtomically(csvPath, toCsv());
}

TraceTable MeasuredData::toTraceTable() const { return TraceTable::readString(toCsv(), origin_); }

}  // namespace amt
