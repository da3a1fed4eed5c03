// The sensors between the plant and a sampled controller (control/Sensors.h,
// control/ControlLoop.h, a scenario's controller.sensors): an observing
// controller sees each sensor channel delayed by exactly the delay (also one
// that falls between two samples), rounded to its sensor's quantum, with
// noise of its sensor's σ; channels without a sensor reach it exact; a noisy
// run is byte-identical run to run; bad sensor settings are refused with one
// FILE:LINE: KEY: RULE line.
#include "control/Sensors.h"
#include "io/Scenario.h"
#include "studies/ScenarioRun.h"
#include "support/ParameterTesting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace amt;
using amt::testing::expectError;

namespace {

/** Reads omega_e, omega_c2 and gear_state, drives the engine at a constant torque
and logs what it read. The log is the test's window on the loop: mutable,
which a real controller must not be (each sample runs once in a run). */
class Observer : public Controller {
public:
    std::string name() const override { return "observer"; }
    const std::vector<std::string>& inputs() const override {
        static const std::vector<std::string> in{"omega_e", "omega_c2", "gear_state"};
        return in;
    }
    const std::vector<Command>& outputs() const override {
        static const std::vector<Command> out{Command::EngineTorque};
        return out;
    }
    int numStates() const override { return 0; }
    void initialize(double*, double* u) const override { u[0] = 40; }
    void step(double t, const double* y, double*, double* u) const override {
        seen.push_back({t, {y[0], y[1], y[2]}});
        u[0] = 40;  // N·m: the engine speeds up, so a delay shows in omega_e
    }
    struct Sample {
        double t;
        std::vector<double> y;
    };
    mutable std::vector<Sample> seen;
};

constexpr double kPeriod = 1e-3;

/** Engine and clutch-side shafts in neutral, clutch locked, rows every 0.5 ms. */
Scenario neutralRun() {
    return Scenario::loadString(
        "name: sensors\nduration: 0.08\noutput_dt: 5.0e-4\n"
        "initial: {omega_e: 300, gear: 0, clutch: locked}\n",
        "sensors.yaml");
}

struct Observed {
    ScenarioRunResult run;
    std::vector<Observer::Sample> seen;
};

Observed observe(const ControllerSensors& sensors) {
    Observer c;
    Observed o{runScenarioWithController(Parameters::defaults(), neutralRun(), c, kPeriod, {}, {}, sensors), {}};
    o.seen = c.seen;
    return o;
}

/** The trace's value of `name` at its row at time t [s] (t on the output grid). */
double atRow(const Recorder& tr, const std::string& name, double t) {
    const auto& time = tr.getTime();
    for (std::size_t i = 0; i < time.size(); ++i)
        if (std::abs(time[i] - t) < 1e-9) return tr.getColumn(name)[i];
    ADD_FAILURE() << "no row at t = " << t;
    return NAN;
}

}  // namespace

TEST(ControllerSensors, TheControllerSeesTheDelayedValue) {
    // 2 ms: two periods; 2.5 ms: between two samples (a measurement event of its own).
    for (const double delay : {2e-3, 2.5e-3}) {
        ControllerSensors sn;
        sn.delay = delay;
        const Observed o = observe(sn);
        const Recorder& tr = o.run.trace;
        ASSERT_GT(o.seen.size(), 70u);
        int late = 0;
        for (const Observer::Sample& k : o.seen) {
            const double tm = std::max(0.0, k.t - delay);  // before the start: the initial value
            EXPECT_EQ(k.y[0], atRow(tr, "omega_e", tm)) << "t = " << k.t << ", delay " << delay;
            EXPECT_EQ(k.y[1], atRow(tr, "omega_c2", tm)) << "t = " << k.t;
            EXPECT_EQ(k.y[2], atRow(tr, "gear_state", k.t)) << "t = " << k.t;  // no sensor: exact
            if (k.y[0] < atRow(tr, "omega_e", k.t) - 1e-3) ++late;
        }
        EXPECT_GT(late, 60);  // the engine speeds up: a delayed reading lags the truth
    }
}

TEST(ControllerSensors, TheControllerSeesTheQuantisedValue) {
    ControllerSensors sn;
    sn.quantise = true;
    const Observed o = observe(sn);
    const double qw = findSensor("omega_e")->quantum, qc = findSensor("omega_c2")->quantum;
    int rounded = 0;
    for (const Observer::Sample& k : o.seen) {
        const double we = atRow(o.run.trace, "omega_e", k.t), wc = atRow(o.run.trace, "omega_c2", k.t);
        EXPECT_EQ(k.y[0], qw * std::round(we / qw)) << "t = " << k.t;
        EXPECT_EQ(k.y[1], qc * std::round(wc / qc)) << "t = " << k.t;
        EXPECT_LE(std::abs(k.y[0] - we), qw / 2 + 1e-12);
        if (k.y[0] != we) ++rounded;
    }
    EXPECT_GT(rounded, 70);
}

TEST(ControllerSensors, NoiseHasTheSensorsSigmaAndIsDeterministic) {
    ControllerSensors sn;
    sn.noise = true;
    sn.seed = 3;
    const Observed a = observe(sn), b = observe(sn);
    double sum = 0, sum2 = 0;
    for (const Observer::Sample& k : a.seen) {
        const double e = k.y[0] - atRow(a.run.trace, "omega_e", k.t);
        sum += e;
        sum2 += e * e;
    }
    const double n = double(a.seen.size()), sigma = findSensor("omega_e")->sigma;
    EXPECT_LT(std::abs(sum / n), 4 * sigma / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(sum2 / n), sigma, 0.25 * sigma);  // 81 draws: the RMS within 25 %
    ASSERT_EQ(a.seen.size(), b.seen.size());
    for (std::size_t i = 0; i < a.seen.size(); ++i) EXPECT_EQ(a.seen[i].y, b.seen[i].y) << "sample " << i;
    EXPECT_EQ(a.run.trace.toCsv(), b.run.trace.toCsv());
    sn.seed = 4;  // another seed, other draws
    EXPECT_NE(observe(sn).seen[5].y[0], a.seen[5].y[0]);
}

TEST(ControllerSensors, ANoisyRunIsByteIdenticalRunToRun) {
    // The scenario's controller.sensors block reaches the loop: the suite's PI plugin on the engine speed.
    const std::string plugin = std::string(AMT_BINARY_DIR) + "/plugins/speed_pi_current.so";
    auto scenario = [&](const std::string& sensors) {
        return Scenario::loadString(
            "name: speed_pi\nduration: 0.3\noutput_dt: 1.0e-3\n"
            "initial: {omega_e: 300, gear: 0, clutch: locked}\n"
            "controller:\n  plugin: " +
                plugin + "\n  period: 1.0e-3\n  parameters: {w_ref: 320, kp: 2, ki: 20}\n" + sensors,
            "speed_pi.yaml");
    };
    const std::string noisy = "  sensors: {delay: 2.5e-3, quantise: true, noise_seed: 3}\n";
    const ScenarioRunResult clean = runScenario(Parameters::defaults(), scenario(""));
    const ScenarioRunResult a = runScenario(Parameters::defaults(), scenario(noisy));
    const ScenarioRunResult b = runScenario(Parameters::defaults(), scenario(noisy));
    EXPECT_EQ(a.trace.toCsv(), b.trace.toCsv());
    EXPECT_EQ(a.events.toCsv(), b.events.toCsv());
    EXPECT_NE(a.trace.getColumn("cmd_T_e"), clean.trace.getColumn("cmd_T_e"));  // it acted on other readings
}

TEST(ControllerSensors, BadSettingsAreRefusedWithTheirLine) {
    const std::string head =
        "name: x\nduration: 0.5\ninitial: {omega_e: 300, gear: 1, clutch: locked}\n"
        "controller:\n  type: amt_shift\n  shifts: [[0.1, 2]]\n";
    auto load = [&](const std::string& sensors) { return Scenario::loadString(head + sensors, "c.yaml"); };
    expectError([&] { load("  sensors: {delay: -1.0e-3}\n"); }, "c.yaml", 7, "controller.sensors.delay",
                "must be >= 0 s");
    expectError([&] { load("  sensors: {delay: .nan}\n"); }, "c.yaml", 7, "controller.sensors.delay", "finite");
    expectError([&] { load("  sensors: {quantise: 2}\n"); }, "c.yaml", 7, "controller.sensors.quantise",
                "expected true or false");
    expectError([&] { load("  sensors: {noise_seed: 1.5}\n"); }, "c.yaml", 7, "controller.sensors.noise_seed",
                "an integer >= 0");
    expectError([&] { load("  sensors: {noise_seed: -2}\n"); }, "c.yaml", 7, "controller.sensors.noise_seed",
                "an integer >= 0");
    expectError([&] { load("  sensors:\n    noise: 1\n"); }, "c.yaml", 8, "controller.sensors.noise",
                "unknown sensors key");
    expectError([&] { load("  sensors: 3\n"); }, "c.yaml", 7, "controller.sensors", "expected a map");
    const Scenario ok = load("  sensors: {delay: 2.0e-3, quantise: true, noise_seed: 3}\n");
    EXPECT_EQ(ok.controller->sensors.delay, 2e-3);
    EXPECT_TRUE(ok.controller->sensors.quantise);
    EXPECT_TRUE(ok.controller->sensors.noise);
    EXPECT_EQ(ok.controller->sensors.seed, 3u);
}
