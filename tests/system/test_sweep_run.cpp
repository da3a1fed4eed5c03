// Sweep (studies/Sweep.h) on the drivetrain-level upshift: the rows are the same
// for 1 and 2 threads; failed cases (a solver failure, a sampled value or a
// combination breaking a rule) are recorded and the sweep goes on; a case whose
// scenario checks fail is checks_failed and out of the statistics; a sweep
// stopped part-way (with a torn journal line) resumes to the same file as an
// uninterrupted run; a changed grid or scenario is refused unless restarted.
#include "core/Text.h"
#include "model/Parameters.h"
#include "studies/Sweep.h"

#define AMT_CLI_SUITE "test_sweep_run"
#include "support/CliHarness.h"  // slurp, scratch

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>

using namespace amt;
namespace fs = std::filesystem;
using amt::testing::scratch;
using amt::testing::slurp;

namespace {

const std::string& drivetrainScenario() {
    static const std::string t =
        detail::readTextFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2_drivetrain.yaml");
    return t;
}

const char* kGrid = "grid:\n  drivetrain.kcg: [2800, 3600]\n  drivetrain.bcg: {from: 2, to: 8, steps: 2}\n";

SweepStudy study(const std::string& grid, const std::string& scenario = drivetrainScenario()) {
    return SweepStudy(SweepSpec::loadString(grid, "grid.yaml"), scenario, "upshift_1_2_drivetrain.yaml");
}

SweepOptions options(const fs::path& dir, int threads) {
    SweepOptions o;
    o.outDir = dir.string();
    o.threads = threads;
    o.quiet = true;
    o.plots = false;
    return o;
}

/** DIR/cases.csv of an uninterrupted single-thread run of kGrid in DIR =
scratch(name) (ctest runs each test in its own process, at the same time). */
std::string referenceCsv(const std::string& name) {
    const fs::path d = scratch(name);
    const SweepOutcome r = runSweep(study(kGrid), options(d, 1));
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.ran, 4u);
    return slurp(d / "cases.csv");
}

}  // namespace

TEST(Sweep, OneAndTwoThreadsGiveTheSameRows) {
    const std::string ref = referenceCsv("threads1");
    const fs::path d = scratch("threads2");
    const SweepOutcome r = runSweep(study(kGrid), options(d, 2));
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.threads, 2);
    EXPECT_EQ(slurp(d / "cases.csv"), ref);
    // Every output but timing.json is byte-identical (docs/verification.md "Robustness"): the
    // journal is sorted by case id once the sweep is complete.
    const fs::path one = fs::path(AMT_BINARY_DIR) / "test_sweep_run/threads1";
    EXPECT_EQ(slurp(d / "summary.json"), slurp(one / "summary.json"));
    EXPECT_EQ(slurp(d / "journal.csv"), slurp(one / "journal.csv"));
    EXPECT_EQ(nlohmann::json::parse(slurp(d / "timing.json"))["threads_per_rank"], 2);
    // Header, one sorted row per case, every case ok with its metrics.
    std::istringstream in(ref);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line,
              "case,drivetrain.kcg,drivetrain.bcg,status,shift_time,torque_interruption,peak_jerk,rms_jerk,lurch,"
              "synchro_time,clutch_energy,impacts,peak_impact_speed,peak_impact_impulse,steps,failed_checks,error");
    for (int id = 0; id < 4; ++id) {
        ASSERT_TRUE(std::getline(in, line));
        const std::vector<std::string> f = splitCsvRow(line);
        ASSERT_EQ(f.size(), 17u) << line;
        EXPECT_EQ(f[0], std::to_string(id));
        EXPECT_EQ(f[1], id < 2 ? "2800" : "3600");
        EXPECT_EQ(f[2], id % 2 ? "8" : "2");
        EXPECT_EQ(f[3], "ok");
        // Drivetrain level: request 0.01 s, clutch relocked near 0.5 s; no synchroniser.
        EXPECT_GT(std::stod(f[4]), 0.4);
        EXPECT_LT(std::stod(f[4]), 0.59);
        EXPECT_EQ(f[9], "");               // synchro_time
        EXPECT_GT(std::stod(f[10]), 0.0);  // clutch_energy
        EXPECT_EQ(f[15], "");              // every check of the scenario passed
        EXPECT_EQ(f[16], "");
    }
    // A different stiffness gives a different run (the values reach the model).
    EXPECT_NE(splitCsvRow(ref.substr(ref.find("\n0,") + 1))[4], splitCsvRow(ref.substr(ref.find("\n2,") + 1))[4]);
}

TEST(Sweep, FailedCasesAreRecordedAndTheSweepGoesOn) {
    // (Jw, xS1): a 1e-9 kg·m² vehicle makes CPodes fail; xS1 = −7 mm breaks xD1 < xS1.
    const fs::path d = scratch("failed");
    const SweepOutcome r =
        runSweep(study("grid:\n  drivetrain.Jw: [193, 1.0e-9]\n  actuator.xS1: [-4.8e-3, -7.0e-3]\n"), options(d, 2));
    ASSERT_TRUE(r.complete);
    EXPECT_EQ(r.failed, 3u);
    std::istringstream in(slurp(d / "cases.csv"));
    std::string line;
    std::getline(in, line);
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) rows.push_back(splitCsvRow(line));
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0][3], "ok");
    EXPECT_EQ(rows[1][3], "bad_input");
    EXPECT_NE(rows[1].back().find("actuator.xD1"), std::string::npos) << rows[1].back();
    EXPECT_EQ(rows[2][3], "solver_failure");
    EXPECT_NE(rows[2].back().find("simulation failed at t = "), std::string::npos) << rows[2].back();
    EXPECT_EQ(rows[2][4], "");  // no metrics for a failed case
    EXPECT_EQ(rows[3][3], "bad_input");
    const nlohmann::json s = nlohmann::json::parse(slurp(d / "summary.json"));
    EXPECT_EQ(s["ok"], 1);
    EXPECT_EQ(s["failed"], 3);
    EXPECT_EQ(s["by_status"]["solver_failure"], 1);
    ASSERT_EQ(s["failed_cases"].size(), 3u);
    EXPECT_EQ(s["failed_cases"][1]["case"], 2);
    EXPECT_EQ(s["metrics"]["shift_time"]["n"], 1);

    // A sampled value that breaks its key's rule fails that case only.
    const fs::path d2 = scratch("sampled");
    const SweepStudy mc = study(
        "monte_carlo:\n  count: 4\n  seed: 1\n  parameters:\n"
        "    drivetrain.bcg: {dist: normal, mean: 0, sd: 3}\n");
    ASSERT_TRUE(runSweep(mc, options(d2, 2)).complete);
    std::istringstream in2(slurp(d2 / "cases.csv"));
    std::getline(in2, line);
    int negative = 0;
    for (std::size_t id = 0; std::getline(in2, line); ++id) {
        const std::vector<std::string> f = splitCsvRow(line);
        EXPECT_EQ(f[1], mc.getSpec().caseValues(id)[0]);
        const bool bad = std::stod(f[1]) < 0;
        negative += bad;
        EXPECT_EQ(f[2], bad ? "bad_input" : "ok") << line;
        if (bad) EXPECT_EQ(f.back().rfind("grid.yaml:5: drivetrain.bcg: must be >= 0, got -", 0), 0u) << line;
    }
    EXPECT_GT(negative, 0);  // this seed samples both signs
    EXPECT_LT(negative, 4);
}

TEST(Sweep, InterruptedSweepResumesToTheSameFile) {
    const std::string ref = referenceCsv("uninterrupted");
    const fs::path d = scratch("resume");
    SweepOptions o = options(d, 2);
    o.maxNewCases = 1;  // stop after one case, as if killed
    const SweepOutcome a = runSweep(study(kGrid), o);
    EXPECT_FALSE(a.complete);
    EXPECT_EQ(a.ran, 1u);
    EXPECT_FALSE(fs::exists(d / "cases.csv"));  // final files only at the end
    // A crash in the middle of a write leaves a torn last line.
    { std::ofstream(d / "journal.csv", std::ios::app) << "3,3600,8,ok,0.49"; }
    o.maxNewCases = std::numeric_limits<std::size_t>::max();
    const SweepOutcome b = runSweep(study(kGrid), o);
    EXPECT_TRUE(b.complete);
    EXPECT_EQ(b.resumed, 1u);
    EXPECT_EQ(b.ran, 3u);
    EXPECT_EQ(slurp(d / "cases.csv"), ref);
    // Rerun when complete: nothing to run, the same files.
    const SweepOutcome c = runSweep(study(kGrid), o);
    EXPECT_EQ(c.ran, 0u);
    EXPECT_EQ(c.resumed, 4u);
    EXPECT_EQ(slurp(d / "cases.csv"), ref);
}

TEST(Sweep, ChangedGridOrScenarioIsRefusedUnlessRestarted) {
    const fs::path d = scratch("changed");
    SweepOptions o = options(d, 1);
    o.maxNewCases = 1;
    runSweep(study(kGrid), o);
    o.maxNewCases = 0;
    const std::string other = "grid:\n  drivetrain.kcg: [2800, 3700]\n  drivetrain.bcg: {from: 2, to: 8, steps: 2}\n";
    std::string longer = drivetrainScenario();
    longer.replace(longer.find("duration: 0.6"), 13, "duration: 0.7");
    for (const SweepStudy& s : {study(other), study(kGrid, longer)}) {
        try {
            runSweep(s, o);
            ADD_FAILURE() << "a changed sweep reused the journal";
        } catch (const InputError& e) {
            const std::string w = e.what();
            EXPECT_EQ(w.rfind((d / "journal.csv").string() + ":1: was written by a different sweep", 0), 0u) << w;
            EXPECT_NE(w.find("--restart to discard its 1 finished case(s)"), std::string::npos) << w;
        }
    }
    // Comments and formatting of the grid file are not part of the sweep.
    EXPECT_NO_THROW(runSweep(study(std::string("# the same grid\n") + kGrid), o));
    o.restart = true;
    const SweepOutcome r = runSweep(study(other), o);
    EXPECT_EQ(r.resumed, 0u);
    EXPECT_EQ(slurp(d / "journal.csv").find('\n') + 1, slurp(d / "journal.csv").size());  // the header only
}

TEST(Sweep, CaseFailingItsChecksIsNotOkAndStaysOutOfTheStatistics) {
    // The paper's upshift with half the synchroniser's cone torque never reaches second gear
    // (it ends in Synchro2): its scenario checks fail although the run itself succeeds.
    const std::string upshift =
        detail::readTextFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2.yaml");
    const SweepStudy st(SweepSpec::loadString("grid:\n  gearbox.kgS: [0.10, 0.20]\n", "grid.yaml"), upshift,
                        "upshift_1_2.yaml");
    const fs::path d = scratch("checks_failed");
    const SweepOutcome r = runSweep(st, options(d, 2));
    ASSERT_TRUE(r.complete);
    EXPECT_EQ(r.failed, 1u);
    EXPECT_EQ(r.byStatus.at(SweepStatus::ChecksFailed), 1u);
    std::istringstream in(slurp(d / "cases.csv"));
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> head = splitCsvRow(line);
    const std::size_t status = 2, checks = head.size() - 2,
                      interruption =
                          std::size_t(std::find(head.begin(), head.end(), "torque_interruption") - head.begin());
    ASSERT_EQ(head[checks], "failed_checks");
    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) rows.push_back(splitCsvRow(line));
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0][status], "checks_failed");
    EXPECT_EQ(rows[1][status], "ok");
    EXPECT_EQ(rows[1][checks], "");
    // The names listed are the scenario's own checks, among them the final gear.
    std::vector<std::string> names;
    for (const ScenarioCheck& c : st.getScenario().checks) names.push_back(c.name);
    const nlohmann::json s = nlohmann::json::parse(slurp(d / "summary.json"));
    ASSERT_EQ(s["failed_cases"].size(), 1u);
    const nlohmann::json& listed = s["failed_cases"][0]["failed_checks"];
    ASSERT_FALSE(listed.empty());
    for (const auto& n : listed)
        EXPECT_NE(std::find(names.begin(), names.end(), n.get<std::string>()), names.end()) << n;
    EXPECT_NE(std::find(listed.begin(), listed.end(), "ends in second gear"), listed.end()) << listed;
    EXPECT_NE(rows[0][checks].find("ends in second gear"), std::string::npos) << rows[0][checks];
    // The statistics cover the completed case only; the completion rate says how many finished.
    EXPECT_EQ(s["ok"], 1);
    EXPECT_EQ(s["by_status"]["checks_failed"], 1);
    EXPECT_DOUBLE_EQ(s["completion_rate"].get<double>(), 0.5);
    EXPECT_FALSE(rows[0][interruption].empty());             // the failed case measured a torque interruption ...
    EXPECT_EQ(s["metrics"]["torque_interruption"]["n"], 1);  // ... that no statistic counts
    EXPECT_EQ(s["metrics"]["torque_interruption"]["mean"].get<double>(), std::stod(rows[1][interruption]));
    EXPECT_EQ(s["metrics"]["shift_time"]["n"], 1);
    EXPECT_NE(sweepReportLine(r, d.string()).find("completion rate 0.5 (1 of 2 cases ok)"), std::string::npos)
        << sweepReportLine(r, d.string());
}
