// The driveline built from a plain configuration (model/DrivelineConfig.h),
// without a scenario: the paper's upshift written out as a DrivelineConfig
// runs bit for bit as examples/scenarios/upshift_1_2.yaml does through
// studies/DrivelineSetup and runScenario (to 0.25 s: through the whole shift,
// second gear is in at 0.2 s), so a mapping that chose another topology,
// table or initial state would show in the trace.
#include "model/Driveline.h"
#include "model/DrivelineConfig.h"
#include "studies/DrivelineSetup.h"
#include "studies/ScenarioRun.h"

#include "support/PaperScenario.h"

#include <gtest/gtest.h>

#include <string>

using namespace amt;
using amt::testing::paperUpshift;
using amt::testing::paramsOf;

namespace {

/** examples/scenarios/upshift_1_2.yaml, by hand. */
DrivelineConfig upshiftConfig() {
    DrivelineConfig c;
    c.clutch = ClutchDrive::ActuatorPressure;
    c.gearbox = GearboxDrive::Automaton;
    c.engineTorque = Table1D({0, 0.01, 0.05, 0.105, 0.125, 0.20, 0.40}, {200, 200, 90, 90, -20, -20, 200});
    c.loadTorque = Table1D::constant(20);
    c.clutchInput = Table1D({0, 0.02, 0.06, 0.10, 0.12, 0.20, 0.24, 0.28, 0.34, 0.40, 0.55},
                            {0, 0, 2.0e6, 2.45e6, 3.2e6, 3.2e6, 2.0e6, 1.4e6, 1.5e6, 1.75e6, 0});
    c.current1 = Table1D({0, 0.01, 0.02, 0.085, 0.10}, {0, 0, 1.2, 1.2, 2.1});
    c.current2 = Table1D::constant(0);
    c.initial.omegaE = 4020 * 3.14159265358979323846 / 30.0;  // rpm -> rad/s as io/Scenario
    c.initial.gear = 1;
    c.initial.clutch = InitialClutch::Locked;
    c.initial.steady = true;
    c.origin = "upshift by hand";
    return c;
}

}  // namespace

TEST(DrivelineConfig, UpshiftBuiltWithoutAScenarioRunsAsTheScenarioDoes) {
    const Scenario sc = paperUpshift(0.25);
    const Parameters p = paramsOf(sc);
    Driveline dl(p, upshiftConfig());
    ASSERT_NE(dl.getClutchActuator(), nullptr);
    ASSERT_NE(dl.getAutomaton(), nullptr);
    SimTK::State s = dl.makeInitialState();
    Recorder trace(dl.getSignals());
    SolverOptions o;
    o.integrator = p.solver.integrator;
    o.accuracy = p.solver.accuracy;
    o.maxStep = p.solver.max_step;
    o.minStep = p.solver.min_step;
    o.outputDt = 1.0e-3;  // the scenario's output_dt
    Simulation sim(dl.getNetwork().getSystem(), o);
    sim.run(s, 0.25, [&trace](const SimTK::State& st) { trace.sample(st); });

    const ScenarioRunResult viaScenario = runScenario(p, sc);
    ASSERT_EQ(trace.getNumRows(), viaScenario.trace.getNumRows());
    EXPECT_TRUE(trace.toCsv() == viaScenario.trace.toCsv()) << "the traces differ";
    EXPECT_TRUE(dl.getNetwork().getEventLog().toCsv() == viaScenario.events.toCsv()) << "the events differ";
}

// The mapping's topology for each clutch and gearbox form of a scenario.
TEST(DrivelineConfig, ScenarioInputsChooseTheTopology) {
    auto config = [](const std::string& inputs, const std::string& extra = "") {
        return drivelineConfig(Scenario::loadString(
            "duration: 0.3\ninitial: {engine_speed_rpm: 3000, gear: 2, clutch: slipping}\ninputs: " + inputs + "\n" +
                extra,
            "topology.yaml"));
    };
    const DrivelineConfig full = config("{T_e: 100}");
    EXPECT_EQ(full.clutch, ClutchDrive::FullClamp);
    EXPECT_EQ(full.gearbox, GearboxDrive::FixedGear);
    EXPECT_TRUE(full.loadTorque.empty());
    EXPECT_EQ(full.initial.clutch, InitialClutch::Slipping);
    EXPECT_EQ(full.initial.gear, 2);
    EXPECT_EQ(full.origin, "topology.yaml");
    EXPECT_EQ(config("{T_cM: 300}").clutch, ClutchDrive::CapacityTable);
    EXPECT_EQ(config("{n_c: 3000}").clutch, ClutchDrive::NormalForceTable);
    const DrivelineConfig pressure = config("{p_cp: 1.0e6}");
    EXPECT_EQ(pressure.clutch, ClutchDrive::ActuatorPressure);
    EXPECT_EQ(pressure.clutchInput(0.0), 1.0e6);
    const DrivelineConfig schedule = config("{T_cM: 300}", "gear_schedule: [[0.1, 0], [0.2, 3]]\n");
    EXPECT_EQ(schedule.gearbox, GearboxDrive::Schedule);
    ASSERT_EQ(schedule.gearSchedule.size(), 2u);
    EXPECT_EQ(schedule.gearSchedule[1].second, 3);
    const DrivelineConfig automaton = config("{i_1: 0, i_2: 1.5, rank: 2}");
    EXPECT_EQ(automaton.gearbox, GearboxDrive::Automaton);
    EXPECT_EQ(automaton.current2(0.0), 1.5);
    EXPECT_EQ(automaton.rank(0.0), 2.0);
}
