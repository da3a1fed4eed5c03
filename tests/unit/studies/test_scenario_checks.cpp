// The `checks:` block of scenario files (io/Scenario parses it,
// studies/ScenarioChecks evaluates it): every kind on a real drivetrain run
// against the rigid-body closed form and the scheduled event time; the
// damped-oscillation measure against an analytic damped sinusoid; the
// initial vehicle speed (`initial.omega_w`) and open-clutch start; every
// format error as a one-line InputError at file:line; and `amtsim simulate`
// writing the checks into summary.json, printing "checks: n/m passed" and
// exiting 4 with --strict when one fails.
#include "core/InputError.h"
#include "io/Scenario.h"
#include "model/Driveline.h"
#include "studies/DrivelineSetup.h"
#include "studies/ScenarioChecks.h"
#include "studies/ScenarioRun.h"

#define AMT_CLI_SUITE "test_scenario_checks"
#include "support/CliHarness.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

using namespace amt;

namespace {

namespace fs = std::filesystem;

bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

/** Expect Scenario::loadString(text, "f.yaml") to fail at `line` naming `key`, with `rule` in the message. */
void expectError(const std::string& text, int line, const std::string& key, const std::string& rule) {
    try {
        Scenario::loadString(text, "f.yaml");
        ADD_FAILURE() << "no InputError for " << key << " in\n" << text;
    } catch (const InputError& e) {
        const std::string w = e.what();
        EXPECT_EQ(e.line(), line) << w;
        EXPECT_EQ(e.key(), key) << w;
        EXPECT_TRUE(contains(w, "f.yaml:" + std::to_string(line) + ": " + key + ": ")) << w;
        EXPECT_TRUE(contains(w, rule)) << "expected '" << rule << "' in: " << w;
        EXPECT_FALSE(contains(w, "\n")) << w;
    }
}

// Lines 1-5; checks start on line 6.
const char* kHead =
    "duration: 0.3\n"
    "initial: {engine_speed_rpm: 3000, gear: 1, clutch: locked, steady: true}\n"
    "inputs: {T_e: 100, T_w: 20}\n"
    "gear_schedule: [[0.1, 0]]\n"
    "checks:\n";

/** ωe(t) of the rigid driveline in gear 1 (locked clutch, quasi-steady
twists): J·ω̇w = Te·r − Tw − bg·r²·ωw with J = (Je + Jc1 + Jc2 + Jg1)·r² +
Jg2 + Jw referred to the secondary shaft, ωe = r·ωw. */
double rigidOmegaE(const Parameters& p, double omegaE0, double t) {
    const DrivetrainParams& d = p.drivetrain;
    const double r = p.gearbox.r1;
    const double J = (d.Je + d.Jc1 + d.Jc2 + d.Jg1) * r * r + d.Jg2 + d.Jw;
    const double c = d.bg * r * r;
    const double wInf = (100.0 * r - 20.0) / c;  // the speed where the bearing loss balances the drive
    const double w0 = omegaE0 / r;
    return r * (wInf + (w0 - wInf) * std::exp(-c * t / J));
}

struct Outcome {
    Scenario sc;
    Parameters p;
    ScenarioRunResult r;
    std::vector<CheckResult> checks;
};

Outcome runText(const std::string& text) {
    Outcome x{Scenario::loadString(text, "run.yaml"), Parameters::defaults(), {}, {}};
    x.sc.applyParameterOverrides(x.p);
    x.p.validate();
    x.r = runScenario(x.p, x.sc);
    x.checks = evaluateChecks(x.sc, x.p, x.r);
    return x;
}

}  // namespace

TEST(ScenarioChecks, ParsesEveryKind) {
    const Scenario s = Scenario::loadString(std::string(kHead) + R"(
  - name: gear out
    event: {subsystem: gearbox, from: Engaged1, to: Neutral}
    window: [0.05, 0.15]
  - count: {subsystem: clutch, to: locked}
    range: [0, 2]
  - value: omega_e
    at: 0.2
    above: 10
  - max: {a: omega_e, b: omega_w, factor: 2.5}
    window: [0, 0.3]
    range: [-1, 1]
  - min: T_c
    window: [0.1, 0.2]
    below: 5
    above: -5
  - difference: {a: omega_e, b: omega_w, factor: gearbox.r1}
    window: [0, 0.09]
    below: 0.5
  - oscillation: omega_w
    measure: damping
    window: [0.1, 0.3]
    range: [0.1, 0.2]
  - final: gear_state
    equals: Neutral
)",
                                            "f.yaml");
    ASSERT_EQ(s.checks.size(), 8u);
    using K = ScenarioCheck::Kind;
    const auto& c = s.checks;
    EXPECT_EQ(c[0].kind, K::Event);
    EXPECT_EQ(c[0].name, "gear out");
    EXPECT_EQ(c[0].key, "checks[1]");
    EXPECT_EQ(c[0].line, 7);
    EXPECT_EQ(c[0].subsystem, "gearbox");
    EXPECT_EQ(c[0].from, "Engaged1");
    EXPECT_EQ(c[0].to, "Neutral");
    EXPECT_DOUBLE_EQ(c[0].t0, 0.05);
    EXPECT_DOUBLE_EQ(c[0].t1, 0.15);
    EXPECT_EQ(c[1].kind, K::Count);
    EXPECT_EQ(c[1].name, "count 2");  // default name: kind and position
    EXPECT_TRUE(c[1].from.empty());
    EXPECT_EQ(c[1].to, "locked");
    EXPECT_DOUBLE_EQ(c[1].hi, 2);
    EXPECT_EQ(c[2].kind, K::Value);
    ASSERT_TRUE(c[2].at.has_value());
    EXPECT_DOUBLE_EQ(*c[2].at, 0.2);
    EXPECT_DOUBLE_EQ(c[2].lo, 10);
    EXPECT_TRUE(std::isinf(c[2].hi));
    EXPECT_EQ(c[3].kind, K::Max);
    EXPECT_EQ(c[3].a, "omega_e");
    EXPECT_EQ(c[3].b, "omega_w");
    EXPECT_DOUBLE_EQ(c[3].factor, 2.5);
    EXPECT_TRUE(c[3].factorKey.empty());
    EXPECT_EQ(c[4].kind, K::Min);
    EXPECT_DOUBLE_EQ(c[4].lo, -5);
    EXPECT_DOUBLE_EQ(c[4].hi, 5);
    EXPECT_EQ(c[5].kind, K::Difference);
    EXPECT_EQ(c[5].factorKey, "gearbox.r1");
    EXPECT_FALSE(c[5].at.has_value());
    EXPECT_DOUBLE_EQ(c[5].hi, 0.5);
    EXPECT_EQ(c[6].kind, K::Oscillation);
    EXPECT_EQ(c[6].measure, "damping");
    EXPECT_EQ(c[6].a, "omega_w");
    EXPECT_EQ(c[7].kind, K::Final);
    EXPECT_EQ(c[7].equals, "Neutral");
    EXPECT_TRUE(Scenario::loadString(kHead, "f.yaml").checks.empty());
}

TEST(ScenarioChecks, FormatErrorsNameFileLineAndKey) {
    const std::string h = kHead;
    expectError(h + "  - value: omega_e\n    at: 0.1\n    rnage: [0, 1]\n", 8, "checks[1].rnage",
                "did you mean 'range'");
    expectError(h + "  - value: omega_e\n    max: omega_e\n    at: 0.1\n    below: 1\n", 7, "checks[1].max",
                "one kind per check");
    expectError(h + "  - name: nothing\n", 6, "checks[1]", "missing: the check kind");
    expectError(h + "  - max: omega_e\n    below: 1\n", 6, "checks[1].window", "needs window");
    expectError(h + "  - max: omega_e\n    window: [0.1, 0.4]\n    below: 1\n", 7, "checks[1].window",
                "t1 <= duration");
    expectError(h + "  - max: omega_e\n    window: [0.2, 0.1]\n    below: 1\n", 7, "checks[1].window", "t0 <= t1");
    expectError(h + "  - value: omega_e\n    at: 0.5\n    below: 1\n", 7, "checks[1].at", "[0, duration = 0.3]");
    expectError(h + "  - value: omega_e\n    at: 0.1\n    range: [2, 1]\n", 8, "checks[1].range", "must not exceed");
    expectError(h + "  - value: omega_e\n    at: 0.1\n", 6, "checks[1].range", "missing: the accepted values");
    expectError(h + "  - value: omega_e\n    at: 0.1\n    range: [0, 1]\n    below: 2\n", 9, "checks[1].below",
                "not both");
    expectError(h + "  - difference: {a: omega_e, b: omega_w, factor: gearbox.r9}\n    at: 0.1\n    below: 1\n", 6,
                "checks[1].difference.factor", "unknown parameter key 'gearbox.r9'");
    expectError(h + "  - difference: {a: omega_e, b: omega_w, factor: solver.integrator}\n    at: 0.1\n    below: 1\n",
                6, "checks[1].difference.factor", "is not a number");
    expectError(h + "  - difference: omega_e\n    at: 0.1\n    below: 1\n", 6, "checks[1].difference",
                "expected a map {a, b, factor}");
    expectError(h + "  - difference: {a: omega_e, b: omega_w}\n    at: 0.1\n    window: [0, 0.1]\n    below: 1\n", 6,
                "checks[1].at", "exactly one of at");
    expectError(h + "  - value: {a: omega_e, factor: 2}\n    at: 0.1\n    below: 1\n", 6, "checks[1].value.factor",
                "needs a signal b");
    expectError(h + "  - oscillation: omega_e\n    measure: frequncy\n    window: [0, 0.3]\n    below: 1\n", 7,
                "checks[1].measure", "did you mean 'frequency'");
    expectError(h + "  - final: omega_e\n    equals: 3\n", 6, "checks[1].final", "gear_state or clutch_state");
    expectError(h + "  - event: {subsystem: gearbox}\n    window: [0, 0.2]\n    at: 0.1\n", 8, "checks[1].at",
                "does not apply to a check of kind event");
    expectError(h + "  - event: {to: Neutral}\n    window: [0, 0.2]\n", 6, "checks[1].event.subsystem", "missing");
    expectError(h + "  - event: {subsystem: gearbox, form: Engaged1}\n    window: [0, 0.2]\n", 6,
                "checks[1].event.form", "did you mean 'from'");
    expectError(h + "  - count: {subsystem: gearbox}\n    range: [0, one]\n", 7, "checks[1].range",
                "expected a number");
    expectError(h + "  oops: 1\n", 6, "checks", "expected a list of checks");
    expectError(h + "  - [1, 2]\n", 6, "checks[1]", "expected a map");
}

TEST(ScenarioChecks, InitialVehicleSpeedRules) {
    const Scenario s = Scenario::loadString(
        "duration: 1\ninitial: {engine_speed_rpm: 1500, gear: 1, clutch: open, omega_w: 0}\n", "f.yaml");
    ASSERT_TRUE(s.omegaW0.has_value());
    EXPECT_EQ(*s.omegaW0, 0.0);
    EXPECT_FALSE(Scenario::loadString(kHead, "f.yaml").omegaW0.has_value());
    expectError("duration: 1\ninitial:\n  engine_speed_rpm: 1500\n  gear: 1\n  clutch: locked\n  omega_w: 10\n", 6,
                "initial.omega_w", "implied");
    expectError("duration: 1\ninitial:\n  engine_speed_rpm: 1500\n  gear: 1\n  clutch: open\n  omega_w: -1\n", 6,
                "initial.omega_w", ">= 0");
}

TEST(ScenarioChecks, InitialVehicleSpeedSetsTheSecondarySide) {
    const Parameters P = Parameters::defaults();
    auto initialState = [&P](const std::string& initial, const std::string& inputs) {
        const Scenario s =
            Scenario::loadString("duration: 0.1\ninitial: " + initial + "\ninputs: " + inputs + "\n", "f.yaml");
        auto dl = std::make_unique<Driveline>(P, drivelineConfig(s));
        const SimTK::State st = dl->makeInitialState();
        return std::make_pair(std::move(dl), st);
    };
    // Standing start: first gear in, clutch open by p_cp(0) = 3.2 MPa, car at rest.
    const auto [dl, st] =
        initialState("{engine_speed_rpm: 1500, gear: 1, clutch: open, omega_w: 0}", "{T_e: 0, T_w: 0, p_cp: 3.2e6}");
    const ShaftNetwork& n = dl->getNetwork();
    EXPECT_NEAR(n.getSpeed(st, Driveline::E), 1500 * M_PI / 30, 1e-9);
    EXPECT_NEAR(n.getSpeed(st, Driveline::C1), 1500 * M_PI / 30, 1e-9);
    for (int b : {Driveline::C2, Driveline::G1, Driveline::G2, Driveline::W}) EXPECT_EQ(n.getSpeed(st, b), 0.0) << b;
    EXPECT_EQ(dl->getClutch().getStateName(st), "open");
    // Engine slower than the main shaft: the clutch slips backward.
    const auto [db, sb] = initialState("{omega_e: 50, gear: 2, clutch: slipping, omega_w: 100}", "{T_e: 0, T_cM: 10}");
    EXPECT_NEAR(db->getNetwork().getSpeed(sb, Driveline::G1), 100 * P.gearbox.r2, 1e-9);
    EXPECT_EQ(db->getClutch().getMode(sb), ClutchMode::SlipBackward);
    // "open" with a clamped clutch (no p_cp: the full clamp load) is an input error.
    try {
        initialState("{engine_speed_rpm: 1500, gear: 1, clutch: open, omega_w: 0}", "{T_e: 0}");
        ADD_FAILURE() << "no InputError";
    } catch (const InputError& e) {
        EXPECT_EQ(e.key(), "initial.clutch");
        EXPECT_TRUE(contains(e.what(), "an open start needs TcM = 0")) << e.what();
    }
}

TEST(ScenarioChecks, MeasuresADampedSinusoid) {
    // y = 3 + A·e^(−ζωn t)·sin(ωd t + φ), sampled at 1 kHz like a trace.
    const double fn = 14.0, zeta = 0.15, wn = 2 * M_PI * fn, wd = wn * std::sqrt(1 - zeta * zeta), A = 5;
    std::vector<double> t, y;
    for (int i = 0; i <= 1000; ++i) {
        t.push_back(1e-3 * i);
        const double tau = t.back() - 0.1;
        y.push_back(3.0 + (tau > 0 ? A * std::exp(-zeta * wn * tau) * std::sin(wd * tau) : 0.0));
    }
    const Oscillation o = measureOscillation(t, y, 0.0, 1.0);
    std::printf("  f %.5f Hz (exact %.5f), zeta %.5f (exact %.5f), amplitude %.4f, %d extrema\n", o.frequency,
                wd / (2 * M_PI), o.damping, zeta, o.amplitude, o.extrema);
    EXPECT_NEAR(o.frequency, wd / (2 * M_PI), 2e-3 * wd / (2 * M_PI));
    EXPECT_NEAR(o.damping, zeta, 0.01 * zeta);
    // Half the first swing: the first peak and the first trough.
    const double peak =
        A * std::exp(-zeta * wn * std::atan2(std::sqrt(1 - zeta * zeta), zeta) / wd) * std::sqrt(1 - zeta * zeta);
    const double trough = peak * std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(o.amplitude, 0.5 * (peak + trough), 2e-3 * A);
    EXPECT_GE(o.extrema, 8);
    // A window with one swing cannot give a frequency.
    const Oscillation s = measureOscillation(t, y, 0.0, 0.12);
    EXPECT_TRUE(std::isnan(s.frequency));
    EXPECT_TRUE(std::isnan(s.damping));
    EXPECT_LT(s.extrema, 4);
}

TEST(ScenarioChecks, EveryKindOnADrivetrainRun) {
    // Rigid motion in gear 1 until the scheduled neutral at 0.1 s (the shaft
    // twists follow the slowly falling acceleration: ωe − r1·ωw ≈ 6e-5 rad/s).
    const Parameters P = Parameters::defaults();
    const double w0 = 3000 * M_PI / 30;
    const double we05 = rigidOmegaE(P, w0, 0.05), we0505 = rigidOmegaE(P, w0, 0.0505), we09 = rigidOmegaE(P, w0, 0.09);
    const std::string text =
        std::string(kHead) + fmt::format(R"(  - event: {{subsystem: gearbox, from: Engaged1, to: Neutral}}
    window: [0.099, 0.101]
  - event: {{subsystem: gearbox, to: Neutral}}
    window: [0.2, 0.3]
  - count: {{subsystem: gearbox}}
    range: [1, 1]
  - count: {{subsystem: clutch}}
    below: 0
  - value: omega_e
    at: 0.05
    range: [{:.9f}, {:.9f}]
  - value: omega_e
    at: 0.0505
    range: [{:.9f}, {:.9f}]
  - value: omega_e
    at: 0.05
    above: {:.9f}
  - max: omega_e
    window: [0, 0.09]
    range: [{:.9f}, {:.9f}]
  - min: omega_e
    window: [0, 0.09]
    below: {:.9f}
  - difference: {{a: omega_e, b: omega_w, factor: gearbox.r1}}
    at: 0.05
    below: 1.0e-3
  - difference: {{a: omega_e, b: omega_w, factor: 3.286}}
    window: [0, 0.09]
    below: 1.0e-3
  - difference: {{a: omega_e, b: omega_w, factor: gearbox.r2}}
    at: 0.05
    below: 1.0
  - final: gear_state
    equals: Neutral
  - final: clutch_state
    equals: slipping
)",
                                         we05 - 1e-3, we05 + 1e-3, we0505 - 1e-3, we0505 + 1e-3, we05 + 1e-2,
                                         we09 - 1e-3, we09 + 1e-3, w0 + 1e-3);
    const Outcome x = runText(text);
    ASSERT_EQ(x.checks.size(), 14u);
    for (const CheckResult& c : x.checks)
        std::printf("  %-14s %-5s %.9g  %s\n", c.name.c_str(), c.passed ? "pass" : "FAIL", c.value, c.limit.c_str());
    const std::vector<bool> want{true, false, true, true, true,  true, false,
                                 true, true,  true, true, false, true, false};
    for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(x.checks[i].passed, want[i]) << x.checks[i].name;
    EXPECT_NEAR(x.checks[0].value, 0.1, 1e-12);  // the scheduled time, exactly
    EXPECT_NEAR(x.checks[1].value, 0.1, 1e-12);  // outside its window: the first matching event
    EXPECT_EQ(x.checks[2].value, 1);
    EXPECT_NEAR(x.checks[4].value, we05, 1e-4);
    EXPECT_NEAR(x.checks[5].value, we0505, 1e-4);  // between samples: interpolated
    EXPECT_NEAR(x.checks[7].value, we09, 1e-4);    // monotonic rise: the max is at the window's end
    EXPECT_NEAR(x.checks[8].value, w0, 1e-9);      // and the min at its start
    EXPECT_NEAR(x.checks[11].value, (P.gearbox.r1 - P.gearbox.r2) * we05 / P.gearbox.r1, 1e-3);
    EXPECT_EQ(x.checks[12].text, "Neutral");
    EXPECT_EQ(x.checks[13].text, "locked");
    EXPECT_EQ(x.checks[13].limit, "== slipping");
    EXPECT_EQ(countPassed(x.checks), 10);
    const nlohmann::json j = checksToJson(x.checks);
    ASSERT_EQ(j.size(), 14u);
    EXPECT_EQ(j[0]["name"], "event 1");
    EXPECT_EQ(j[0]["passed"], true);
    EXPECT_EQ(j[12]["value"], "Neutral");
    EXPECT_EQ(j[1]["limit"], "gearbox * -> Neutral in [0.2, 0.3] s");
}

TEST(ScenarioChecks, SignalMissingFromTheRunIsAnInputErrorAtItsLine) {
    const Scenario sc = Scenario::loadString(std::string(kHead) +
                                                 "  - value: omega_e\n    at: 0.1\n    above: 0\n"
                                                 "  - max: x_p\n    window: [0, 0.1]\n    below: 1\n",
                                             "run.yaml");
    Parameters p = Parameters::defaults();
    const ScenarioRunResult r = runScenario(p, sc);
    try {
        evaluateChecks(sc, p, r);
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        const std::string w = e.what();
        EXPECT_EQ(e.line(), 9) << w;
        EXPECT_EQ(e.key(), "checks[2].max");
        EXPECT_TRUE(contains(w, "run.yaml:9: checks[2].max: signal 'x_p' is not in this run's trace")) << w;
        EXPECT_TRUE(contains(w, "omega_e")) << w;  // the available signals are listed
    }
}

TEST(ScenarioChecks, CliWritesChecksAndStrictExitsFour) {
    using namespace amt::testing;
    const fs::path d = scratch("strict");
    write(d / "s.yaml",
          std::string(kHead) +
              "  - name: gear out\n    event: {subsystem: gearbox, to: Neutral}\n    window: [0.05, 0.15]\n"
              "  - name: too late\n    event: {subsystem: gearbox, to: Neutral}\n    window: [0.2, 0.3]\n");
    const std::string args = "simulate --scenario " + (d / "s.yaml").string() + " --out ";
    const Result r = run(args + (d / "a").string(), d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(contains(r.out, "checks: 1/2 passed")) << r.out;
    EXPECT_TRUE(contains(r.out, "FAILED too late")) << r.out;
    const auto j = nlohmann::json::parse(slurp(d / "a/summary.json"));
    ASSERT_EQ(j["checks"].size(), 2u);
    EXPECT_EQ(j["checks"][0]["passed"], true);
    EXPECT_EQ(j["checks"][1]["passed"], false);
    EXPECT_NEAR(j["checks"][1]["value"].get<double>(), 0.1, 1e-12);

    const Result s = run(args + (d / "b").string() + " --strict --quiet", d);
    EXPECT_EQ(s.status, 4) << s.err;
    EXPECT_TRUE(s.out.empty()) << s.out;
    EXPECT_TRUE(fs::exists(d / "b/summary.json"));  // the outputs are written all the same
    EXPECT_TRUE(fs::exists(d / "b/trace.csv"));

    // A passing set under --strict exits 0.
    write(d / "ok.yaml", std::string(kHead) + "  - final: gear_state\n    equals: Neutral\n");
    EXPECT_EQ(
        run("simulate --strict --quiet --scenario " + (d / "ok.yaml").string() + " --out " + (d / "c").string(), d)
            .status,
        0);

    // A signal this run does not have: bad input, nothing written.
    write(d / "bad.yaml", std::string(kHead) + "  - max: p_cp\n    window: [0, 0.1]\n    below: 1\n");
    const Result b =
        run("simulate --quiet --scenario " + (d / "bad.yaml").string() + " --out " + (d / "e").string(), d);
    EXPECT_EQ(b.status, 2);
    EXPECT_TRUE(contains(b.err, "bad.yaml:6: checks[1].max: signal 'p_cp'")) << b.err;
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1) << b.err;
    EXPECT_FALSE(fs::exists(d / "e/summary.json"));
}
