// ViscousLoss (forces/ViscousLoss.h): the bearing loss −b·ω of paper eq. 1 —
// its sign and power at chosen speeds, the spin-down ω0·exp(−b·t/J) of a free
// shaft under tightening accuracy, and the energy account closing with the
// loss booked as damping (and not closing when part of it is left out).
#include "forces/ViscousLoss.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** One free shaft J spinning at ω0 against the loss b (time constant J/b = 4 s);
`booked` scales the loss the plant's account is told about. */
struct SpinDown {
    const double J = 0.2, b = 0.05, w0 = 100;
    Plant plant;
    MobilizedBody::Pin shaft;
    const ViscousLoss* loss;
    State s;
    explicit SpinDown(double booked = 1.0) : shaft(addPin(plant, J)), loss(adopt(plant, new ViscousLoss(shaft, b))) {
        const ViscousLoss* l = loss;
        plant.addPower(EnergyChannel::Damping,
                       [l, booked](const State& st) { return booked * l->getDissipatedPower(st); });
        s = plant.finalize();
        setState(plant, s, {shaft}, {0.0}, {w0});
    }
};

}  // namespace

TEST(ViscousLoss, TorqueOpposesTheSpinAndItsPowerIsBOmegaSquared) {
    // −b·ω on the shaft's own mobility in either direction; b·ω² = −T·ω ≥ 0; no potential.
    SpinDown r;
    for (double w : {-30.0, -1e-3, 0.0, 2.5, 400.0}) {
        setState(r.plant, r.s, {r.shaft}, {0.7}, {w});
        EXPECT_EQ(r.loss->getTorque(r.s), -r.b * w);
        EXPECT_EQ(appliedForce(r.plant, *r.loss, r.s, r.shaft), -r.b * w);
        EXPECT_DOUBLE_EQ(r.loss->getDissipatedPower(r.s), -r.loss->getTorque(r.s) * w);
        EXPECT_GE(r.loss->getDissipatedPower(r.s), 0.0);
        EXPECT_EQ(r.loss->calcPotentialEnergy(r.s), 0.0);
    }
}

TEST(ViscousLoss, FreeShaftSpinsDownExponentially) {
    // J·ω̇ = −b·ω: ω = ω0·exp(−b·t/J), θ = ω0·J/b·(1 − exp(−b·t/J)), over one time constant.
    expectConverges(
        [](double acc) {
            SpinDown r;
            const double thetaInf = r.w0 * r.J / r.b;
            Simulation sim(r.plant.getSystem(), solverAt(acc, 0.5));
            double err = 0;
            sim.run(r.s, r.J / r.b, [&](const State& st) {
                const double e = std::exp(-r.b * st.getTime() / r.J);
                err = std::max({err, std::abs(r.shaft.getOneU(st, 0) - r.w0 * e) / r.w0,
                                std::abs(r.shaft.getOneQ(st, 0) - thetaInf * (1 - e)) / thetaInf});
            });
            return err;
        },
        1e-8);
}

TEST(ViscousLoss, EnergyAccountClosesWithTheLossBookedAsDamping) {
    // The kinetic energy lost is ∫ b·ω² dt; booking 90 % of the loss leaves a
    // residual of 10 % of it (relative to the 90 % throughput: 1/9).
    for (double booked : {1.0, 0.9}) {
        SpinDown r(booked);
        const AccountRun a = runAccount(r.plant, r.s, 2.0, solverAt(1e-9, 0.01));
        const double lost = a.e0.kinetic - a.e1.kinetic;
        EXPECT_NEAR(lost, 0.5 * r.J * r.w0 * r.w0 * (1 - std::exp(-2 * r.b * 2.0 / r.J)), 1e-7 * lost);
        EXPECT_NEAR(a.e1.dampingLoss, booked * lost, 1e-7 * lost);
        if (booked == 1.0)
            EXPECT_LT(a.relativeResidual(), 1e-8);
        else
            EXPECT_NEAR(a.relativeResidual(), 1.0 / 9.0, 1e-6);
    }
}
