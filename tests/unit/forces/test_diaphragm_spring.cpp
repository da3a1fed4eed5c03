// DiaphragmSpring (forces/DiaphragmSpring.h): −fcb(xc1) on the piston and
// +cr(xc1)·fcb(xc1) on the plate (paper eq. 3) — the two forces at chosen
// states for the polynomial and a table; the piston side deriving from
// V(xc1) = ∫fcb while the plate side does not; a linear spring with a constant
// lever moving both bodies by their closed form; and the energy account that
// closes only with the plate side's power booked as an exchange.
// (springEnergy against springForce and the table's trapezoids are checked in
// tests/unit/model/test_clutch_actuator.cpp.)
#include "forces/DiaphragmSpring.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** Release-bearing piston (m1) and pressure plate (m2), both free, joined by the spring. */
struct Clutch {
    const double m1 = 0.3, m2 = 0.8;
    Plant plant;
    MobilizedBody::Slider piston, plate;
    const DiaphragmSpring* spring;
    State s;
    explicit Clutch(const DiaphragmSpringParams& p = {}, bool bookLever = true)
        : piston(addSlider(plant, m1)),
          plate(addSlider(plant, m2)),
          spring(adopt(plant, new DiaphragmSpring(piston, plate, p))) {
        const DiaphragmSpring* d = spring;
        if (bookLever) plant.addPower(EnergyChannel::Exchange, [d](const State& st) { return d->getLeverPower(st); });
        s = plant.finalize();
        set(0.0, 0.0, 0.0, 0.0);
    }
    void set(double x1, double x2, double v1, double v2) { setState(plant, s, {piston, plate}, {x1, x2}, {v1, v2}); }
};

double fcb(double x) { return 6.0e5 * x - 6.0e7 * x * x + 2.5e9 * x * x * x; }  // MODEL.md §3

}  // namespace

TEST(DiaphragmSpring, PistonGetsMinusFcbAndThePlateGetsLeverTimesFcb) {
    // Both forces depend on xc1 only (not on the plate's position); the plate
    // is lifted (+) and the piston pushed home (−) while fcb > 0.
    Clutch r;
    for (double x1 : {-1e-3, 0.0, 1e-3, 5e-3, 0.01})
        for (double x2 : {-1e-3, 2e-3}) {
            r.set(x1, x2, 0.1, -0.4);
            const double cr = 4.0 * (1 + 20 * x1);
            EXPECT_NEAR(appliedForce(r.plant, *r.spring, r.s, r.piston), -fcb(x1), 1e-9) << x1;
            EXPECT_NEAR(appliedForce(r.plant, *r.spring, r.s, r.plate), cr * fcb(x1), 1e-9) << x1;
            EXPECT_NEAR(r.spring->getLeverPower(r.s), cr * fcb(x1) * -0.4, 1e-9);
            if (x1 > 0) EXPECT_GT(r.spring->getPlateForce(r.s), 0.0);
        }
}

TEST(DiaphragmSpring, PistonSideDerivesFromThePotentialAndThePlateSideDoesNot) {
    // ∂V/∂xc1 = fcb = −Q_piston; ∂V/∂xc2 = 0 although Q_plate ≠ 0 — for the
    // polynomial and for a table (inside it and beyond its end, where it is held).
    DiaphragmSpringParams table;
    table.table = Table1D({0.0, 0.004, 0.012}, {0.0, 2000.0, 3000.0});
    for (const DiaphragmSpringParams& p : {DiaphragmSpringParams{}, table}) {
        Clutch r(p);
        for (double x1 : {1e-3, 3e-3, 7e-3, 0.0135}) {
            r.set(x1, 1e-3, 0.0, 0.0);
            const double h = 1e-7, Qp = appliedForce(r.plant, *r.spring, r.s, r.piston);
            EXPECT_NEAR(potentialSlope(r.plant, *r.spring, r.s, r.piston, h), -Qp, 1e-5 * std::abs(Qp)) << x1;
            EXPECT_EQ(potentialSlope(r.plant, *r.spring, r.s, r.plate, h), 0.0);
            EXPECT_GT(appliedForce(r.plant, *r.spring, r.s, r.plate), 0.0);
        }
    }
    Clutch t(table);
    t.set(0.0135, 0.0, 0.0, 0.0);
    EXPECT_EQ(t.spring->getPistonForce(t.s), -3000.0);  // held constant beyond the table
}

TEST(DiaphragmSpring, LinearSpringWithConstantLeverMovesBothBodiesByTheClosedForm) {
    // fcb = k·x, cr = cr0: m1·ẍ1 = −k·x1 gives x1 = A·cos ω·t (ω = √(k/m1)) and
    // m2·ẍ2 = cr0·k·x1 gives x2 = cr0·(m1/m2)·A·(1 − cos ω·t).
    DiaphragmSpringParams p;
    p.coeffs = {6.0e5};
    p.cr1 = 0;
    const double A = 2e-3;
    expectConverges(
        [&](double acc) {
            Clutch r(p);
            const double w = std::sqrt(6.0e5 / r.m1), B = p.cr0 * r.m1 / r.m2 * A;
            r.set(A, 0.0, 0.0, 0.0);
            Simulation sim(r.plant.getSystem(), solverAt(acc, 5e-4));
            double err = 0;
            sim.run(r.s, 0.03, [&](const State& st) {
                const double c = std::cos(w * st.getTime());
                err = std::max({err, std::abs(r.piston.getOneQ(st, 0) - A * c) / A,
                                std::abs(r.plate.getOneQ(st, 0) - B * (1 - c)) / B});
            });
            return err;
        },
        1e-6);
}

TEST(DiaphragmSpring, EnergyAccountClosesOnlyWithTheLeverPowerBookedAsExchange) {
    // From xc1 = 8 mm the piston oscillates in V while the lever pushes the plate
    // away: its kinetic energy comes from the exchange term cr·fcb·ẋc2, not from V.
    for (bool bookLever : {true, false}) {
        Clutch r({}, bookLever);
        r.set(8e-3, 0.0, 0.0, 0.0);
        const AccountRun a = runAccount(r.plant, r.s, 0.02, solverAt(1e-9, 5e-4));
        const double plateKE = 0.5 * r.m2 * std::pow(r.plate.getOneU(r.s, 0), 2);
        EXPECT_GT(plateKE, 1.0);
        if (bookLever) {
            EXPECT_NEAR(a.e1.exchangeWork, plateKE, 1e-7 * plateKE);
            EXPECT_LT(a.relativeResidual(), 1e-8);
        } else {
            EXPECT_NEAR(a.e1.residual(a.e0), -plateKE, 1e-7 * plateKE);
        }
    }
}
