#include "studies/SubsystemReplay.h"

#include "core/InputError.h"
#include "core/SimTKUsing.h"
#include "core/Text.h"
#include "rigs/ActuatorMechanicsRig.h"
#include "rigs/ClutchActuatorRig.h"
#include "rigs/ClutchDyno.h"
#include "rigs/GearActuatorRig.h"
#include "rigs/Rig.h"
#include "rigs/ValveBench.h"
#include "studies/DrivelineSetup.h"
#include "studies/Replay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace amt {

const char* subsystemName(SubsystemKind s) {
    switch (s) {
        case SubsystemKind::Whole: return "whole";
        case SubsystemKind::Gearbox: return "gearbox";
        case SubsystemKind::Clutch: return "clutch";
        case SubsystemKind::Drivetrain: return "drivetrain";
    }
    return "whole";
}

SubsystemKind parseSubsystem(const std::string& name) {
    static const std::vector<std::string> names{"whole", "gearbox", "clutch", "drivetrain"};
    if (name.empty() || name == "whole") return SubsystemKind::Whole;
    if (name == "gearbox") return SubsystemKind::Gearbox;
    if (name == "clutch") return SubsystemKind::Clutch;
    if (name == "drivetrain") return SubsystemKind::Drivetrain;
    throw InputError("--subsystem", 0, name,
                     "unknown subsystem" + detail::didYouMean(name, names) + "; known: gearbox, clutch, drivetrain");
}

namespace {

/** Every input-table breakpoint of a scenario (the solver stops there). */
std::vector<double> inputBreakpoints(const Scenario& sc) {
    std::vector<double> bp;
    for (const auto& [name, table] : sc.inputs) bp.insert(bp.end(), table.x().begin(), table.x().end());
    std::sort(bp.begin(), bp.end());
    bp.erase(std::unique(bp.begin(), bp.end()), bp.end());
    return bp;
}

/** Integrates `system` from `s` and samples into `trace` (given times, or every output
interval). `mode` describes the contact modes in a failure message (none: "?"). */
RunStats integrate(const MultibodySystem& system, State& s, const Parameters& p, const Scenario& sc,
                   const std::vector<double>& times, const std::function<void(const State&)>& sample,
                   Simulation::ModeDescriber mode = {}) {
    Simulation sim(system, solverOptionsFrom(p, sc));
    if (mode) sim.setModeDescriber(std::move(mode));
    return times.empty() ? sim.run(s, sc.duration, sample) : sim.runAt(s, times, sample);
}

/** The registry's inputs of the rig (rigs/RigRegistry.h) must be given: at
least one of them (anyInput: "missing: <needs>", naming the first) or every
one ("missing: <needs> (model: <name>)", naming the first one absent). */
void requireRigInputs(const Scenario& sc, const RigInfo& rig) {
    if (rig.anyInput) {
        if (std::none_of(rig.inputs.begin(), rig.inputs.end(), [&sc](const std::string& n) { return sc.hasInput(n); }))
            throw InputError(sc.origin, 0, "inputs." + rig.inputs.front(), std::string("missing: ") + rig.needs);
        return;
    }
    for (const std::string& name : rig.inputs)
        if (!sc.hasInput(name))
            throw InputError(sc.origin, 0, "inputs." + name,
                             std::string("missing: ") + rig.needs + " (model: " + rig.name + ")");
}

/** valve_bench: one blocked-chamber bench per circuit with a current table.
The benches are separate plants; the second one's samples are merged into
the first one's rows (same sample times). */
ScenarioRunResult runValveBench(const Parameters& p, const Scenario& sc, const std::vector<double>& times) {
    std::vector<int> circuits;
    for (int k : {1, 2})
        if (sc.hasInput("i_" + std::to_string(k))) circuits.push_back(k);
    ScenarioRunResult r;
    std::vector<std::vector<double>> extra;  // columns of the later benches
    std::vector<Signal> extraSignals;
    auto row = std::make_shared<std::size_t>(0);
    for (std::size_t c = circuits.size(); c-- > 0;) {
        const int k = circuits[c];
        const Table1D cur = sc.inputs.at("i_" + std::to_string(k));
        ValveBenchOptions o;
        o.circuit = k;
        ValveBench bench(
            p, [cur](double t) { return cur(t); }, o);
        bench.getPlant().addBreakpoints(inputBreakpoints(sc));
        State s = bench.makeInitialState();
        std::vector<Signal> sig = bench.getSignals();
        if (c > 0) {  // a later circuit: keep its columns for the first bench's rows
            const std::size_t base = extra.size();
            extra.resize(base + sig.size());
            integrate(bench.getPlant().getSystem(), s, p, sc, times, [&](const State& st) {
                for (std::size_t j = 0; j < sig.size(); ++j) extra[base + j].push_back(sig[j].value(st));
            });
            for (std::size_t j = 0; j < sig.size(); ++j) {
                const std::vector<double>* col = &extra[base + j];
                extraSignals.push_back({sig[j].name, sig[j].unit,
                                        [col, row](const State&) { return (*col)[std::min(*row, col->size() - 1)]; }});
            }
            continue;
        }
        sig.insert(sig.end(), extraSignals.begin(), extraSignals.end());
        r.trace = Recorder(sig);
        r.stats = integrate(bench.getPlant().getSystem(), s, p, sc, times, [&](const State& st) {
            r.trace.sample(st);
            ++*row;
        });
        r.events = bench.getPlant().getEventLog();
    }
    return r;
}

/** The bench `kind` on the scenario's tables and initial condition; the valve
bench is one rig per circuit (runValveBench). */
std::unique_ptr<Rig> makeRig(RigKind kind, const Parameters& p, const Scenario& sc) {
    switch (kind) {
        case RigKind::GearActuator:
            return std::make_unique<GearActuatorRig>(p, sc.inputs.at("i_1"), sc.inputs.at("i_2"), sc.gear0);
        case RigKind::GearActuatorMechanics:
            return std::make_unique<ActuatorMechanicsRig>(p, sc.inputs.at("p_1"), sc.inputs.at("p_2"), sc.gear0);
        case RigKind::ClutchActuator: return std::make_unique<ClutchActuatorRig>(p, sc.inputs.at("p_cp"));
        case RigKind::ClutchDyno: return std::make_unique<ClutchDyno>(p, sc.inputs.at("p_cp"), sc.omegaE0);
        case RigKind::ValveBench: break;
    }
    throw std::logic_error("makeRig: the valve bench runs one rig per circuit");
}

/** Integrates a rig from its initial state, stopping at every input breakpoint. */
ScenarioRunResult runRig(Rig& rig, const Parameters& p, const Scenario& sc, const std::vector<double>& times) {
    rig.getPlant().addBreakpoints(inputBreakpoints(sc));
    State s = rig.makeInitialState();
    ScenarioRunResult r;
    r.trace = Recorder(rig.getSignals());
    r.stats = integrate(
        rig.getPlant().getSystem(), s, p, sc, times, [&](const State& st) { r.trace.sample(st); },
        [&rig](const State& st) { return rig.describeMode(st); });
    r.events = rig.getPlant().getEventLog();
    return r;
}

/** The first sample at t = 0 and at least two samples (as Replay). */
void checkTimes(const MeasuredData& data) {
    const std::vector<double>& t = data.time();
    if (t.size() < 2) throw InputError(data.origin(), 0, "time", "needs at least two samples to replay");
    if (std::abs(t.front()) > 1e-9)
        throw InputError(data.origin(), 2, "time",
                         fmt::format("the first sample is at {} s; a replay starts at t0 = 0 s, where the initial "
                                     "state is defined (shift the time column)",
                                     t.front()));
}

/** Replaces the scenario's tables of `names` by the data's channels (those it has). */
void imposeChannels(SubsystemSetup& r, const MeasuredData& data, const std::vector<std::string>& names) {
    for (const std::string& name : names) {
        const MeasuredChannel* c = data.find(name);
        if (!c) continue;
        r.scenario.inputs[name] = replayTable(data.time(), *c);
        r.imposed.push_back(name);
    }
}

/** Gear changes from a gear_state channel: Engaged<k> → k, anything else → 0. */
std::vector<std::pair<double, int>> gearScheduleFrom(const MeasuredData& data, int gear0) {
    std::vector<std::pair<double, int>> gs;
    const MeasuredChannel* c = data.find("gear_state");
    if (!c) return gs;
    int last = gear0;
    for (std::size_t i = 0; i < c->values.size(); ++i) {
        const std::size_t level = std::size_t(std::lround(c->values[i]));
        const std::string name = level < c->levels.size() ? c->levels[level] : "";
        const int g = name.rfind("Engaged", 0) == 0 ? std::atoi(name.c_str() + 7) : 0;
        if (g != last && data.time()[i] > 0) gs.emplace_back(data.time()[i], g);
        last = g;
    }
    return gs;
}

}  // namespace

ScenarioRunResult runModelScenario(const Parameters& p, const Scenario& sc, const std::vector<double>& times) {
    if (!sc.rig) return runScenario(p, sc, {}, times);
    // The valves' dead time and hysteresis act on the currents of a bench as on the
    // driveline's (model/InputEffects); the driveline applies them itself.
    const Scenario acting = actingInputs(sc, p.effects);
    requireRigInputs(acting, rigInfo(*sc.rig));
    ScenarioRunResult r;
    if (*sc.rig == RigKind::ValveBench) {
        r = runValveBench(p, acting, times);
    } else {
        const std::unique_ptr<Rig> rig = makeRig(*sc.rig, p, acting);
        r = runRig(*rig, p, acting, times);
    }
    r.summary = {{"scenario", sc.name},
                 {"model", sc.modelName()},
                 {"duration_s", times.empty() ? sc.duration : times.back()},
                 {"stats", {{"steps", r.stats.steps}}},
                 {"events", {{"total", r.events.getEvents().size()}}},
                 {"samples", r.trace.getNumRows()}};
    r.timing = timingJson(r.stats);
    return r;
}

ReplaySetup makeModelReplay(const Scenario& base, const MeasuredData& data) {
    if (!base.rig) return makeReplay(base, data);
    SubsystemSetup ss = makeSubsystemReplay(SubsystemKind::Whole, base, data);
    return ReplaySetup{std::move(ss.scenario), std::move(ss.sampleTimes), std::move(ss.imposed)};
}

SubsystemSetup makeSubsystemReplay(SubsystemKind sub, const Scenario& base, const MeasuredData& data) {
    checkTimes(data);
    const std::string& f = data.origin();
    SubsystemSetup r;
    r.subsystem = sub;
    // A drivetrain-level scenario (no valve currents) is its own whole model.
    const bool drivetrainLevel = !base.rig && !base.hasInput("i_1") && !base.hasInput("i_2");
    if (sub == SubsystemKind::Whole && !base.rig && !drivetrainLevel) {
        ReplaySetup rs = makeReplay(base, data);
        r.scenario = std::move(rs.scenario);
        r.sampleTimes = std::move(rs.sampleTimes);
        r.imposed = std::move(rs.imposed);
        return r;
    }
    r.scenario = base;
    r.scenario.checks.clear();
    r.scenario.duration = data.time().back();
    r.scenario.outputDt.reset();
    r.scenario.origin = f + " (" + subsystemName(sub) + " replay on " + base.origin + ")";
    r.sampleTimes = data.time();
    auto need = [&](const std::string& name, const std::string& why) {
        if (!data.has(name) && !r.scenario.hasInput(name))
            throw InputError(
                f, 1, name,
                "missing boundary channel: " + why + " (the scenario '" + base.name + "' does not give it either)");
    };
    switch (sub) {
        case SubsystemKind::Whole:  // a bench scenario replayed as a whole, or a drivetrain-level one
            if (!drivetrainLevel) {
                imposeChannels(r, data, rigInfo(*base.rig).inputs);
                break;
            }
            [[fallthrough]];
        case SubsystemKind::Drivetrain: {
            if (base.rig)
                throw InputError(
                    base.origin, 0, "model",
                    std::string("--subsystem drivetrain needs a driveline scenario, not model: ") + base.modelName());
            need("T_e", "the engine torque drives the drivetrain");
            const bool automaton = base.hasInput("i_1") || base.hasInput("i_2");
            for (const char* k : {"i_1", "i_2", "rank"}) r.scenario.inputs.erase(k);
            imposeChannels(r, data, {"T_e", "T_w", "p_cp"});
            if (data.has("p_cp")) {  // the pressure drives the clutch actuator; a capacity table would compete
                r.scenario.inputs.erase("T_cM");
                r.scenario.inputs.erase("n_c");
            }
            if (automaton && r.scenario.gearSchedule.empty()) {
                if (!data.has("gear_state"))
                    throw InputError(f, 1, "gear_state",
                                     "missing: the drivetrain alone takes its gear changes from the scenario's "
                                     "gear_schedule or the data's gear_state, and '" +
                                         base.name + "' has neither");
                r.scenario.gearSchedule = gearScheduleFrom(data, base.gear0);
                r.imposed.push_back("gear_state");
            }
            auto& gs = r.scenario.gearSchedule;
            gs.erase(std::remove_if(gs.begin(), gs.end(), [&](const auto& e) { return e.first > data.time().back(); }),
                     gs.end());
            break;
        }
        case SubsystemKind::Gearbox:
            r.scenario.rig = base.rig == RigKind::ValveBench ? RigKind::ValveBench : RigKind::GearActuator;
            if (r.scenario.rig == RigKind::GearActuator) {
                need("i_1", "the gearbox alone is driven by both valve currents");
                need("i_2", "the gearbox alone is driven by both valve currents");
            } else if (!data.has("i_1") && !data.has("i_2") && !base.hasInput("i_1") && !base.hasInput("i_2")) {
                need("i_1", "the valve bench is driven by a valve current i_1 or i_2");
            }
            imposeChannels(r, data, {"i_1", "i_2"});
            break;
        case SubsystemKind::Clutch:
            r.scenario.rig = RigKind::ClutchActuator;
            need("p_cp", "the clutch actuator alone is driven by the clutch pressure");
            imposeChannels(r, data, {"p_cp"});
            break;
    }
    return r;
}

}  // namespace amt
