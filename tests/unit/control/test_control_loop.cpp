// The controller in the loop (control/ControlLoop.h, control/PluginController.h):
// a plugin built by this suite (tests/plugins/speed_pi_controller.c) loaded
// from a scenario closes a PI loop on the engine speed; its held output changes
// only at sample instants (zero-order hold), reaches the plant the engine delay
// later, and two runs are byte-identical; bad controller settings are refused
// with one FILE:LINE: KEY: RULE line.
#include "control/ControllerSpec.h"
#include "io/Scenario.h"
#include "studies/ScenarioRun.h"
#include "support/ParameterTesting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace amt;
using amt::testing::expectError;
using amt::testing::writeTestFile;

namespace {

const std::string kPlugin = std::string(AMT_BINARY_DIR) + "/plugins/speed_pi_current.so";
const std::string kWrongAbi = std::string(AMT_BINARY_DIR) + "/plugins/speed_pi_wrong_abi.so";

/** Engine and clutch-side shafts in neutral (clutch locked, full clamp): the PI plugin on T_e. */
std::string speedScenario(const std::string& plugin, double period, const std::string& extra = "") {
    return "name: speed_pi\nduration: 1.2\noutput_dt: 1.0e-3\n"
           "initial: {omega_e: 300, gear: 0, clutch: locked}\n"
           "controller:\n  plugin: " +
           plugin + "\n  period: " + std::to_string(period) + "\n  parameters: {w_ref: 320, kp: 2, ki: 20" + extra +
           "}\n";
}

ScenarioRunResult run(const std::string& text, Parameters p = Parameters::defaults()) {
    const Scenario sc = Scenario::loadString(text, "speed_pi.yaml");
    return runScenario(p, sc);
}

bool atSample(double t, double period) {
    const double k = std::round(t / period);
    return std::abs(t - k * period) < 1e-9;
}

}  // namespace

TEST(ControlLoop, PluginClosesTheSpeedLoop) {
    const ScenarioRunResult r = run(speedScenario(kPlugin, 5e-3));
    const auto& we = r.trace.getColumn("omega_e");
    // The PI loop on J = Je + Jc1 + Jc2 + Jg1 settles on its reference without offset.
    EXPECT_NEAR(we.back(), 320.0, 0.5);
    EXPECT_GT(*std::max_element(we.begin(), we.end()), 320.5);  // ζ ≈ 0.45: it overshoots
    EXPECT_EQ(r.trace.getColumn("ctrl_mode").back(), 1.0);      // the plugin's mode: within its band
    EXPECT_EQ(r.trace.getColumn("ctrl_mode").front(), 0.0);
}

TEST(ControlLoop, OutputChangesOnlyAtSampleInstants) {
    const double period = 5e-3;
    const ScenarioRunResult r = run(speedScenario(kPlugin, period));
    const auto& t = r.trace.getTime();
    const auto& u = r.trace.getColumn("cmd_T_e");
    const auto& te = r.trace.getColumn("T_e");
    int changes = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
        // A change between two rows needs a sample instant in [t[i-1], t[i]) (a
        // row at a sample instant is the state the sample reads, before its output).
        const double k = std::ceil((t[i - 1] - 1e-9) / period);
        const bool sampleBetween = k * period < t[i] - 1e-9;
        if (u[i] != u[i - 1]) {
            ++changes;
            EXPECT_TRUE(sampleBetween) << "cmd_T_e changed between " << t[i - 1] << " and " << t[i] << " s";
        }
        EXPECT_EQ(te[i], u[i]) << "t = " << t[i];  // no engine delay: the engine gets the held value
    }
    EXPECT_GT(changes, 100);  // the loop is active: the output moves at most every 5 ms
}

TEST(ControlLoop, EngineDelayActsOnTheHeldCommand) {
    // 2 ms, and 10 ms = two periods (each delayed value lands on a later sample).
    for (const int rows : {2, 10}) {
        const double period = 5e-3, delay = rows * 1e-3;
        Parameters p = Parameters::defaults();
        p.effects.engine_delay = delay;
        const ScenarioRunResult r = run(speedScenario(kPlugin, period), p);
        const auto& t = r.trace.getTime();
        const auto& u = r.trace.getColumn("cmd_T_e");
        const auto& te = r.trace.getColumn("T_e");
        int compared = 0;
        for (std::size_t i = rows; i < t.size(); ++i) {
            // Rows at an instant where something switches are left out (pre/post-event).
            if (atSample(t[i], period) || atSample(t[i] - delay, period)) continue;
            EXPECT_EQ(te[i], u[i - rows]) << "t = " << t[i] << ", delay " << delay;  // T_e(t) = cmd(t − delay)
            ++compared;
        }
        EXPECT_GT(compared, 500);
    }
}

TEST(ControlLoop, RunsAreByteIdentical) {
    const ScenarioRunResult a = run(speedScenario(kPlugin, 1e-3));
    const ScenarioRunResult b = run(speedScenario(kPlugin, 1e-3));
    EXPECT_EQ(a.trace.toCsv(), b.trace.toCsv());
    EXPECT_EQ(a.events.toCsv(), b.events.toCsv());
}

TEST(ControlLoop, PluginProblemsNameTheKey) {
    // Built for another ABI version.
    expectError([&] { run(speedScenario(kWrongAbi, 1e-3)); }, "speed_pi.yaml", 6, "controller.plugin",
                "ABI version 99");
    // The plugin refuses a parameter it does not know.
    expectError([&] { run(speedScenario(kPlugin, 1e-3, ", kd: 1")); }, "speed_pi.yaml", 6, "controller.plugin",
                "unknown parameter");
    // No such library.
    expectError([&] { Scenario::loadString(speedScenario("/nonexistent/ctrl.so", 1e-3), "speed_pi.yaml"); },
                "speed_pi.yaml", 6, "controller.plugin", "no such file");
}

TEST(ControlLoop, BadSettingsAreRefusedWithTheirLine) {
    const std::string head = "name: x\nduration: 0.5\ninitial: {omega_e: 300, gear: 1, clutch: locked}\n";
    auto load = [&](const std::string& block) { return Scenario::loadString(head + block, "c.yaml"); };
    expectError([&] { load("controller:\n  type: pid\n"); }, "c.yaml", 5, "controller.type",
                "unknown controller type 'pid'");
    expectError([&] { load("controller:\n  type: amt_shift\n  period: 0\n  shifts: [[0.1, 2]]\n"); }, "c.yaml", 6,
                "controller.period", "must be > 0");
    expectError([&] { load("controller:\n  type: amt_shift\n  period: -1e-3\n"); }, "c.yaml", 6, "controller.period",
                "must be > 0");
    expectError([&] { load("controller:\n  type: plugin\n"); }, "c.yaml", 5, "controller.plugin", "missing");
    expectError([&] { load("controller:\n  type: amt_shift\n  parameters: {kp_x: .nan}\n"); }, "c.yaml", 6,
                "controller.parameters.kp_x", "finite");
    // The amt_shift's own rules, checked when the controller is made.
    auto make = [&](const std::string& block) { return makeController(*load(block).controller); };
    expectError([&] { make("controller:\n  type: amt_shift\n  shifts: [[0.1, 2]]\n  parameters: {kpx: 1}\n"); },
                "c.yaml", 7, "controller.parameters.kpx", "unknown amt_shift parameter");
    expectError([&] { make("controller:\n  type: amt_shift\n  shifts: [[0.1, 2]]\n  parameters: {kp_x: -5}\n"); },
                "c.yaml", 7, "controller.parameters.kp_x", "must be > 0");
    expectError([&] { make("controller:\n  type: amt_shift\n  shifts: [[0.1, 2], [0.3, 4]]\n"); }, "c.yaml", 6,
                "controller.shifts", "one side of neutral");
    expectError([&] { make("controller:\n  type: amt_shift\n"); }, "c.yaml", 4, "controller.shifts", "missing");
}
