#include "studies/EffectSignatures.h"

#include "core/ParallelFor.h"
#include "io/ParameterFile.h"
#include "model/Effects.h"
#include "studies/ScenarioRun.h"
#include "studies/SensorModel.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace amt {

namespace {
constexpr double kDt = 0.005;  // the rig's sampling [s]

/** A run recorded noise-free on the grid, and its trace for the phases. */
struct Recorded {
    MeasuredData data;
    TraceTable trace;
};

Recorded record(const Parameters& p, const Scenario& sc, const std::vector<std::string>& channels) {
    const std::vector<double> grid = sampleGrid(sc.duration, kDt);
    const double delay = p.effects.sensor_delay;
    const ScenarioRunResult run = runScenario(p, sc, {}, truthSampleTimes(grid, delay));
    SensorOptions so;
    so.delay = delay;
    return Recorded{recordChannels(channels, grid, sc, traceLookup(run.trace), so, "signatures", sc.name),
                    TraceTable::readString(run.trace.toCsv(), "signatures")};
}
}  // namespace

std::vector<SignatureCell> EffectSignature::above(double threshold) const {
    std::vector<SignatureCell> out;
    for (const SignatureCell& c : cells)
        if (c.score > threshold) out.push_back(c);
    std::stable_sort(out.begin(), out.end(),
                     [](const SignatureCell& a, const SignatureCell& b) { return a.score > b.score; });
    return out;
}

SignatureResult computeSignatures(const Parameters& p, const Scenario& sc, const SignatureOptions& o) {
    // The specs, checked before any run.
    std::vector<std::string> specs = o.effects;
    if (specs.empty())
        for (const EffectInfo& e : effectCatalogue()) specs.push_back(e.name);
    std::vector<Parameters> params;
    SignatureResult r;
    r.threshold = o.threshold;
    for (const std::string& s : specs) {
        Parameters q = p;
        const EffectInfo& e = applyEffectSpec(q, s);
        params.push_back(q);
        r.effects.push_back(EffectSignature{e.name, s, e.subsystem, "", {}});
    }
    // Measured, non-input channels the scenario's trace has (probe with the nominal run).
    std::vector<std::string> channels;
    for (const SensorSpec& s : sensorSpecs())
        if (!s.input) channels.push_back(s.channel);
    {
        const ScenarioRunResult probe = runScenario(p, sc, {}, {0.0, std::min(sc.duration, kDt)});
        channels.erase(std::remove_if(channels.begin(), channels.end(),
                                      [&](const std::string& c) { return probe.trace.findSignal(c) < 0; }),
                       channels.end());
    }
    r.channels = channels;
    const Recorded nominal = record(p, sc, channels);
    r.phases = ShiftPhases::fromTrace(nominal.trace);
    const std::vector<int> phaseOf = r.phases.indexOf(nominal.data.time());

    // One effect per job; each job catches its own errors into its signature.
    parallelFor(int(specs.size()), o.threads, [&](int job) {
        const std::size_t k = std::size_t(job);
        EffectSignature& sig = r.effects[k];
        try {
            const Recorded eff = record(params[k], sc, channels);
            for (const std::string& c : channels) {
                const std::vector<double>& a = nominal.data.channel(c).values;
                const std::vector<double>& b = eff.data.channel(c).values;
                const double sigma = findSensor(c)->totalSigma();
                for (std::size_t ph = 0; ph < r.phases.phases().size(); ++ph) {
                    double sum = 0;
                    long n = 0;
                    for (std::size_t i = 0; i < a.size(); ++i)
                        if (phaseOf[i] == int(ph)) {
                            const double d = (b[i] - a[i]) / sigma;
                            sum += d * d;
                            ++n;
                        }
                    if (n > 0) sig.cells.push_back({c, r.phases.phases()[ph].name, std::sqrt(sum / double(n))});
                }
            }
        } catch (const std::exception& e) {
            sig.error = e.what();
        }
    });
    return r;
}

nlohmann::json SignatureResult::toJson() const {
    nlohmann::json j = {{"threshold_sigma", threshold},
                        {"score", "RMS over the phase of (effect - nominal) / sensor sigma, noise-free 5 ms records"},
                        {"channels", channels},
                        {"phases", phases.toJson()}};
    nlohmann::json effs = nlohmann::json::array();
    for (const EffectSignature& e : effects) {
        nlohmann::json cells = nlohmann::json::array(), moved = nlohmann::json::array();
        for (const SignatureCell& c : e.cells)
            cells.push_back({{"channel", c.channel}, {"phase", c.phase}, {"score", c.score}});
        for (const SignatureCell& c : e.above(threshold))
            moved.push_back({{"channel", c.channel}, {"phase", c.phase}, {"score", c.score}});
        nlohmann::json x = {
            {"effect", e.effect}, {"spec", e.spec}, {"subsystem", e.subsystem}, {"moves", moved}, {"cells", cells}};
        if (!e.error.empty()) x["error"] = e.error;
        effs.push_back(x);
    }
    j["effects"] = effs;
    return j;
}

std::string SignatureResult::toText() const {
    std::string out = fmt::format("phases (nominal run):");
    for (const ShiftPhase& ph : phases.phases()) out += fmt::format(" {} [{:.3f}, {:.3f})", ph.name, ph.t0, ph.t1);
    out += fmt::format("\nscore = RMS (effect - nominal) / sensor sigma per channel x phase; listed above {:g}\n",
                       threshold);
    for (const EffectSignature& e : effects) {
        out += fmt::format("\n{} ({}, {})", e.effect, e.subsystem, e.spec);
        if (!e.error.empty()) {
            out += ": run failed: " + e.error + "\n";
            continue;
        }
        const std::vector<SignatureCell> a = e.above(threshold);
        if (a.empty()) {
            out += ": moves nothing above the threshold\n";
            continue;
        }
        std::vector<std::string> chans, phs;
        for (const SignatureCell& c : a) {
            if (std::find(chans.begin(), chans.end(), c.channel) == chans.end()) chans.push_back(c.channel);
            if (std::find(phs.begin(), phs.end(), c.phase) == phs.end()) phs.push_back(c.phase);
        }
        out += fmt::format("\n  channels: {}\n  phases:   {}\n", fmt::join(chans, " "), fmt::join(phs, " "));
        for (const SignatureCell& c : a) out += fmt::format("    {:<9} {:<15} {:10.1f}\n", c.channel, c.phase, c.score);
    }
    return out;
}

}  // namespace amt
