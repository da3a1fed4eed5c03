// The physics of the catalogue effects (MODEL.md §8): each extension's law
// against its analytic form, its off value recovering the nominal model to
// 1e-12, and every extension booked in the energy account.
#include "core/SimTKUsing.h"
#include "forces/ShaftSpringDamper.h"
#include "io/ParameterFile.h"
#include "model/Effects.h"
#include "model/InputEffects.h"
#include "model/ShaftNetwork.h"
#include "studies/DrivelineSetup.h"
#include "studies/ScenarioRun.h"
#include "studies/SubsystemReplay.h"

#include "support/PaperScenario.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace amt;
using amt::testing::paperUpshift;
using amt::testing::paramsOf;

// ---------------------------------------------------------------------------
// Input effects: delays and the valve current play
// ---------------------------------------------------------------------------

TEST(InputEffects, DelayShiftsTheTableAndZeroIsTheTableItself) {
    const Table1D u({0.0, 0.1, 0.2}, {200.0, 200.0, -20.0});
    const Table1D d = delayTable(u, 0.015);
    for (double t : {0.0, 0.05, 0.114, 0.13, 0.2, 0.3}) EXPECT_DOUBLE_EQ(d(t), u(t - 0.015)) << t;
    const Table1D z = delayTable(u, 0.0);
    EXPECT_EQ(z.x(), u.x());
    EXPECT_EQ(z.y(), u.y());
}

TEST(InputEffects, PlayOfATriangleIsTheAnalyticHysteresisLoop) {
    // u: 0 → 1 A over [0, 1] s, back to 0 at 2 s; width w = 0.2 A (h = 0.1).
    // Output: 0 until u = 0.1 (t = 0.1), then u − 0.1 up to 0.9; at the
    // reversal it holds 0.9 until u = 0.8 (t = 1.2), then u + 0.1 down to 0.1.
    const Table1D u({0.0, 1.0, 2.0}, {0.0, 1.0, 0.0});
    const Table1D y = playTable(u, 0.2);
    auto expected = [](double t) {
        if (t <= 0.1) return 0.0;
        if (t <= 1.0) return t - 0.1;
        if (t <= 1.2) return 0.9;
        return (2.0 - t) + 0.1;
    };
    for (double t = 0; t <= 2.0 + 1e-12; t += 0.01) EXPECT_NEAR(y(t), expected(t), 1e-12) << t;
    // |u − y| ≤ w/2 everywhere: the play never lets the output lag more than half the band.
    for (double t = 0; t <= 2.0; t += 0.001) EXPECT_LE(std::abs(u(t) - y(t)), 0.1 + 1e-12) << t;
}

TEST(InputEffects, PlayStartsCentredAndZeroWidthIsTheTableItself) {
    const Table1D u({0.0, 0.01, 0.3, 0.35}, {0.0, 2.1, 2.1, 1.0});
    const Table1D y = playTable(u, 0.1);
    EXPECT_EQ(y(0.0), u(0.0));          // steady start unchanged
    EXPECT_NEAR(y(0.2), 2.05, 1e-12);   // after the rise: u − w/2
    EXPECT_NEAR(y(0.35), 1.05, 1e-12);  // after the fall: u + w/2
    const Table1D z = playTable(u, 0.0);
    EXPECT_EQ(z.x(), u.x());
    EXPECT_EQ(z.y(), u.y());
    // Both currents through dead time then play; other inputs untouched.
    Scenario sc = paperUpshift();
    EffectsParams e;
    e.valve_deadtime = 0.008;
    e.valve_hysteresis_width = 0.1;
    const Scenario a = actingInputs(sc, e);
    for (double t : {0.02, 0.1, 0.25})
        EXPECT_DOUBLE_EQ(a.input("i_1", t), playTable(delayTable(sc.inputs.at("i_1"), 0.008), 0.1)(t));
    EXPECT_EQ(a.inputs.at("p_cp").y(), sc.inputs.at("p_cp").y());
}

// ---------------------------------------------------------------------------
// Backlash: the dead-zone shaft law
// ---------------------------------------------------------------------------

TEST(Backlash, DeadZoneTorqueEnergyAndDamperAreConsistent) {
    // Two unit inertias on one shaft with 0.04 rad of play: torque zero inside
    // |θ| < a − δ, k(|θ| − a) beyond a + δ; dE/dθ = the elastic torque; the
    // damper's power ≥ 0 and zero in the gap; C¹ across the rounded edges.
    const double k = 16000, c = 90, lash = 0.04, a = lash / 2, d = 0.05 * a;
    ShaftNetwork net;
    const int A = net.addInertia("a", 1.0), B = net.addInertia("b", 1.0);
    const ShaftSpringDamper& sh = net.addShaft("gw", A, B, {k, c, lash});
    State s = net.finalize();
    auto at = [&](double th, double w) {
        net.getBody(A).setOneQ(s, 0, th);
        net.getBody(B).setOneQ(s, 0, 0.0);
        net.setSpeed(s, A, w);
        net.setSpeed(s, B, 0.0);
        net.getSystem().realize(s, Stage::Dynamics);
        return std::pair<double, double>(sh.getTorque(s), sh.calcPotentialEnergy(s));
    };
    EXPECT_EQ(at(0.5 * a, 3.0).first, 0.0);
    EXPECT_EQ(at(-0.5 * a, 3.0).first, 0.0);
    EXPECT_NEAR(at(a + 2 * d, 0.0).first, k * 2 * d, 1e-9);
    EXPECT_NEAR(at(-(a + 0.01), 0.0).first, -k * 0.01, 1e-9);
    for (double th : {a - 0.5 * d, a, a + 0.5 * d, a + 3 * d, -a - 0.3 * d}) {
        const double h = 1e-7 * a;
        const double dE = (at(th + h, 0).second - at(th - h, 0).second) / (2 * h);
        EXPECT_NEAR(dE, at(th, 0).first, 1e-6 * k * a) << th;
    }
    for (double edge : {a - d, a + d}) {
        const double e = 1e-9 * a;
        EXPECT_NEAR(at(edge - e, 0).first, at(edge + e, 0).first, 1e-6 * k * d) << edge;
    }
    at(0.5 * a, 3.0);
    EXPECT_EQ(sh.getDissipatedPower(s), 0.0);
    at(a + 2 * d, 3.0);
    EXPECT_NEAR(sh.getDissipatedPower(s), c * 9.0, 1e-9);
    // lash = 0 is paper eq. 2 bit for bit.
    ShaftNetwork n0;
    const int A0 = n0.addInertia("a", 1.0), B0 = n0.addInertia("b", 1.0);
    const ShaftSpringDamper& s0 = n0.addShaft("gw", A0, B0, {k, c, 0.0});
    State t = n0.finalize();
    n0.getBody(A0).setOneQ(t, 0, 0.013);
    n0.setSpeed(t, A0, 2.0);
    n0.getSystem().realize(t, Stage::Dynamics);
    EXPECT_EQ(s0.getTorque(t), k * 0.013 + c * 2.0);
}

// ---------------------------------------------------------------------------
// Whole model: off recovers the nominal run; on, each law shows in the trace
// ---------------------------------------------------------------------------

namespace {
const std::vector<std::string> kOn{"backlash",         "tyre",          "engine_delay",
                                   "clutch_mu_slip",   "oil_air",       "valve_deadtime",
                                   "valve_hysteresis", "seal_friction", "sync_mu"};

Parameters withEffects(const std::vector<std::string>& specs) {
    Parameters p = paramsOf(paperUpshift());
    for (const std::string& s : specs) applyEffectSpec(p, s);
    return p;
}

double column(const ScenarioRunResult& r, const std::string& name, std::size_t i) {
    return r.trace.getColumn(name).at(i);
}
}  // namespace

TEST(EffectsOnModel, OffValuesRecoverTheNominalRunTo1e12) {
    const Scenario sc = paperUpshift(0.3);
    const ScenarioRunResult nominal = runScenario(paramsOf(sc), sc);
    std::vector<std::string> off;
    for (const EffectInfo& e : effectCatalogue()) {
        std::string spec = e.name + ":";
        for (const EffectParam& ep : e.params) spec += ep.name + "=" + std::to_string(ep.off) + ",";
        spec.pop_back();
        off.push_back(spec);
    }
    const ScenarioRunResult r = runScenario(withEffects(off), sc);
    ASSERT_EQ(r.trace.getNumRows(), nominal.trace.getNumRows());
    double worst = 0;
    for (const Signal& sig : nominal.trace.getSignals()) {
        const auto& a = nominal.trace.getColumn(sig.name);
        const auto& b = r.trace.getColumn(sig.name);
        for (std::size_t i = 0; i < a.size(); ++i)
            worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(a[i])));
    }
    std::printf("every effect at its off value: worst relative difference %.3g over %zu signals\n", worst,
                nominal.trace.getSignals().size());
    EXPECT_LE(worst, 1e-12);
    EXPECT_EQ(r.events.getEvents().size(), nominal.events.getEvents().size());
}

TEST(EffectsOnModel, EveryExtensionActsByItsLawAndTheEnergyBalanceCloses) {
    // All nine model effects at their typical sizes in one run (the stacked
    // delays make the synchronisation finish after the clutch has closed, so
    // the shift does not complete: that is what the data of such a rig would show).
    const Scenario sc = paperUpshift();
    const Parameters p = withEffects(kOn);
    const ScenarioRunResult r = runScenario(p, sc);
    const EffectsParams& fx = p.effects;
    const auto& t = r.trace.getTime();
    double worstTe = 0, worstI = 0, worstMu = 0, worstSync = 0;
    int slipRows = 0, syncRows = 0;
    const Table1D i1 = playTable(delayTable(sc.inputs.at("i_1"), fx.valve_deadtime), fx.valve_hysteresis_width);
    for (std::size_t i = 0; i < t.size(); ++i) {
        // engine_delay: the engine delivers the command of `delay` earlier.
        worstTe = std::max(worstTe, std::abs(column(r, "T_e", i) - sc.input("T_e", t[i] - fx.engine_delay)));
        // valve_deadtime + valve_hysteresis: the valve's acting current.
        worstI = std::max(worstI, std::abs(column(r, "i_1", i) - i1(t[i])));
        // clutch_mu_slip: TcM = TcM(nc)·(1 + slope·|Δω|) while slipping.
        const double slip = std::abs(column(r, "omega_c1", i) - column(r, "omega_c2", i));
        if (column(r, "clutch_state", i) != 0 && column(r, "n_c", i) > 100) {
            ++slipRows;
            const double nominalTcM = p.clutchCapacity(column(r, "n_c", i));
            worstMu =
                std::max(worstMu, std::abs(column(r, "T_cM", i) / nominalTcM - (1 + fx.clutch_mu_slip_slope * slip)));
        }
        // sync_mu: in Synchro the cone torque is factor·kgS·|fg|.
        const int gs = int(column(r, "gear_state", i));
        if (gs / 10 == 3 && std::abs(column(r, "f_g", i)) > 10) {
            ++syncRows;
            worstSync =
                std::max(worstSync, std::abs(std::abs(column(r, "T_g1", i)) -
                                             fx.sync_mu_factor * p.gearbox.kgS * std::abs(column(r, "f_g", i))) /
                                        (p.gearbox.kgS * std::abs(column(r, "f_g", i))));
        }
    }
    std::printf("T_e delay %.3g N*m, i_1 play %.3g A, mu(slip) %.3g over %d rows, sync %.3g over %d rows\n", worstTe,
                worstI, worstMu, slipRows, worstSync, syncRows);
    EXPECT_LT(worstTe, 1e-9);
    EXPECT_LT(worstI, 1e-12);
    EXPECT_GT(slipRows, 50);
    EXPECT_LT(worstMu, 1e-9);
    EXPECT_GT(syncRows, 20);
    EXPECT_LT(worstSync, 1e-9);
    // tyre: the vehicle is a separate body, joined by the tyre torque.
    EXPECT_GE(r.trace.findSignal("omega_v"), 0);
    EXPECT_GE(r.trace.findSignal("T_t"), 0);
    // Seal friction and the dead-zone damper are booked as losses.
    const double rel = r.summary["energy"]["relative_residual"].get<double>();
    std::printf("energy relative residual with all nine extensions: %.3g (throughput %.4g J), seal friction %.4g J\n",
                rel, r.summary["energy"]["throughput_J"].get<double>(),
                r.summary["energy"]["seal_friction_loss_J"].get<double>());
    EXPECT_LT(rel, 1e-6);
    EXPECT_GT(r.summary["energy"]["seal_friction_loss_J"].get<double>(), 0.0);
}

TEST(EffectsOnModel, BacklashStartsSettledInsideThePlay) {
    // The steady start takes up the play in the direction of the load: the
    // secondary shaft is twisted by lash/2 + T/k, so nothing moves at t = 0.
    Scenario sc = paperUpshift(0.009);  // the inputs are constant until 0.01 s
    const Parameters p = withEffects({"backlash:lash=0.06"});
    auto drift = [&](const ScenarioRunResult& run) {
        const auto& wg2 = run.trace.getColumn("omega_g2");
        const auto& ww = run.trace.getColumn("omega_w");
        double worst = 0;
        for (std::size_t i = 0; i < wg2.size(); ++i) worst = std::max(worst, std::abs(wg2[i] - ww[i]));
        return worst;
    };
    const ScenarioRunResult r = runScenario(p, sc);
    const double nominal = drift(runScenario(paramsOf(sc), sc)), worst = drift(r);
    std::printf(
        "backlash 0.06 rad, steady start: max |w_g2 - w_w| over 9 ms %.3g rad/s (nominal %.3g), "
        "T_gw(0) %.6g N*m\n",
        worst, nominal, column(r, "T_gw", 0));
    // A start off the steady state would ring with amplitudes of rad/s; the
    // settled one drifts only as much as the nominal (integration error).
    EXPECT_LT(worst, 2 * nominal + 1e-9);
    EXPECT_GT(column(r, "T_gw", 0), 0.0);
}

// A bench sees the valves' input effects as the driveline does
// (runModelScenario): on the valve bench a dead time d moves the whole response
// by d, and a play of width w leaves a ramp up held at u with the steady
// pressure of u − w/2; at their off values the run is the nominal one bit for bit.
TEST(EffectsOnModel, ValveBenchSeesTheDeadTimeAndThePlay) {
    auto bench = [](double peak) {
        return Scenario::loadString(fmt::format("model: valve_bench\nname: ramp\nduration: 0.5\noutput_dt: 1.0e-3\n"
                                                "inputs:\n  i_1: [[0, 0], [0.05, 0], [0.25, {}]]\n",
                                                peak),
                                    "test ramp");
    };
    std::vector<double> times, later;
    for (int k = 0; k <= 400; ++k) {
        times.push_back(1e-3 * k);
        later.push_back(1e-3 * k + 0.01);
    }
    const Parameters p0 = withEffects({});
    auto p1 = [&](const Parameters& p, double peak, const std::vector<double>& t) {
        return runModelScenario(p, bench(peak), t).trace.getColumn("p_1");
    };
    const std::vector<double> nominal = p1(p0, 1.2, times);
    EXPECT_EQ(p1(withEffects({"valve_deadtime:delay=0", "valve_hysteresis:width=0"}), 1.2, times), nominal);

    const std::vector<double> dead = p1(withEffects({"valve_deadtime:delay=0.01"}), 1.2, later);
    const double pMax = *std::max_element(nominal.begin(), nominal.end());
    double worst = 0;
    for (std::size_t i = 0; i < nominal.size(); ++i) worst = std::max(worst, std::abs(dead[i] - nominal[i]));
    std::printf("valve bench, dead time 10 ms: worst |p_1(t + d) - p_1 nominal(t)| = %.3g Pa of %.3g Pa\n", worst,
                pMax);
    EXPECT_LT(worst, 3e-4 * pMax);

    const double played = p1(withEffects({"valve_hysteresis:width=0.1"}), 1.2, times).back();
    const double lower = p1(p0, 1.15, times).back();
    std::printf("valve bench, play 0.1 A held at 1.2 A: p_1 = %.6g Pa, nominal at 1.15 A %.6g Pa, at 1.2 A %.6g Pa\n",
                played, lower, nominal.back());
    EXPECT_NEAR(played, lower, 1e-4 * pMax);
    EXPECT_GT(nominal.back() - played, 0.02 * pMax);  // the play is not lost in the tolerance of the check
}
