#include "studies/SubsystemReplay.h"

#include "rigs/ValveBench.h"
#include "model/ClutchActuator.h"
#include "model/Effects.h"
#include "model/GearboxHydraulics.h"
#include "core/InputError.h"
#include "studies/DrivelineSetup.h"
#include "studies/Replay.h"
#include "model/ShaftNetwork.h"
#include "core/SimTKUsing.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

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

/** The input tables a bench model reads. */
std::vector<std::string> benchInputs(const std::string& model) {
    if (model == "valve_bench" || model == "gear_actuator") return {"i_1", "i_2"};
    if (model == "gear_actuator_mechanics") return {"p_1", "p_2"};
    if (model == "clutch_actuator" || model == "clutch_dyno") return {"p_cp"};
    return {};
}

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

void requireInput(const Scenario& sc, const std::string& name, const std::string& why) {
    if (!sc.hasInput(name))
        throw InputError(sc.origin, 0, "inputs." + name, "missing: " + why + " (model: " + sc.model + ")");
}

/** Signals of circuit k's valve and line (MODEL.md §9 names), appended to `sig`. */
void addCircuitSignals(std::vector<Signal>& sig, int k, const PressureControlValve* v, const Pipeline* l) {
    const std::string n = std::to_string(k);
    sig.push_back({"i_" + n, "A", [v](const State& s) { return v->getCurrent(s); }});
    sig.push_back({"x_v" + n, "m", [v](const State& s) { return v->getXv(s); }});
    sig.push_back({"p_c" + n, "Pa", [v](const State& s) { return v->getPc(s); }});
    sig.push_back({"p_u" + n, "Pa", [l](const State& s) { return l->getPu(s); }});
    sig.push_back({"q_" + n, "m^3/s", [l](const State& s) { return l->getQ(s); }});
}

/** Valve-bench signals of circuit k: valve, line and the blocked chamber p_k. */
std::vector<Signal> valveBenchSignals(const ValveBench& b, int k) {
    std::vector<Signal> sig;
    addCircuitSignals(sig, k, &b.getValve(), &b.getPipeline());
    sig.push_back({"p_" + std::to_string(k), "Pa", [&b](const State& s) { return b.getChamberPressure(s); }});
    return sig;
}

/** valve_bench: one blocked-chamber bench per circuit with a current table.
The benches are separate plants; the second one's samples are merged into
the first one's rows (same sample times). */
ScenarioRunResult runValveBench(const Parameters& p, const Scenario& sc, const std::vector<double>& times) {
    std::vector<int> circuits;
    for (int k : {1, 2})
        if (sc.hasInput("i_" + std::to_string(k))) circuits.push_back(k);
    if (circuits.empty())
        throw InputError(sc.origin, 0, "inputs.i_1", "missing: a valve bench needs the current i_1 and/or i_2");
    ScenarioRunResult r;
    std::vector<std::vector<double>> extra;  // columns of the later benches
    std::vector<Signal> extraSignals;
    auto row = std::make_shared<std::size_t>(0);
    for (std::size_t c = circuits.size(); c-- > 0;) {
        const int k = circuits[c];
        const Table1D cur = sc.inputs.at("i_" + std::to_string(k));
        ValveBenchOptions o;
        o.circuit = k;
        ValveBench bench(p, [cur](double t) { return cur(t); }, o);
        bench.getPlant().addBreakpoints(inputBreakpoints(sc));
        State s = bench.makeInitialState();
        std::vector<Signal> sig = valveBenchSignals(bench, k);
        if (c > 0) {  // a later circuit: keep its columns for the first bench's rows
            const std::size_t base = extra.size();
            extra.resize(base + sig.size());
            integrate(bench.getPlant().getSystem(), s, p, sc, times, [&](const State& st) {
                for (std::size_t j = 0; j < sig.size(); ++j) extra[base + j].push_back(sig[j].value(st));
            });
            for (std::size_t j = 0; j < sig.size(); ++j) {
                const std::vector<double>* col = &extra[base + j];
                extraSignals.push_back({sig[j].name, sig[j].unit, [col, row](const State&) {
                                            return (*col)[std::min(*row, col->size() - 1)];
                                        }});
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

/** The actuator's body and chamber signals (MODEL.md §9 names), appended to `sig`. */
void addActuatorSignals(std::vector<Signal>& sig, const GearActuator* act) {
    for (ActuatorChambers::Chamber c :
         {ActuatorChambers::P1, ActuatorChambers::P2, ActuatorChambers::P1i, ActuatorChambers::P2i})
        sig.push_back({ActuatorChambers::name(c), "Pa", [act, c](const State& st) { return act->getPressure(st, c); }});
    sig.push_back({"x_p", "m", [act](const State& st) { return act->getPistonPosition(st); }});
    sig.push_back({"x_1", "m", [act](const State& st) { return act->getTappet1Position(st); }});
    sig.push_back({"x_2", "m", [act](const State& st) { return act->getTappet2Position(st); }});
    sig.push_back({"v_p", "m/s", [act](const State& st) { return act->getPistonSpeed(st); }});
}

/** The stop of initial.gear as (xp, x1, x2) [m]: odd gears left, even right, 0 centred (as the driveline). */
std::array<double, 3> gearStop(const ActuatorParams& a, int gear) {
    if (gear == 0) return {{0.0, 0.0, 0.0}};
    if (gear % 2) return {{a.x1_min, a.x1_min, 0.0}};
    return {{a.x2_max, 0.0, a.x2_max}};
}

/** gear_actuator: both circuits and the free piston and tappets. */
ScenarioRunResult runGearActuator(const Parameters& p, const Scenario& sc, const std::vector<double>& times) {
    requireInput(sc, "i_1", "the gear actuator needs both valve currents i_1 and i_2");
    requireInput(sc, "i_2", "the gear actuator needs both valve currents i_1 and i_2");
    const Table1D i1 = sc.inputs.at("i_1"), i2 = sc.inputs.at("i_2");
    Plant plant(1.0);
    GearboxHydraulics h(plant, p, [i1](double t) { return i1(t); }, [i2](double t) { return i2(t); },
                        GearboxHydraulicsSpec::from(p));
    plant.addBreakpoints(inputBreakpoints(sc));
    State s = plant.finalize();
    s.setTime(0);
    const std::array<double, 3> x = gearStop(p.actuator, sc.gear0);
    h.initializeAtCurrents(s, x[0], x[1], x[2]);
    std::vector<Signal> sig;
    for (int k : {1, 2}) addCircuitSignals(sig, k, &h.valve(k), &h.pipeline(k));
    const GearActuator* act = &h.actuator();
    addActuatorSignals(sig, act);
    ScenarioRunResult r;
    r.trace = Recorder(sig);
    r.stats = integrate(plant.getSystem(), s, p, sc, times, [&](const State& st) { r.trace.sample(st); },
                        [act](const State& st) { return act->describeContacts(st); });
    r.events = plant.getEventLog();
    return r;
}

/** gear_actuator_mechanics: the piston, tappets and chambers, each outer chamber k held
at its set point p_k(t) by a pressure-controlled supply (no valves, no lines; the hoses'
C/2 stays lumped in V′_k). The supply delivers the flow the chamber's volume change and
orifice take plus the compliance flow that brings p_k to the set point as a first-order
lag, ṗ_k = (p_set − p_k)/kMechanicsSupplyLag (paper eq. 10 solved for the inflow), so the
chamber pressure does not sag with the piston's speed. Seal friction and entrained air
act as on the vehicle. */
ScenarioRunResult runGearActuatorMechanics(const Parameters& p, const Scenario& sc, const std::vector<double>& times) {
    requireInput(sc, "p_1", "the actuator mechanics are driven by both supply pressures p_1 and p_2");
    requireInput(sc, "p_2", "the actuator mechanics are driven by both supply pressures p_1 and p_2");
    const std::array<Table1D, 2> supply{{sc.inputs.at("p_1"), sc.inputs.at("p_2")}};
    const GearboxHydraulicsSpec spec = GearboxHydraulicsSpec::from(p);
    Plant plant(1.0);
    GearActuator act(plant, p.actuator, ActuatorChambersParams::from(p), makeChamberOil(OilModel(p.oil, spec.oil)),
                     spec.actuator);
    const ActuatorChambers* ch = &act.getChambers();
    for (int k : {1, 2}) {
        const auto c = k == 1 ? ActuatorChambers::P1 : ActuatorChambers::P2;
        const Table1D set = supply[std::size_t(k - 1)];
        act.setInflow(k, [ch, c, k, set](const State& st) {
            const double pk = ch->getPressure(st, c);
            const double compliance = ch->getEffectiveVolume(st, c) * ch->getOil().invBulkModulus(pk);  // V′/β [m³/Pa]
            return ch->getOrificeFlow(st, k) + ch->getVolumeRate(st, c) +
                   compliance * (set(st.getTime()) - pk) / kMechanicsSupplyLag;
        });
    }
    plant.addBreakpoints(inputBreakpoints(sc));
    State s = plant.finalize();
    s.setTime(0);
    plant.updAux().applyZWeights(s);
    const std::array<double, 3> x = gearStop(p.actuator, sc.gear0);
    const double p1 = supply[0](0.0), p2 = supply[1](0.0);
    act.initialize(s, x[0], x[1], x[2], {{p1, p2, p1, p2}});
    std::vector<Signal> sig;
    addActuatorSignals(sig, &act);
    ScenarioRunResult r;
    r.trace = Recorder(sig);
    r.stats = integrate(plant.getSystem(), s, p, sc, times, [&](const State& st) { r.trace.sample(st); },
                        [&act](const State& st) { return act.describeContacts(st); });
    r.events = plant.getEventLog();
    return r;
}

/** clutch_actuator: the clutch actuator alone. */
ScenarioRunResult runClutchActuator(const Parameters& p, const Scenario& sc, const std::vector<double>& times) {
    requireInput(sc, "p_cp", "the clutch actuator needs the pressure p_cp");
    const Table1D pcp = sc.inputs.at("p_cp");
    Plant plant;
    ClutchActuator act(plant, p, [pcp](double t) { return pcp(t); });
    plant.addBreakpoints(inputBreakpoints(sc));
    State s = plant.finalize();
    s.setTime(0);
    act.settle(s);
    plant.updAux().applyZWeights(s);
    plant.getSystem().realize(s, Stage::Acceleration);
    const ClutchActuator* a = &act;
    ScenarioRunResult r;
    r.trace = Recorder({{"p_cp", "Pa", [a](const State& st) { return a->getPressure(st); }},
                        {"x_c1", "m", [a](const State& st) { return a->getPistonPosition(st); }},
                        {"x_c2", "m", [a](const State& st) { return a->getPlateLift(st); }},
                        {"n_c", "N", [a](const State& st) { return a->getNormalForce(st); }},
                        {"T_cM", "N*m", [a](const State& st) { return a->getCapacity(st); }}});
    r.stats = integrate(plant.getSystem(), s, p, sc, times, [&](const State& st) { r.trace.sample(st); });
    r.events = plant.getEventLog();
    return r;
}

/** clutch_dyno: the clutch actuator closing the friction clutch between the
dyno's input flywheel (kDynoInputInertia, at initial.engine_speed_rpm) and
its output flywheel (kDynoOutputInertia, at rest). The slip falls from the
input speed to the lock as the torque TcM·(1 + slope·|Δω|) (the μ(slip)
effect, as Driveline::capacity) spins the output up and the input down;
locked, the two turn together. */
ScenarioRunResult runClutchDyno(const Parameters& p, const Scenario& sc, const std::vector<double>& times) {
    requireInput(sc, "p_cp", "the clutch dyno closes its clutch with the pressure p_cp");
    const Table1D pcp = sc.inputs.at("p_cp");
    Plant plant;
    ClutchActuator act(plant, p, [pcp](double t) { return pcp(t); });
    ShaftNetwork net(plant);
    const int in = net.addInertia("dyno_in", kDynoInputInertia), out = net.addInertia("dyno_out", kDynoOutputInertia);
    const double slope = p.effects.clutch_mu_slip_slope;
    const ShaftNetwork* n = &net;
    const ClutchActuator* a = &act;
    const FrictionClutch& clutch = net.addClutch("clutch", in, out, [a, n, in, out, slope](const State& st) {
        return a->getCapacity(st) * muSlipFactor(slope, n->getSpeed(st, in) - n->getSpeed(st, out));  // TcM(nc), MODEL.md §2–3
    });
    plant.addBreakpoints(inputBreakpoints(sc));
    State s = plant.finalize();
    s.setTime(0);
    net.setSpeed(s, in, sc.omegaE0);
    net.setSpeed(s, out, 0.0);
    act.settle(s);
    plant.updAux().applyZWeights(s);
    net.initializeClutches(s);
    plant.getSystem().realize(s, Stage::Acceleration);
    const FrictionClutch* c = &clutch;
    ScenarioRunResult r;
    r.trace = Recorder({{"omega_e", "rad/s", [n, in](const State& st) { return n->getSpeed(st, in); }},
                        {"omega_c2", "rad/s", [n, out](const State& st) { return n->getSpeed(st, out); }},
                        {"p_cp", "Pa", [a](const State& st) { return a->getPressure(st); }},
                        {"x_c1", "m", [a](const State& st) { return a->getPistonPosition(st); }},
                        {"x_c2", "m", [a](const State& st) { return a->getPlateLift(st); }},
                        {"n_c", "N", [a](const State& st) { return a->getNormalForce(st); }},
                        {"T_cM", "N*m", [a](const State& st) { return a->getCapacity(st); }},
                        {"T_c", "N*m", [c](const State& st) { return c->getTorque(st); }}});
    r.stats = integrate(plant.getSystem(), s, p, sc, times, [&](const State& st) { r.trace.sample(st); },
                        [c](const State& st) { return "clutch " + c->getStateName(st); });
    r.events = plant.getEventLog();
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
        r.scenario.inputs[name] = Table1D(data.time(), c->values);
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
    if (sc.model == "driveline") return runScenario(p, sc, {}, times);
    // The valves' dead time and hysteresis act on the currents of a bench as on the
    // driveline's (model/InputEffects); the driveline applies them itself.
    const Scenario acting = actingInputs(sc, p.effects);
    ScenarioRunResult r = sc.model == "valve_bench"               ? runValveBench(p, acting, times)
                          : sc.model == "gear_actuator"           ? runGearActuator(p, acting, times)
                          : sc.model == "gear_actuator_mechanics" ? runGearActuatorMechanics(p, acting, times)
                          : sc.model == "clutch_dyno"             ? runClutchDyno(p, acting, times)
                                                                  : runClutchActuator(p, acting, times);
    r.summary = {{"scenario", sc.name},
                 {"model", sc.model},
                 {"duration_s", times.empty() ? sc.duration : times.back()},
                 {"stats", {{"steps", r.stats.steps}}},
                 {"events", {{"total", r.events.getEvents().size()}}},
                 {"samples", r.trace.getNumRows()}};
    r.timing = timingJson(r.stats);
    return r;
}

ReplaySetup makeModelReplay(const Scenario& base, const MeasuredData& data) {
    if (base.model == "driveline") return makeReplay(base, data);
    SubsystemSetup ss = makeSubsystemReplay(SubsystemKind::Whole, base, data);
    return ReplaySetup{std::move(ss.scenario), std::move(ss.sampleTimes), std::move(ss.imposed)};
}

SubsystemSetup makeSubsystemReplay(SubsystemKind sub, const Scenario& base, const MeasuredData& data) {
    checkTimes(data);
    const std::string& f = data.origin();
    SubsystemSetup r;
    r.subsystem = sub;
    // A drivetrain-level scenario (no valve currents) is its own whole model.
    const bool drivetrainLevel = base.model == "driveline" && !base.hasInput("i_1") && !base.hasInput("i_2");
    if (sub == SubsystemKind::Whole && base.model == "driveline" && !drivetrainLevel) {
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
            throw InputError(f, 1, name, "missing boundary channel: " + why + " (the scenario '" + base.name +
                                             "' does not give it either)");
    };
    switch (sub) {
        case SubsystemKind::Whole:  // a bench scenario replayed as a whole, or a drivetrain-level one
            if (!drivetrainLevel) {
                imposeChannels(r, data, benchInputs(base.model));
                break;
            }
            [[fallthrough]];
        case SubsystemKind::Drivetrain: {
            if (base.model != "driveline")
                throw InputError(base.origin, 0, "model",
                                 "--subsystem drivetrain needs a driveline scenario, not model: " + base.model);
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
                                     "gear_schedule or the data's gear_state, and '" + base.name + "' has neither");
                r.scenario.gearSchedule = gearScheduleFrom(data, base.gear0);
                r.imposed.push_back("gear_state");
            }
            auto& gs = r.scenario.gearSchedule;
            gs.erase(std::remove_if(gs.begin(), gs.end(), [&](const auto& e) { return e.first > data.time().back(); }),
                     gs.end());
            break;
        }
        case SubsystemKind::Gearbox:
            r.scenario.model = base.model == "valve_bench" ? "valve_bench" : "gear_actuator";
            if (r.scenario.model == "gear_actuator") {
                need("i_1", "the gearbox alone is driven by both valve currents");
                need("i_2", "the gearbox alone is driven by both valve currents");
            } else if (!data.has("i_1") && !data.has("i_2") && !base.hasInput("i_1") && !base.hasInput("i_2")) {
                need("i_1", "the valve bench is driven by a valve current i_1 or i_2");
            }
            imposeChannels(r, data, {"i_1", "i_2"});
            break;
        case SubsystemKind::Clutch:
            r.scenario.model = "clutch_actuator";
            need("p_cp", "the clutch actuator alone is driven by the clutch pressure");
            imposeChannels(r, data, {"p_cp"});
            break;
    }
    return r;
}

}  // namespace amt
