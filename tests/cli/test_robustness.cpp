// Faults injected into whole runs (docs/verification.md "Robustness"): an impossible state
// reached during the run, a runaway input that breaks the solver, an
// interrupted run. Each stops with one line naming the time, the automaton
// state and the offending variable, exit 3 (or the signal), and leaves no
// file under a final name. Bad input files are test_cli's and the fuzz
// targets' (tests/fuzz).
#define AMT_CLI_SUITE "test_robustness"
#include "support/CliHarness.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>

using namespace amt::testing;

namespace {

/** No trace, events or summary under a final name, no temporary left over. */
void expectNothingWritten(const fs::path& out) {
    for (const char* f : {"trace.csv", "events.csv", "summary.json", "timing.json", "fig8.png"})
        EXPECT_FALSE(fs::exists(out / f)) << f;
    if (fs::exists(out))
        for (const auto& e : fs::directory_iterator(out)) ADD_FAILURE() << "left in the output: " << e.path();
}

// The gear actuator pushed from second gear to the left end by 2.1 A, with
// soft external stops (1e6 N/m) and a 2 mm line: the parameters pass their
// checks (V_1' > 0 between the rigid stops; with them the run goes through),
// but the tappet presses 0.1 mm into its soft stop and outer chamber 1 empties.
const char* kEmptying = R"(model: gear_actuator
name: chamber_empties
duration: 0.4
initial: {gear: 2}
inputs:
  i_1: 0
  i_2: [[0, 0], [0.01, 0], [0.02, 2.1]]
)";

/** The run's last message, which must be one line (exit 3: a solver failure). */
std::string failureLine(const Result& r) {
    EXPECT_EQ(r.status, 3) << r.err;
    const std::size_t at = r.err.rfind("amtsim: ");
    const std::string line = at == std::string::npos ? r.err : r.err.substr(at);
    EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << line;
    return line;
}

}  // namespace

TEST(Robustness, ChamberThatEmptiesStopsTheRunNamingTimeModeAndVolume) {
    const fs::path d = scratch("empties");
    write(d / "s.yaml", kEmptying);
    const Result r = run("simulate --quiet --no-plot --scenario " + (d / "s.yaml").string() +
                             " --set actuator.stop_law=compliant --set actuator.stop_stiffness=1e6"
                             " --set pipeline.lp=0.002 --out " +
                             (d / "out").string(),
                         d);
    const std::string line = failureLine(r);
    EXPECT_NE(line.find("simulation failed at t = 0.14"), std::string::npos) << line;
    // On the bench itself (until simulate ran every scenario on the driveline, which named gear=Engaged1).
    EXPECT_NE(line.find("mode: piston_tappet1 closed"), std::string::npos) << line;
    EXPECT_NE(line.find("tappet1_external closed"), std::string::npos) << line;
    EXPECT_NE(line.find("effective volume of chamber p_1"), std::string::npos) << line;
    EXPECT_NE(line.find("x_1 = -0.0123"), std::string::npos) << line;  // past x1_min = -12.2 mm
    expectNothingWritten(d / "out");
}

TEST(Robustness, RunawayInputIsASolverFailureNamingTheNonFiniteSignal) {
    const fs::path d = scratch("runaway");
    write(d / "s.yaml", R"(name: runaway
duration: 0.2
initial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}
inputs:
  T_e: [[0, 100], [0.05, 100], [0.06, 1.0e300]]
  T_w: 10
)");
    const Result r =
        run("simulate --quiet --no-plot --scenario " + (d / "s.yaml").string() + " --out " + (d / "out").string(), d);
    const std::string line = failureLine(r);
    EXPECT_NE(line.find("simulation failed at t = 0.0"), std::string::npos) << line;
    EXPECT_NE(line.find("mode: gear=Engaged1 clutch=locked"), std::string::npos) << line;
    EXPECT_NE(line.find("non-finite: "), std::string::npos) << line;
    expectNothingWritten(d / "out");
}

TEST(Robustness, InterruptedRunLeavesNoFinalFile) {
    const fs::path d = scratch("interrupted");
    const fs::path out = d / "out";
    const std::string cmd =
        kAmtsim + " simulate --quiet --no-plot --out " + out.string() + " >/dev/null 2>&1 & echo $!";
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    int pid = 0;
    ASSERT_EQ(std::fscanf(p, "%d", &pid), 1);
    ::pclose(p);
    std::this_thread::sleep_for(std::chrono::milliseconds(800));  // mid-run: the default run takes seconds
    ASSERT_EQ(::kill(pid, SIGTERM), 0);
    for (int k = 0; k < 100 && ::kill(pid, 0) == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    expectNothingWritten(out);
}
