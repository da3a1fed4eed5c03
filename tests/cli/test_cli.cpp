// End-to-end checks of the amtsim program: outputs of the default run, and
// bad input -> one clear message, non-zero exit, nothing written.
#include "io/GnuplotPng.h"
#include "io/TraceCsv.h"

#define AMT_CLI_SUITE "test_cli"
#include "support/CliHarness.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using namespace amt::testing;

const char* kScenario = R"(name: cli
duration: 0.05
initial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}
inputs:
  T_e: 100
  T_w: 10
)";

}  // namespace

TEST(Cli, DefaultRunWritesTraceEventsAndSummary) {
    const fs::path d = scratch("default");
    const Result r = run("simulate --quiet --out " + (d / "out").string(), d);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string trace = slurp(d / "out/trace.csv");
    EXPECT_EQ(trace.rfind("time,omega_e,omega_c1,omega_c2,omega_g1,omega_g2,omega_w,T_e,T_w,", 0), 0u);
    EXPECT_NE(trace.find(",Engaged1,locked"), std::string::npos);
    EXPECT_EQ(slurp(d / "out/events.csv").rfind("time,subsystem,from,to\n", 0), 0u);
    const auto summary = nlohmann::json::parse(slurp(d / "out/summary.json"));
    EXPECT_EQ(summary["scenario"], "upshift_1_2");
    EXPECT_LT(summary["energy"]["relative_residual"].get<double>(), 1e-4);
    EXPECT_EQ(summary["samples"].get<int>(), 601);
    if (amt::gnuplotAvailable()) {  // the paper's Fig. 8 panels
        const std::string png = slurp(d / "out/fig8.png");
        EXPECT_GT(png.size(), 20000u);
        EXPECT_EQ(png.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
    }
    for (const auto& f : fs::directory_iterator(d / "out"))
        EXPECT_EQ(f.path().string().find(".tmp"), std::string::npos) << "left over " << f.path();
}

// A bench scenario runs on its bench, not on the driveline (before, `simulate` ran
// the default driveline for the bench's duration): the actuator mechanics give the
// piston's stroke from the supply pressures, and a record of it replays with --inputs.
TEST(Cli, BenchScenarioRunsOnItsBench) {
    const fs::path d = scratch("bench");
    const std::string bench = std::string(AMT_SOURCE_DIR) + "/examples/benches/actuator_mechanics.yaml";
    const Result r = run("simulate --scenario " + bench + " --out " + (d / "out").string(), d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("model gear_actuator_mechanics"), std::string::npos) << r.out;
    const amt::TraceTable t = amt::TraceTable::readFile((d / "out/trace.csv").string());
    const std::vector<double>& xp = t.column("x_p").values;
    EXPECT_EQ(t.find("omega_e"), -1);
    EXPECT_NEAR(xp.front(), -12.2e-3, 1e-9);                   // first gear's stop
    EXPECT_GT(*std::max_element(xp.begin(), xp.end()), 5e-3);  // across neutral at 0.4 MPa
    const auto summary = nlohmann::json::parse(slurp(d / "out/summary.json"));
    EXPECT_EQ(summary["model"], "gear_actuator_mechanics");
    // Its record, replayed from the measured supply pressures, gives the stroke back.
    const Result s =
        run("synth --scenario " + bench + " --channels bench --out " + (d / "rec.csv").string() + " --quiet", d);
    ASSERT_EQ(s.status, 0) << s.err;
    const Result rr = run("simulate --scenario " + bench + " --inputs " + (d / "rec.csv").string() + " --out " +
                              (d / "replay").string() + " --quiet",
                          d);
    ASSERT_EQ(rr.status, 0) << rr.err;
    const amt::TraceTable rt = amt::TraceTable::readFile((d / "replay/trace.csv").string());
    const amt::TraceTable rec = amt::TraceTable::readFile((d / "rec.csv").string());
    const std::vector<double>&rx = rt.column("x_p").values, &mx = rec.column("x_p").values;
    ASSERT_EQ(rx.size(), mx.size());
    // Within 22 µm (the sensor's σ is 10 µm): the replay's chambers follow the
    // recorded pressures, sampled every 5 ms, one supply lag later.
    double worst = 0, sq = 0;
    for (std::size_t i = 0; i < rx.size(); ++i) {
        worst = std::max(worst, std::abs(rx[i] - mx[i]));
        sq += (rx[i] - mx[i]) * (rx[i] - mx[i]);
    }
    EXPECT_LT(worst, 3e-5);
    EXPECT_LT(std::sqrt(sq / double(rx.size())), 1e-5);
}

TEST(Cli, ParamsPrintsEffectiveSetWithOverrides) {
    const fs::path d = scratch("params");
    const Result r = run("params --set drivetrain.kcg=3000", d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("kcg: 3000"), std::string::npos);
    const Result j = run("params --format json", d);
    ASSERT_EQ(j.status, 0);
    EXPECT_DOUBLE_EQ(nlohmann::json::parse(j.out)["drivetrain"]["Je"].get<double>(), 0.159);
}

TEST(Cli, BadInputsGiveOneLineErrorAndWriteNothing) {
    const fs::path d = scratch("bad");
    write(d / "ok.yaml", kScenario);
    write(d / "neg_inertia.yaml", "drivetrain:\n  Je: -1\n");
    write(d / "unknown.yaml", "drivetrain:\n  Jee: 1\n");
    write(d / "nan.yaml", "clutch:\n  fc0: .nan\n");
    write(d / "type.yaml", "drivetrain:\n  kcg: stiff\n");
    write(d / "time.yaml", std::string(kScenario) + "  T_cM: [[0, 500], [0.02, 400], [0.01, 300]]\n");
    struct Case {
        std::string args, mustMention;
    };
    const std::string sc = "--scenario " + (d / "ok.yaml").string();
    const std::vector<Case> cases = {
        {sc + " --params " + (d / "neg_inertia.yaml").string(), "neg_inertia.yaml:2"},
        {sc + " --params " + (d / "neg_inertia.yaml").string(), "drivetrain.Je"},
        {sc + " --params " + (d / "unknown.yaml").string(), "drivetrain.Jee"},
        {sc + " --params " + (d / "nan.yaml").string(), "clutch.fc0"},
        {sc + " --params " + (d / "type.yaml").string(), "drivetrain.kcg"},
        {sc + " --params " + (d / "missing.yaml").string(), "missing.yaml"},
        {"--scenario " + (d / "time.yaml").string(), "time.yaml:7"},
        {sc + " --set drivetrain.kcg", "drivetrain.kcg"},
        {sc + " --set drivetrain.kcg=nan", "drivetrain.kcg"},
        {sc + " --set nosuch.key=1", "nosuch.key"},
        {sc + " --set drivetrain.Jw=0", "drivetrain.Jw"},
    };
    for (const Case& c : cases) {
        const fs::path out = d / "out";
        fs::remove_all(out);
        const Result r = run("simulate --quiet " + c.args + " --out " + out.string(), d);
        EXPECT_NE(r.status, 0) << c.args;
        EXPECT_NE(r.err.find(c.mustMention), std::string::npos) << c.args << " -> " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(out / "trace.csv")) << c.args;
    }
    // Independent errors of one scenario file come in one run, one line each; the first line is
    // the FILE:LINE: KEY: RULE of the first, and still exit 2 with nothing written.
    write(d / "two.yaml", std::string(kScenario) + "  T_x: 1\nchecks:\n  - {name: no kind}\n");
    const Result r =
        run("simulate --quiet --scenario " + (d / "two.yaml").string() + " --out " + (d / "o2").string(), d);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
    EXPECT_EQ(r.err.rfind("amtsim: error: " + (d / "two.yaml").string() + ":7: inputs.T_x: unknown input", 0), 0u)
        << r.err;
    EXPECT_NE(r.err.find("\namtsim: error: " + (d / "two.yaml").string() + ":9: checks[1]: missing"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(d / "o2"));
}

TEST(Cli, ImpossibleLockedStartIsRejected) {
    const fs::path d = scratch("lock");
    write(d / "s.yaml", std::string(kScenario) + "  T_cM: 1\n");
    const Result r =
        run("simulate --quiet --scenario " + (d / "s.yaml").string() + " --out " + (d / "out").string(), d);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("initial.clutch"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "out/trace.csv"));
}

TEST(Cli, UnwritableOutputIsAnError) {
    const fs::path d = scratch("unwritable");
    write(d / "ok.yaml", kScenario);
    write(d / "afile", "x");
    const Result r =
        run("simulate --quiet --scenario " + (d / "ok.yaml").string() + " --out " + (d / "afile").string(), d);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("afile"), std::string::npos) << r.err;
}

TEST(Cli, CheckReadsEverythingAndSimulatesNothing) {
    const fs::path d = scratch("check");
    const Result ok = run("simulate --check --out " + (d / "out").string(), d);
    EXPECT_EQ(ok.status, 0) << ok.err;
    EXPECT_NE(ok.out.find("upshift_1_2: scenario, parameters checked: driveline model, 0.6 s"), std::string::npos)
        << ok.out;
    EXPECT_FALSE(fs::exists(d / "out"));
    const Result bad = run("simulate --check --set drivetrain.Jw=0 --out " + (d / "out").string(), d);
    EXPECT_EQ(bad.status, 2);
    EXPECT_NE(bad.err.find("drivetrain.Jw"), std::string::npos) << bad.err;
    // --check writes nothing, so it needs no --out; a run without --out is one clear line, exit 2.
    const Result noOut = run("simulate --check --quiet", d);
    EXPECT_EQ(noOut.status, 0) << noOut.err;
    EXPECT_TRUE(noOut.err.empty()) << noOut.err;
    const Result runNoOut = run("simulate --quiet", d);
    EXPECT_EQ(runNoOut.status, 2) << runNoOut.err;
    EXPECT_NE(runNoOut.err.find("--out"), std::string::npos) << runNoOut.err;
    EXPECT_EQ(std::count(runNoOut.err.begin(), runNoOut.err.end(), '\n'), 1) << runNoOut.err;
}
