// External benchmark: Modelica.Mechanics.Rotational.Examples.CoupledClutches
// (rigs/CoupledClutches.h) against the cross-tool reference spot values of
// the FMI cross-check (reference/coupled_clutches/SOURCE.md), closed-form
// solutions of its first phases, its clutch events and its energy balance.
#include "core/Interpolate.h"
#include "rigs/CoupledClutches.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <string>

using namespace amt;

namespace {

const std::string kSpotFile = std::string(AMT_TEST_DATA_DIR) + "/coupled_clutches/spot_values.csv";
// Tools that lock exactly and sample exact times closely (SOURCE.md): the
// benchmark must match them within 0.01 rad/s at every spot time.
const std::set<std::string> kStrictTools{"SimulationX3.6_fmi1cs", "JModelica1.15_fmi1cs"};
const double kSpotTol = 0.01;  // [rad/s]

SolverOptions options(const std::string& integrator) {
    SolverOptions o;
    o.integrator = integrator;
    o.accuracy = 1e-8;
    o.maxStep = 1e-3;
    o.outputDt = 1e-3;
    return o;
}

/** One run per integrator, shared by the tests of this file. */
const CoupledClutchesResult& run(const std::string& integrator) {
    static std::map<std::string, CoupledClutchesResult> cache;
    auto it = cache.find(integrator);
    if (it == cache.end()) it = cache.emplace(integrator, runCoupledClutches(options(integrator))).first;
    return it->second;
}

/** Root of f on [a, b] by bisection (f(a), f(b) of opposite sign). */
double bisect(const std::function<double(double)>& f, double a, double b) {
    double fa = f(a);
    EXPECT_LT(fa * f(b), 0) << "no sign change on [" << a << ", " << b << "]";
    for (int i = 0; i < 200 && b - a > 1e-15; ++i) {
        const double m = 0.5 * (a + b), fm = f(m);
        if ((fm < 0) == (fa < 0)) {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

// Closed form while clutch1 slips forward with torque 10·cos(0.4πt) and
// J1 = 1: J1' = 10 sin(10πt) − 10 cos(0.4πt).
double w1Exact(double t) { return 10 + (1 - std::cos(10 * M_PI * t)) / M_PI - 25 * std::sin(0.4 * M_PI * t) / M_PI; }
// ∫ 10·cos(0.4πt) dt from 0.
double clutch1Impulse(double t) { return 25 * std::sin(0.4 * M_PI * t) / M_PI; }

}  // namespace

TEST(CoupledClutches, SpotValueFileIsReadCompletely) {
    const std::vector<SpotRow> rows = readSpotValues(kSpotFile);
    ASSERT_EQ(rows.size(), 155u);
    std::map<std::string, int> perTool;
    for (const SpotRow& r : rows) ++perTool[r.tool];
    ASSERT_EQ(perTool.size(), 5u);
    for (const auto& kv : perTool) EXPECT_EQ(kv.second, 31) << kv.first;
    EXPECT_EQ(rows.front().tool, "Dymola2016_fmi1cs");
    EXPECT_DOUBLE_EQ(rows.front().w[0], 10.0);
    EXPECT_NEAR(rows[1].w[3], -1.5534666838356226e-15, 1e-30);  // "e-015" exponents parse
    EXPECT_THROW(readSpotValues(kSpotFile + ".missing"), std::runtime_error);
}

TEST(CoupledClutches, InterpolateTrace) {
    const std::vector<double> t{0, 1, 2}, y{0, 10, 0};
    EXPECT_DOUBLE_EQ(interpolateTrace(t, y, 0.25), 2.5);
    EXPECT_DOUBLE_EQ(interpolateTrace(t, y, 1.0), 10.0);
    EXPECT_DOUBLE_EQ(interpolateTrace(t, y, 1.5), 5.0);
    EXPECT_DOUBLE_EQ(interpolateTrace(t, y, -1), 0.0);
    EXPECT_DOUBLE_EQ(interpolateTrace(t, y, 3), 0.0);
    EXPECT_DOUBLE_EQ(interpolateTrace({0, 1, 1, 2}, {0, 10, 20, 0}, 1.0), 20.0);  // repeated time: the later sample
    EXPECT_TRUE(std::isnan(interpolateTrace({}, {}, 0.5)));
    EXPECT_THROW(interpolateTrace(t, {0, 1}, 0.5), std::invalid_argument);
}

TEST(CoupledClutches, MatchesModelicaToolsAtEverySpotTime) {
    const std::vector<SpotRow> rows = readSpotValues(kSpotFile);
    for (const char* integ : {"cpodes", "rkmerson"}) {
        const CoupledClutchesResult& r = run(integ);
        ASSERT_EQ(r.t.size(), 1501u) << integ;
        EXPECT_NEAR(r.t.back(), 1.5, 1e-12);
        // Every spot time lies on the 1 ms grid to within float32 rounding
        // (Dymola: up to 5e-8 s, i.e. < 1e-6 rad/s at these accelerations),
        // so the interpolation is a sample, not an approximation.
        for (const SpotRow& row : rows) {
            const double grid = std::round(row.time * 1000) / 1000;
            EXPECT_LT(std::abs(row.time - grid), 1e-7) << row.tool << " t=" << row.time;
        }
        int checked = 0;
        for (const SpotRow& row : rows) {
            if (!kStrictTools.count(row.tool)) continue;
            for (int k = 0; k < 4; ++k) {
                ++checked;
                EXPECT_NEAR(r.speedAt(k, row.time), row.w[k], kSpotTol)
                    << integ << " vs " << row.tool << ": J" << k + 1 << "_w at t = " << row.time;
            }
        }
        EXPECT_EQ(checked, 2 * 31 * 4);

        const std::vector<SpotDeviation> dev = compareSpotValues(r, rows);
        ASSERT_EQ(dev.size(), 5u);
        std::printf("[%s] max |deviation| [rad/s] per tool (31 spot times each)\n", integ);
        std::printf("  %-24s %10s %10s %10s %10s\n", "tool", "J1_w", "J2_w", "J3_w", "J4_w");
        for (const SpotDeviation& d : dev) {
            std::printf("  %-24s %10.3g %10.3g %10.3g %10.3g\n", d.tool.c_str(), d.maxAbs[0], d.maxAbs[1], d.maxAbs[2],
                        d.maxAbs[3]);
            for (int k = 0; k < 4; ++k) {
                char value[32];
                std::snprintf(value, sizeof value, "%.3g", d.maxAbs[k]);
                ::testing::Test::RecordProperty(std::string(integ) + "_" + d.tool + "_J" + std::to_string(k + 1) + "_w",
                                                value);
            }
            // The three other tools carry their own documented errors
            // (SOURCE.md); bound them loosely so a gross regression still shows.
            const double loose = d.tool.rfind("MapleSim", 0) == 0 ? 0.6 : 0.02;
            for (int k = 0; k < 4; ++k) EXPECT_LT(d.maxAbs[k], loose) << integ << " " << d.tool;
        }
        std::fflush(stdout);
    }
}

TEST(CoupledClutches, FirstPhasesMatchClosedForm) {
    // [0, 0.4]: only clutch1 slips (J2 = ∫c1). [0.4, tL2]: clutch2 slips at
    // 10 N·m, J3 = 10(t − 0.4), until J2 = J3 (lock: it needs only
    // c1/2 ≈ 3 N·m < 11). [tL2, tL1]: J2 = J3 share c1, until J1 = J2.
    const double T2 = 0.4;
    auto w2B = [&](double t) { return clutch1Impulse(t) - 10 * (t - T2); };
    auto w3B = [&](double t) { return 10 * (t - T2); };
    const double tL2 = bisect([&](double t) { return w2B(t) - w3B(t); }, 0.5, 0.75);
    auto w23C = [&](double t) { return w3B(tL2) + 0.5 * (clutch1Impulse(t) - clutch1Impulse(tL2)); };
    const double tL1 = bisect([&](double t) { return w1Exact(t) - w23C(t); }, tL2 + 1e-3, 0.85);
    std::printf("closed form: clutch2 locks at %.9f s, clutch1 at %.9f s\n", tL2, tL1);

    for (const char* integ : {"cpodes", "rkmerson"}) {
        const CoupledClutchesResult& r = run(integ);
        double e = 0;
        for (std::size_t i = 0; i < r.t.size() && r.t[i] < tL1 - 1e-3; ++i) {
            const double t = r.t[i];
            double w2, w3;
            if (t <= T2) {
                w2 = clutch1Impulse(t);
                w3 = 0;
            } else if (t <= tL2) {
                w2 = w2B(t);
                w3 = w3B(t);
            } else {
                w2 = w3 = w23C(t);
            }
            e = std::max(
                {e, std::abs(r.w1[i] - w1Exact(t)), std::abs(r.w2[i] - w2), std::abs(r.w3[i] - w3), std::abs(r.w4[i])});
        }
        std::printf("[%s] max |error| against the closed form on [0, %.3f]: %.3g rad/s\n", integ, tL1, e);
        EXPECT_LT(e, 1e-6) << integ;
        ASSERT_GE(r.events.size(), 2u) << integ;
        EXPECT_NEAR(r.events[0].time, tL2, 1e-7) << integ;
        EXPECT_NEAR(r.events[1].time, tL1, 1e-7) << integ;
    }
}

TEST(CoupledClutches, AngularMomentumFollowsTheInputTorque) {
    // The clutches are internal: Σ J·ω = 10 + ∫ 10 sin(10πt) dt at all times,
    // whatever the modes. (The reference tools' own drift of this sum, e.g.
    // SimulationX −1.8e-3 rad/s at 0.85 s, is most of their deviation.)
    for (const char* integ : {"cpodes", "rkmerson"}) {
        const CoupledClutchesResult& r = run(integ);
        double e = 0;
        for (std::size_t i = 0; i < r.t.size(); ++i) {
            const double exact = 10 + (1 - std::cos(10 * M_PI * r.t[i])) / M_PI;
            e = std::max(e, std::abs(r.w1[i] + r.w2[i] + r.w3[i] + r.w4[i] - exact));
        }
        std::printf("[%s] max |Σ J·ω − (10 + ∫T dt)| = %.3g N·m·s\n", integ, e);
        EXPECT_LT(e, 1e-5) << integ;  // integration error at accuracy 1e-8 (cpodes 3e-6)
    }
}

TEST(CoupledClutches, BreakawayUsesPeak) {
    // clutch1 breaks away at |λ| = peak·TcM (0.831 s) and then slips with
    // TcM. The slip J1 − J2 at 0.85 s does not depend on the total momentum,
    // and with peak = 1 (breakaway at 0.827 s) it is 1.4e-3 rad/s larger
    // than SimulationX's; with peak = 1.1 it agrees within 3e-4.
    struct Ref {
        const char* tool;
        double t, slip;
    };
    const Ref refs[] = {{"SimulationX3.6_fmi1cs", 0.85, 0}, {"JModelica1.15_fmi1cs", 0.849, 0}};
    const std::vector<SpotRow> rows = readSpotValues(kSpotFile);
    for (const Ref& ref : refs) {
        double slip = NAN;
        for (const SpotRow& row : rows)
            if (row.tool == ref.tool && std::abs(row.time - ref.t) < 1e-9) slip = row.w[0] - row.w[1];
        ASSERT_FALSE(std::isnan(slip)) << ref.tool;
        for (const char* integ : {"cpodes", "rkmerson"}) {
            const CoupledClutchesResult& r = run(integ);
            const double ours = r.speedAt(0, ref.t) - r.speedAt(1, ref.t);
            std::printf("[%s] clutch1 slip at %.3f s: %.6f (%s %.6f)\n", integ, ref.t, ours, ref.tool, slip);
            EXPECT_NEAR(ours, slip, 3e-4) << integ << " vs " << ref.tool;
        }
    }
}

TEST(CoupledClutches, ClutchEventsHappenAndEnergyBalances) {
    for (const char* integ : {"cpodes", "rkmerson"}) {
        const CoupledClutchesResult& r = run(integ);
        // The network's event log (FrictionClutch handlers).
        int locks = 0, unlocks = 0, other = 0;
        std::map<std::string, std::pair<int, int>> perClutch;  // subsystem -> (locks, unlocks)
        std::printf("[%s] %zu clutch events:\n", integ, r.events.size());
        for (const LoggedEvent& e : r.events) {
            std::printf("  t = %.9f  %s %s -> %s\n", e.time, e.subsystem.c_str(), e.from.c_str(), e.to.c_str());
            EXPECT_EQ(e.subsystem.rfind("clutch:", 0), 0u) << e.subsystem;
            if (e.to == "locked")
                ++locks, ++perClutch[e.subsystem].first;
            else if (e.from == "locked")
                ++unlocks, ++perClutch[e.subsystem].second;
            else
                ++other;
        }
        EXPECT_EQ(r.events.size(), std::size_t(6)) << integ;
        EXPECT_EQ(locks, 4) << integ;
        EXPECT_EQ(unlocks, 2) << integ;
        EXPECT_EQ(other, 0) << integ;
        // Per clutch, from the log and cross-checked by the modes sampled every 1 ms.
        // clutch2 locks J2–J3 at 0.71 s; clutch1 locks at 0.79 s, breaks away
        // at 0.83 s, locks again at 0.91 s and breaks away for good at 1.0 s;
        // clutch3 locks J4 to J3 at 1.14 s. The reference tools agree
        // (SimulationX: J1 = J2 at 0.8, 0.95, 1.0 s; J1 ≠ J2 at 0.85, 0.9, 1.05 s).
        EXPECT_EQ(perClutch["clutch:clutch1"], std::make_pair(2, 2)) << integ;
        EXPECT_EQ(perClutch["clutch:clutch2"], std::make_pair(1, 0)) << integ;
        EXPECT_EQ(perClutch["clutch:clutch3"], std::make_pair(1, 0)) << integ;
        EXPECT_EQ(r.locks[0], 2) << integ;
        EXPECT_EQ(r.unlocks[0], 2) << integ;
        EXPECT_EQ(r.locks[1], 1) << integ;
        EXPECT_EQ(r.unlocks[1], 0) << integ;
        EXPECT_EQ(r.locks[2], 1) << integ;
        EXPECT_EQ(r.unlocks[2], 0) << integ;
        // End state: clutch1 open (fn <= 0 after 1.25 s), clutch2/3 locked.
        EXPECT_NE(r.modes.back()[0], int(ClutchMode::Locked));
        EXPECT_EQ(r.modes.back()[1], int(ClutchMode::Locked));
        EXPECT_EQ(r.modes.back()[2], int(ClutchMode::Locked));
        EXPECT_DOUBLE_EQ(r.w2.back(), r.w3.back());
        EXPECT_NEAR(r.w3.back(), r.w4.back(), 1e-9);

        // inputWork = Δ(kinetic) + dissipated.
        const EnergyAccount& e0 = r.energy0;
        const EnergyAccount& e1 = r.energy1;
        const double dKE = e1.kinetic - e0.kinetic;
        const double scale = std::max({std::abs(e1.inputWork), std::abs(dKE), e1.dissipated()});
        std::printf(
            "[%s] energy: input %.9g J = dKE %.9g J + clutch %.9g J + impulse %.3g J; residual %.3g J "
            "(relative %.3g)\n",
            integ, e1.inputWork, dKE, e1.clutchLoss, e1.impulseLoss, r.energyResidual(), r.energyResidual() / scale);
        EXPECT_NEAR(e0.kinetic, 50.0, 1e-12);
        EXPECT_NEAR(e1.kinetic,
                    0.5 * (r.w1.back() * r.w1.back() + r.w2.back() * r.w2.back() + r.w3.back() * r.w3.back() +
                           r.w4.back() * r.w4.back()),
                    1e-9);
        EXPECT_GT(e1.clutchLoss, 0);
        EXPECT_GE(e1.impulseLoss, -1e-12);
        EXPECT_LT(std::abs(r.energyResidual()), 1e-4 * scale) << integ;
        std::fflush(stdout);
    }
}

TEST(CoupledClutches, WritesTheTraceAtomically) {
    const CoupledClutchesResult& r = run("cpodes");
    const std::string path = std::string(AMT_BINARY_DIR) + "/test_coupled_clutches_trace.csv";
    std::remove(path.c_str());
    writeCoupledClutchesCsv(r, path);
    std::ifstream in(path);
    ASSERT_TRUE(in.good());
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "time,J1_w,J2_w,J3_w,J4_w");
    int n = 0;
    std::string last;
    while (std::getline(in, line)) {
        ++n;
        last = line;
    }
    EXPECT_EQ(n, 1501);
    EXPECT_EQ(last.rfind("1.500000,", 0), 0u) << last;
    EXPECT_FALSE(std::ifstream(path + ".tmp").good());
    std::remove(path.c_str());
}
