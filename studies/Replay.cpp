#include "studies/Replay.h"

#include "core/InputError.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace amt {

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
        r.scenario.inputs[name] = Table1D(t, c->values);
        r.imposed.push_back(name);
        if (name == "p_cp") {  // the pressure drives the clutch actuator; a capacity table would compete
            r.scenario.inputs.erase("T_cM");
            r.scenario.inputs.erase("n_c");
        }
    }
    // Gear changes after the record would never be reached; keep the rest.
    auto& gs = r.scenario.gearSchedule;
    gs.erase(std::remove_if(gs.begin(), gs.end(), [&](const auto& e) { return e.first > t.back(); }), gs.end());
    r.sampleTimes = t;
    return r;
}

}  // namespace amt
