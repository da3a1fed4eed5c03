// `amtsim sweep` end to end: a sweep killed (SIGKILL) part-way and rerun with
// the same command gives the file of an uninterrupted run on another thread
// count; a bad grid file is one line naming file:line and key, exit 2 and
// nothing written; a changed grid on a journal is refused until --restart;
// summary.json and the plots.
#include "io/GnuplotPng.h"

#define AMT_CLI_SUITE "test_sweep_cli"
#include "support/CliHarness.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <chrono>
#include <csignal>
#include <thread>

using namespace amt::testing;

namespace {

const std::string kScenario = std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2_drivetrain.yaml";

const char* kGrid = R"(# three stiffnesses x two dampings of the main shaft
grid:
  drivetrain.kcg: [2800, 3200, 3600]
  drivetrain.bcg: {from: 2, to: 8, steps: 2}
)";

std::string sweepArgs(const fs::path& grid, const fs::path& out, const std::string& extra = "") {
    return "sweep --scenario " + kScenario + " --grid " + grid.string() + " --out " + out.string() + " " + extra;
}

std::size_t journalRows(const fs::path& j) {
    const std::string t = slurp(j);
    std::size_t n = 0;
    for (char c : t) n += c == '\n';
    return n > 0 ? n - 1 : 0;  // minus the fingerprint line
}

}  // namespace

TEST(SweepCli, KilledSweepResumesToTheUninterruptedFile) {
    const fs::path d = scratch("killed");
    write(d / "grid.yaml", kGrid);
    const Result ref = run(sweepArgs(d / "grid.yaml", d / "ref", "--threads 2 --no-plots"), d);
    ASSERT_EQ(ref.status, 0) << ref.err;
    EXPECT_NE(ref.out.find("sweep: 6 cases (0 resumed, 6 run"), std::string::npos) << ref.out;

    // Start on one thread in a child process, kill -9 once two rows are journaled.
    const fs::path out = d / "out";
    const std::string cmd = "exec " + kAmtsim + " " +
                            sweepArgs(d / "grid.yaml", out, "--threads 1 --quiet --no-plots") + " >/dev/null 2>&1";
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    const auto t0 = std::chrono::steady_clock::now();
    while (journalRows(out / "journal.csv") < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const std::size_t done = journalRows(out / "journal.csv");
    ASSERT_GE(done, 2u);
    if (done == 6) GTEST_SKIP() << "the sweep finished before it could be killed";
    EXPECT_FALSE(fs::exists(out / "cases.csv"));

    const Result again = run(sweepArgs(d / "grid.yaml", out, "--threads 2 --no-plots"), d);
    ASSERT_EQ(again.status, 0) << again.err;
    EXPECT_NE(again.out.find("(" + std::to_string(done) + " resumed, " + std::to_string(6 - done) + " run"),
              std::string::npos)
        << again.out;
    EXPECT_EQ(slurp(out / "cases.csv"), slurp(d / "ref/cases.csv"));
    EXPECT_NE(again.err.find("amtsim sweep [##############################] 6/6 cases"), std::string::npos)
        << again.err;
}

TEST(SweepCli, BadGridIsOneLineExit2AndNothingWritten) {
    const fs::path d = scratch("bad");
    write(d / "grid.yaml", "grid:\n  drivetrain.kcg: [2800]\n  drivetrain.bcg: [2, -1]\n");
    const Result r = run(sweepArgs(d / "grid.yaml", d / "out"), d);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err, "amtsim: error: " + (d / "grid.yaml").string() + ":3: drivetrain.bcg: must be >= 0, got -1\n");
    EXPECT_FALSE(fs::exists(d / "out"));
    const Result missing = run(sweepArgs(d / "nope.yaml", d / "out"), d);
    EXPECT_EQ(missing.status, 2);
    EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos);
    const Result badSet = run(sweepArgs(d / "grid.yaml", d / "out", "--set drivetrain.kcgg=1"), d);
    EXPECT_EQ(badSet.status, 2);
    EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(SweepCli, ChangedGridNeedsRestartAndOutputsAreComplete) {
    const fs::path d = scratch("restart");
    write(d / "grid.yaml", "grid:\n  drivetrain.kcg: [2800, 3600]\n");
    const Result a = run(sweepArgs(d / "grid.yaml", d / "out", "--quiet"), d);
    ASSERT_EQ(a.status, 0) << a.err;
    write(d / "grid.yaml", "grid:\n  drivetrain.kcg: [2800, 3700]\n");
    const Result b = run(sweepArgs(d / "grid.yaml", d / "out"), d);
    EXPECT_EQ(b.status, 2);
    EXPECT_NE(b.err.find("journal.csv:1: was written by a different sweep"), std::string::npos) << b.err;
    EXPECT_EQ(std::count(b.err.begin(), b.err.end(), '\n'), 1);
    const Result c = run(sweepArgs(d / "grid.yaml", d / "out", "--restart --quiet"), d);
    ASSERT_EQ(c.status, 0) << c.err;
    EXPECT_NE(slurp(d / "out/cases.csv").find("\n1,3700,ok,"), std::string::npos);
    const auto s = nlohmann::json::parse(slurp(d / "out/summary.json"));
    EXPECT_EQ(s["cases"], 2);
    EXPECT_EQ(s["ok"], 2);
    EXPECT_EQ(s["kind"], "grid");
    EXPECT_EQ(s["parameters"][0]["key"], "drivetrain.kcg");
    EXPECT_EQ(s["metrics"]["shift_time"]["unit"], "s");
    EXPECT_FALSE(s.contains("throughput"));  // session figures live in timing.json
    EXPECT_EQ(nlohmann::json::parse(slurp(d / "out/timing.json"))["session_cases"], 2);
    if (amt::gnuplotAvailable()) {
        const std::string png = slurp(d / "out/plots/drivetrain.kcg.png");
        EXPECT_EQ(png.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
        EXPECT_EQ(s["plots"][0], "plots/drivetrain.kcg.png");
    }
    for (const auto& f : fs::recursive_directory_iterator(d / "out"))
        EXPECT_EQ(f.path().string().find(".tmp"), std::string::npos) << "left over " << f.path();
}
