#include "studies/SensorModel.h"

#include "core/InputError.h"
#include "core/Interpolate.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace amt {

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
            if (o.noise) v = spec->read(v, rng.normal(), true);
            c.values.push_back(v);
        }
        out.push_back(std::move(c));
    }
    return MeasuredData(origin, grid, std::move(out), source, o.sampleTime);
}

}  // namespace amt
