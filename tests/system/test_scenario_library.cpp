// The scenario library (examples/scenarios/*.yaml, MODEL.md §10): every file
// found there runs with its own parameters and meets every check of its
// `checks:` block, with a finite trace, an energy balance closed to 1e-3 of
// the largest term and every actuator contact complementary (gaps >= 0).
// The directory is globbed, so a new file is covered without editing this
// test (files longer than 10 s simulated are soak cycles: tests/study_soak). tipin_2's shuffle is compared with the second-gear torsional mode
// computed here from the inertias, stiffnesses and dampings.
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "studies/ScenarioChecks.h"
#include "studies/ScenarioRun.h"
#include "studies/Synth.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace amt;

namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(AMT_SOURCE_DIR) / "examples" / "scenarios";

std::vector<std::string> libraryStems() {
    std::vector<std::string> out;
    // Soak cycles (longer than kSoakSeconds simulated, e.g. drive_cycle_120s:
    // ~4 min wall) run with the same checks in the study suite (study_soak).
    constexpr double kSoakSeconds = 10;
    for (const auto& f : fs::directory_iterator(kDir))
        if (f.path().extension() == ".yaml" && Scenario::loadFile(f.path().string()).duration <= kSoakSeconds)
            out.push_back(f.path().stem().string());
    std::sort(out.begin(), out.end());
    return out;
}

struct Outcome {
    Scenario sc;
    Parameters p;
    ScenarioRunResult r;
};

Outcome runFile(const std::string& stem) {
    Outcome x{Scenario::loadFile((kDir / (stem + ".yaml")).string()), Parameters::defaults(), {}};
    x.sc.applyParameterOverrides(x.p);
    x.p.validate();
    x.r = runScenario(x.p, x.sc);
    return x;
}

/** Smallest value of a − b·c... over the trace: the gap g = Σ coef·column + offset. */
double minGap(const Recorder& t, const std::vector<std::pair<std::string, double>>& terms, double offset) {
    double worst = HUGE_VAL;
    for (std::size_t i = 0; i < t.getNumRows(); ++i) {
        double g = offset;
        for (const auto& [name, coef] : terms) g += coef * t.getColumn(name)[i];
        worst = std::min(worst, g);
    }
    return worst;
}

class ScenarioLibrary : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(ScenarioLibrary, RunsAndMeetsItsChecks) {
    const Outcome x = runFile(GetParam());
    const std::vector<CheckResult> checks = evaluateChecks(x.sc, x.p, x.r);
    std::printf("  %s: %.3f s simulated, %ld steps, %.2f s wall\n", x.sc.name.c_str(), x.sc.duration, x.r.stats.steps,
                x.r.stats.wallSeconds);
    for (const CheckResult& c : checks)
        std::printf("  %-4s %-62s %s  (%s)\n", c.passed ? "ok" : "FAIL", c.name.c_str(),
                    c.kind == "final" ? c.text.c_str() : std::to_string(c.value).c_str(), c.limit.c_str());
    EXPECT_FALSE(checks.empty()) << "every library scenario states its acceptance in a checks: block";
    for (const CheckResult& c : checks)
        EXPECT_TRUE(c.passed) << c.name << ": " << (c.kind == "final" ? c.text : std::to_string(c.value)) << ", want "
                              << c.limit << (c.detail.empty() ? "" : " (" + c.detail + ")");

    // The run covers the duration with finite samples.
    const Recorder& t = x.r.trace;
    ASSERT_GT(t.getNumRows(), 2u);
    EXPECT_NEAR(t.getTime().back(), x.sc.duration, 1e-9);
    for (const Signal& s : t.getSignals())
        for (double v : t.getColumn(s.name)) ASSERT_TRUE(std::isfinite(v)) << s.name;
    double prev = -1;
    for (const LoggedEvent& e : x.r.events.getEvents()) {
        ASSERT_TRUE(std::isfinite(e.time));
        EXPECT_GE(e.time, prev);
        prev = e.time;
    }

    // Energy: input work = stored change + losses.
    const double rel = x.r.summary["energy"]["relative_residual"].get<double>();
    std::printf("  energy: input %.4g J, relative residual %.3g\n", x.r.summary["energy"]["input_work_J"].get<double>(),
                rel);
    EXPECT_LT(rel, 1e-3);

    // Unilateral contacts never penetrate (MODEL.md §3, §4.3).
    const double tol = 1e-6;  // m
    if (t.findSignal("x_p") >= 0) {
        const ActuatorParams& a = x.p.actuator;
        EXPECT_GT(minGap(t, {{"x_p", 1}, {"x_1", -1}}, 0), -tol) << "piston through tappet 1";
        EXPECT_GT(minGap(t, {{"x_2", 1}, {"x_p", -1}}, 0), -tol) << "piston through tappet 2";
        EXPECT_GT(minGap(t, {{"x_1", -1}}, 0), -tol) << "tappet 1 past its internal stop";
        EXPECT_GT(minGap(t, {{"x_2", 1}}, 0), -tol) << "tappet 2 past its internal stop";
        EXPECT_GT(minGap(t, {{"x_1", 1}}, -a.x1_min), -tol) << "tappet 1 past its external stop";
        EXPECT_GT(minGap(t, {{"x_2", -1}}, a.x2_max), -tol) << "tappet 2 past its external stop";
    }
    if (t.findSignal("x_c2") >= 0) {
        EXPECT_GT(minGap(t, {{"x_c2", 1}}, 0), -tol) << "pressure plate through the disks";
        EXPECT_GT(minGap(t, {{"n_c", 1}}, 0), -1e-6 * x.p.clutch.fc0) << "plate pulling the disks";
    }
}

INSTANTIATE_TEST_SUITE_P(Examples, ScenarioLibrary, ::testing::ValuesIn(libraryStems()),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

TEST(ScenarioLibraryContents, HasTheManoeuvresOfModelSection10) {
    const std::vector<std::string> have = libraryStems();
    for (const char* n :
         {"upshift_1_2", "upshift_1_2_low", "upshift_1_2_high", "upshift_2_3", "downshift_2_1", "launch_1", "tipin_2"})
        EXPECT_NE(std::find(have.begin(), have.end(), n), have.end()) << n;
}

/** The shuffle of tipin_2 against the lowest oscillatory mode of the linear
driveline in second gear with the clutch locked: bodies e, c (= c1 + c2),
g (the secondary cogwheel, the main shaft turning at r2 times it) and w;
shafts ec, cg (between c and r2·g), gw; bearing loss bg on the main shaft. */
TEST(ScenarioLibraryContents, TipIn2ShuffleIsTheSecondGearTorsionalMode) {
    const Outcome x = runFile("tipin_2");
    const DrivetrainParams& d = x.p.drivetrain;
    const double r = x.p.gearbox.r2;
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero(), K = Eigen::Matrix4d::Zero(), C = Eigen::Matrix4d::Zero();
    M.diagonal() << d.Je, d.Jc1 + d.Jc2, d.Jg1 * r * r + d.Jg2, d.Jw;
    auto element = [](Eigen::Matrix4d& A, const Eigen::Vector4d& v, double k) { A += k * v * v.transpose(); };
    element(K, {1, -1, 0, 0}, d.kec), element(C, {1, -1, 0, 0}, d.bec);
    element(K, {0, 1, -r, 0}, d.kcg), element(C, {0, 1, -r, 0}, d.bcg);
    element(K, {0, 0, 1, -1}, d.kgw), element(C, {0, 0, 1, -1}, d.bgw);
    element(C, {0, 0, r, 0}, d.bg);
    Eigen::Matrix<double, 8, 8> A = Eigen::Matrix<double, 8, 8>::Zero();
    A.topRightCorner<4, 4>().setIdentity();
    A.bottomLeftCorner<4, 4>() = -M.inverse() * K;
    A.bottomRightCorner<4, 4>() = -M.inverse() * C;
    const Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>> es(A);
    std::complex<double> shuffle(0, HUGE_VAL);
    for (int i = 0; i < 8; ++i) {
        const std::complex<double> l = es.eigenvalues()[i];
        if (l.imag() > 1e-6 && l.imag() < shuffle.imag()) shuffle = l;
    }
    ASSERT_TRUE(std::isfinite(shuffle.imag()));
    const double fd = shuffle.imag() / (2 * M_PI), zeta = -shuffle.real() / std::abs(shuffle);

    const std::vector<double>& we = x.r.trace.getColumn("omega_e");
    const std::vector<double>& ww = x.r.trace.getColumn("omega_w");
    std::vector<double> rel(we.size());
    for (std::size_t i = 0; i < we.size(); ++i) rel[i] = we[i] - r * ww[i];  // trend-free relative speed
    const Oscillation in = measureOscillation(x.r.trace.getTime(), rel, 0.05, 0.6);
    const Oscillation out = measureOscillation(x.r.trace.getTime(), rel, 0.6, 1.2);
    std::printf(
        "  analytic: %.4f Hz, zeta %.4f; tip-in: %.4f Hz, zeta %.4f, amplitude %.3f rad/s (%d extrema); "
        "tip-out: %.4f Hz, zeta %.4f, amplitude %.3f rad/s\n",
        fd, zeta, in.frequency, in.damping, in.amplitude, in.extrema, out.frequency, out.damping, out.amplitude);
    EXPECT_NEAR(in.frequency, fd, 2e-3 * fd);
    EXPECT_NEAR(out.frequency, fd, 2e-3 * fd);
    EXPECT_NEAR(in.damping, zeta, 0.02 * zeta);
    EXPECT_NEAR(out.damping, zeta, 0.02 * zeta);
    // The linear driveline answers the 200 N·m tip-in and tip-out alike.
    EXPECT_NEAR(in.amplitude, out.amplitude, 0.01 * in.amplitude);
}

/** A vehicle of the diagnosis harness (±5 % draw, seed 17) with a 30 % weaker
synchroniser, sampled like the rig (every 5 ms): the rev-matched downshift
closes its clutch at 0.1 rad/s of slip, and there CPodes' BDF failed its
error test down to the minimum step at 0.2924 s. The run goes on after one
restart of the integrator from the last accepted state (Simulation) and
completes the shift. */
TEST(ScenarioLibraryContents, RevMatchedDownshiftOnADrawnVehicleRunsThroughTheSolverRestart) {
    Outcome x{Scenario::loadFile((kDir / "downshift_2_1_low.yaml").string()), Parameters::defaults(), {}};
    x.sc.applyParameterOverrides(x.p);
    perturbParameters(x.p, 17);
    setParameter(x.p, "effects.sync_mu_factor=0.7");
    x.p.validate();
    std::vector<double> times;
    for (int k = 0; k <= 120; ++k) times.push_back(0.005 * k);
    x.r = runScenario(x.p, x.sc, {}, times);
    const auto& st = x.r.summary["stats"];
    std::printf("  steps %ld, integrator restarts %d\n", st["steps"].get<long>(), st["integrator_restarts"].get<int>());
    EXPECT_LE(st["integrator_restarts"].get<int>(), Simulation::kMaxRestarts);
    EXPECT_EQ(x.r.summary["final"]["gear_state"], "Engaged1");
    EXPECT_EQ(x.r.summary["final"]["clutch_state"], "locked");
    const std::vector<double>& we = x.r.trace.getColumn("omega_e");
    const std::vector<double>& ww = x.r.trace.getColumn("omega_w");
    EXPECT_LT(std::abs(we.back() - x.p.gearbox.r1 * ww.back()), 1.0);  // rad/s: synchronous with first gear
}
