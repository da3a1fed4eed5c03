/** @file
`amtsim simulate` without its command line: the scenario, its inputs and the effective
parameters read and checked (prepareSimulation), then the run with its checks and the
provenance summary.json records (runSimulation). The CLI (apps/amtsim.cpp) and the Python
module's `amtsim.simulate` (python/) both call these, so their results are the same. */
#pragma once

#include "control/Controller.h"
#include "core/Simulation.h"
#include "model/Parameters.h"
#include "studies/Replay.h"
#include "studies/ScenarioChecks.h"
#include "studies/ScenarioRun.h"

#include <string>
#include <vector>

namespace amt {

/** The options of `amtsim simulate` that choose what runs. */
struct SimulateRequest {
    std::string scenarioFile;       ///< --scenario; "": the embedded default upshift_1_2
    std::string paramsFile;         ///< --params
    std::vector<std::string> sets;  ///< --set, in order
    std::string integrator;         ///< --integrator; "": the parameter's
    double accuracy = 0;            ///< --accuracy [-]; <= 0: the parameter's
    std::string inputsFile;         ///< --inputs (measured data replayed); "": none
};

/** A request read and checked: the scenario (with replayed inputs), its sample times and the
parameters (defaults -> --params -> the scenario's overrides -> --set -> validate). */
struct PreparedSimulation {
    ReplaySetup replay;  ///< replay.scenario is what runs
    Parameters params;
    bool bench = false;  ///< a bench scenario (`model:` a rig) runs on its own plant
};

/** @throws InputError for any bad input; nothing is simulated */
PreparedSimulation prepareSimulation(const SimulateRequest& rq);

/** The run of what prepareSimulation read and checked, with the summary of `amtsim simulate`
(the scenario's checks, the replay, the program, the scenario file, the parameters). With
`controller` (a driveline scenario only) that controller runs at `period` [s] in place of
the scenario's. @throws SimulationError on a solver failure, InputError for a controller on a
bench scenario */
ScenarioRunResult runSimulation(const PreparedSimulation& ps, const SimulateRequest& rq,
                                std::vector<CheckResult>& checks, const Simulation::Progress& progress = {},
                                const Controller* controller = nullptr, double period = 0);

}  // namespace amt
