#include "studies/ScenarioRun.h"

#include "control/ControlLoop.h"
#include "core/CouplingAccount.h"
#include "io/MeasuredData.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "studies/DrivelineSetup.h"
#include "studies/ShiftMetrics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace amt {

SolverOptions solverOptionsFrom(const Parameters& p, const Scenario& sc) {
    SolverOptions o;
    o.integrator = p.solver.integrator;
    o.accuracy = p.solver.accuracy;
    o.maxStep = p.solver.max_step;
    o.minStep = p.solver.min_step;
    o.jacobian = p.solver.jacobian;
    o.outputDt = sc.effectiveOutputDt(p);
    return o;
}

namespace {
const char* channelName(EnergyChannel c) {
    switch (c) {
        case EnergyChannel::Input: return "input";
        case EnergyChannel::Damping: return "damping";
        case EnergyChannel::ClutchSlip: return "clutch_slip";
        case EnergyChannel::Friction: return "friction";
        case EnergyChannel::Hydraulic: return "hydraulic";
        case EnergyChannel::Exchange: return "exchange";
    }
    return "other";
}

/** The "coupling" block of summary.json's "energy" (core/CouplingAccount.h). */
nlohmann::json couplingJson(const CouplingAccount& c) {
    nlohmann::json ports = nlohmann::json::object();
    for (const CouplingAccount::Term& t : c.getTerms())
        ports[t.label] = {{t.sideA + "_work_J", t.workA}, {t.sideB + "_work_J", t.workB}, {"residual_J", t.residual}};
    return {{"ports", ports},
            {"residual_J", c.residual()},
            {"throughput_J", c.throughput()},
            {"relative_residual", c.relativeResidual()},
            {"method",
             "independent of the balance above: at each port the two sides' powers are computed apart (a chamber's "
             "hydraulic side p*dV/dt from its pressure and volume law at the walls' pressure areas, its mechanical "
             "side the force it applies times the walls' speeds; the clutch lever's plate-side work against "
             "cr(xc1)*|fcb| times the plate speed) and agree at every instant in a consistent model; works by the "
             "trapezoidal rule over the output samples; relative_residual = |residual| / sum of |work| of both sides"}};
}

/** The "energy" block of summary.json (see ScenarioRun.h): the totals, every
labelled term, the boundary and the residual relative to the throughput. */
nlohmann::json energyJson(const EnergyAccount& e0, const EnergyAccount& e1, const CouplingAccount& coupling) {
    const double stored = e1.stored() - e0.stored();
    const double residual = e1.residual(e0);
    nlohmann::json j = {{"input_work_J", e1.inputWork},
                        {"boundary_work_J", e1.boundaryWork},
                        {"exchange_work_J", e1.exchangeWork},
                        {"stored_change_J", stored},
                        {"kinetic_initial_J", e0.kinetic},
                        {"kinetic_final_J", e1.kinetic},
                        {"elastic_initial_J", e0.elastic},
                        {"elastic_final_J", e1.elastic},
                        {"fluid_initial_J", e0.fluid},
                        {"fluid_final_J", e1.fluid},
                        {"damping_loss_J", e1.dampingLoss},
                        {"clutch_slip_loss_J", e1.clutchLoss},
                        {"friction_loss_J", e1.frictionLoss},
                        {"hydraulic_loss_J", e1.hydraulicLoss},
                        {"impulse_loss_J", e1.impulseLoss},
                        {"throughput_J", e1.throughput(e0)},
                        {"residual_J", residual},
                        {"relative_residual", e1.relativeResidual(e0)}};
    // The breakdown: a labelled term as "<label>_J" (stores: _initial_J and
    // _final_J); a channel's unlabelled rest as "<channel>_other_J" when the
    // channel also has labelled terms (else its total above is that rest).
    std::string inputs, exchange;
    for (std::size_t i = 0; i < e1.terms.size(); ++i) {
        const EnergyTerm& t = e1.terms[i];
        const double v0 = i < e0.terms.size() ? e0.terms[i].value : 0.0;
        if (t.kind == EnergyTerm::Kind::Store) {
            if (t.label.empty()) continue;
            j[t.label + "_initial_J"] = v0;
            j[t.label + "_final_J"] = t.value;
            continue;
        }
        std::string key = t.label;
        if (key.empty()) {
            const bool labelledSibling = std::any_of(e1.terms.begin(), e1.terms.end(), [&](const EnergyTerm& u) {
                return !u.label.empty() && u.kind == t.kind &&
                       (t.kind == EnergyTerm::Kind::Impulse || u.channel == t.channel);
            });
            if (!labelledSibling) continue;
            key =
                t.kind == EnergyTerm::Kind::Impulse ? "impulse_other" : std::string(channelName(t.channel)) + "_other";
        }
        j[key + "_J"] = t.value - v0;
        if (t.kind == EnergyTerm::Kind::Power && t.channel == EnergyChannel::Input)
            inputs += (inputs.empty() ? "" : ", ") + key;
        if (t.kind == EnergyTerm::Kind::Power && t.channel == EnergyChannel::Exchange)
            exchange += (exchange.empty() ? "" : ", ") + key;
    }
    j["boundary"] =
        "inputs = work across the plant boundary only (" + (inputs.empty() ? std::string("input") : inputs) +
        "): engine and load torques, imposed pressures on pistons, valve supply/tank ports ps*q_s - p0*q_t and "
        "solenoid forces kf*|i|*v_v; ports between elements (valve -> line -> chamber, oil -> piston) are "
        "internal; exchange = work the model's equations create without a store or loss (" +
        (exchange.empty() ? std::string("none") : exchange) +
        "), counted in input_work_J; residual = input_work - stored_change - losses; relative_residual = "
        "|residual| / throughput, throughput = sum of |work| of every input, exchange, loss and impulse term";
    if (!coupling.empty()) j["coupling"] = couplingJson(coupling);
    return j;
}
}  // namespace

namespace {
ScenarioRunResult runWith(const Parameters& p, const Scenario& sc, const Controller* controller,
                          const ControlLoop::Options& loopOptions, const Simulation::Progress& progress,
                          const std::vector<double>& sampleTimes) {
    // A controller in the loop (control/ControlLoop.h): its commands replace their tables.
    std::unique_ptr<ControlLoop> loop;
    Driveline::Attach attach;
    if (controller) attach = [&](Driveline& d) { loop = std::make_unique<ControlLoop>(d, *controller, loopOptions); };
    Driveline dl(p, drivelineConfig(controller ? withControllerCommands(sc, *controller) : sc), attach);
    SimTK::State s = dl.makeInitialState();
    if (loop) loop->start(s);
    ScenarioRunResult r;
    r.trace = Recorder(dl.getSignals());
    r.initialEnergy = dl.getNetwork().getEnergy(s);
    const SolverOptions opt = solverOptionsFrom(p, sc);
    Simulation sim(dl.getNetwork().getSystem(), opt);
    sim.setModeDescriber([&dl](const SimTK::State& st) { return dl.describeMode(st); });
    sim.setStateDescriber([&dl](const SimTK::State& st) { return describeSignals(dl, st); });
    if (progress) sim.setProgress(progress);
    CouplingAccount coupling(dl.getNetwork().getPlant().getCouplingPorts());
    const auto sampler = [&r, &coupling](const SimTK::State& st) {
        r.trace.sample(st);
        coupling.sample(st);
    };
    r.stats = sampleTimes.empty() ? sim.run(s, sc.duration, sampler) : sim.runAt(s, sampleTimes, sampler);
    r.finalEnergy = dl.getNetwork().getEnergy(s);
    r.events = dl.getNetwork().getEventLog();

    nlohmann::json fin;
    for (const Signal& sg : dl.getSignals())
        if (sg.text)
            fin[sg.name] = sg.text(s);
        else if (sg.name.rfind("omega_", 0) == 0)
            fin[sg.name] = sg.value(s);
    r.summary = {
        {"scenario", sc.name},
        {"duration_s", sc.duration},
        {"solver",
         {{"integrator", opt.integrator},
          {"accuracy", opt.accuracy},
          {"max_step_s", opt.maxStep},
          {"output_dt_s", opt.outputDt}}},
        {"stats",
         {{"steps", r.stats.steps},
          {"attempts", r.stats.attempts},
          {"realizations", r.stats.realizations},
          {"projections", r.stats.projections},
          {"error_test_failures", r.stats.errorTestFailures},
          {"convergence_failures", r.stats.convergenceFailures},
          {"newton_iterations", r.stats.newtonIterations},
          {"integrator_restarts", r.stats.restarts}}},
        {"events",
         {{"total", r.events.getEvents().size()},
          {"clutch", r.events.count("clutch")},
          {"gearbox", r.events.count("gearbox")},
          {"clutch_slip_reversals", dl.getClutch().getNumReversals()}}},
        {"energy", energyJson(r.initialEnergy, r.finalEnergy, coupling)},
        {"final", fin},
        {"samples", r.trace.getNumRows()},
    };
    r.timing = timingJson(r.stats);
    // The shift's figures of merit (studies/ShiftMetrics.h), as sweep's columns.
    ShiftMetricsOptions mo;
    mo.requestTime = shiftRequestTime(sc);
    r.summary["shift_metrics"] = shiftMetricsJson(computeShiftMetrics(r, p, mo));
    // A run of several shifts (a drive cycle): each in its own window.
    if (const std::vector<ShiftMetrics> each = computeEachShiftMetrics(r, p, sc); !each.empty())
        r.summary["shifts"] = eachShiftMetricsJson(each);
    if (!sampleTimes.empty()) {
        r.summary["duration_s"] = sampleTimes.back();
        r.summary["sampling"] = "given";
    }
    return r;
}
}  // namespace

ScenarioRunResult runScenario(const Parameters& p, const Scenario& sc, const Simulation::Progress& progress,
                              const std::vector<double>& sampleTimes) {
    const std::unique_ptr<Controller> controller = sc.controller ? makeController(*sc.controller) : nullptr;
    ControlLoop::Options o;
    if (sc.controller) o = {sc.controller->period, sc.controller->sensors};
    return runWith(p, sc, controller.get(), o, progress, sampleTimes);
}

ScenarioRunResult runScenarioWithController(const Parameters& p, const Scenario& sc, const Controller& controller,
                                            double period, const Simulation::Progress& progress,
                                            const std::vector<double>& sampleTimes, const ControllerSensors& sensors) {
    return runWith(p, sc, &controller, ControlLoop::Options{period, sensors}, progress, sampleTimes);
}

std::string describeSignals(const Driveline& dl, const SimTK::State& failed) {
    SimTK::State s = failed;
    std::string bad, rest;
    try {
        dl.getNetwork().getSystem().realize(s, SimTK::Stage::Acceleration);
    } catch (const std::exception&) {  // the failure itself says why
        rest = "(the state does not realize to accelerations; forces may be missing) ";
    }
    for (const Signal& sg : dl.getSignals()) {
        if (sg.text) continue;
        std::string item;
        try {
            const double v = sg.value(s);
            item = fmt::format("{} = {:.6g} {}", sg.name, v, sg.unit);
            (std::isfinite(v) ? rest : bad) += item + ", ";
        } catch (const std::exception&) {
            rest += sg.name + " = ?, ";
        }
    }
    std::string text = (bad.empty() ? "" : "non-finite: " + bad) + rest;
    if (text.size() > 2) text.resize(text.size() - 2);
    if (text.size() > 900) text = text.substr(0, 900) + "...";
    return text;
}

nlohmann::json timingJson(const RunStats& stats) {
    return {{"wall_time_s", stats.wallSeconds}, {"real_time_factor", stats.realTimeFactor()}};
}

std::string traceSidecar(const ScenarioRunResult& r) {
    std::vector<SidecarChannel> channels;
    for (const Signal& sg : r.trace.getSignals())
        if (!sg.text) channels.push_back({sg.name, sg.unit, std::nullopt});  // sigma unknown: a model has none
    std::optional<double> dt;
    if (!r.summary.contains("sampling") && r.summary.contains("solver"))
        dt = r.summary["solver"].value("output_dt_s", 0.0);
    std::string source = "simulated trace of scenario " + r.summary.value("scenario", std::string());
    if (r.summary.contains("program")) source += ", amtsim " + r.summary["program"].value("version", std::string());
    return sidecarYaml(channels, source, dt && *dt > 0 ? dt : std::nullopt);
}

void writeScenarioOutputs(const ScenarioRunResult& r, const Parameters& p, const std::string& dir) {
    ensureDirectory(dir);
    // Render everything first so a failure leaves no partial set behind.
    const std::string trace = r.trace.toCsv(), events = r.events.toCsv(), summary = r.summary.dump(2) + "\n",
                      timing = r.timing.dump(2) + "\n", sidecar = traceSidecar(r), params = parametersToYaml(p);
    // The sidecar first: a reader that finds the trace finds its units too.
    writeFileAtomically(dir + "/trace.meta.yaml", sidecar);
    writeFileAtomically(dir + "/trace.csv", trace);
    writeFileAtomically(dir + "/events.csv", events);
    writeFileAtomically(dir + "/summary.json", summary);
    writeFileAtomically(dir + "/params.yaml", params);
    writeFileAtomically(dir + "/timing.json", timing);
}

}  // namespace amt
