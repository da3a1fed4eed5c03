#include "studies/SensorModel.h"

#include "core/InputError.h"
#include "core/Interpolate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace amt {

double SensorSpec::totalSigma() const { return std::sqrt(sigma * sigma + quantum * quantum / 12.0); }

const std::vector<SensorSpec>& sensorSpecs() {
    // See the table of the file comment for the sensors behind the figures.
    static const std::vector<SensorSpec> s{
        {"omega_e", 0.3, 0.1, false},
        {"omega_c2", 0.3, 0.1, false},
        {"omega_g1", 0.3, 0.1, false},
        {"omega_w", 0.1, 0.05, false},
        {"x_c2", 5e-6, 10e-3 / 4096, false},
        {"x_p", 10e-6, 30e-3 / 4096, false},
        {"p_u1", 5e3, 10e6 / 4096, false},
        {"p_u2", 5e3, 10e6 / 4096, false},
        {"p_1", 5e3, 10e6 / 4096, false},
        {"p_2", 5e3, 10e6 / 4096, false},
        {"T_e", 0, 0, true},
        {"p_cp", 0, 0, true},
        {"i_1", 0, 0, true},
        {"i_2", 0, 0, true},
    };
    return s;
}

const SensorSpec* findSensor(const std::string& channel) {
    for (const SensorSpec& s : sensorSpecs())
        if (s.channel == channel) return &s;
    return nullptr;
}

std::vector<std::string> parseChannelSet(const std::string& option) {
    static const std::vector<std::string> vehicle{"omega_e", "omega_g1", "omega_w", "x_c2", "x_p",
                                                  "i_1",     "i_2",      "p_cp",    "T_e"};
    static const std::vector<std::string> bench{"p_u1", "p_u2",    "p_1",      "p_2",  "x_p", "i_1",
                                                "i_2",  "omega_e", "omega_c2", "x_c2", "p_cp"};
    if (option == "vehicle") return vehicle;
    if (option == "bench") return bench;
    std::vector<std::string> out;
    if (option == "all") {
        for (const SensorSpec& s : sensorSpecs())
            if (s.channel != "omega_c2") out.push_back(s.channel);
        return out;
    }
    std::stringstream ss(option);
    std::string name;
    while (std::getline(ss, name, ',')) {
        if (!findSensor(name)) {
            std::string known;
            for (const SensorSpec& s : sensorSpecs()) known += (known.empty() ? "" : " ") + s.channel;
            throw InputError("--channels", 0, name,
                             "unknown channel (vehicle, bench, all, or a list of: " + known + ")");
        }
        if (std::find(out.begin(), out.end(), name) != out.end())
            throw InputError("--channels", 0, name, "listed twice");
        out.push_back(name);
    }
    if (out.empty()) throw InputError("--channels", 0, option, "no channel given");
    return out;
}

std::vector<double> sampleGrid(double duration, double dt) {
    std::vector<double> g;
    const long n = long(std::floor(duration / dt + 1e-9));
    for (long k = 0; k <= n; ++k) g.push_back(double(k) * dt);
    return g;
}

std::vector<double> truthSampleTimes(const std::vector<double>& grid, double delay) {
    std::vector<double> t = grid;
    if (delay > 0)
        for (double g : grid)
            if (g - delay > 1e-12) t.push_back(g - delay);
    std::sort(t.begin(), t.end());
    // Times closer than 1e-12 s are one sample (the solver cannot step between them).
    t.erase(std::unique(t.begin(), t.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12; }), t.end());
    return t;
}

TruthLookup traceLookup(const Recorder& r) {
    return [&r](const std::string& name, double x) { return interpolateTrace(r.getTime(), r.getColumn(name), x); };
}

ChannelNoise channelNoise(const MeasuredChannel& c) {
    if (c.sigma > 0) return {c.sigma, "sidecar"};
    if (const SensorSpec* s = findSensor(c.name); s && s->totalSigma() > 0) return {s->totalSigma(), "sensor model"};
    return {};
}

MeasuredData recordChannels(const std::vector<std::string>& channels, const std::vector<double>& grid,
                            const Scenario& sc, const TruthLookup& truth, const SensorOptions& o,
                            const std::string& origin, const std::string& source) {
    GaussianSource rng(o.seed);
    std::vector<MeasuredChannel> out;
    for (const std::string& name : channels) {
        const SensorSpec* spec = findSensor(name);
        if (!spec) throw InputError("--channels", 0, name, "not a recordable channel");
        MeasuredChannel c;
        c.name = name;
        c.sigma = o.noise ? spec->totalSigma() : 0.0;
        c.values.reserve(grid.size());
        bool commanded = false;
        if (spec->input && sc.controller) try {
                truth("cmd_" + name, 0.0);
                commanded = true;
            } catch (const std::out_of_range&) {  // the controller does not write it: the table
            }
        c.held = commanded;  // a sampled controller's command: zero-order hold between its samples
        for (std::size_t k = 0; k < grid.size(); ++k) {
            const double t = grid[k];
            if (commanded) {
                // A controller's held command (cmd_<input>, control/ControlLoop.h),
                // logged as issued at t: the value held after t. The trace's row at
                // a sample instant precedes that sample's event, so it is read at
                // the next grid time (at most one period later: the hold's end).
                c.values.push_back(truth("cmd_" + name, k + 1 < grid.size() ? grid[k + 1] : t));
                continue;
            }
            if (spec->input) {  // as commanded: the scenario's table, noise-free, undelayed
                c.values.push_back(sc.input(name, t));
                continue;
            }
            double v = truth(name, std::max(0.0, t - o.delay));
            if (o.noise) {
                v += spec->sigma * rng.normal();
                if (spec->quantum > 0) v = spec->quantum * std::round(v / spec->quantum);
            }
            c.values.push_back(v);
        }
        out.push_back(std::move(c));
    }
    return MeasuredData(origin, grid, std::move(out), source, o.sampleTime);
}

GaussianSource::GaussianSource(std::uint64_t seed) : engine_(seed) {}

double GaussianSource::uniform() { return double(engine_() >> 11) * (1.0 / 9007199254740992.0); }

double GaussianSource::normal() {
    if (spare_) {
        spare_ = false;
        return spareValue_;
    }
    const double u1 = 1.0 - uniform(), u2 = uniform();  // u1 in (0, 1]
    const double r = std::sqrt(-2.0 * std::log(u1)), a = 2.0 * M_PI * u2;
    spare_ = true;
    spareValue_ = r * std::sin(a);
    return r * std::cos(a);
}

}  // namespace amt
