#include "SimulateRun.h"

#include "AmtVersion.h"
#include "DataCommands.h"
#include "DefaultScenario.h"
#include "core/InputError.h"
#include "core/Text.h"
#include "io/MeasuredData.h"
#include "io/ParameterFile.h"
#include "io/Sha256.h"
#include "studies/SubsystemReplay.h"

#include <fmt/format.h>

namespace amt {

namespace {

/** What summary.json says of where a run came from: the program and its
version, the scenario file with the SHA-256 of its bytes (the embedded
default's own text when none was given) and the effective parameters, which
DIR/params.yaml holds loadable with --params. */
void recordProvenance(nlohmann::json& summary, const std::string& scenarioFile, const Parameters& p) {
    summary["program"] = {{"name", "amtsim"}, {"version", programVersion()}};
    if (scenarioFile.empty())
        summary["scenario_file"] = {
            {"path", "<default upshift_1_2>"},
            {"embedded", "the default scenario built into this amtsim from examples/scenarios/upshift_1_2.yaml"},
            {"sha256", sha256Hex(defaultScenarioText())}};
    else
        summary["scenario_file"] = {{"path", scenarioFile}, {"sha256", sha256Hex(detail::readTextFile(scenarioFile))}};
    summary["parameters"] = parametersToJson(p);
    summary["parameters_file"] = "params.yaml";
}

}  // namespace

PreparedSimulation prepareSimulation(const SimulateRequest& rq) {
    const Scenario base = loadScenario(rq.scenarioFile);
    PreparedSimulation ps;
    ps.bench = base.rig.has_value();
    // --inputs: the data file's input channels replace the scenario's (studies/Replay.h; a
    // bench's through studies/SubsystemReplay.h).
    ps.replay = rq.inputsFile.empty() ? ReplaySetup{base, {}, {}}
                                      : makeModelReplay(base, MeasuredData::readFile(rq.inputsFile));
    std::vector<std::string> sets = rq.sets;
    if (!rq.integrator.empty()) sets.push_back("solver.integrator=" + rq.integrator);
    if (rq.accuracy > 0) sets.push_back(fmt::format("solver.accuracy={:.17g}", rq.accuracy));
    ps.params = parameters(rq.paramsFile, ps.replay.scenario, sets);
    return ps;
}

ScenarioRunResult runSimulation(const PreparedSimulation& ps, const SimulateRequest& rq,
                                std::vector<CheckResult>& checks, const Simulation::Progress& progress,
                                const Controller* controller, double period) {
    const Scenario& sc = ps.replay.scenario;
    const Parameters& p = ps.params;
    if (controller && ps.bench)
        throw InputError(sc.origin, 0, "controller",
                         "a controller closes the loop of a driveline scenario, not of a bench");
    // A bench scenario runs on its own plant (it has no energy account of the driveline's form).
    ScenarioRunResult r = ps.bench ? runModelScenario(p, sc, ps.replay.sampleTimes)
                          : controller
                              ? runScenarioWithController(p, sc, *controller, period, progress, ps.replay.sampleTimes)
                              : runScenario(p, sc, progress, ps.replay.sampleTimes);
    if (!rq.inputsFile.empty()) r.summary["replay"] = {{"inputs_file", rq.inputsFile}, {"imposed", ps.replay.imposed}};
    // The scenario's acceptance checks (studies/ScenarioChecks).
    checks = evaluateChecks(sc, p, r);
    r.summary["checks"] = checksToJson(checks);
    recordProvenance(r.summary, rq.scenarioFile, p);
    return r;
}

}  // namespace amt
