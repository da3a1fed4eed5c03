// Replay (`amtsim simulate --inputs`): sampling at given times leaves the
// solution unchanged, a replay of the model's own record reproduces it, the
// trace has exactly the file's sample times, and every data-format error is
// one line, exit 2, nothing written.
#include "io/MeasuredData.h"
#include "io/Scenario.h"
#include "io/TraceCsv.h"
#include "model/Parameters.h"
#include "studies/Replay.h"
#include "studies/ScenarioRun.h"
#include "studies/SensorModel.h"
#include "studies/Synth.h"

#define AMT_CLI_SUITE "test_replay"
#include "support/CliHarness.h"
#include "support/PaperScenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace amt::testing;

// A held channel (zero-order hold) keeps each sample's value up to the next
// sample where it changes, then steps within kHoldStep; a linear one ramps.
TEST(Replay, AHeldChannelStepsAtItsSamplesALinearOneRamps) {
    amt::MeasuredChannel c{"p_cp", "", 0, false, {0, 2e5, 2e5, 1e5}, {}, true};
    const std::vector<double> t{0, 1e-3, 2e-3, 3e-3};
    const amt::Table1D held = amt::replayTable(t, c);
    EXPECT_EQ(held(0.5e-3), 0);    // the first sample's value up to the second sample
    EXPECT_EQ(held(1e-3), 2e5);    // from the sample on, its value
    EXPECT_EQ(held(2.9e-3), 2e5);  // unchanged sample: no step
    EXPECT_EQ(held(3e-3 - amt::kHoldStep), 2e5);
    EXPECT_EQ(held(3e-3), 1e5);
    c.held = false;
    EXPECT_DOUBLE_EQ(amt::replayTable(t, c)(0.5e-3), 1e5);  // linear between samples
}

// Sampling at a given list equal to the uniform grid steps to the same
// targets, so the trace is the uniform one (the uniform path is unchanged).
TEST(Replay, GivenSampleTimesEqualToTheGridReproduceTheUniformRun) {
    amt::Scenario sc = paperUpshift();
    sc.duration = 0.15;  // through the clutch opening and first gear out
    const amt::Parameters p = paramsOf(sc);
    const amt::ScenarioRunResult u = amt::runScenario(p, sc);
    std::vector<double> grid;
    for (std::size_t k = 0; k < u.trace.getNumRows(); ++k) grid.push_back(u.trace.getTime()[k]);
    const amt::ScenarioRunResult g = amt::runScenario(p, sc, {}, grid);
    ASSERT_EQ(g.trace.getNumRows(), u.trace.getNumRows());
    EXPECT_EQ(g.trace.toCsv(), u.trace.toCsv());
    EXPECT_EQ(g.summary["sampling"], "given");
}

// The model's own noise-free 5 ms record replayed: every input breakpoint of
// the paper's tables lies on the 5 ms grid, so the replayed tables are the
// scenario's and the replayed outputs equal the record to a small fraction
// of the sensor noise (differences come only from the extra solver stops).
// Both runs at accuracy 1e-7: at the default 1e-6 the two runs' solver error
// alone reaches 320 Pa in p_2 at the engagement's pressure ripple (0.063 σ;
// 15 Pa at 1e-7, 5 Pa at 1e-8), which is the integrator's figure, not the replay's.
TEST(Replay, ReplayOfTheModelsOwnRecordReproducesIt) {
    const amt::Scenario sc = paperUpshift();
    amt::Parameters p = paramsOf(sc);
    p.solver.accuracy = 1e-7;
    amt::SynthOptions o;
    o.channels = "all";
    const amt::SynthResult rec = amt::synthesize(p, sc, o);
    const amt::ReplaySetup rp = amt::makeReplay(sc, rec.data);
    EXPECT_EQ(rp.imposed, (std::vector<std::string>{"T_e", "p_cp", "i_1", "i_2"}));
    const amt::ScenarioRunResult r = amt::runScenario(p, rp.scenario, {}, rp.sampleTimes);
    ASSERT_EQ(r.trace.getNumRows(), rec.data.numSamples());
    for (const amt::MeasuredChannel& c : rec.data.channels()) {
        const amt::SensorSpec* s = amt::findSensor(c.name);
        const std::vector<double>& y = r.trace.getColumn(c.name);
        double worst = 0;
        for (std::size_t i = 0; i < y.size(); ++i) worst = std::max(worst, std::abs(y[i] - c.values[i]));
        const double tol = s->input ? 1e-9 * (1 + std::abs(c.values.back())) : 0.05 * s->totalSigma();
        EXPECT_LE(worst, tol) << c.name;
    }
}

// End to end: irregular sample times come back exactly in trace.csv.
TEST(Replay, CliWritesTheFilesSampleTimes) {
    const fs::path d = scratch("times");
    write(d / "data.csv",
          "time,T_e,p_cp,omega_e\n0,200,0,420\n0.003,200,0,420\n0.0071,195,0,420\n0.0125,190,1e5,421\n"
          "0.02,180,2e5,421\n0.0333,170,3e5,421\n");
    write(d / "data.meta.yaml", "channels:\n  p_cp: {unit: Pa}\n  omega_e: {unit: rad/s, sigma: 0.3}\n");
    // p_cp without currents: the default scenario gives i_1, i_2.
    const Result r =
        run("simulate --quiet --no-plot --inputs " + (d / "data.csv").string() + " --out " + (d / "out").string(), d);
    ASSERT_EQ(r.status, 0) << r.err;
    const amt::TraceTable t = amt::TraceTable::readFile((d / "out/trace.csv").string());
    EXPECT_EQ(t.time(), (std::vector<double>{0, 0.003, 0.0071, 0.0125, 0.02, 0.0333}));
    // T_e imposed from the file: its value at the samples is the file's.
    EXPECT_NEAR(t.column("T_e").values[2], 195, 1e-9);
    EXPECT_NEAR(t.column("p_cp").values[0], 0, 1.0);  // the actuator pressure follows the imposed one
}

// Bad data: one line naming the file and the rule, exit 2, no output directory.
TEST(Replay, BadDataIsOneLineExit2NothingWritten) {
    const fs::path d = scratch("bad");
    write(d / "nocl.yaml",
          "name: noclutch\nduration: 0.05\ninitial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}\n"
          "inputs: {T_e: 100, T_w: 10}\n");
    struct Case {
        const char* name;
        std::string csv, sidecar, scenario, expect;
    };
    const std::vector<Case> cases{
        {"unsorted", "time,T_e,p_cp\n0,1,0\n0.02,1,0\n0.01,1,0\n", "", "", "time"},
        {"duplicate", "time,T_e,p_cp\n0,1,0\n0.01,1,0\n0.01,1,0\n", "", "", "time"},
        {"nan", "time,T_e,p_cp\n0,1,0\n0.01,nan,0\n", "", "", "T_e"},
        {"no_T_e", "time,p_cp,i_1\n0,0,0\n0.01,0,0\n", "", "", "T_e"},
        {"unknown_unit", "time,T_e,p_cp\n0,1,0\n0.01,1,0\n", "channels:\n  p_cp: {unit: psi}\n", "", "p_cp"},
        {"late_start", "time,T_e,p_cp\n0.01,1,0\n0.02,1,0\n", "", "", "t0 = 0"},
        {"no_clutch_input", "time,T_e\n0,100\n0.01,100\n", "", "nocl.yaml", "p_cp"},
        {"no_currents", "time,T_e,p_cp\n0,100,0\n0.01,100,0\n", "", "nocl.yaml", "i_1"},
        {"unknown_channel", "time,T_e,torque\n0,100,0\n0.01,100,0\n", "", "", "torque"},
    };
    for (const Case& c : cases) {
        const fs::path csv = d / (std::string(c.name) + ".csv"), out = d / (std::string(c.name) + "_out");
        write(csv, c.csv);
        if (!c.sidecar.empty()) write(d / (std::string(c.name) + ".meta.yaml"), c.sidecar);
        const std::string sc = c.scenario.empty() ? "" : " --scenario " + (d / c.scenario).string();
        const Result r = run("simulate --quiet --inputs " + csv.string() + sc + " --out " + out.string(), d);
        EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
        EXPECT_NE(r.err.find(csv.stem().string()), std::string::npos) << c.name << ": " << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
        EXPECT_FALSE(fs::exists(out)) << c.name;
    }
}
