#include "studies/Replay.h"

#include "core/InputError.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace amt {

Table1D replayTable(const std::vector<double>& t, const MeasuredChannel& c) {
    if (!c.held) return Table1D(t, c.values);
    std::vector<double> x{t.front()}, y{c.values.front()};
    for (std::size_t k = 1; k < t.size(); ++k) {
        if (c.values[k] == y.back()) continue;
        // The step ends at the sample: the value from there on is the sample's.
        const double start = t[k] - std::min(kHoldStep, 0.25 * (t[k] - t[k - 1]));
        if (start > x.back()) x.push_back(start), y.push_back(y.back());
        x.push_back(t[k]), y.push_back(c.values[k]);
    }
    return Table1D(std::move(x), std::move(y));
}

ReplaySetup makeReplay(const Scenario& base, const MeasuredData& data) {
    const std::string& f = data.origin();
    const std::vector<double>& t = data.time();
    if (t.size() < 2) throw InputError(f, 0, "time", "needs at least two samples to replay");
    if (std::abs(t.front()) > 1e-9)
        throw InputError(f, 2, "time",
                         fmt::format("the first sample is at {} s; replay starts at the scenario's t0 = 0 s, "
                                     "where its initial state is defined (shift the time column)",
                                     t.front()));
    if (!data.has("T_e")) throw InputError(f, 1, "T_e", "missing input channel (the engine torque drives the replay)");
    const bool clutchGiven = base.hasInput("p_cp") || base.hasInput("T_cM") || base.hasInput("n_c");
    if (!data.has("p_cp") && !clutchGiven)
        throw InputError(
            f, 1, "p_cp",
            "missing input channel (scenario '" + base.name + "' gives no clutch input p_cp, T_cM or n_c)");
    for (const char* cur : {"i_1", "i_2"})
        if (!data.has(cur) && !base.hasInput(cur))
            throw InputError(f, 1, cur,
                             std::string("missing input channel (scenario '") + base.name + "' gives no " + cur + ")");

    ReplaySetup r;
    r.scenario = base;
    r.scenario.checks.clear();
    r.scenario.duration = t.back();
    r.scenario.outputDt.reset();
    r.scenario.origin = f + " (replay on " + base.origin + ")";
    for (const std::string& name : MeasuredData::inputChannels()) {
        const MeasuredChannel* c = data.find(name);
        if (!c) continue;
        r.scenario.inputs[name] = replayTable(t, *c);
        r.imposed.push_back(name);
        if (name == "p_cp") {  // the pressure drives the clutch actuator; a capacity table would compete
            r.scenario.inputs.erase("T_cM");
            r.scenario.inputs.erase("n_c");
        }
    }
    // Gear changes after the record would never be reached; keep the rest.
    auto& gs = r.scenario.gearSchedule;
    gs.erase(std::remove_if(gs.begin(), gs.end(), [&](const auto& e) { return e.first > t.back(); }), gs.end());
    // A closed-loop record: the replay imposes the recorded commands, so the
    // controller is left out; the rank it set (not a recorded channel) follows
    // its shift requests, each target gear's rank from its request on.
    if (base.controller) {
        if (!r.scenario.hasInput("rank") && !base.controller->shifts.empty()) {
            std::vector<double> x{0.0}, y{double(std::max(1, (base.gear0 + 1) / 2))};
            for (const ShiftRequest& q : base.controller->shifts) {
                if (q.t <= x.back() + 2e-6) continue;
                x.push_back(q.t - 1e-6), y.push_back(y.back());
                x.push_back(q.t), y.push_back(double((q.gear + 1) / 2));
            }
            r.scenario.inputs["rank"] = Table1D(x, y);
        }
        r.scenario.controller.reset();
    }
    r.sampleTimes = t;
    return r;
}

}  // namespace amt
