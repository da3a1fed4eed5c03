// The built-in shift controller (control/AmtShiftController.h) on the nominal
// plant, upshift_1_2_closed_loop: its position loop on x_p against its design
// (no overshoot beyond 5 %, a 10-90 % rise on the gear-in stroke within
// 40 ms — the first-order loop's 2.2·τ, τ = bvp/(force_gain·valve_gain·kp_x) =
// 5.9 ms, plus the valve and line's pressure rise of 17-25 ms, MODEL.md §4.1),
// the clutch's tracking of its slip trajectory s0·(1 − τ)² and the lock
// without lurch (slip acceleration at the lock a fraction of the trajectory's),
// and the replay of its rig record on the commands the controller gave.
#include "control/AmtShiftController.h"
#include "io/Scenario.h"
#include "studies/Replay.h"
#include "studies/ScenarioRun.h"
#include "studies/Synth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace amt;

namespace {

const ScenarioRunResult& upshift() {
    static const ScenarioRunResult r = [] {
        const Scenario sc =
            Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2_closed_loop.yaml");
        return runScenario(Parameters::defaults(), sc);
    }();
    return r;
}

/** First row in controller phase `name`. */
std::size_t firstInPhase(const Recorder& tr, ShiftPhase ph) {
    const auto& m = tr.getColumn("ctrl_mode");
    for (std::size_t k = 0; k < m.size(); ++k)
        if (m[k] == double(ph)) return k;
    ADD_FAILURE() << "phase " << int(ph) << " never entered";
    return 0;
}

}  // namespace

TEST(ShiftControl, PositionLoopMeetsItsDesign) {
    const Recorder& tr = upshift().trace;
    const AmtShiftParams p;
    const auto& t = tr.getTime();
    const auto& xp = tr.getColumn("x_p");
    const std::size_t k0 = firstInPhase(tr, ShiftPhase::GearIn);
    const double x0 = xp[k0], xref = p.x_engaged, step = xref - x0;  // second gear: right of neutral
    ASSERT_GT(step, 3e-3);
    double t10 = NAN, t90 = NAN, peak = x0;
    for (std::size_t k = k0; k < t.size(); ++k) {
        const double f = (xp[k] - x0) / step;
        if (std::isnan(t10) && f >= 0.1) t10 = t[k];
        if (std::isnan(t90) && f >= 0.9) t90 = t[k];
        peak = std::max(peak, xp[k]);
    }
    const double tau = 4500 / (p.force_gain * p.valve_gain * p.kp_x);  // bvp = 4500 N·s/m
    EXPECT_GT(t90 - t10, 2.2 * tau);                                   // no faster than the linear loop itself
    EXPECT_LT(t90 - t10, 2.2 * tau + 0.025);
    EXPECT_LT((peak - xref) / step, 0.05);  // overshoot
    EXPECT_NEAR(xp.back(), xref, p.x_tol);  // held there
    EXPECT_LT(peak, 0.0122);                // never on the stop
}

TEST(ShiftControl, SlipTracksItsTrajectory) {
    const Recorder& tr = upshift().trace;
    const AmtShiftParams p;
    const auto& t = tr.getTime();
    const auto& we = tr.getColumn("omega_e");
    const auto& wc2 = tr.getColumn("omega_c2");
    const auto& clutch = tr.getColumn("clutch_state");
    const std::size_t k0 = firstInPhase(tr, ShiftPhase::Engage);
    const double s0 = we[k0] - wc2[k0];
    ASSERT_GT(s0, 50.0);  // the engine is above r2·ωw at the gear-in: there is slip to remove
    double sum = 0, worst = 0;
    std::size_t n = 0, lock = 0;
    for (std::size_t k = k0; k < t.size(); ++k) {
        if (clutch[k] == 0) {  // locked
            lock = k;
            break;
        }
        const double tau = std::min(1.0, (t[k] - t[k0]) / p.engage_time);
        const double e = (we[k] - wc2[k]) - s0 * (1 - tau) * (1 - tau);
        sum += e * e, ++n, worst = std::max(worst, std::abs(e));
    }
    ASSERT_GT(lock, k0);
    EXPECT_LT(std::sqrt(sum / n), 0.08 * s0);
    EXPECT_LT(worst, 0.25 * s0);
    EXPECT_LT(t[lock] - t[k0], 1.2 * p.engage_time);  // locks by the trajectory's end
    // No lurch: the slip decelerates at the lock at a fraction of the
    // trajectory's initial rate 2·s0/engage_time.
    const double sDot = ((we[lock - 1] - wc2[lock - 1]) - (we[lock - 3] - wc2[lock - 3])) / (t[lock - 1] - t[lock - 3]);
    EXPECT_LT(std::abs(sDot), 0.25 * 2 * s0 / p.engage_time);
}

TEST(ShiftControl, AClosedLoopRecordReplaysOnTheCommandsItLogged) {
    // A rig record of the closed-loop run holds the controller's commands
    // (cmd_*, not the scenario's tables), logged at its samples and marked
    // held; its replay drops the controller and imposes them held between the
    // samples as the controller did, so the nominal plant retraces the record
    // to the solver's tolerance (interpolated linearly between 5 ms samples
    // they departed from it by a few rad/s).
    const Scenario sc =
        Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2_closed_loop.yaml");
    SynthOptions o;
    o.origin = "cl.csv";
    const SynthResult rec = synthesize(Parameters::defaults(), sc, o);
    const MeasuredChannel* pcp = rec.data.find("p_cp");
    ASSERT_NE(pcp, nullptr);
    EXPECT_GT(*std::max_element(pcp->values.begin(), pcp->values.end()), 3e6);  // the clutch opened: not a table of 0
    EXPECT_TRUE(pcp->held);
    EXPECT_FALSE(rec.data.channel("omega_e").held);
    ASSERT_TRUE(rec.data.getSampleTime().has_value());
    EXPECT_EQ(*rec.data.getSampleTime(), sc.controller->period);  // logged at every controller sample
    const ReplaySetup rs = makeReplay(sc, rec.data);
    EXPECT_FALSE(rs.scenario.controller.has_value());
    const ScenarioRunResult replay = runScenario(Parameters::defaults(), rs.scenario, {}, rs.sampleTimes);
    EXPECT_EQ(replay.summary["final"]["gear_state"], "Engaged2");
    EXPECT_EQ(replay.summary["final"]["clutch_state"], "locked");
    const auto& we = replay.trace.getColumn("omega_e");
    const MeasuredChannel* rwe = rec.data.find("omega_e");
    ASSERT_NE(rwe, nullptr);
    ASSERT_EQ(we.size(), rwe->values.size());
    auto worst = [&](const std::string& name) {
        const auto& a = replay.trace.getColumn(name);
        const auto& b = rec.data.channel(name).values;
        double w = 0;
        for (std::size_t k = 0; k < a.size(); ++k) w = std::max(w, std::abs(a[k] - b[k]));
        std::printf("  %s: worst replay error %.3g\n", name.c_str(), w);
        return w;
    };
    // Solver tolerance: 1e-4 of the engine's 400 rad/s, a micrometre of the piston's 10 mm.
    EXPECT_LT(worst("omega_e"), 0.04);
    EXPECT_LT(worst("omega_w"), 0.01);
    EXPECT_LT(worst("x_p"), 1e-6);
    EXPECT_LT(worst("x_c2"), 1e-6);
}

TEST(ShiftControl, ACapacityMapErrorStillEndsLocked) {
    // The controller's capacity map 40 N·m above the plant's (as on a unit
    // with a weaker clutch): the slip loop alone leaves a steady slip past the
    // trajectory's end (finish_rate ≈ 0); the finishing ramp closes the clutch.
    Scenario sc = Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2_closed_loop.yaml");
    sc.controller->parameters.push_back({"clutch_t0", 640, 0});
    Scenario off = sc;
    off.controller->parameters.push_back({"finish_rate", 1e-3, 0});
    EXPECT_EQ(runScenario(Parameters::defaults(), off).summary["final"]["clutch_state"], "slipping");
    EXPECT_EQ(runScenario(Parameters::defaults(), sc).summary["final"]["clutch_state"], "locked");
}

TEST(ShiftControl, ALaunchOnAUnitWithAWeakerClutchLocksWithoutStalling) {
    // Unit 1 of the robustness table (synth --perturb 1): its clutch carries 8 %
    // less than the controller's capacity map (mu_c, fc0, Rm, ns drawn low). Without
    // integral action the slip lagged its trajectory by ~7 rad/s over the 2.8 s launch
    // and the finishing ramp pulled the engine down through the gearbox speed; the
    // launch must lock in first, the engine above 500 rpm (the scenario's check).
    const Scenario sc =
        Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/launch_1_closed_loop.yaml");
    Parameters p = Parameters::defaults();
    perturbParameters(p, 1);
    const ScenarioRunResult r = runScenario(p, sc);
    EXPECT_EQ(r.summary["final"]["gear_state"], "Engaged1");
    EXPECT_EQ(r.summary["final"]["clutch_state"], "locked");
    EXPECT_EQ(r.events.count("clutch"), 1u);  // one lock, no re-slip
    const auto& we = r.trace.getColumn("omega_e");
    EXPECT_GT(*std::min_element(we.begin(), we.end()), 52.4);  // rad/s: no stall
    // The slip followed its trajectory s0·(1 − τ)² (eq. E1) to the lock: at three quarters of it
    // (τ = 0.75, s_ref = s0/16) within 2 rad/s.
    const AmtShiftParams cp;
    const auto& t = r.trace.getTime();
    const auto& wc2 = r.trace.getColumn("omega_c2");
    const std::size_t k = std::size_t(std::lower_bound(t.begin(), t.end(), 0.75 * cp.launch_time) - t.begin());
    EXPECT_NEAR(we[k] - wc2[k], (we[0] - wc2[0]) / 16, 2.0) << "t = " << t[k];
}
