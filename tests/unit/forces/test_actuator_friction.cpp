// ActuatorFriction (forces/ActuatorFriction.h): −b(v) with b(v) = viscous·v +
// coulomb·tanh(v/vs), the bc1/bc2 terms of paper eq. 3 — the law, its oddness
// and its split power at chosen speeds; the tanh smoothing (finite slope
// viscous + coulomb/vs at rest, tanh(1) of the level at vs, the full level
// beyond 10·vs); a slider stopped by viscous + Coulomb friction at the
// closed-form time and distance without reversing; and the energy account
// closing with the two parts booked as damping and friction.
#include "forces/ActuatorFriction.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** A slider of mass m launched at v0 against the friction; `bookCoulomb` = false
leaves the Coulomb part out of the plant's account. */
struct Launch {
    const double m = 5, v0 = 0.2;
    const ActuatorFrictionParams p{300.0, 30.0, 1e-3};
    Plant plant;
    MobilizedBody::Slider body;
    const ActuatorFriction* friction;
    State s;
    explicit Launch(bool bookCoulomb = true)
        : body(addSlider(plant, m)), friction(adopt(plant, new ActuatorFriction(body, p))) {
        const ActuatorFriction* f = friction;
        plant.addPower(EnergyChannel::Damping, [f](const State& st) { return f->getViscousPower(st); });
        if (bookCoulomb)
            plant.addPower(EnergyChannel::Friction, [f](const State& st) { return f->getCoulombPower(st); });
        s = plant.finalize();
        setState(plant, s, {body}, {0.0}, {v0});
    }
    /** The unsmoothed closed form: m·v̇ = −b·v − C while v > 0. */
    double speed(double t) const {
        return (v0 + p.coulomb / p.viscous) * std::exp(-p.viscous * t / m) - p.coulomb / p.viscous;
    }
    double stopTime() const { return m / p.viscous * std::log(1 + p.viscous * v0 / p.coulomb); }
    double stopDistance() const { return (m * v0 - p.coulomb * stopTime()) / p.viscous; }
};

}  // namespace

TEST(ActuatorFriction, ResistanceIsOddAndItsTwoPowersAddUpToForceTimesSpeed) {
    // F = −(viscous·v + coulomb·tanh(v/vs)) on the slider; b(−v) = −b(v);
    // viscous·v² and coulomb·v·tanh(v/vs) are each ≥ 0 and sum to −F·v.
    Launch r;
    for (double v : {-0.3, -2e-3, -1e-4, 0.0, 5e-4, 1e-3, 0.05}) {
        setState(r.plant, r.s, {r.body}, {1e-3}, {v});
        const double b = r.p.viscous * v + r.p.coulomb * std::tanh(v / r.p.vsmooth);
        EXPECT_DOUBLE_EQ(r.friction->resistance(v), b);
        EXPECT_EQ(r.friction->resistance(-v), -r.friction->resistance(v));
        EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.friction, r.s, r.body), -b);
        EXPECT_GE(r.friction->getViscousPower(r.s), 0.0);
        EXPECT_GE(r.friction->getCoulombPower(r.s), 0.0);
        const double power = r.friction->getViscousPower(r.s) + r.friction->getCoulombPower(r.s);
        EXPECT_NEAR(power, -r.friction->getForce(r.s) * v, 1e-14 * power);
        EXPECT_EQ(r.friction->calcPotentialEnergy(r.s), 0.0);
    }
}

TEST(ActuatorFriction, TanhSmoothingHasAFiniteSlopeAtRestAndTheFullLevelBeyondTenVs) {
    Launch r;
    const double vs = r.p.vsmooth, C = r.p.coulomb, h = 1e-4 * vs;
    // Regularised stick: a finite slope viscous + C/vs through v = 0.
    EXPECT_EQ(r.friction->resistance(0.0), 0.0);
    const double slope = (r.friction->resistance(h) - r.friction->resistance(-h)) / (2 * h);
    EXPECT_NEAR(slope, r.p.viscous + C / vs, 1e-6 * C / vs);
    // At the smoothing speed tanh(1) of the level; beyond 10·vs the level itself (to 1e-8).
    EXPECT_NEAR(r.friction->resistance(vs) - r.p.viscous * vs, C * std::tanh(1.0), 1e-12 * C);
    for (double v : {10 * vs, 100 * vs, -10 * vs})
        EXPECT_NEAR(r.friction->resistance(v) - r.p.viscous * v, std::copysign(C, v), 1e-8 * C) << v;
}

TEST(ActuatorFriction, SlidingBodyFollowsTheClosedFormAndStopsAtItsDistanceWithoutReversing) {
    // v = (v0 + C/b)·e^(−b·t/m) − C/b while v ≫ vs, zero at ts = m/b·ln(1 + b·v0/C) after
    // xs = (m·v0 − C·ts)/b; the smoothed law then creeps to rest and never reverses.
    expectConverges(
        [](double acc) {
            Launch r;
            Simulation sim(r.plant.getSystem(), solverAt(acc, 4e-3));
            double err = 0, vmin = 1;
            sim.run(r.s, 2 * r.stopTime(), [&](const State& st) {
                const double v = r.body.getOneU(st, 0);
                vmin = std::min(vmin, v);
                if (v > 20 * r.p.vsmooth) err = std::max(err, std::abs(v - r.speed(st.getTime())) / r.v0);
            });
            EXPECT_GT(vmin, -10 * acc);                             // no reversal, but for the integrator's overshoot
            EXPECT_LT(std::abs(r.body.getOneU(r.s, 0)), 10 * acc);  // at rest by 2·ts
            const double creep = r.m * std::pow(20 * r.p.vsmooth, 2) / r.p.coulomb;  // travel left at 20·vs
            EXPECT_NEAR(r.body.getOneQ(r.s, 0), r.stopDistance(), creep);
            return err;
        },
        1e-6);
}

TEST(ActuatorFriction, EnergyAccountClosesWithViscousAsDampingAndSealAsFriction) {
    // ½·m·v0² = ∫viscous·v² + ∫C·v·tanh(v/vs), the seal's loss being C times the
    // distance slid but for the creep below 20·vs; unbooked, that loss is the residual.
    for (bool bookCoulomb : {true, false}) {
        Launch r(bookCoulomb);
        const AccountRun a = runAccount(r.plant, r.s, 0.04, solverAt(1e-9, 1e-3));
        const double ke0 = 0.5 * r.m * r.v0 * r.v0;
        EXPECT_NEAR(a.e0.kinetic, ke0, 1e-15);
        EXPECT_GT(a.e1.dampingLoss, 0.1 * ke0);
        const double seal = bookCoulomb ? a.e1.frictionLoss : a.e1.residual(a.e0);
        const double creep = r.m * std::pow(20 * r.p.vsmooth, 2) / r.p.coulomb;
        EXPECT_NEAR(seal, r.p.coulomb * r.body.getOneQ(r.s, 0), r.p.coulomb * creep);
        if (bookCoulomb) EXPECT_LT(a.relativeResidual(), 1e-8);
    }
}
