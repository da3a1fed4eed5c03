// Scenario files: parsing, inputs, parameter overrides, and every error rule.
#include "io/ParameterFile.h"
#include "io/Scenario.h"

#include "support/ParameterTesting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

using amt::InputError;
using amt::Parameters;
using amt::Scenario;
using amt::testing::contains;
using amt::testing::expectError;

namespace {

namespace fs = std::filesystem;

fs::path tmpDir() { return amt::testing::testTmpDir("scenario"); }

std::string writeFile(const std::string& name, const std::string& text) {
    return amt::testing::writeTestFile("scenario", name, text);
}

/// A valid scenario with one line replaced (1-based `lineNo`), for targeted errors.
const char* kBase =
    "name: base\n"                                  // 1
    "duration: 0.6\n"                               // 2
    "initial:\n"                                    // 3
    "  engine_speed_rpm: 4020\n"                    // 4
    "  gear: 1\n"                                   // 5
    "  clutch: locked\n"                            // 6
    "inputs:\n"                                     // 7
    "  T_e: [[0, 200], [0.01, 200], [0.05, 90]]\n"  // 8
    "  T_w: 20\n"                                   // 9
    "gear_schedule: [[0.1, 0], [0.2, 2]]\n";        // 10

std::string withLine(int lineNo, const std::string& replacement) {
    std::string out;
    std::string s = kBase;
    int n = 1;
    std::size_t pos = 0;
    while (pos < s.size()) {
        const std::size_t e = s.find('\n', pos);
        const std::string line = s.substr(pos, e - pos);
        out += (n == lineNo ? replacement : line) + "\n";
        pos = e + 1;
        ++n;
    }
    return out;
}

/// Scenario text that must fail at `line` of file `name` with key/rule.
std::string expectScenarioError(const std::string& name, const std::string& text, int line, const std::string& key,
                                const std::string& ruleSub) {
    const std::string path = writeFile(name, text);
    return expectError([&] { Scenario::loadFile(path); }, path, line, key, ruleSub);
}

}  // namespace

TEST(Scenario, FullValidFileParses) {
    const std::string path = writeFile("upshift_1_2.yaml",
                                       "name: upshift_1_2          # string\n"
                                       "description: \"The paper's 1->2 upshift (Fig. 8)\"\n"
                                       "duration: 0.6\n"
                                       "output_dt: 2.0e-3\n"
                                       "initial:\n"
                                       "  engine_speed_rpm: 4020\n"
                                       "  gear: 1\n"
                                       "  clutch: locked\n"
                                       "  steady: false\n"
                                       "inputs:\n"
                                       "  T_e: [[0, 200], [0.01, 200], [0.05, 90]]\n"
                                       "  T_w: 20\n"
                                       "  T_cM:\n"
                                       "    - [0, 600]\n"
                                       "    - [0.1, 0]\n"
                                       "  p_cp: [[0, 0], [0.1, 3.0e6]]\n"
                                       "  i_1: [[0, 0], [0.02, 1.5]]\n"
                                       "  i_2: 0\n"
                                       "  rank: 1\n"
                                       "gear_schedule: [[0.1, 0], [0.2, 2]]\n"
                                       "parameters: {drivetrain: {kcg: 3000}, solver: {integrator: rkmerson}}\n");
    const Scenario s = Scenario::loadFile(path);
    EXPECT_EQ(s.name, "upshift_1_2");
    EXPECT_EQ(s.description, "The paper's 1->2 upshift (Fig. 8)");
    EXPECT_EQ(s.origin, path);
    EXPECT_DOUBLE_EQ(s.duration, 0.6);
    ASSERT_TRUE(s.outputDt.has_value());
    EXPECT_DOUBLE_EQ(*s.outputDt, 2e-3);
    EXPECT_NEAR(s.omegaE0, 4020 * M_PI / 30, 1e-9);
    EXPECT_NEAR(s.omegaE0, 420.97, 0.01);
    EXPECT_EQ(s.gear0, 1);
    EXPECT_EQ(s.clutch0, "locked");
    EXPECT_FALSE(s.steady);

    EXPECT_EQ(s.inputs.size(), 7u);
    for (const char* n : {"T_e", "T_w", "T_cM", "p_cp", "i_1", "i_2", "rank"}) EXPECT_TRUE(s.hasInput(n)) << n;
    EXPECT_FALSE(s.hasInput("n_c"));
    EXPECT_DOUBLE_EQ(s.input("T_e", 0.0), 200);
    EXPECT_DOUBLE_EQ(s.input("T_e", 0.03), 145);
    EXPECT_DOUBLE_EQ(s.input("T_e", 0.5), 90);  // held after the last row
    EXPECT_DOUBLE_EQ(s.input("T_w", 0.3), 20);
    EXPECT_DOUBLE_EQ(s.input("T_cM", 0.05), 300);
    EXPECT_DOUBLE_EQ(s.input("p_cp", 0.05), 1.5e6);
    EXPECT_DOUBLE_EQ(s.input("i_1", 0.01), 0.75);

    ASSERT_EQ(s.gearSchedule.size(), 2u);
    EXPECT_DOUBLE_EQ(s.gearSchedule[0].first, 0.1);
    EXPECT_EQ(s.gearSchedule[0].second, 0);
    EXPECT_DOUBLE_EQ(s.gearSchedule[1].first, 0.2);
    EXPECT_EQ(s.gearSchedule[1].second, 2);

    EXPECT_DOUBLE_EQ(s.nextBreakpointAfter(0.0), 0.01);
    EXPECT_DOUBLE_EQ(s.nextBreakpointAfter(0.01), 0.02);
    EXPECT_DOUBLE_EQ(s.nextBreakpointAfter(0.05), 0.1);
    EXPECT_DOUBLE_EQ(s.nextBreakpointAfter(0.1), 0.2);
    EXPECT_EQ(s.nextBreakpointAfter(0.2), std::numeric_limits<double>::infinity());

    Parameters p;
    EXPECT_DOUBLE_EQ(s.effectiveOutputDt(p), 2e-3);
    s.applyParameterOverrides(p);
    EXPECT_DOUBLE_EQ(p.drivetrain.kcg, 3000);
    EXPECT_EQ(p.solver.integrator, "rkmerson");
    EXPECT_DOUBLE_EQ(p.drivetrain.kec, 32000);
}

TEST(Scenario, MinimalFileAndDefaults) {
    const Scenario s = Scenario::loadString("duration: 1\ninitial: {omega_e: 100, gear: 0, clutch: open}\n",
                                            "examples/scenarios/launch_1.yaml");
    EXPECT_EQ(s.name, "launch_1");  // from the origin's stem
    EXPECT_TRUE(s.description.empty());
    EXPECT_DOUBLE_EQ(s.omegaE0, 100);
    EXPECT_EQ(s.gear0, 0);
    EXPECT_EQ(s.clutch0, "open");
    EXPECT_TRUE(s.steady);
    EXPECT_FALSE(s.outputDt.has_value());
    EXPECT_TRUE(s.inputs.empty());
    EXPECT_TRUE(s.gearSchedule.empty());
    Parameters p;
    EXPECT_DOUBLE_EQ(s.effectiveOutputDt(p), p.solver.output_dt);
    const nlohmann::json before = parametersToJson(p);
    s.applyParameterOverrides(p);  // none
    EXPECT_EQ(parametersToJson(p), before);
    EXPECT_EQ(Scenario::loadString(kBase, "x.yaml").name, "base");
    const Scenario n = Scenario::loadString(withLine(5, "  gear: 6"), "x.yaml");
    EXPECT_EQ(n.gear0, 6);
    const Scenario c = Scenario::loadString(withLine(9, "  n_c: [[0, 8000], [0.1, 0]]"), "x.yaml");
    EXPECT_DOUBLE_EQ(c.input("n_c", 0.05), 4000);
}

TEST(Scenario, InputAbsentThrows) {
    const Scenario s = Scenario::loadString(kBase, "base.yaml");
    expectError([&] { s.input("p_cp", 0.0); }, "base.yaml", 0, "inputs.p_cp", "not given");
    expectError([&] { s.input("T_ee", 0.0); }, "base.yaml", 0, "inputs.T_ee", "did you mean 'T_e'");
}

TEST(ScenarioErrors, FileAndSyntax) {
    const std::string missing = (tmpDir() / "nope.yaml").string();
    expectError([&] { Scenario::loadFile(missing); }, missing, 0, "", "no such file");
    expectScenarioError("syntax.yaml", withLine(8, "  T_e: [[0, 200], [0.01, 200]"), 9, "", "syntax");
    // A tab among the blanks that indent a line: yaml-cpp's own words ("illegal map value") do not say so.
    const std::string tab = "tab in indentation (YAML indents with spaces)";
    expectScenarioError("tab.yaml", withLine(5, "\tgear: 1"), 5, "", tab);
    expectScenarioError("tab2.yaml", withLine(9, " \tT_w: 20"), 9, "", tab);
    std::string allTabs = kBase;
    for (std::size_t at = allTabs.find("\n  "); at != std::string::npos; at = allTabs.find("\n  ", at))
        allTabs.replace(at, 3, "\n\t");
    expectScenarioError("tabs.yaml", allTabs, 4, "", tab);
    expectScenarioError("empty.yaml", "# nothing\n", 0, "", "empty");
    expectScenarioError("list.yaml", "- 1\n", 1, "", "expected a map");
}

TEST(ScenarioErrors, UnknownKeys) {
    expectScenarioError("top.yaml", withLine(2, "duratoin: 0.6"), 2, "duratoin", "did you mean 'duration'");
    expectScenarioError("top2.yaml", kBase + std::string("solver: {}\n"), 11, "solver", "unknown scenario key");
    expectScenarioError("init.yaml", withLine(5, "  gears: 1"), 5, "initial.gears", "did you mean 'gear'");
    expectScenarioError("inp.yaml", withLine(9, "  Tw: 20"), 9, "inputs.Tw", "did you mean 'T_w'");
    expectScenarioError("inp2.yaml", withLine(9, "  torque: 20"), 9, "inputs.torque", "unknown input");
    expectScenarioError("dup.yaml", kBase + std::string("duration: 1\n"), 11, "duration", "twice");
    expectScenarioError("par.yaml", kBase + std::string("parameters:\n  drivetrain:\n    kcgg: 3000\n"), 13,
                        "drivetrain.kcgg", "did you mean 'drivetrain.kcg'");
}

TEST(ScenarioErrors, WrongTypes) {
    expectScenarioError("w1.yaml", withLine(2, "duration: abc"), 2, "duration", "expected a number");
    expectScenarioError("w2.yaml", withLine(2, "duration: [0.6]"), 2, "duration", "expected a number");
    expectScenarioError("w3.yaml", withLine(2, "duration: \"0.6\""), 2, "duration", "quoted");
    expectScenarioError("w4.yaml", withLine(1, "name: {a: 1}"), 1, "name", "expected text");
    expectScenarioError("w5.yaml", "duration: 1\ninitial: {omega_e: 1, gear: 1, clutch: locked}\ninputs: 5\n", 3,
                        "inputs", "expected a map");
    expectScenarioError("w6.yaml", withLine(9, "  T_w: {a: 1}"), 9, "inputs.T_w", "expected a number or a time table");
    expectScenarioError("w7.yaml", withLine(9, "  T_w: [[0, x]]"), 9, "inputs.T_w", "row 1: expected a number");
    expectScenarioError("w8.yaml", withLine(9, "  T_w: [[0, 1, 2]]"), 9, "inputs.T_w", "row 1: expected a pair");
    expectScenarioError("w9.yaml", withLine(9, "  T_w: []"), 9, "inputs.T_w", "empty");
    expectScenarioError("w10.yaml", withLine(6, "  clutch: locked\n  steady: maybe"), 7, "initial.steady",
                        "true or false");
    expectScenarioError("w11.yaml", withLine(5, "  gear: first"), 5, "initial.gear", "expected a number");
    expectScenarioError("w12.yaml", "name: x\nduration: 1\ninitial: 3\n", 3, "initial", "expected a map");
    expectScenarioError("w13.yaml", withLine(10, "gear_schedule: 3"), 10, "gear_schedule", "expected a table");
    expectScenarioError("w14.yaml", kBase + std::string("parameters: [1]\n"), 11, "parameters", "expected a map");
    expectScenarioError("w15.yaml", kBase + std::string("parameters:\n  drivetrain: {Je: abc}\n"), 12, "drivetrain.Je",
                        "expected a number");
}

TEST(ScenarioErrors, NonFinite) {
    expectScenarioError("n1.yaml", withLine(2, "duration: .inf"), 2, "duration", "finite");
    expectScenarioError("n2.yaml", withLine(9, "  T_w: .nan"), 9, "inputs.T_w", "finite");
    expectScenarioError("n3.yaml", withLine(8, "  T_e:\n    - [0, 200]\n    - [0.01, .nan]"), 10, "inputs.T_e",
                        "row 2: must be a finite number");
    expectScenarioError("n4.yaml", withLine(4, "  engine_speed_rpm: .inf"), 4, "initial.engine_speed_rpm", "finite");
    expectScenarioError("n5.yaml", withLine(8, "  T_e: [[.inf, 200]]"), 8, "inputs.T_e", "finite");
}

TEST(ScenarioErrors, TimeColumn) {
    const std::string w = expectScenarioError("t1.yaml",
                                              withLine(8,
                                                       "  T_e:\n"
                                                       "    - [0, 200]\n"
                                                       "    - [0.02, 200]\n"
                                                       "    - [0.01, 90]"),
                                              11, "inputs.T_e", "row 3");
    EXPECT_TRUE(contains(w, "strictly increasing")) << w;
    expectScenarioError("t2.yaml", withLine(8, "  T_e:\n    - [0, 200]\n    - [0, 90]"), 10, "inputs.T_e",
                        "strictly increasing");
    expectScenarioError("t3.yaml", withLine(8, "  T_e:\n    - [-0.1, 200]\n    - [0, 90]"), 9, "inputs.T_e",
                        "row 1: time t = -0.1 must be >= 0");
}

TEST(ScenarioErrors, DurationAndOutputDt) {
    expectScenarioError("d1.yaml", withLine(2, "duration: 0"), 2, "duration", "must be > 0");
    expectScenarioError("d2.yaml", withLine(2, "duration: -1"), 2, "duration", "must be > 0");
    expectScenarioError("d3.yaml", withLine(2, "#"), 0, "duration", "missing");
    expectScenarioError("d4.yaml", withLine(2, "duration: 1\noutput_dt: 0"), 3, "output_dt", "must be > 0");
}

TEST(ScenarioErrors, InitialState) {
    expectScenarioError("g1.yaml", withLine(5, "  gear: 7"), 5, "initial.gear", "0..6");
    expectScenarioError("g2.yaml", withLine(5, "  gear: -1"), 5, "initial.gear", "0..6");
    expectScenarioError("g3.yaml", withLine(5, "  gear: 1.5"), 5, "initial.gear", "integer");
    expectScenarioError("g4.yaml", withLine(5, "#"), 3, "initial.gear", "missing");
    expectScenarioError("c1.yaml", withLine(6, "  clutch: closed"), 6, "initial.clutch", "unknown clutch state");
    expectScenarioError("c2.yaml", withLine(6, "  clutch: lockd"), 6, "initial.clutch", "did you mean 'locked'");
    expectScenarioError("c3.yaml", withLine(6, "#"), 3, "initial.clutch", "missing");
    expectScenarioError("s1.yaml", withLine(4, "  engine_speed_rpm: 4020\n  omega_e: 421"), 5, "initial.omega_e",
                        "not both");
    expectScenarioError("s2.yaml", withLine(4, "#"), 3, "initial.engine_speed_rpm", "exactly one");
    expectScenarioError("s3.yaml", withLine(4, "  omega_e: -1"), 4, "initial.omega_e", ">= 0");
    expectScenarioError("i1.yaml", "duration: 1\n", 0, "initial", "missing");
}

TEST(ScenarioErrors, GearSchedule) {
    expectScenarioError("gs1.yaml", withLine(10, "gear_schedule: [[0.2, 0], [0.1, 2]]"), 10, "gear_schedule",
                        "strictly increasing");
    expectScenarioError("gs2.yaml", withLine(10, "gear_schedule:\n  - [0.1, 0]\n  - [0.7, 2]"), 12, "gear_schedule",
                        "beyond the duration");
    expectScenarioError("gs3.yaml", withLine(10, "gear_schedule: [[0.1, 0], [0.2, 8]]"), 10, "gear_schedule",
                        "row 2: gear must be an integer 0..6");
    expectScenarioError("gs4.yaml", withLine(10, "gear_schedule: [[0.1, 1.5]]"), 10, "gear_schedule", "integer");
    expectScenarioError("gs5.yaml", withLine(10, "gear_schedule: [[-0.1, 0]]"), 10, "gear_schedule", ">= 0");
    // A change exactly at the end is allowed.
    EXPECT_NO_THROW(Scenario::loadString(withLine(10, "gear_schedule: [[0.6, 0]]"), "ok.yaml"));
}

TEST(ScenarioErrors, ClutchInputsNonNegative) {
    expectScenarioError("k1.yaml", withLine(9, "  T_cM: -5"), 9, "inputs.T_cM", ">= 0");
    expectScenarioError("k2.yaml", withLine(9, "  T_cM:\n    - [0, 600]\n    - [0.1, -1]"), 11, "inputs.T_cM",
                        "row 2: value -1 must be >= 0");
    expectScenarioError("k3.yaml", withLine(9, "  n_c: [[0, -8000]]"), 9, "inputs.n_c", ">= 0");
    expectScenarioError("k4.yaml", withLine(9, "  T_cM: 600\n  n_c: 8000"), 10, "inputs.n_c", "not both");
    // Other inputs may be negative (engine braking torque, negative current).
    EXPECT_NO_THROW(Scenario::loadString(withLine(9, "  T_w: -20\n  i_1: -1"), "ok.yaml"));
}

TEST(ScenarioErrors, ParameterOverrides) {
    // A per-key error points into the scenario at load time.
    expectScenarioError("p1.yaml", kBase + std::string("parameters:\n  drivetrain:\n    kcg: -1\n"), 13,
                        "drivetrain.kcg", "> 0");
    // A cross-field error is found when the overrides meet the final set.
    const std::string path = writeFile("p2.yaml", kBase + std::string("parameters:\n  actuator:\n    xD1: -13e-3\n"));
    const Scenario s = Scenario::loadFile(path);
    Parameters p;
    p.drivetrain.kcg = 2500;
    const nlohmann::json before = parametersToJson(p);
    expectError([&] { s.applyParameterOverrides(p); }, path, 13, "actuator.xD1", "x1_min < xD1");
    EXPECT_EQ(parametersToJson(p), before);
    // ... and is fine if the final set makes room for it.
    p.actuator.x1_min = -14e-3;
    EXPECT_NO_THROW(s.applyParameterOverrides(p));
    EXPECT_DOUBLE_EQ(p.actuator.xD1, -13e-3);
}

TEST(ScenarioErrors, IndependentErrorsOfOneFileAreReportedTogether) {
    // Four mistakes in four sections: a misspelt top-level key, a negative duration, an unknown
    // input and a check of no kind. The first found (an unknown key: the keys are read first)
    // stays what(), the one-line contract; the others come with it, section by section, each
    // its own FILE:LINE: KEY: RULE line.
    std::string text = withLine(2, "duration: -0.6");
    text = text.substr(0, text.find("inputs:")) + "inputs:\n  T_e: 100\n  torque: 20\n" +
           "checks:\n  - {name: nothing}\n" + "gear_shedule: []\n";
    const std::string w = expectScenarioError("many.yaml", text, 12, "gear_shedule", "unknown scenario key");
    try {
        Scenario::loadString(text, "many.yaml");
    } catch (const InputError& e) {
        const std::vector<std::string> more = e.further();
        ASSERT_EQ(more.size(), 3u) << w;
        EXPECT_EQ(more[0].rfind("many.yaml:2: duration: must be > 0", 0), 0u) << more[0];
        EXPECT_EQ(more[1].rfind("many.yaml:9: inputs.torque: unknown input", 0), 0u) << more[1];
        EXPECT_EQ(more[2].rfind("many.yaml:11: checks[1]: missing: the check kind", 0), 0u) << more[2];
        for (const std::string& l : e.lines()) EXPECT_EQ(l.find('\n'), std::string::npos) << l;
        EXPECT_EQ(e.lines().size(), 4u);
    }
    // An error that follows from another is not repeated: with the model unknown, its initial
    // state and inputs are not judged (they would be judged by the wrong model's rules).
    try {
        Scenario::loadString("model: bench_of_nothing\nduration: 0.1\ninputs: {p_1: 1}\n", "m.yaml");
        ADD_FAILURE() << "accepted an unknown model";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown model"), std::string::npos) << e.what();
        EXPECT_TRUE(e.further().empty()) << e.further().front();
    }
}
