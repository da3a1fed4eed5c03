// ExternalTorque (forces/ExternalTorque.h): a prescribed T(t) on one shaft —
// +Te on the engine and −Tw on the wheels (paper eq. 1) at chosen times, the
// speed and angle under a ramped torque, a kink of the torque that the
// integrator meets exactly when its instant is declared as a breakpoint, and
// the energy account closing with the sources' works as inputs.
#include "forces/ExternalTorque.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** An engine shaft (T = T0 + a·t, sign +1) and a wheel shaft (load Tw, sign −1). */
struct TwoShafts {
    const double Je = 0.25, Jw = 2.0, T0 = 40, a = 30, Tw = 15, we0 = 80, ww0 = 20;
    Plant plant;
    MobilizedBody::Pin engine, wheel;
    const ExternalTorque *te, *tw;
    State s;
    explicit TwoShafts(double bookedLoad = 1.0)
        : engine(addPin(plant, Je)),
          wheel(addPin(plant, Jw)),
          te(adopt(plant, new ExternalTorque(engine, [this](double t) { return T0 + a * t; }))),
          tw(adopt(plant, new ExternalTorque(
                              wheel, [this](double) { return Tw; }, -1.0))) {
        const ExternalTorque *e = te, *w = tw;
        plant.addPower(
            EnergyChannel::Input, [e](const State& st) { return e->getPower(st); }, "engine_work");
        plant.addPower(
            EnergyChannel::Input, [w, bookedLoad](const State& st) { return bookedLoad * w->getPower(st); },
            "load_work");
        s = plant.finalize();
        setState(plant, s, {engine, wheel}, {0.0, 0.0}, {we0, ww0});
    }
};

}  // namespace

TEST(ExternalTorque, SourceIsAppliedWithItsSignOnItsOwnShaft) {
    // At t = 0.5: +T(t) on the engine only, −Tw on the wheel only; the source
    // value is unsigned; the power is the signed torque times the shaft speed.
    TwoShafts r;
    r.s.setTime(0.5);
    setState(r.plant, r.s, {r.engine, r.wheel}, {1.0, 2.0}, {100.0, 20.0});
    const double Te = r.T0 + r.a * 0.5;
    EXPECT_EQ(r.te->getAppliedTorque(r.s), Te);
    EXPECT_EQ(r.tw->getAppliedTorque(r.s), -r.Tw);
    EXPECT_EQ(r.tw->getSourceValue(r.s), r.Tw);
    EXPECT_EQ(appliedForce(r.plant, *r.te, r.s, r.engine), Te);
    EXPECT_EQ(appliedForce(r.plant, *r.te, r.s, r.wheel), 0.0);
    EXPECT_EQ(appliedForce(r.plant, *r.tw, r.s, r.wheel), -r.Tw);
    EXPECT_EQ(appliedForce(r.plant, *r.tw, r.s, r.engine), 0.0);
    EXPECT_EQ(r.te->getPower(r.s), Te * 100.0);
    EXPECT_EQ(r.tw->getPower(r.s), -r.Tw * 20.0);  // a load takes power out
}

TEST(ExternalTorque, RampedTorqueGivesTheIntegratedSpeedAndAngle) {
    // J·ω̇ = T0 + a·t: ω = ω0 + (T0·t + a·t²/2)/J, θ = ω0·t + (T0·t²/2 + a·t³/6)/J;
    // the wheel decelerates linearly at Tw/Jw. (Polynomials: every accuracy is exact.)
    TwoShafts r;
    Simulation sim(r.plant.getSystem(), solverAt(1e-4, 0.05));
    double err = 0;
    sim.run(r.s, 1.0, [&](const State& st) {
        const double t = st.getTime(), t2 = t * t, t3 = t2 * t;
        err = std::max({err, std::abs(r.engine.getOneU(st, 0) - (r.we0 + (r.T0 * t + r.a * t2 / 2) / r.Je)),
                        std::abs(r.engine.getOneQ(st, 0) - (r.we0 * t + (r.T0 * t2 / 2 + r.a * t3 / 6) / r.Je)),
                        std::abs(r.wheel.getOneU(st, 0) - (r.ww0 - r.Tw / r.Jw * t))});
    });
    EXPECT_LT(err, 1e-10);
}

namespace {
/** |ω(1) − exact| of one shaft whose torque starts ramping, T = a·(t − t1)⁺, at t1 = 0.3037 s. */
double kinkError(bool declared) {
    const double J = 0.1, a = 50, t1 = 0.3037;
    Plant plant;
    MobilizedBody::Pin shaft = addPin(plant, J);
    adopt(plant, new ExternalTorque(shaft, [=](double t) { return t < t1 ? 0.0 : a * (t - t1); }));
    if (declared) plant.addBreakpoints({t1});
    State s = plant.finalize();
    setState(plant, s, {shaft}, {0.0}, {0.0});
    Simulation sim(plant.getSystem(), solverAt(1e-4, 0.1));
    sim.run(s, 1.0, [](const State&) {});
    return std::abs(shaft.getOneU(s, 0) - a / J * (1.0 - t1) * (1.0 - t1) / 2);
}
}  // namespace

TEST(ExternalTorque, TorqueKinkIsExactOnlyWhenItsInstantIsABreakpoint) {
    // ω = a/J·((t − t1)⁺)²/2: with the kink declared no step straddles it and
    // each piece is integrated exactly; undeclared, the error controller only bounds it.
    const double declared = kinkError(true), undeclared = kinkError(false);
    std::printf("  kink declared: |dω| %.3e, undeclared: %.3e rad/s\n", declared, undeclared);
    EXPECT_LT(declared, 1e-10);
    EXPECT_GT(undeclared, 1e-7);
}

TEST(ExternalTorque, EnergyAccountClosesWithEngineAndLoadWorksAsInputs) {
    // ΔKE = ∫Te·ωe dt − ∫Tw·ωw dt; leaving the load out leaves its work as the residual.
    for (double booked : {1.0, 0.0}) {
        TwoShafts r(booked);
        const AccountRun a = runAccount(r.plant, r.s, 1.0, solverAt(1e-8, 0.05));
        const double ww1 = r.ww0 - r.Tw / r.Jw, loadWork = -r.Tw * (r.ww0 + ww1) / 2;  // ω linear in t
        EXPECT_NEAR(a.e1.inputWork - a.e0.inputWork, a.e1.kinetic - a.e0.kinetic - (1 - booked) * loadWork,
                    1e-9 * a.e1.inputWork);
        if (booked == 1.0)
            EXPECT_LT(a.relativeResidual(), 1e-10);
        else
            EXPECT_NEAR(a.e1.residual(a.e0), -loadWork, 1e-8);
    }
}
