// The clutch actuator coupled to the paper's drivetrain in one Plant
// (MODEL.md §2–3): the clutch opens under engine torque and unlocks exactly
// when TcM(nc) falls to the torque the lock transmits, T̂c (paper eq. 5).
#include "core/InputError.h"
#include "model/Driveline.h"
#include "studies/DrivelineSetup.h"
#include "studies/ScenarioRun.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

using namespace amt;
using SimTK::State;

namespace {

const char* kOpening = R"(
name: clutch_opens_under_torque
duration: 0.12
output_dt: 2.0e-5
initial: {engine_speed_rpm: 4020, gear: 1, clutch: locked, steady: true}
inputs:
  T_e: 200
  T_w: 20
  p_cp: [[0, 0], [0.01, 0], [0.11, 3.5e6]]
)";

}  // namespace

TEST(ClutchCoupling, UnlocksWhenCapacityFallsToTheTransmittedTorque) {
    const Parameters p = Parameters::defaults();
    const Scenario sc = Scenario::loadString(kOpening, "opening");
    const ScenarioRunResult r = runScenario(p, sc);
    const Recorder& tr = r.trace;
    const auto& t = tr.getTime();
    const auto &Tec = tr.getColumn("T_ec"), &Tcg = tr.getColumn("T_cg"), &x1 = tr.getColumn("x_c1"),
               &Tc = tr.getColumn("T_c"), &TcM = tr.getColumn("T_cM"), &nc = tr.getColumn("n_c"),
               &state = tr.getColumn("clutch_state");
    const DrivetrainParams& d = p.drivetrain;
    const ClutchParams& c = p.clutch;
    // Independent prediction from the sampled states: paper eq. 5 for T̂c and
    // MODEL.md §2–3 for TcM = μc·ns·Rm·(fc0 − cr(xc1)·fcb(xc1)).
    auto That = [&](std::size_t i) { return d.Jc1 * d.Jc2 / (d.Jc1 + d.Jc2) * (Tec[i] / d.Jc1 + Tcg[i] / d.Jc2); };
    auto capacity = [&](std::size_t i) {
        return c.mu_c * c.ns * c.Rm * (c.fc0 - p.clutchLeverRatio(x1[i]) * p.clutchSpringForce(x1[i]));
    };
    double tPred = NAN, worstLock = 0, worstCap = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
        if (state[i] != 0) break;  // locked samples only
        worstLock = std::max(worstLock, std::abs(Tc[i] - That(i)));
        worstCap = std::max(worstCap, std::abs(TcM[i] - capacity(i)));
        const double w0 = capacity(i - 1) - std::abs(That(i - 1)), w1 = capacity(i) - std::abs(That(i));
        if (w0 > 0 && w1 <= 0) tPred = t[i - 1] + (t[i] - t[i - 1]) * w0 / (w0 - w1);
    }
    const double tUnlock = r.events.firstTime("clutch", "locked", "slipping");
    // The sample after the event (the last locked one may precede it).
    if (std::isnan(tPred)) {
        for (std::size_t i = 1; i < t.size(); ++i)
            if (t[i] > tUnlock) {
                const double w0 = capacity(i - 1) - std::abs(That(i - 1)), w1 = capacity(i) - std::abs(That(i));
                tPred = t[i - 1] + (t[i] - t[i - 1]) * w0 / (w0 - w1);
                break;
            }
    }
    const double tLift = r.events.firstTime("contact:plate", "closed", "open");
    std::printf(
        "unlock at %.9f s, predicted T^c = TcM at %.9f s (error %.3g s); max |Tc - T^c(eq. 5)| = %.3g N*m, "
        "max |TcM - formula| = %.3g N*m; plate lifts at %.6f s; %zu events\n",
        tUnlock, tPred, tUnlock - tPred, worstLock, worstCap, tLift, r.events.getEvents().size());
    for (const auto& e : r.events.getEvents())
        std::printf("  %.9f %s %s -> %s\n", e.time, e.subsystem.c_str(), e.from.c_str(), e.to.c_str());
    ASSERT_FALSE(std::isnan(tUnlock));
    ASSERT_FALSE(std::isnan(tPred));
    EXPECT_NEAR(tUnlock, tPred, 1e-5);
    EXPECT_LT(worstLock, 1e-6 * 200);
    // (the formula leaves out kc·xc2 + bc2·ẋc2, ~1e-10 m of constraint drift)
    EXPECT_LT(worstCap, 1e-7 * 576);
    // The clutch slips before the plate lifts, with the torque at capacity,
    // and is open (TcM = 0) once the plate has lifted.
    ASSERT_FALSE(std::isnan(tLift));
    EXPECT_LT(tUnlock, tLift);
    for (std::size_t i = 0; i < t.size(); ++i) {
        EXPECT_GE(nc[i], 0.0);
        if (t[i] > tUnlock + 1e-4 && t[i] < tLift) {
            EXPECT_EQ(state[i], double(ClutchMode::SlipForward)) << t[i];
            EXPECT_NEAR(Tc[i], TcM[i], 1e-9 * 576) << t[i];
        }
        if (t[i] > tLift + 1e-4) EXPECT_EQ(TcM[i], 0.0) << t[i];
    }
    // Energy closes over the whole coupled plant (shafts, clutch slip, actuator).
    const double res = r.summary["energy"]["residual_J"], rel = r.summary["energy"]["relative_residual"];
    std::printf("energy residual %.3g J (relative %.3g)\n", res, rel);
    EXPECT_LT(rel, 1e-6);
}

TEST(ClutchCoupling, ActuatorIsBuiltOnlyForAPressureInputAndSettlesStatically) {
    const Parameters p = Parameters::defaults();
    {  // No p_cp: the foundation's behaviour, no actuator, no extra signals.
        const Scenario sc = Scenario::loadString(
            "duration: 0.1\ninitial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}\n"
            "inputs: {T_e: 100, T_w: 10, T_cM: 500}\n",
            "plain");
        Driveline dl(p, drivelineConfig(sc));
        EXPECT_EQ(dl.getClutchActuator(), nullptr);
        for (const Signal& s : dl.getSignals()) EXPECT_NE(s.name, "x_c1");
    }
    {  // p_cp(0) = 2 MPa: piston where Acp·pcp = fcb, plate clamped with fc0 − cr·fcb.
        const Scenario sc = Scenario::loadString(
            "duration: 0.1\ninitial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}\n"
            "inputs: {T_e: 100, T_w: 10, p_cp: 2.0e6}\n",
            "held");
        Driveline dl(p, drivelineConfig(sc));
        const ClutchActuator* a = dl.getClutchActuator();
        ASSERT_NE(a, nullptr);
        State s = dl.makeInitialState();
        const double x1 = a->getPistonPosition(s);
        EXPECT_NEAR(p.clutchSpringForce(x1), p.clutch.Acp * 2e6, 1e-9 * 1330);
        EXPECT_TRUE(a->getPlateContact().isClosed(s));
        const double nc = p.clutch.fc0 - p.clutchLeverRatio(x1) * p.clutchSpringForce(x1);
        EXPECT_NEAR(a->getNormalForce(s), nc, 1e-9 * p.clutch.fc0);
        EXPECT_NEAR(a->getContactMultiplier(s), nc, 1e-9 * p.clutch.fc0);
        EXPECT_NEAR(dl.getClutch().getCapacity(s), p.clutchCapacity(nc), 1e-9);
        EXPECT_NEAR(a->getPiston().getOneUDot(s, 0), 0, 1e-9);
    }
    {  // A locked start the clamp cannot hold is refused, naming the key.
        const Scenario sc = Scenario::loadString(
            "duration: 0.1\ninitial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}\n"
            "inputs: {T_e: 300, T_w: 10, p_cp: 2.9e6}\n",
            "lifted");
        Driveline dl(p, drivelineConfig(sc));
        try {
            dl.makeInitialState();
            FAIL() << "expected an InputError";
        } catch (const InputError& e) {
            EXPECT_EQ(e.key(), "initial.clutch");
        }
    }
    {  // p_cp with T_cM is ambiguous.
        const Scenario sc = Scenario::loadString(
            "duration: 0.1\ninitial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}\n"
            "inputs: {T_e: 100, T_cM: 500, p_cp: 1.0e6}\n",
            "both.yaml");
        try {
            Driveline dl(p, drivelineConfig(sc));
            FAIL() << "expected an InputError";
        } catch (const InputError& e) {
            EXPECT_EQ(e.file(), "both.yaml");
            EXPECT_EQ(e.key(), "inputs.T_cM");
            EXPECT_NE(std::string(e.what()).find("p_cp"), std::string::npos) << e.what();
        }
    }
}
