// ForkForce (forces/ForkForce.h): the fork's +fg on the actuator piston
// (paper eq. 9) read from a shared, replaceable port — zero while the port is
// empty, +x on the piston only, power fg·v; a state-dependent port (−k·x −
// c·v) that makes the piston a damped oscillator with a closed form; and a
// port replaced between two runs, which acts at once, with the energy account
// closing across the change when the fork's work is booked as an input.
#include "forces/ForkForce.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace amt;
using namespace amt::testing;

namespace {

/** The actuator piston (mass m) and a bystander slider; the fork's port is `slot`. */
struct Fork {
    const double m = 0.4;
    Plant plant;
    MobilizedBody::Slider piston, other;
    std::shared_ptr<ForkForce::Source> slot = std::make_shared<ForkForce::Source>();
    const ForkForce* fork;
    State s;
    explicit Fork(bool booked = true)
        : piston(addSlider(plant, m)), other(addSlider(plant, 1.0)), fork(adopt(plant, new ForkForce(piston, slot))) {
        const ForkForce* f = fork;
        if (booked) plant.addPower(EnergyChannel::Input, [f](const State& st) { return f->getPower(st); });
        s = plant.finalize();
        setState(plant, s, {piston, other}, {0.0, 0.0}, {0.0, 0.0});
    }
};

}  // namespace

TEST(ForkForce, AppliesThePortValueAlongPlusXOnThePistonOnly) {
    // Empty port: no force, no power. Filled after the system adopted the
    // element: fg(s) on the piston's +x, nothing elsewhere, power fg·v.
    Fork r;
    setState(r.plant, r.s, {r.piston, r.other}, {2e-3, 0.0}, {0.3, 1.0});
    EXPECT_EQ(r.fork->getForce(r.s), 0.0);
    EXPECT_EQ(appliedForce(r.plant, *r.fork, r.s, r.piston), 0.0);
    EXPECT_EQ(r.fork->getPower(r.s), 0.0);
    *r.slot = [&r](const State& st) { return -800.0 + 1e5 * r.piston.getOneQ(st, 0); };
    EXPECT_DOUBLE_EQ(r.fork->getForce(r.s), -600.0);
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.fork, r.s, r.piston), -600.0);
    EXPECT_EQ(appliedForce(r.plant, *r.fork, r.s, r.other), 0.0);
    EXPECT_DOUBLE_EQ(r.fork->getPower(r.s), -600.0 * 0.3);
    EXPECT_EQ(r.fork->calcPotentialEnergy(r.s), 0.0);
}

TEST(ForkForce, StateDependentPortMakesADampedOscillator) {
    // fg = −k·x − c·v: m·ẍ + c·ẋ + k·x = 0 from x0, at rest:
    // x = x0·e^(−ζωn·t)(cos ωd·t + ζωn/ωd·sin ωd·t).
    const double k = 4e4, c = 8, x0 = 2e-3;
    expectConverges(
        [&](double acc) {
            Fork r;
            const double wn = std::sqrt(k / r.m), zeta = c / (2 * std::sqrt(k * r.m));
            const double wd = wn * std::sqrt(1 - zeta * zeta);
            const MobilizedBody::Slider p = r.piston;
            *r.slot = [p, k, c](const State& st) { return -k * p.getOneQ(st, 0) - c * p.getOneU(st, 0); };
            setState(r.plant, r.s, {r.piston, r.other}, {x0, 0.0}, {0.0, 0.0});
            Simulation sim(r.plant.getSystem(), solverAt(acc, 0.002));
            double err = 0;
            sim.run(r.s, 0.2, [&](const State& st) {
                const double t = st.getTime();
                const double x = x0 * std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
                err = std::max(err, std::abs(r.piston.getOneQ(st, 0) - x) / x0);
            });
            return err;
        },
        1e-5);
}

TEST(ForkForce, PortReplacedBetweenRunsActsAtOnceAndTheAccountCloses) {
    // 50 N for 0.1 s, then −20 N for 0.1 s: v = 50·t/m, then v(0.1) − 20·(t − 0.1)/m.
    // The fork's work equals the kinetic energy when booked; unbooked, all of it is residual.
    for (bool booked : {true, false}) {
        Fork r(booked);
        *r.slot = [](const State&) { return 50.0; };
        const EnergyAccount e0 = r.plant.getEnergy(r.s);
        Simulation first(r.plant.getSystem(), solverAt(1e-6, 0.01));
        first.run(r.s, 0.1, [](const State&) {});
        *r.slot = [](const State&) { return -20.0; };
        Simulation second(r.plant.getSystem(), solverAt(1e-6, 0.01));
        second.run(r.s, 0.2, [](const State&) {});
        const double v = 50 * 0.1 / r.m - 20 * 0.1 / r.m;
        EXPECT_NEAR(r.piston.getOneU(r.s, 0), v, 1e-12);
        const double x = 50 * 0.01 / (2 * r.m) + 50 * 0.1 / r.m * 0.1 - 20 * 0.01 / (2 * r.m);
        EXPECT_NEAR(r.piston.getOneQ(r.s, 0), x, 1e-12);
        const EnergyAccount e1 = r.plant.getEnergy(r.s);
        const double ke = 0.5 * r.m * v * v;
        EXPECT_NEAR(e1.kinetic - e0.kinetic, ke, 1e-12);
        if (booked)
            EXPECT_LT(e1.relativeResidual(e0), 1e-10);
        else
            EXPECT_NEAR(e1.residual(e0), -ke, 1e-12);
    }
}
