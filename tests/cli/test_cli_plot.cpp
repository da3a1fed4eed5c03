// End-to-end checks of `amtsim plot`: a simulated trace plotted stacked and
// overlaid (a real PNG), several traces in the same panels, and every bad
// input -> one line naming the file, line and rule, exit status 2, no PNG written.
#include "io/GnuplotPng.h"

#define AMT_CLI_SUITE "test_cli_plot"
#include "support/CliHarness.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;

namespace {

using namespace amt::testing;

bool isPng(const fs::path& p) {
    const std::string s = slurp(p);
    return s.size() > 1000 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

void expectNoLeftovers(const fs::path& d) {
    for (const auto& f : fs::directory_iterator(d))
        EXPECT_EQ(f.path().string().find(".tmp"), std::string::npos) << "left over " << f.path();
}

const char* kScenario = R"(name: plot
duration: 0.05
initial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}
inputs:
  T_e: [[0, 100], [0.02, 150]]
  T_w: 10
)";

/** Simulates kScenario into d/run; returns its trace.csv ("" if the run failed). */
std::string simulatedTrace(const fs::path& d) {
    write(d / "s.yaml", kScenario);
    const Result sim =
        run("simulate --quiet --scenario " + (d / "s.yaml").string() + " --out " + (d / "run").string(), d);
    EXPECT_EQ(sim.status, 0) << sim.err;
    return sim.status == 0 ? (d / "run/trace.csv").string() : std::string();
}

}  // namespace

TEST(CliPlot, PlotsASimulatedTraceStackedAndOverlaid) {
    if (!amt::gnuplotAvailable()) GTEST_SKIP() << "gnuplot not installed";
    const fs::path d = scratch("ok");
    const std::string trace = simulatedTrace(d);
    ASSERT_FALSE(trace.empty());
    const Result a = run("plot " + trace + " --signals omega_e,omega_w,T_e,gear_state,clutch_state --out " +
                             (d / "png/stacked.png").string(),
                         d);
    ASSERT_EQ(a.status, 0) << a.err;
    EXPECT_NE(a.out.find("5 panel(s)"), std::string::npos) << a.out;
    EXPECT_TRUE(isPng(d / "png/stacked.png"));
    const Result b = run("plot " + trace +
                             " --signals omega_e --signals omega_w,T_e,T_c --layout overlay --title 'Upshift' "
                             "--quiet --out " +
                             (d / "overlay.png").string(),
                         d);
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_TRUE(b.out.empty()) << b.out;
    EXPECT_TRUE(isPng(d / "overlay.png"));
    expectNoLeftovers(d);
    expectNoLeftovers(d / "png");
}

TEST(CliPlot, OverlaysSeveralTracesInTheSamePanels) {
    if (!amt::gnuplotAvailable()) GTEST_SKIP() << "gnuplot not installed";
    const fs::path d = scratch("several");
    const std::string trace = simulatedTrace(d);
    ASSERT_FALSE(trace.empty());
    // A record of the same run: other sample times, the states in another order.
    write(d / "rec.csv",
          "time,omega_e,T_e,gear_state\n0,314,100,Neutral\n0.02,320,150,Engaged1\n0.05,330,150,Engaged1\n");
    const std::string rec = (d / "rec.csv").string();
    const Result a =
        run("plot " + rec + " " + trace + " --signals omega_e,T_e,gear_state --labels measured,simulated --out " +
                (d / "png/both.png").string(),
            d);
    ASSERT_EQ(a.status, 0) << a.err;
    EXPECT_NE(a.out.find("3 panel(s), 2 traces"), std::string::npos) << a.out;
    EXPECT_TRUE(isPng(d / "png/both.png"));
    const Result b = run("plot " + trace + " " + rec + " " + trace +
                             " --signals omega_e,T_e --layout overlay --quiet --out " + (d / "three.png").string(),
                         d);
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_TRUE(isPng(d / "three.png"));
    // A signal one file lacks names that file; a label count that does not match is refused: exit 2, nothing written.
    const std::vector<std::pair<std::string, std::vector<std::string>>> bad = {
        {trace + " " + rec + " --signals omega_e,omega_w",
         {"rec.csv", "omega_w", "unknown signal", "available: omega_e, T_e"}},
        {trace + " " + rec + " --signals omega_e --labels one", {"--labels", "1 label(s) for 2 trace file(s)"}},
        {trace + " " + (d / "nope.csv").string() + " --signals omega_e", {"nope.csv", "cannot open"}},
    };
    for (const auto& [args, mustMention] : bad) {
        const Result r = run("plot " + args + " --out " + (d / "out/x.png").string(), d);
        EXPECT_EQ(r.status, 2) << args << " -> " << r.err;
        for (const std::string& m : mustMention)
            EXPECT_NE(r.err.find(m), std::string::npos) << args << " -> " << r.err << " (wanted: " << m << ")";
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(d / "out")) << args;
    }
    expectNoLeftovers(d);
    expectNoLeftovers(d / "png");
}

TEST(CliPlot, BadInputsGiveOneLineErrorExit2AndWriteNothing) {
    const fs::path d = scratch("bad");
    const std::string good = "time,p_1,gear_state\n0,0,Neutral\n0.001,1e6,Neutral\n0.002,2e6,Engaged1\n";
    write(d / "good.csv", good);
    write(d / "columns.csv", "time,p_1,gear_state\n0,0,Neutral\n0.001,1e6\n");
    write(d / "number.csv", "time,p_1,gear_state\n0,0,Neutral\n0.001,1e6,Neutral\n0.002,2.0.1,Neutral\n");
    write(d / "time.csv", "time,p_1,gear_state\n0,0,Neutral\n0.002,1e6,Neutral\n0.001,2e6,Neutral\n");
    write(d / "header.csv", "t,p_1\n0,0\n");
    write(d / "empty.csv", "");
    struct Case {
        std::string args;
        std::vector<std::string> mustMention;
    };
    const std::string g = (d / "good.csv").string();
    const std::vector<Case> cases = {
        {(d / "missing.csv").string() + " --signals p_1", {"missing.csv", "cannot open"}},
        {(d / "columns.csv").string() + " --signals p_1", {"columns.csv:3:", "expected 3", "found 2"}},
        {(d / "number.csv").string() + " --signals p_1", {"number.csv:4:", "p_1", "'2.0.1' is not a finite number"}},
        {(d / "time.csv").string() + " --signals p_1", {"time.csv:4:", "time", "strictly increasing"}},
        {(d / "header.csv").string() + " --signals p_1", {"header.csv:1:", "time"}},
        {(d / "empty.csv").string() + " --signals p_1", {"empty.csv:1:", "header"}},
        {g + " --signals p_1,p_9", {"good.csv", "p_9", "unknown signal", "available: p_1, gear_state"}},
        {g + " --signals time", {"good.csv", "abscissa", "available: p_1, gear_state"}},
        {g, {"good.csv", "--signals", "available: p_1, gear_state"}},
        {g + " --signals p_1 --out " + d.string(), {"is a directory"}},
    };
    for (const Case& c : cases) {
        const fs::path out = d / "out" / "x.png";
        fs::remove_all(d / "out");
        const std::string args = c.args.find("--out") == std::string::npos ? c.args + " --out " + out.string() : c.args;
        const Result r = run("plot " + args, d);
        EXPECT_EQ(r.status, 2) << c.args << " -> " << r.err;
        for (const std::string& m : c.mustMention)
            EXPECT_NE(r.err.find(m), std::string::npos) << c.args << " -> " << r.err << " (wanted: " << m << ")";
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(d / "out")) << c.args;
    }
    // bad --layout is a command-line error (CLI11), also exit 2
    const Result r = run("plot " + g + " --signals p_1 --layout grid --out " + (d / "out/x.png").string(), d);
    EXPECT_EQ(r.status, 2);
    EXPECT_FALSE(fs::exists(d / "out"));
    expectNoLeftovers(d);
}

TEST(CliPlot, MissingGnuplotIsAClearError) {
    const fs::path d = scratch("nognuplot");
    write(d / "good.csv", "time,p_1\n0,0\n0.001,1e6\n");
    // An empty PATH hides gnuplot (amtsim is started by absolute path).
    const Result r = run("plot " + (d / "good.csv").string() + " --signals p_1 --out " + (d / "sub/x.png").string(), d,
                         "PATH=/nonexistent ");
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find("gnuplot is not installed"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "sub")) << "not even the directory is created";
    expectNoLeftovers(d);
}

TEST(CliPlot, SvgAndPdfByTheExtensionAndDisplayUnits) {
    if (!amt::gnuplotAvailable()) GTEST_SKIP() << "gnuplot not installed";
    const fs::path d = scratch("formats");
    const std::string trace = simulatedTrace(d);
    ASSERT_FALSE(trace.empty());
    const std::string args = "plot " + trace + " " + trace + " --labels a,b --signals omega_e,T_e --units omega=rpm";
    for (const auto& [name, magic] : std::vector<std::pair<std::string, std::string>>{
             {"p.svg", "<?xml"}, {"p.pdf", "%PDF-"}, {"P.PDF", "%PDF-"}, {"p.png", "\x89PNG"}}) {
        const Result r = run(args + " --quiet --out " + (d / "img" / name).string(), d);
        ASSERT_EQ(r.status, 0) << name << ": " << r.err;
        const std::string s = slurp(d / "img" / name);
        EXPECT_GT(s.size(), 1000u) << name;
        EXPECT_EQ(s.compare(0, magic.size(), magic), 0) << name << " starts " << s.substr(0, 8);
        if (name == "p.svg") {
            EXPECT_NE(s.find("<svg"), std::string::npos);
            EXPECT_NE(s.find("[rpm]"), std::string::npos) << "the display unit in the y label";
            EXPECT_NE(s.find("omega_e (b)"), std::string::npos) << "a legend entry per file";
        }
    }
    expectNoLeftovers(d / "img");
    // A bad unit, prefix or image type: one line, exit 2, nothing written.
    for (const auto& [extra, wanted] : std::vector<std::pair<std::string, std::string>>{
             {"--units p=psi --out " + (d / "bad/x.png").string(), "--units: p=psi: unknown unit 'psi'"},
             {"--units zeta=rpm --out " + (d / "bad/x.png").string(), "unknown quantity prefix 'zeta'"},
             {"--out " + (d / "bad/x.jpg").string(), "unknown image type"}}) {
        const Result r = run("plot " + trace + " --signals omega_e " + extra, d);
        EXPECT_EQ(r.status, 2) << extra << " -> " << r.err;
        EXPECT_NE(r.err.find(wanted), std::string::npos) << extra << " -> " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(d / "bad")) << extra;
    }
}
