// Synchroniser (forces/Synchroniser.h): the cone torque of paper Fig. 5,
// Tg1 = kgS·|fg|·sign(ωg1 − r·ωg2) taken from the primary and Tg2 = r·Tg1 given
// to the secondary — at chosen states (signs, inactive ratio, zero slip, the
// frozen direction port); its power Tg1·slip as what the shafts lose; the
// synchronisation of two free shafts at the closed-form instant with
// r·J1·ω1 + J2·ω2 kept and ½·Jeff·s0² dissipated; and the energy account.
// (Its place in the gearbox automaton is tested in
// tests/unit/model/test_gear_automaton.cpp.)
#include "forces/Synchroniser.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** Main shaft g1 (J1) and secondary g2 (J2) with the ports held in members:
ratio r (0: inactive), fork force fg, and, if `frozen`, the direction `dir`. */
struct Synchro {
    const double J1 = 0.05, J2 = 0.4, kgS = 0.15, w10 = 300, w20 = 100;
    double ratio = 1.5, fg = -800, dir = 1;
    Plant plant;
    MobilizedBody::Pin g1, g2;
    const Synchroniser* sync;
    State s;
    explicit Synchro(bool frozen = false, bool book = true)
        : g1(addPin(plant, J1)),
          g2(addPin(plant, J2)),
          sync(adopt(plant, new Synchroniser(
                                g1, g2, SynchroniserParams{kgS}, [this](const State&) { return ratio; },
                                [this](const State&) { return fg; }, frozen ? direction() : nullptr))) {
        const Synchroniser* f = sync;
        if (book) plant.addPower(EnergyChannel::Friction, [f](const State& st) { return f->getDissipatedPower(st); });
        s = plant.finalize();
        set(w10, w20);
    }
    Synchroniser::StateFunction direction() {
        return [this](const State&) { return dir; };
    }
    void set(double w1, double w2) { setState(plant, s, {g1, g2}, {0.0, 0.0}, {w1, w2}); }
    double Jeff() const { return 1 / (1 / J1 + ratio * ratio / J2); }
    double syncTime() const { return (w10 - ratio * w20) * Jeff() / (kgS * std::abs(fg)); }
};

}  // namespace

TEST(Synchroniser, ConeTorqueBrakesTheFasterSideAndTheSecondaryGetsRTimesIt) {
    // r = 1.5, |fg| = 800 N: Tg1 = 120 N·m; ω1 = 300 > r·ω2 = 225: −120 on g1, +180 on g2.
    Synchro r;
    r.set(300.0, 150.0);
    EXPECT_DOUBLE_EQ(r.sync->getSlip(r.s), 75.0);
    EXPECT_DOUBLE_EQ(r.sync->getPrimaryTorque(r.s), 120.0);
    EXPECT_DOUBLE_EQ(r.sync->getSecondaryTorque(r.s), 180.0);
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.sync, r.s, r.g1), -120.0);
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.sync, r.s, r.g2), 180.0);
    r.set(300.0, 250.0);  // main shaft slower: driven up, the secondary held back
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.sync, r.s, r.g1), 120.0);
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.sync, r.s, r.g2), -180.0);
    r.set(300.0, 200.0);  // synchronous: no torque without a direction
    EXPECT_EQ(r.sync->getPrimaryTorque(r.s), 0.0);
    r.ratio = 0;  // inactive: no slip, no torque
    r.set(300.0, 150.0);
    EXPECT_EQ(r.sync->getSlip(r.s), 0.0);
    EXPECT_EQ(appliedForce(r.plant, *r.sync, r.s, r.g1), 0.0);
    EXPECT_EQ(appliedForce(r.plant, *r.sync, r.s, r.g2), 0.0);
    // The direction port overrides the live slip sign (it is frozen at the start of Synchro).
    Synchro f(true);
    f.set(300.0, 250.0);
    EXPECT_DOUBLE_EQ(f.sync->getPrimaryTorque(f.s), 120.0);
    EXPECT_LT(f.sync->getDissipatedPower(f.s), 0.0);  // the sign no longer matches the slip
    EXPECT_EQ(f.sync->calcPotentialEnergy(f.s), 0.0);
}

TEST(Synchroniser, PowerIsWhatTheShaftsLoseAndIsNonNegativeWithTheLiveSign) {
    // Tg1·slip = −(Q1·ω1 + Q2·ω2) for either slip sign and either fork force sign.
    Synchro r;
    for (double fg : {-800.0, 300.0})
        for (double w2 : {50.0, 199.0, 201.0, 400.0}) {
            r.fg = fg;
            r.set(300.0, w2);
            const double Q1 = appliedForce(r.plant, *r.sync, r.s, r.g1);
            const double Q2 = appliedForce(r.plant, *r.sync, r.s, r.g2);
            EXPECT_NEAR(r.sync->getDissipatedPower(r.s), -(Q1 * 300.0 + Q2 * w2), 1e-9) << fg << " " << w2;
            EXPECT_GT(r.sync->getDissipatedPower(r.s), 0.0);
        }
}

TEST(Synchroniser, SynchronisesAtTheClosedFormInstantKeepingTheReflectedMomentum) {
    // ṡ = −kgS·|fg|·(1/J1 + r²/J2): s = s0 − kgS·|fg|·t/Jeff, zero at t* = s0·Jeff/(kgS·|fg|);
    // d(r·J1·ω1 + J2·ω2)/dt = −r·Tg1 + r·Tg1 = 0. With the frozen direction the slip
    // then carries on through zero (the automaton engages the gear there).
    Synchro r(true);
    const double s0 = r.w10 - r.ratio * r.w20, ts = r.syncTime(), L = r.ratio * r.J1 * r.w10 + r.J2 * r.w20;
    Simulation sim(r.plant.getSystem(), solverAt(1e-6, ts / 20));
    double err = 0, momentum = 0;
    sim.run(r.s, 1.5 * ts, [&](const State& st) {
        err = std::max(err, std::abs(r.sync->getSlip(st) - (s0 - r.kgS * 800 * st.getTime() / r.Jeff())));
        const double reflected = r.ratio * r.J1 * r.g1.getOneU(st, 0) + r.J2 * r.g2.getOneU(st, 0);
        momentum = std::max(momentum, std::abs(reflected - L));
    });
    EXPECT_LT(err, 1e-10 * s0);
    EXPECT_LT(momentum, 1e-12 * L);
    EXPECT_NEAR(r.sync->getSlip(r.s), -0.5 * s0, 1e-10 * s0);
}

TEST(Synchroniser, EnergyAccountBooksTheSlipEnergyAsFriction) {
    // To t* the cone dissipates ½·Jeff·s0², the kinetic energy of the slip;
    // unbooked, that energy is the residual.
    for (bool book : {true, false}) {
        Synchro r(false, book);
        const double s0 = r.w10 - r.ratio * r.w20, loss = 0.5 * r.Jeff() * s0 * s0;
        const AccountRun a = runAccount(r.plant, r.s, r.syncTime(), solverAt(1e-8, r.syncTime() / 20));
        EXPECT_NEAR(a.e0.kinetic - a.e1.kinetic, loss, 1e-9 * loss);
        if (book)
            EXPECT_LT(a.relativeResidual(), 1e-10);
        else
            EXPECT_NEAR(a.e1.residual(a.e0), loss, 1e-9 * loss);
    }
}
