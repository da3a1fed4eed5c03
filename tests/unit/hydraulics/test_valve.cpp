// Pressure-control servovalve (paper eqs. 6–8, MODEL.md §4.1) on the valve
// bench: the Fig. 6 steady characteristic (dead zone, slope kf/Ac, hysteresis
// kv(xvf − xvd)/Ac), the Fig. 7 response, the overlap dead zone of eq. 8, the
// orifice regularisation, and the located spool stroke-limit events.
#include "core/SimTKUsing.h"
#include "hydraulics/Orifice.h"
#include "rigs/ValveBench.h"
#include "studies/BenchRuns.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace amt;

namespace {
const Parameters P;
double steady(double i, bool rising, const ValveParams& v = P.valve) {
    const double x = rising ? v.xvf : v.xvd;
    return std::max(0.0, (v.kf * i + v.fv0 - v.kv * x) / v.Ac);
}
}  // namespace

TEST(Orifice, RegularisedLawIsC1AndMonotone) {
    const double K = 3e-7, dpt = 1e3;
    // value and slope continuous at the transition, both signs
    for (double sgn : {1.0, -1.0}) {
        const double a = orificeFlow(K, sgn * dpt * (1 - 1e-9), dpt), b = orificeFlow(K, sgn * dpt * (1 + 1e-9), dpt);
        EXPECT_NEAR(a, b, 1e-8 * K * std::sqrt(dpt));  // = slope·2e-9·dpt + roundoff
        EXPECT_NEAR(orificeConductance(K, sgn * dpt * (1 - 1e-12), dpt),
                    orificeConductance(K, sgn * dpt * (1 + 1e-12), dpt), 1e-6 * orificeConductance(K, dpt, dpt));
    }
    // the exact square-root law above the transition
    EXPECT_DOUBLE_EQ(orificeFlow(K, 4e6, dpt), K * 2000.0);
    EXPECT_DOUBLE_EQ(orificeFlow(K, -4e6, dpt), -K * 2000.0);
    // odd, strictly increasing, finite slope at 0
    double prev = -1e300;
    for (double dp = -3 * dpt; dp <= 3 * dpt; dp += dpt / 50) {
        const double q = orificeFlow(K, dp, dpt);
        EXPECT_GT(q, prev);
        EXPECT_NEAR(q, -orificeFlow(K, -dp, dpt), 1e-20);
        prev = q;
    }
    EXPECT_NEAR(orificeConductance(K, 0, dpt), 1.25 * K / std::sqrt(dpt), 1e-18);
    // sensing orifice transition from Re = 10 is a few hundred Pa
    const double dps = laminarTransitionDrop(P.valve.Aoc, P.valve.cdoc, P.oil.rho, P.oil.nu, 10);
    EXPECT_GT(dps, 100);
    EXPECT_LT(dps, 1000);
}

TEST(PressureControlValve, OverlapDeadZoneFlowAndFlowForces) {
    ValveBench b(P, [](double) { return 1.0; });
    State s = b.makeInitialState();
    PressureControlValve& v = b.getValve();
    b.getPipeline().setState(s, 2e6, 0);
    const double xs[] = {P.valve.xvd + 1e-7, 0.5 * (P.valve.xvd + P.valve.xvf), P.valve.xvf - 1e-7};
    for (double x : xs) {
        v.setState(s, x, 0, 2e6);
        b.getPlant().getSystem().realize(s, Stage::Acceleration);
        EXPECT_EQ(v.getFlow(s), 0.0) << x;
        EXPECT_EQ(v.getBernoulliForce(s), 0.0) << x;
    }
    // filling: qu = no cd Af √(2(ps − pu)/ρ), flow force closes (−x)
    const double dx = 1e-4;
    v.setState(s, P.valve.xvf + dx, 0, 2e6);
    b.getPlant().getSystem().realize(s, Stage::Acceleration);
    const double qf = P.valve.no * P.valve.cd * P.valve.w * dx * std::sqrt(2 * (P.valve.ps - 2e6) / P.oil.rho);
    EXPECT_NEAR(v.getFlow(s), qf, 1e-12 * qf);
    EXPECT_NEAR(v.getSupplyFlow(s), qf, 1e-12 * qf);
    EXPECT_LT(v.getBernoulliForce(s), 0);
    EXPECT_NEAR(v.getBernoulliForce(s), -2 * P.valve.no * P.valve.cdb * P.valve.w * dx * (P.valve.ps - 2e6), 1e-12);
    // dumping: negative flow, flow force closes (+x)
    v.setState(s, P.valve.xvd - dx, 0, 2e6);
    b.getPlant().getSystem().realize(s, Stage::Acceleration);
    const double qd = P.valve.no * P.valve.cd * P.valve.w * dx * std::sqrt(2 * 2e6 / P.oil.rho);
    EXPECT_NEAR(v.getFlow(s), -qd, 1e-12 * qd);
    EXPECT_NEAR(v.getTankFlow(s), qd, 1e-12 * qd);
    EXPECT_GT(v.getBernoulliForce(s), 0);
    EXPECT_DOUBLE_EQ(v.getElectromagneticForce(s), P.valve.kf * 1.0);
}

TEST(PressureControlValve, Fig6SteadyCharacteristic) {
    CharacteristicOptions o;
    o.step = 0.02;  // coarser than the example (5 mA) to keep the test short
    const CharacteristicResult r = runValveCharacteristic(P, o);
    const ValveParams& v = P.valve;
    const double i0 = (v.kv * v.xvf - v.fv0) / v.kf;  // MODEL.md §4.1: 0.64 A
    EXPECT_NEAR(r.deadZoneCurrent, 0.64, 0.01);
    EXPECT_NEAR(r.deadZoneCurrent, i0, 0.005);
    EXPECT_NEAR(r.onsetCurrent, i0, 0.02 + 1e-9);
    EXPECT_LT(r.maxBelowOnset, 1e3) << "pressure must be zero in the dead zone";
    EXPECT_NEAR(r.pAt1, 1.23e6, 0.03 * 1.23e6);
    EXPECT_NEAR(r.pAt15, 2.94e6, 0.03 * 2.94e6);
    EXPECT_NEAR(r.pAt1, steady(1.0, true), 0.005 * steady(1.0, true));
    EXPECT_NEAR(r.pAt15, steady(1.5, true), 0.005 * steady(1.5, true));
    EXPECT_NEAR(r.slopeRising, v.kf / v.Ac, 0.01 * v.kf / v.Ac);
    EXPECT_NEAR(r.slopeFalling, v.kf / v.Ac, 0.01 * v.kf / v.Ac);
    const double band = v.kv * (v.xvf - v.xvd) / v.Ac;  // ≈ 51 kPa
    EXPECT_NEAR(r.hysteresis, band, 0.1 * band);
    // the falling branch returns to zero pressure
    EXPECT_LT(std::abs(r.pu.back()), 1e3);
    // spool rests in its stroke: no stop events with the paper's values
    EXPECT_EQ(r.stopEvents, 0);
}

TEST(PressureControlValve, Fig7ResponseSettlesOnFig6Value) {
    const PressureResponseResult r = runPressureResponse(P);
    EXPECT_NEAR(r.settled, r.steadyFig6, 0.01 * r.steadyFig6);
    EXPECT_GT(r.riseTime, 5e-3);  // MODEL.md: 17–25 ms with bv = 30
    EXPECT_LT(r.riseTime, 40e-3);
    EXPECT_LT(r.overshoot, 0.10);
    EXPECT_LT(r.ripple, 44e3);                                    // MODEL.md §4.1: ≤ 44 kPa with bv = 30
    EXPECT_LT(std::abs(r.trace.back().pk), 0.02 * r.steadyFig6);  // dumped after the step down
    EXPECT_GT(r.minPressure, P.oil.p_vapour);
}

TEST(PressureControlValve, StrokeLimitEventsAreLocatedAndBounded) {
    // Narrower stroke than the paper's so the spool reaches both stops: at
    // rest (fv0/kv = −1.23 mm) it sits on the lower one; at 1.5 A with the
    // line empty it runs into the upper one.
    Parameters p = P;
    p.valve.xv_min = -1.0e-3;
    p.valve.xv_max = 1.2e-3;
    PressureResponseOptions o;
    const PressureResponseResult r = runPressureResponse(p, o);
    int closings = 0, openings = 0;
    for (const LoggedEvent& e : r.events) {
        ASSERT_TRUE(e.subsystem == "contact:valve1.xv_min" || e.subsystem == "contact:valve1.xv_max") << e.subsystem;
        closings += (e.to == "closed");
        openings += (e.from == "closed");
    }
    EXPECT_GE(openings, 2) << "leaves the lower stop at the rise, the upper stop as pressure builds";
    EXPECT_GE(closings, 2);
    EXPECT_LE(r.stopEvents, 20) << "bounded: no chattering";
    EXPECT_TRUE(std::abs(openings - closings) <= 1);
    for (const LoggedEvent& e : r.events)
        std::printf("  t = %.9f %s %s -> %s\n", e.time, e.subsystem.c_str(), e.from.c_str(), e.to.c_str());
    // located: the spool never passes a stop by more than the localisation error
    double lo = 1e300, hi = -1e300;
    for (const ResponseSample& x : r.trace) {
        lo = std::min(lo, x.xv);
        hi = std::max(hi, x.xv);
    }
    EXPECT_GE(lo, p.valve.xv_min - 1e-9);
    EXPECT_LE(hi, p.valve.xv_max + 1e-9);
    EXPECT_NEAR(hi, p.valve.xv_max, 1e-9) << "the upper stop is reached";
    EXPECT_NEAR(lo, p.valve.xv_min, 1e-9) << "the lower stop is held";
    // the stops do not disturb the steady state
    EXPECT_NEAR(r.settled, r.steadyFig6, 0.01 * r.steadyFig6);
}
