// ShaftSpringDamper (forces/ShaftSpringDamper.h): T = k·θ + c·(ωa − ωb) of
// paper eq. 2 acting −T on a and +T on b; its potential against the applied
// forces of both shafts (with and without free play); the damped twist of two
// inertias against its closed form with the angular momentum kept; the C¹
// rounding of the dead zone; an undamped rattle through the play that
// rebounds elastically, and the energy account over a damped one.
// (The free-decay period and log decrement and the dead-zone torque values are
// checked in tests/unit/model/test_shaft_network.cpp and test_effects_physics.cpp.)
#include "forces/ShaftSpringDamper.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** Shafts a and b (inertias Ja, Jb) joined by the element; `booked` scales the
damper loss the plant's account is told about. */
struct TwoShafts {
    Plant plant;
    MobilizedBody::Pin a, b;
    const ShaftSpringDamper* shaft;
    State s;
    TwoShafts(double Ja, double Jb, const ShaftSpringDamperParams& p, double booked = 1.0)
        : a(addPin(plant, Ja)), b(addPin(plant, Jb)), shaft(adopt(plant, new ShaftSpringDamper(a, b, p))) {
        const ShaftSpringDamper* sh = shaft;
        plant.addPower(EnergyChannel::Damping,
                       [sh, booked](const State& st) { return booked * sh->getDissipatedPower(st); });
        s = plant.finalize();
    }
    void set(double qa, double qb, double wa, double wb) { setState(plant, s, {a, b}, {qa, qb}, {wa, wb}); }
};

}  // namespace

TEST(ShaftSpringDamper, TorqueIsEq2AndActsMinusOnAPlusOnB) {
    // a ahead of b (θ > 0) and faster: T > 0 brakes a and drives b; action = reaction.
    const double k = 1000, c = 0.8;
    TwoShafts r(0.1, 0.3, {k, c});
    r.set(0.03, 0.01, 5.0, 2.0);
    const double T = k * 0.02 + c * 3.0;
    EXPECT_DOUBLE_EQ(r.shaft->getTwist(r.s), 0.02);
    EXPECT_DOUBLE_EQ(r.shaft->getRelativeSpeed(r.s), 3.0);
    EXPECT_DOUBLE_EQ(r.shaft->getTorque(r.s), T);
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.shaft, r.s, r.a), -T);
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.shaft, r.s, r.b), T);
    r.set(-0.01, 0.0, 0.0, 1.0);  // b ahead: the shaft pulls a forward
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.shaft, r.s, r.a), k * 0.01 + c * 1.0);
}

TEST(ShaftSpringDamper, PotentialGivesTheSpringForcesAndTheDamperDissipates) {
    // For both shafts Q = −∂V/∂q − (damper part), the damper part being c·d′·Δω
    // (d′ = 1 without play), and the dissipated power is that part times Δω ≥ 0.
    const double k = 16000, c = 90, lash = 0.04, a = lash / 2, d = 0.05 * a;
    for (double play : {0.0, lash}) {
        TwoShafts r(1.0, 1.0, {k, c, play});
        for (double th : {-a - 3 * d, -a + 0.5 * d, 0.3 * a, a - 0.2 * d, a + 0.7 * d, a + 4 * d}) {
            for (double dw : {0.0, -2.0, 3.0}) {
                r.set(0.2 + th, 0.2, 1.0 + dw, 1.0);
                const double h = 1e-4 * d;
                const double Qa = appliedForce(r.plant, *r.shaft, r.s, r.a);
                const double Qb = appliedForce(r.plant, *r.shaft, r.s, r.b);
                const double dampA = -Qa - potentialSlope(r.plant, *r.shaft, r.s, r.a, h);
                const double dampB = Qb + potentialSlope(r.plant, *r.shaft, r.s, r.b, h);
                EXPECT_NEAR(dampA, dampB, 1e-7 * k * d) << "play " << play << " θ " << th;
                EXPECT_NEAR(r.shaft->getDissipatedPower(r.s), dampA * dw, 1e-6 * k * d * std::abs(dw));
                EXPECT_GE(r.shaft->getDissipatedPower(r.s), 0.0);
                if (dw == 0) EXPECT_NEAR(dampA, 0.0, 1e-6 * k * d);
            }
        }
    }
}

TEST(ShaftSpringDamper, DampedTwistFollowsItsClosedFormAndKeepsTheMomentum) {
    // Jr·θ̈ + c·θ̇ + k·θ = 0 with Jr = JaJb/(Ja + Jb): θ = e^(−ζωn·t)(θ0 cos ωd·t +
    // (θ̇0 + ζωn·θ0)/ωd·sin ωd·t); Ja·ωa + Jb·ωb stays constant (the torque is internal).
    const double Ja = 0.1, Jb = 0.3, k = 1000, c = 0.8, th0 = 0.01, dw0 = 2.0;
    const double Jr = Ja * Jb / (Ja + Jb), wn = std::sqrt(k / Jr), zeta = c / (2 * std::sqrt(k * Jr));
    const double wd = wn * std::sqrt(1 - zeta * zeta), L0 = Ja * dw0;
    expectConverges(
        [&](double acc) {
            TwoShafts r(Ja, Jb, {k, c});
            r.set(th0, 0.0, dw0, 0.0);
            Simulation sim(r.plant.getSystem(), solverAt(acc, 0.01));
            double err = 0, momentum = 0;
            sim.run(r.s, 0.5, [&](const State& st) {
                const double t = st.getTime();
                const double th = std::exp(-zeta * wn * t) *
                                  (th0 * std::cos(wd * t) + (dw0 + zeta * wn * th0) / wd * std::sin(wd * t));
                err = std::max(err, std::abs(r.shaft->getTwist(st) - th) / th0);
                momentum = std::max(momentum, std::abs(Ja * r.a.getOneU(st, 0) + Jb * r.b.getOneU(st, 0) - L0));
            });
            EXPECT_LT(momentum, 1e-12 * L0);
            return err;
        },
        1e-5);
}

TEST(ShaftSpringDamper, DeadZoneRoundingIsC1AtBothEdges) {
    // The spring torque k·d(θ) and its slope k·d′(θ) are continuous at |θ| = a ± δ:
    // one-sided slopes just inside and outside each edge agree.
    const double k = 16000, lash = 0.04, a = lash / 2, d = 0.05 * a, e = 1e-4 * d;
    TwoShafts r(1.0, 1.0, {k, 0.0, lash});
    auto T = [&](double th) {
        r.set(th, 0.0, 0.0, 0.0);
        return r.shaft->getTorque(r.s);
    };
    for (double edge : {a - d, a + d, -a - d, -a + d}) {
        const double left = (T(edge - e) - T(edge - 2 * e)) / e, right = (T(edge + 2 * e) - T(edge + e)) / e;
        EXPECT_NEAR(left, right, 1e-3 * k) << "edge " << edge;
        EXPECT_NEAR(T(edge - 1e-12), T(edge + 1e-12), 1e-6 * k * d) << "edge " << edge;
    }
    EXPECT_NEAR((T(a + 2 * d) - T(a + 1.5 * d)) / (0.5 * d), k, 1e-6 * k);  // full contact: slope k
}

TEST(ShaftSpringDamper, UndampedRattleThroughThePlayReboundsElastically) {
    // From the centre of the play at Δω0 = 1 rad/s the shafts fly free (no torque:
    // θ = Δω0·t exactly) until θ = a − δ at t = (a − δ)/Δω0, then the spring turns
    // the relative motion back: it leaves the flank with Δω = −Δω0 and crosses the play.
    const double k = 16000, lash = 0.04, a = lash / 2, d = 0.05 * a, dw0 = 1.0;
    TwoShafts r(1.0, 1.0, {k, 0.0, lash});
    r.set(0.0, 0.0, dw0, 0.0);
    const double dt = 1e-4, tTouch = (a - d) / dw0;
    Simulation sim(r.plant.getSystem(), solverAt(1e-10, dt));
    double firstTouch = -1, flightErr = 0, returnSpeed = 0;
    sim.run(r.s, 0.06, [&](const State& st) {
        const double th = r.shaft->getTwist(st), dw = r.shaft->getRelativeSpeed(st);
        if (firstTouch < 0 && th > a - d) firstTouch = st.getTime();
        if (firstTouch < 0) flightErr = std::max({flightErr, std::abs(dw - dw0), std::abs(th - dw0 * st.getTime())});
        if (firstTouch > 0 && std::abs(th) < a - d) returnSpeed = dw;
    });
    EXPECT_LT(flightErr, 1e-12);
    EXPECT_GE(firstTouch, tTouch - 1e-12);
    EXPECT_LE(firstTouch, tTouch + dt + 1e-12);
    EXPECT_NEAR(returnSpeed, -dw0, 1e-8);
}

TEST(ShaftSpringDamper, EnergyAccountClosesOverADampedRattle) {
    // With c > 0 the damper works only on the flanks; the account books c·d′·Δω²
    // and closes; leaving it out leaves the whole damper loss as the residual.
    const double k = 16000, c = 20, lash = 0.04;
    for (double booked : {1.0, 0.0}) {
        TwoShafts r(1.0, 1.0, {k, c, lash}, booked);
        r.set(0.0, 0.0, 1.0, 0.0);
        const AccountRun run = runAccount(r.plant, r.s, 0.2, solverAt(1e-10, 1e-3));
        const double lost = run.e0.stored() - run.e1.stored();
        EXPECT_GT(lost, 0.05 * run.e0.kinetic);
        if (booked == 1.0)
            EXPECT_LT(std::abs(run.e1.residual(run.e0)), 1e-8 * lost);
        else
            EXPECT_NEAR(run.e1.residual(run.e0), lost, 1e-8 * lost);
    }
}
