// ClutchFriction (forces/ClutchFriction.h): the slipping branch of paper
// eq. 4, Tc = TcM·dir with dir held in the clutch mode, −Tc on a and +Tc on b
// — at chosen states for each mode, with the capacity clipped at zero and the
// sign taken from the mode, not from the live slip; its power Tc·(ωa − ωb);
// two free inertias whose slip closes under a ramped capacity at the
// closed-form instant with the momentum kept and ½·Jr·s0² dissipated, after
// which the locked mode transmits nothing; and the energy account.
// (Lock, unlock and their events belong to model/FrictionClutch, tested in
// tests/unit/model/test_shaft_network.cpp and tests/unit/rigs.)
#include "forces/ClutchFriction.h"
#include "support/ForceRig.h"

#include "core/AuxStateSubsystem.h"
#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

using namespace amt;
using namespace amt::testing;

namespace {

/** Shafts a (Ja) and b (Jb) coupled by the friction of capacity TcM(t) = α·t
(or `capacity`); `book` registers Tc·slip as clutch-slip loss. */
struct Clutch {
    const double Ja = 0.2, Jb = 0.6, alpha = 400, wa0 = 150, wb0 = 100;
    Plant plant;
    MobilizedBody::Pin a, b;
    Mode<ClutchMode> mode;
    const ClutchFriction* friction;
    State s;
    explicit Clutch(ClutchFriction::Capacity capacity = nullptr, bool book = true)
        : a(addPin(plant, Ja)),
          b(addPin(plant, Jb)),
          mode(plant.updAux().addMode("clutch", ClutchMode::SlipForward)),
          friction(adopt(
              plant, new ClutchFriction(
                         a, b, mode, capacity ? capacity : [this](const State& st) { return alpha * st.getTime(); }))) {
        const ClutchFriction* f = friction;
        if (book)
            plant.addPower(EnergyChannel::ClutchSlip,
                           [f](const State& st) { return f->getSlipTorque(st) * f->getSlip(st); });
        s = plant.finalize();
        set(wa0, wb0);
    }
    void set(double wa, double wb) { setState(plant, s, {a, b}, {0.0, 0.0}, {wa, wb}); }
    void setMode(ClutchMode m) {
        mode.set(s, m);
        plant.getSystem().realize(s, Stage::Velocity);
    }
    double slipStop() const { return std::sqrt(2 * (wa0 - wb0) / (alpha * (1 / Ja + 1 / Jb))); }
};

}  // namespace

TEST(ClutchFriction, TorqueIsCapacityTimesTheModesSignMinusOnAPlusOnB) {
    // TcM = 12 N·m: SlipForward brakes a and drives b, SlipBackward the reverse,
    // Locked applies nothing; the mode's sign holds even against the live slip.
    Clutch r([](const State&) { return 12.0; });
    for (auto [m, dir] :
         {std::pair{ClutchMode::SlipForward, 1.0}, {ClutchMode::SlipBackward, -1.0}, {ClutchMode::Locked, 0.0}}) {
        r.setMode(m);
        for (double wb : {100.0, 200.0}) {  // slip +50, then −50
            r.set(150.0, wb);
            EXPECT_EQ(r.friction->getMode(r.s), m);
            EXPECT_EQ(r.friction->getSlip(r.s), 150.0 - wb);
            EXPECT_EQ(r.friction->getSlipTorque(r.s), 12.0 * dir);
            EXPECT_EQ(appliedForce(r.plant, *r.friction, r.s, r.a), -12.0 * dir);
            EXPECT_EQ(appliedForce(r.plant, *r.friction, r.s, r.b), 12.0 * dir);
        }
    }
    // Power Tc·slip = what the bodies lose, −(Qa·ωa + Qb·ωb); ≥ 0 while the mode matches the slip.
    r.setMode(ClutchMode::SlipForward);
    r.set(150.0, 100.0);
    const double Qa = appliedForce(r.plant, *r.friction, r.s, r.a);
    const double Qb = appliedForce(r.plant, *r.friction, r.s, r.b);
    EXPECT_DOUBLE_EQ(r.friction->getSlipTorque(r.s) * r.friction->getSlip(r.s), -(Qa * 150.0 + Qb * 100.0));
    EXPECT_EQ(r.friction->calcPotentialEnergy(r.s), 0.0);
    // A negative capacity is clipped: no torque, no sign flip.
    Clutch n([](const State&) { return -5.0; });
    EXPECT_EQ(n.friction->getCapacity(n.s), 0.0);
    EXPECT_EQ(appliedForce(n.plant, *n.friction, n.s, n.a), 0.0);
}

TEST(ClutchFriction, SlipClosesAtTheClosedFormInstantThenTheLockedModeTransmitsNothing) {
    // ṡ = −α·t·(1/Ja + 1/Jb): s = s0 − α·t²·(1/Ja + 1/Jb)/2, zero at t* = √(2·s0/(α·(1/Ja + 1/Jb)));
    // Ja·ωa + Jb·ωb is kept. (Polynomial in t: exact at any accuracy.) Locked at t*,
    // the two shafts then run on together at the common speed.
    Clutch r;
    const double s0 = r.wa0 - r.wb0, k = 1 / r.Ja + 1 / r.Jb, ts = r.slipStop();
    const double L = r.Ja * r.wa0 + r.Jb * r.wb0, wc = L / (r.Ja + r.Jb);
    Simulation sim(r.plant.getSystem(), solverAt(1e-6, ts / 20));
    double err = 0, momentum = 0;
    sim.run(r.s, ts, [&](const State& st) {
        const double t = st.getTime();
        err = std::max(err, std::abs(r.friction->getSlip(st) - (s0 - r.alpha * t * t * k / 2)));
        momentum = std::max(momentum, std::abs(r.Ja * r.a.getOneU(st, 0) + r.Jb * r.b.getOneU(st, 0) - L));
    });
    EXPECT_LT(err, 1e-10 * s0);
    EXPECT_LT(momentum, 1e-12 * L);
    EXPECT_NEAR(r.a.getOneU(r.s, 0), wc, 1e-10 * wc);
    r.setMode(ClutchMode::Locked);
    Simulation after(r.plant.getSystem(), solverAt(1e-6, 0.01));
    after.run(r.s, ts + 0.1, [](const State&) {});
    EXPECT_NEAR(r.a.getOneU(r.s, 0), wc, 1e-10 * wc);
    EXPECT_NEAR(r.b.getOneU(r.s, 0), wc, 1e-10 * wc);
}

TEST(ClutchFriction, EnergyAccountBooksTheRelativeKineticEnergyAsSlipLoss) {
    // To t* the slip loss is the relative kinetic energy ½·Jr·s0², Jr = JaJb/(Ja + Jb);
    // unbooked, it is the residual. Past t* in SlipForward (no reversal event) Tc·slip < 0.
    for (bool book : {true, false}) {
        Clutch r(nullptr, book);
        const double s0 = r.wa0 - r.wb0, Jr = r.Ja * r.Jb / (r.Ja + r.Jb), loss = 0.5 * Jr * s0 * s0;
        const AccountRun a = runAccount(r.plant, r.s, r.slipStop(), solverAt(1e-8, r.slipStop() / 20));
        if (book) {
            EXPECT_NEAR(a.e1.clutchLoss, loss, 1e-9 * loss);
            EXPECT_LT(a.relativeResidual(), 1e-10);
            Simulation past(r.plant.getSystem(), solverAt(1e-8, 0.01));
            past.run(r.s, r.slipStop() + 0.01, [](const State&) {});
            EXPECT_LT(r.friction->getSlipTorque(r.s) * r.friction->getSlip(r.s), 0.0);
        } else {
            EXPECT_NEAR(a.e1.residual(a.e0), loss, 1e-9 * loss);
        }
    }
}
