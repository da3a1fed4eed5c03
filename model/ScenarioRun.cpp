#include "model/ScenarioRun.h"

#include "model/OutputFiles.h"

#include <cmath>

namespace amt {

SolverOptions solverOptionsFrom(const Parameters& p, const Scenario& sc) {
    SolverOptions o;
    o.integrator = p.solver.integrator;
    o.accuracy = p.solver.accuracy;
    o.maxStep = p.solver.max_step;
    o.minStep = p.solver.min_step;
    o.outputDt = sc.effectiveOutputDt(p);
    return o;
}

namespace {
nlohmann::json energyJson(const EnergyAccount& e0, const EnergyAccount& e1) {
    const double stored = e1.stored() - e0.stored();
    const double residual = e1.inputWork - stored - e1.dissipated();
    const double scale = std::max({std::abs(e1.inputWork), std::abs(stored), e1.dissipated(), 1e-300});
    return {{"input_work_J", e1.inputWork},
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
            {"residual_J", residual},
            {"relative_residual", std::abs(residual) / scale}};
}
} // namespace

ScenarioRunResult runScenario(const Parameters& p, const Scenario& sc,
                              const Simulation::Progress& progress) {
    Driveline dl(p, sc);
    SimTK::State s = dl.makeInitialState();
    ScenarioRunResult r;
    r.trace = Recorder(dl.getSignals());
    r.initialEnergy = dl.getNetwork().getEnergy(s);
    const SolverOptions opt = solverOptionsFrom(p, sc);
    Simulation sim(dl.getNetwork().getSystem(), opt);
    sim.setModeDescriber([&dl](const SimTK::State& st) { return dl.describeMode(st); });
    if (progress) sim.setProgress(progress);
    r.stats = sim.run(s, sc.duration, [&r](const SimTK::State& st) { r.trace.sample(st); });
    r.finalEnergy = dl.getNetwork().getEnergy(s);
    r.events = dl.getNetwork().getEventLog();

    nlohmann::json fin;
    for (const Signal& sg : dl.getSignals())
        if (sg.text) fin[sg.name] = sg.text(s);
        else if (sg.name.rfind("omega_", 0) == 0) fin[sg.name] = sg.value(s);
    r.summary = {
        {"scenario", sc.name},
        {"duration_s", sc.duration},
        {"solver",
         {{"integrator", opt.integrator}, {"accuracy", opt.accuracy}, {"max_step_s", opt.maxStep},
          {"output_dt_s", opt.outputDt}}},
        {"stats",
         {{"steps", r.stats.steps},
          {"attempts", r.stats.attempts},
          {"realizations", r.stats.realizations},
          {"projections", r.stats.projections},
          {"error_test_failures", r.stats.errorTestFailures},
          {"convergence_failures", r.stats.convergenceFailures},
          {"wall_time_s", r.stats.wallSeconds},
          {"real_time_factor", r.stats.realTimeFactor()}}},
        {"events",
         {{"total", r.events.getEvents().size()},
          {"clutch", r.events.count("clutch")},
          {"gearbox", r.events.count("gearbox")},
          {"clutch_slip_reversals", dl.getClutch().getNumReversals()}}},
        {"energy", energyJson(r.initialEnergy, r.finalEnergy)},
        {"final", fin},
        {"samples", r.trace.getNumRows()},
    };
    return r;
}

void writeScenarioOutputs(const ScenarioRunResult& r, const std::string& dir) {
    ensureDirectory(dir);
    // Render everything first so a failure leaves no partial set behind.
    const std::string trace = r.trace.toCsv(), events = r.events.toCsv(),
                      summary = r.summary.dump(2) + "\n";
    writeFileAtomically(dir + "/trace.csv", trace);
    writeFileAtomically(dir + "/events.csv", events);
    writeFileAtomically(dir + "/summary.json", summary);
}

} // namespace amt
