// Outputs that describe themselves (amtsim simulate): trace.meta.yaml gives the
// trace's units in the sidecar format of measured data, so a simulated trace
// reads back as a record; summary.json records the program version, the
// scenario file with its SHA-256 and the effective parameters, and params.yaml
// beside it reproduces the run through --params; `amtsim --version`; bounces in
// events.csv are named impacts.
#include "io/MeasuredData.h"
#include "io/Sha256.h"
#include "io/TraceCsv.h"

#define AMT_CLI_SUITE "test_self_describing"
#include "support/CliHarness.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using namespace amt::testing;

namespace {

/** A simulated trace read back through the measured-data reader: every
column is a channel, every numeric one with an SI unit the reader accepts and
the trace's own values (a factor 1), the output step as sample_time. */
void expectReadsBackAsData(const fs::path& out) {
    ASSERT_TRUE(fs::exists(out / "trace.meta.yaml"));
    const amt::TraceTable t = amt::TraceTable::readFile((out / "trace.csv").string());
    const amt::MeasuredData d = amt::MeasuredData::readFile((out / "trace.csv").string());
    ASSERT_EQ(d.channels().size(), t.columns().size());
    EXPECT_EQ(d.time(), t.time());
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    if (summary.contains("solver")) {
        ASSERT_TRUE(d.getSampleTime().has_value());
        EXPECT_EQ(*d.getSampleTime(), summary["solver"]["output_dt_s"].get<double>());
    }
    EXPECT_NE(d.source().find(summary["scenario"].get<std::string>()), std::string::npos) << d.source();
    for (std::size_t i = 0; i < t.columns().size(); ++i) {
        const amt::TraceColumn& c = t.columns()[i];
        const amt::MeasuredChannel& m = d.channels()[i];
        EXPECT_EQ(m.name, c.name);
        if (c.discrete) continue;
        // The unit the plant declared is one the reader takes for this quantity, and it is SI.
        const std::vector<std::string> units = amt::MeasuredData::acceptedUnits(c.name);
        ASSERT_FALSE(units.empty()) << c.name;
        EXPECT_NE(std::find(units.begin(), units.end(), m.fileUnit), units.end()) << c.name << ": " << m.fileUnit;
        EXPECT_EQ(m.values, c.values) << c.name << " in " << m.fileUnit << " is not SI";
        EXPECT_EQ(m.sigma, 0.0) << c.name;  // a model has no sensor noise to state
    }
}

}  // namespace

TEST(SelfDescribing, TraceReadsBackAsMeasuredDataAndBouncesAreImpacts) {
    const fs::path d = scratch("default");
    ASSERT_EQ(run("simulate --quiet --no-plot --out " + (d / "out").string(), d).status, 0);
    expectReadsBackAsData(d / "out");
    // A bounce (the contact closed and reopened within one event) is an impact, not open -> open.
    std::istringstream ev(slurp(d / "out/events.csv"));
    std::string line;
    int impacts = 0;
    while (std::getline(ev, line)) {
        if (line.find(",contact:") == std::string::npos) continue;
        EXPECT_EQ(line.find(",open,open"), std::string::npos) << line;
        impacts += line.size() > 12 && line.compare(line.size() - 12, 12, ",open,impact") == 0;
    }
    EXPECT_GT(impacts, 0);  // the plate and the gear actuator's tappets bounce in the paper's upshift
    // A bench's trace reads back too (its own channels).
    const fs::path b = scratch("bench");
    ASSERT_EQ(run("simulate --quiet --no-plot --scenario " + std::string(AMT_SOURCE_DIR) +
                      "/examples/benches/valve_step.yaml --out " + (b / "out").string(),
                  b)
                  .status,
              0);
    expectReadsBackAsData(b / "out");
}

TEST(SelfDescribing, SummaryRecordsProvenanceAndParamsYamlReproducesTheRun) {
    const fs::path d = scratch("params");
    const Result a = run("simulate --quiet --no-plot --set gearbox.kgS=0.12 --out " + (d / "a").string(), d);
    ASSERT_EQ(a.status, 0) << a.err;
    const auto sa = nlohmann::json::parse(slurp(d / "a/summary.json"));
    EXPECT_EQ(sa["program"]["name"], "amtsim");
    EXPECT_EQ(sa["parameters"]["gearbox"]["kgS"], 0.12);  // the effective set, --set included
    EXPECT_EQ(sa["scenario_file"]["path"], "<default upshift_1_2>");
    EXPECT_TRUE(sa["scenario_file"].contains("embedded"));
    // The embedded default is the shipped file's text, byte for byte.
    const std::string file = std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2.yaml";
    EXPECT_EQ(sa["scenario_file"]["sha256"], amt::sha256Hex(slurp(file)));
    // The same scenario from its file, the parameters only from params.yaml: the same run.
    const Result b = run("simulate --quiet --no-plot --scenario " + file + " --params " +
                             (d / "a/params.yaml").string() + " --out " + (d / "b").string(),
                         d);
    ASSERT_EQ(b.status, 0) << b.err;
    const std::string trace = slurp(d / "a/trace.csv");
    EXPECT_TRUE(slurp(d / "b/trace.csv") == trace);  // byte for byte (not printed: 600 rows)
    EXPECT_EQ(slurp(d / "b/events.csv"), slurp(d / "a/events.csv"));
    EXPECT_EQ(slurp(d / "b/params.yaml"), slurp(d / "a/params.yaml"));
    const auto sb = nlohmann::json::parse(slurp(d / "b/summary.json"));
    EXPECT_EQ(sb["scenario_file"]["path"], file);
    EXPECT_FALSE(sb["scenario_file"].contains("embedded"));
    EXPECT_EQ(sb["scenario_file"]["sha256"], sa["scenario_file"]["sha256"]);
    EXPECT_EQ(sb["parameters"], sa["parameters"]);
    // The --set mattered: the nominal kgS gives another run.
    const Result c = run("simulate --quiet --no-plot --out " + (d / "c").string(), d);
    ASSERT_EQ(c.status, 0) << c.err;
    EXPECT_TRUE(slurp(d / "c/trace.csv") != trace);
}

TEST(SelfDescribing, VersionFlag) {
    const fs::path d = scratch("version");
    const Result v = run("--version", d);
    EXPECT_EQ(v.status, 0) << v.err;
    EXPECT_TRUE(std::regex_match(v.out, std::regex("amtsim [0-9]+\\.[0-9]+\\.[0-9]+( \\(git [^)]+\\))?\n"))) << v.out;
    // The version summary.json records is the same.
    const Result s = run("simulate --quiet --no-plot --scenario " + std::string(AMT_SOURCE_DIR) +
                             "/examples/benches/valve_step.yaml --out " + (d / "out").string(),
                         d);
    ASSERT_EQ(s.status, 0) << s.err;
    const auto summary = nlohmann::json::parse(slurp(d / "out/summary.json"));
    EXPECT_EQ("amtsim " + summary["program"]["version"].get<std::string>() + "\n", v.out);
}
