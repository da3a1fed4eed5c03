// Parameter files (io/ParameterFile): YAML/JSON I/O, --set, located errors.
#include "io/ParameterFile.h"

#include "support/ParameterTesting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

using amt::InputError;
using amt::Parameters;
using amt::ParamInfo;
using amt::testing::contains;
using amt::testing::expectError;
using amt::testing::perturbedSet;

namespace {

namespace fs = std::filesystem;

fs::path tmpDir() { return amt::testing::testTmpDir("parameters"); }

std::string writeFile(const std::string& name, const std::string& text) {
    return amt::testing::writeTestFile("parameters", name, text);
}

/// Load `text` (a section/key pair nested the usual way) from a file and
/// expect an error at that file's `line`; the object must be unchanged.
std::string expectFileError(const std::string& fileName, const std::string& text, int line, const std::string& key,
                            const std::string& ruleSub = "") {
    const std::string path = writeFile(fileName, text);
    Parameters p;
    const nlohmann::json before = parametersToJson(p);
    const std::string w = expectError([&] { loadParameterFile(p, path); }, path, line, key, ruleSub);
    EXPECT_EQ(parametersToJson(p), before) << "failed load changed the parameters: " << w;
    return w;
}

}  // namespace

// ---------------------------------------------------------------------------
// Round trips
// ---------------------------------------------------------------------------

TEST(ParametersIO, EveryKeyRoundTripsThroughYaml) {
    const Parameters src = perturbedSet();
    ASSERT_NO_THROW(src.validate());
    const Parameters def;
    // The perturbed set must really differ in every key, or the test proves nothing.
    const nlohmann::json srcJson = parametersToJson(src);
    const nlohmann::json defJson = parametersToJson(def);
    int keys = 0;
    for (const auto& [sec, obj] : srcJson.items())
        for (const auto& [sym, val] : obj.items()) {
            EXPECT_NE(val, defJson.at(sec).at(sym)) << sec << "." << sym;
            ++keys;
        }
    EXPECT_EQ(keys, static_cast<int>(Parameters::registry().size()));

    const std::string yaml = parametersToYaml(src);
    Parameters back;
    ASSERT_NO_THROW(loadParameterString(back, yaml, "roundtrip.yaml")) << yaml;
    EXPECT_EQ(parametersToJson(back), parametersToJson(src));
    for (const ParamInfo& i : Parameters::registry())
        if (i.type == ParamInfo::Type::Scalar) {
            EXPECT_EQ(back.get(i.key), src.get(i.key)) << i.key;
        }
    EXPECT_EQ(back.clutch.TcM_table, src.clutch.TcM_table);
    EXPECT_EQ(back.clutch.fcb_table, src.clutch.fcb_table);
    EXPECT_EQ(back.clutch.fcb_coeffs, src.clutch.fcb_coeffs);
    EXPECT_EQ(back.solver.integrator, "rkmerson");

    // Defaults round-trip too (empty tables as []).
    Parameters d2 = src;
    ASSERT_NO_THROW(loadParameterString(d2, parametersToYaml(def), "defaults.yaml"));
    EXPECT_EQ(parametersToJson(d2), parametersToJson(def));
}

TEST(ParametersIO, YamlLinesCarryUnitAndSource) {
    const std::string yaml = parametersToYaml(Parameters());
    std::istringstream in(yaml);
    std::string line, section;
    std::map<std::string, std::string> lineOf;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        if (line[0] != ' ') {
            section = line.substr(0, line.find(':'));
            continue;
        }
        const auto b = line.find_first_not_of(' ');
        lineOf[section + "." + line.substr(b, line.find(':') - b)] = line;
    }
    for (const ParamInfo& i : Parameters::registry()) {
        ASSERT_TRUE(lineOf.count(i.key)) << i.key << "\n" << yaml;
        const std::string& l = lineOf[i.key];
        EXPECT_TRUE(contains(l, "# [" + i.unit + "] " + ParamInfo::sourceName(i.source) + ":")) << l;
    }
    EXPECT_TRUE(contains(lineOf["drivetrain.bcg"], "chosen")) << lineOf["drivetrain.bcg"];
    EXPECT_TRUE(contains(lineOf["drivetrain.Je"], "paper")) << lineOf["drivetrain.Je"];
}

TEST(ParametersIO, JsonFileLoads) {
    const Parameters src = perturbedSet();
    const std::string path = writeFile("full.json", parametersToJson(src).dump(2));
    Parameters p;
    ASSERT_NO_THROW(loadParameterFile(p, path));
    EXPECT_EQ(parametersToJson(p), parametersToJson(src));

    // A compact JSON subset.
    const std::string sub =
        writeFile("subset.json", R"({"drivetrain":{"kcg":3000,"Je":0.2},"solver":{"integrator":"rkmerson"}})");
    Parameters q;
    loadParameterFile(q, sub);
    EXPECT_DOUBLE_EQ(q.drivetrain.kcg, 3000);
    EXPECT_DOUBLE_EQ(q.drivetrain.Je, 0.2);
    EXPECT_EQ(q.solver.integrator, "rkmerson");
    EXPECT_DOUBLE_EQ(q.drivetrain.kec, 32000);

    // Errors in JSON carry the line too.
    expectFileError("bad.json", "{\n  \"drivetrain\": {\n    \"kcg\": -5\n  }\n}\n", 3, "drivetrain.kcg", "> 0");
    expectFileError("badstr.json", "{\n  \"valve\": {\"kf\": \"9\"}\n}\n", 2, "valve.kf", "quoted string");
}

TEST(ParametersIO, SubsetFileMergesOverCurrentValues) {
    const std::string path =
        writeFile("subset.yaml",
                  "# partial set\n"
                  "drivetrain:\n"
                  "  kcg: 3000\n"
                  "clutch: {TcM_table: [[0, 0], [8000, 500]], fcb_coeffs: [6.0e5, -6.0e7, 2.5e9]}\n"
                  "oil:\n");
    Parameters p;
    p.drivetrain.Je = 0.2;
    loadParameterFile(p, path);
    EXPECT_DOUBLE_EQ(p.drivetrain.kcg, 3000);
    EXPECT_DOUBLE_EQ(p.drivetrain.Je, 0.2);  // untouched
    EXPECT_DOUBLE_EQ(p.clutchCapacity(8000), 500);
    Parameters q;
    loadParameterString(q, "", "empty.yaml");  // an empty file is an empty subset
    EXPECT_EQ(parametersToJson(q), parametersToJson(Parameters()));
    loadParameterString(q, "# just a comment\n", "comment.yaml");
    EXPECT_EQ(parametersToJson(q), parametersToJson(Parameters()));
}

// ---------------------------------------------------------------------------
// File-level errors
// ---------------------------------------------------------------------------

TEST(ParametersErrors, MissingFileAndDirectory) {
    const std::string missing = (tmpDir() / "does_not_exist.yaml").string();
    Parameters p;
    expectError([&] { loadParameterFile(p, missing); }, missing, 0, "", "no such file");
    const std::string dir = tmpDir().string();
    expectError([&] { loadParameterFile(p, dir); }, dir, 0, "", "directory");
}

TEST(ParametersErrors, SyntaxErrorGivesLine) {
    expectFileError("syntax.yaml", "drivetrain:\n  Je: 0.2\n  kcg: [1, 2\nclutch:\n  fc0: 1\n", 4, "", "syntax");
    expectFileError("syntax2.yaml", "drivetrain:\n  Je: 0.2: 3\n", 2, "", "syntax");
    expectFileError("tab.yaml", "drivetrain:\n  Je: 0.2\n\tkcg: 3000\n", 3, "", "tab in indentation");
}

TEST(ParametersErrors, StructureErrors) {
    expectFileError("top_list.yaml", "- 1\n- 2\n", 1, "", "expected a map of sections");
    expectFileError("sec_scalar.yaml", "\ndrivetrain: 3\n", 2, "drivetrain", "expected a map");
    expectFileError("dup_key.yaml", "drivetrain:\n  Je: 0.2\n  Je: 0.3\n", 3, "drivetrain.Je", "twice");
    expectFileError("dup_sec.yaml", "oil:\n  rho: 800\noil:\n  nu: 1e-5\n", 3, "oil", "twice");
    expectFileError("flat.yaml", "drivetrain.kcg: 3000\n", 1, "drivetrain.kcg", "nested by section");
}

TEST(ParametersErrors, UnknownSectionOrKeySuggestsClosest) {
    expectFileError("sec.yaml", "drivetrian:\n  Je: 0.2\n", 1, "drivetrian", "did you mean 'drivetrain'");
    expectFileError("key.yaml", "drivetrain:\n  Je: 0.2\n  kcgg: 3000\n", 3, "drivetrain.kcgg",
                    "did you mean 'drivetrain.kcg'");
    expectFileError("key2.yaml", "clutch:\n  kec: 1\n", 2, "clutch.kec", "did you mean 'drivetrain.kec'");
    const std::string w = expectFileError("key3.yaml", "valve:\n  completely_wrong: 1\n", 2, "valve.completely_wrong",
                                          "unknown parameter");
    EXPECT_FALSE(contains(w, "did you mean")) << w;
    const std::string w2 = expectFileError("sec2.yaml", "\n\nhydraulics: {}\n", 3, "hydraulics", "unknown section");
    EXPECT_FALSE(contains(w2, "did you mean")) << w2;
}

TEST(ParametersErrors, WrongTypes) {
    expectFileError("t1.yaml", "drivetrain:\n  Je: abc\n", 2, "drivetrain.Je", "expected a number");
    expectFileError("t2.yaml", "drivetrain:\n  Je: {a: 1}\n", 2, "drivetrain.Je", "got a map");
    expectFileError("t3.yaml", "drivetrain:\n  Je: [1, 2]\n", 2, "drivetrain.Je", "got a list");
    expectFileError("t4.yaml", "drivetrain:\n  Je:\n  kcg: 3\n", 2, "drivetrain.Je", "null");
    expectFileError("t5.yaml", "drivetrain:\n  Je: \"0.2\"\n", 2, "drivetrain.Je", "quoted string");
    expectFileError("t6.yaml", "drivetrain:\n  Je: true\n", 2, "drivetrain.Je", "expected a number");
    expectFileError("t7.yaml", "drivetrain:\n  Je: 0.2kg\n", 2, "drivetrain.Je", "expected a number");
    expectFileError("t8.yaml", "clutch:\n  TcM_table: 5\n", 2, "clutch.TcM_table", "expected a table");
    expectFileError("t9.yaml", "clutch:\n  fcb_coeffs: 5\n", 2, "clutch.fcb_coeffs", "expected a list");
    expectFileError("t10.yaml", "solver:\n  integrator: [cpodes]\n", 2, "solver.integrator", "expected a name");
    expectFileError("t11.yaml", "clutch:\n  fcb_coeffs: [1, x]\n", 2, "clutch.fcb_coeffs", "element 2");
}

TEST(ParametersErrors, NonFiniteValuesForEveryScalarKey) {
    int n = 0;
    for (const ParamInfo& i : Parameters::registry()) {
        if (i.type != ParamInfo::Type::Scalar) continue;
        for (const char* bad : {".nan", ".inf", "-.inf", ".NaN", "nan", "1e999"}) {
            const std::string text = "# line 1\n" + i.section() + ":\n  " + i.symbol() + ": " + bad + "\n";
            expectFileError("nonfinite.yaml", text, 3, i.key, "finite");
            ++n;
        }
    }
    EXPECT_GT(n, 500);
}

TEST(ParametersErrors, EveryScalarRuleIsEnforcedWithFileLineAndKey) {
    using R = ParamInfo::Rule;
    int checked = 0;
    for (const ParamInfo& i : Parameters::registry()) {
        if (i.type != ParamInfo::Type::Scalar) continue;
        std::vector<std::string> bad;
        switch (i.rule) {
            case R::Positive: bad = {"0", "-1"}; break;
            case R::NonNegative: bad = {"-1e-9"}; break;
            case R::Negative: bad = {"0", "1e-3"}; break;
            case R::AtLeastOne: bad = {"0.99", "-1"}; break;
            case R::Fraction01: bad = {"-0.1", "1.5"}; break;
            case R::FractionHalfOpen01: bad = {"-0.1", "1"}; break;
            case R::Accuracy: bad = {"0", "0.1", "-1e-6"}; break;
            case R::AboveVacuum: bad = {"-101325", "-2e5"}; break;
            case R::Finite: break;  // only non-finite values break it (tested above)
            default: ADD_FAILURE() << "untested scalar rule for " << i.key;
        }
        for (const std::string& b : bad) {
            const std::string text = "# header\n\n" + i.section() + ":\n  " + i.symbol() + ": " + b + "\n";
            expectFileError("rule.yaml", text, 4, i.key, ParamInfo::ruleText(i.rule));
            ++checked;
        }
    }
    EXPECT_GT(checked, 120);
}

TEST(ParametersErrors, TableAndVectorRules) {
    expectFileError("tab1.yaml", "clutch:\n  TcM_table:\n    - [0, 0]\n    - [8000, 576]\n    - [8000, 600]\n", 5,
                    "clutch.TcM_table", "row 3");
    expectFileError("tab2.yaml", "clutch:\n  TcM_table:\n    - [0, 0]\n    - [8000, -1]\n", 4, "clutch.TcM_table",
                    "negative");
    expectFileError("tab3.yaml", "clutch:\n  TcM_table: [[0, 0], [1, .nan]]\n", 2, "clutch.TcM_table", "finite");
    expectFileError("tab4.yaml", "clutch:\n  TcM_table:\n    - [0, 0, 1]\n", 3, "clutch.TcM_table", "pair");
    // A lifted plate (nc = 0) transmits nothing: a capacity table must give 0
    // at nc <= 0, else a lifted clutch keeps capacity and reads `slipping`.
    expectFileError("tab7.yaml", "clutch:\n  TcM_table:\n    - [1000, 100]\n    - [8000, 576]\n", 3, "clutch.TcM_table",
                    "0 at every x <= 0");
    expectFileError("tab8.yaml", "clutch:\n  TcM_table:\n    - [-100, 0]\n    - [100, 20]\n", 4, "clutch.TcM_table",
                    "gives 10 at x = 0");
    {
        Parameters q;
        expectError([&] { setParameter(q, "clutch.TcM_table=[[1000,100],[8000,576]]"); }, "--set", 0,
                    "clutch.TcM_table", "start it at [0, 0]");
        // A table that starts at nc > 0 with 0 is a dead band of clamp load: accepted.
        loadParameterString(q, "clutch:\n  TcM_table: [[500, 0], [8000, 576]]\n", "dead_band.yaml");
        EXPECT_EQ(q.clutchCapacity(0.0), 0.0);
        EXPECT_EQ(q.clutchCapacity(-10.0), 0.0);
        EXPECT_GT(q.clutchCapacity(1000.0), 0.0);
    }
    expectFileError("tab5.yaml", "clutch:\n  fcb_table:\n    - [0, 0]\n    - [0.005, 2000]\n    - [0.01, 2000]\n", 5,
                    "clutch.fcb_table", "strictly increasing");
    expectFileError("tab6.yaml", "clutch:\n  fcb_table:\n    - [0, 0]\n    - [0.01, 100]\n    - [0.005, 200]\n", 5,
                    "clutch.fcb_table", "strictly increasing");
    expectFileError("vec1.yaml", "clutch:\n  fcb_coeffs: []\n", 2, "clutch.fcb_coeffs", "non-empty");
    expectFileError("vec2.yaml", "clutch:\n  fcb_coeffs:\n    - 1\n    - .inf\n", 4, "clutch.fcb_coeffs", "finite");
    expectFileError("str1.yaml", "solver:\n  integrator: cpode\n", 2, "solver.integrator", "did you mean 'cpodes'");
    expectFileError("str2.yaml", "solver:\n  integrator: euler\n", 2, "solver.integrator", "cpodes|rkmerson");

    // An empty table is valid: it selects the closed-form law again.
    Parameters p;
    p.clutch.TcM_table = amt::Table1D({0, 1}, {0, 1});
    loadParameterString(p, "clutch:\n  TcM_table: []\n", "reset.yaml");
    EXPECT_TRUE(p.clutch.TcM_table.empty());
    EXPECT_NEAR(p.clutchCapacity(8000), 576, 1e-9);
}

TEST(ParametersErrors, CrossFieldRules) {
    // Threshold chain x1_min < xD1 < xS1 < 0 < xS2 < xD2 < x2_max.
    expectFileError("c1.yaml", "actuator:\n  xD1: -13e-3\n", 2, "actuator.xD1", "x1_min < xD1 < xS1");
    expectFileError("c2.yaml", "actuator:\n  xS1: -7e-3\n", 2, "actuator.xS1", "x1_min < xD1 < xS1");
    expectFileError("c3.yaml", "actuator:\n  xS2: 7e-3\n", 2, "actuator.xS2", "xS2 < xD2");
    expectFileError("c4.yaml", "actuator:\n  x2_max: 6e-3\n", 2, "actuator.x2_max", "xD2 < x2_max");
    expectFileError("c5.yaml", "actuator:\n  x1_min: -5e-3\n", 2, "actuator.x1_min", "x1_min < xD1");
    // Valve.
    expectFileError("c6.yaml", "valve:\n  xvd: 9.5e-4\n", 2, "valve.xvd", "xvd");
    expectFileError("c7.yaml", "valve:\n  xv_max: -2e-3\n", 2, "valve.xv_max", "xv_min < xv_max");
    expectFileError("c8.yaml", "valve:\n  ps: 1\n  p0: 2\n", 2, "valve.ps", "must exceed tank pressure");
    expectFileError("c9.yaml", "valve:\n  p0: -1e5\n", 2, "valve.p0", "vapour pressure");
    expectFileError("c10.yaml", "valve:\n  Vc0: 1e-9\n", 2, "valve.Vc0", "sensing chamber volume");
    // Effective outer chamber volumes with the line's half capacitance.
    expectFileError("c11.yaml", "pipeline:\n  lp: 0.01\nactuator:\n  V10: 1e-9\n", 4, "actuator.V10",
                    "V10 + A1*x1_min + beta*C/2");
    expectFileError("c12.yaml", "actuator:\n  V20: 1e-9\npipeline:\n  lp: 0.01\n", 2, "actuator.V20",
                    "V20 - A2*x2_max + beta*C/2");
    // Without the half capacitance the paper's own V10 would fail: make C tiny.
    expectFileError("c13.yaml", "oil:\n  beta: 1e6\n", 2, "oil.beta", "outer chamber 1");
    // Clutch: fcb must increase on [0, xc1_max]; lever ratio positive.
    expectFileError("c14.yaml", "clutch:\n  fcb_coeffs: [6.0e5, -6.0e7, 0]\n", 2, "clutch.fcb_coeffs",
                    "strictly increasing on [0, xc1_max]");
    {
        // A quadratic spring peaking at 5 mm is fine on a 4 mm stroke, not on a 6 mm one.
        Parameters q;
        ASSERT_NO_THROW(loadParameterString(q, "clutch:\n  fcb_coeffs: [6.0e5, -6.0e7]\n  xc1_max: 4e-3\n", "q.yaml"));
        expectError([&] { loadParameterString(q, "\nclutch:\n  xc1_max: 6e-3\n", "q2.yaml"); }, "q2.yaml", 3,
                    "clutch.xc1_max", "strictly increasing");
        EXPECT_DOUBLE_EQ(q.clutch.xc1_max, 4e-3);
    }
    expectFileError("c16.yaml", "clutch:\n  cr1: -100\n", 2, "clutch.cr1", "cr0*(1 + cr1*x)");
    // Solver.
    expectFileError("c17.yaml", "solver:\n  min_step: 1e-2\n", 2, "solver.min_step", "max_step");

    // With a diaphragm table the coefficients are not used, so not checked.
    Parameters p;
    EXPECT_NO_THROW(
        loadParameterString(p, "clutch:\n  fcb_coeffs: [-1]\n  fcb_table: [[0, 0], [0.012, 3000]]\n", "ok.yaml"));
    EXPECT_DOUBLE_EQ(p.clutchSpringForce(0.006), 1500);
}

TEST(ParametersErrors, FailedLoadLeavesObjectUnchanged) {
    Parameters p;
    p.drivetrain.kcg = 2500;  // a prior, valid edit
    const nlohmann::json before = parametersToJson(p);
    // The first values are fine and would be applied by a non-transactional loader.
    EXPECT_THROW(loadParameterString(p, "drivetrain:\n  Je: 0.2\n  kec: 1000\nclutch:\n  fc0: -1\n", "a.yaml"),
                 InputError);
    EXPECT_EQ(parametersToJson(p), before);
    EXPECT_THROW(loadParameterString(p, "drivetrain:\n  Je: 0.2\nactuator:\n  xD1: -13e-3\n", "b.yaml"),
                 InputError);  // cross
    EXPECT_EQ(parametersToJson(p), before);
    EXPECT_THROW(loadParameterString(p, "drivetrain: {Je: 0.2}\nbogus: 1\n", "c.yaml"), InputError);
    EXPECT_EQ(parametersToJson(p), before);
    EXPECT_THROW(setParameter(p, "clutch.fcb_coeffs=[1, .nan]"), InputError);
    EXPECT_EQ(parametersToJson(p), before);
    EXPECT_DOUBLE_EQ(p.drivetrain.Je, 0.159);
}

// ---------------------------------------------------------------------------
// --set
// ---------------------------------------------------------------------------

TEST(ParametersSet, GoodAssignments) {
    Parameters p;
    setParameter(p, "drivetrain.kcg=3000");
    EXPECT_DOUBLE_EQ(p.get("drivetrain.kcg"), 3000);
    setParameter(p, "  drivetrain.Je = 1.5e-1 ");
    EXPECT_DOUBLE_EQ(p.drivetrain.Je, 0.15);
    setParameter(p, "valve.fv0=-4");
    EXPECT_DOUBLE_EQ(p.valve.fv0, -4);
    setParameter(p, "clutch.fcb_coeffs=[1,2,3]");
    EXPECT_EQ(p.clutch.fcb_coeffs, (std::vector<double>{1, 2, 3}));
    setParameter(p, "clutch.TcM_table=[[0,0],[8000,600]]");
    EXPECT_DOUBLE_EQ(p.clutchCapacity(4000), 300);
    setParameter(p, "solver.integrator=rkmerson");
    EXPECT_EQ(p.solver.integrator, "rkmerson");
    // Related values can be moved one --set at a time; validate() checks the result.
    setParameter(p, "actuator.xD1=-13e-3");
    EXPECT_THROW(p.validate(), InputError);
    setParameter(p, "actuator.x1_min=-14e-3");
    EXPECT_NO_THROW(p.validate());
}

TEST(ParametersSet, BadAssignments) {
    Parameters p;
    const nlohmann::json before = parametersToJson(p);
    expectError([&] { setParameter(p, "drivetrain.kcg"); }, "--set", 0, "drivetrain.kcg", "no '='");
    expectError([&] { setParameter(p, "=3000"); }, "--set", 0, "", "missing key");
    expectError([&] { setParameter(p, "drivetrain.kcgg=3000"); }, "--set", 0, "drivetrain.kcgg",
                "did you mean 'drivetrain.kcg'");
    expectError([&] { setParameter(p, "drivetrian.kcg=3000"); }, "--set", 0, "drivetrian.kcg",
                "did you mean 'drivetrain.kcg'");
    expectError([&] { setParameter(p, "kcg=3000"); }, "--set", 0, "kcg", "unknown parameter");
    expectError([&] { setParameter(p, "drivetrain.kcg=abc"); }, "--set", 0, "drivetrain.kcg", "expected a number");
    expectError([&] { setParameter(p, "drivetrain.kcg="); }, "--set", 0, "drivetrain.kcg", "expected a number");
    expectError([&] { setParameter(p, "drivetrain.kcg=.nan"); }, "--set", 0, "drivetrain.kcg", "finite");
    expectError([&] { setParameter(p, "drivetrain.kcg=nan"); }, "--set", 0, "drivetrain.kcg", "finite");
    expectError([&] { setParameter(p, "drivetrain.kcg=inf"); }, "--set", 0, "drivetrain.kcg", "finite");
    expectError([&] { setParameter(p, "drivetrain.kcg=-1"); }, "--set", 0, "drivetrain.kcg", "must be > 0");
    expectError([&] { setParameter(p, "drivetrain.kcg=[1]"); }, "--set", 0, "drivetrain.kcg", "expected a number");
    expectError([&] { setParameter(p, "clutch.fcb_coeffs=[1,2"); }, "--set", 0, "clutch.fcb_coeffs", "syntax");
    expectError([&] { setParameter(p, "clutch.TcM_table=[[1,0],[0,1]]"); }, "--set", 0, "clutch.TcM_table",
                "strictly increasing");
    expectError([&] { setParameter(p, "solver.integrator=euler"); }, "--set", 0, "solver.integrator",
                "cpodes|rkmerson");
    expectError([&] { setParameter(p, "solver.accuracy=0.5"); }, "--set", 0, "solver.accuracy", "(0, 0.1)");
    EXPECT_EQ(parametersToJson(p), before);
}
