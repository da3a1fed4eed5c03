// ChamberPressureForces (forces/ChamberPressureForces.h): the gearbox
// actuator's chamber pressures on its piston and tappets (paper eq. 9:
// Fp = Ap·(p1i − p2i), F1 = At·p1 − Ati·p1i, F2 = Ati·p2i − At·p2) — each
// chamber alone pushing its own walls by their areas and directions, the
// left/right mirror, the power Σ F·v; three free bodies driven by prescribed
// pressures against their closed forms; and the energy account closing with
// that power booked as an input.
#include "forces/ChamberPressureForces.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** Piston and tappets as free sliders; the pressures p1, p2, p1i, p2i are read
from `p` (held values) unless `timed` replaces them by functions of time. */
struct Actuator {
    const double mp = 0.5, m1 = 0.1, m2 = 0.15;
    const ChamberPressureForcesParams a;  // paper Table V areas
    std::array<double, 4> p{};            // p1, p2, p1i, p2i [Pa]
    Plant plant;
    MobilizedBody::Slider piston, tappet1, tappet2;
    const ChamberPressureForces* forces;
    State s;
    explicit Actuator(ChamberPressureInputs timed = {}, double booked = 1.0)
        : piston(addSlider(plant, mp)),
          tappet1(addSlider(plant, m1)),
          tappet2(addSlider(plant, m2)),
          forces(adopt(plant, new ChamberPressureForces(timed.p1 ? timed : held(), piston, tappet1, tappet2, a))) {
        const ChamberPressureForces* f = forces;
        plant.addPower(EnergyChannel::Input, [f, booked](const State& st) { return booked * f->getPower(st); });
        s = plant.finalize();
        set({0.1, -0.2, 0.3});
    }
    ChamberPressureInputs held() {
        auto at = [this](int j) { return [this, j](const State&) { return p[j]; }; };
        return {at(0), at(1), at(2), at(3)};
    }
    void set(const std::array<double, 3>& v) {
        setState(plant, s, {piston, tappet1, tappet2}, {0.0, -5e-3, 5e-3}, {v[0], v[1], v[2]});
    }
    std::array<double, 3> applied() const {
        return {appliedForce(plant, *forces, s, piston), appliedForce(plant, *forces, s, tappet1),
                appliedForce(plant, *forces, s, tappet2)};
    }
};

}  // namespace

TEST(ChamberPressureForces, EachChamberPushesItsOwnWallsByTheirAreas) {
    // 1 MPa in one chamber at a time: the outer chambers push their tappet inward
    // (p1: +At on tappet 1; p2: −At on tappet 2); an inner chamber pushes the
    // piston away (+Ap for 1i, −Ap for 2i) and its tappet back (−Ati, +Ati).
    Actuator r;
    const double P = 1e6, Ap = r.a.Ap, At = r.a.At, Ati = r.a.Ati;
    const std::array<std::array<double, 3>, 4> expected{
        {{0.0, At * P, 0.0}, {0.0, 0.0, -At * P}, {Ap * P, -Ati * P, 0.0}, {-Ap * P, 0.0, Ati * P}}};
    for (int j = 0; j < 4; ++j) {
        r.p = {};
        r.p[j] = P;
        const auto F = r.applied();
        for (int b = 0; b < 3; ++b) EXPECT_DOUBLE_EQ(F[b], expected[j][b]) << "chamber " << j << " body " << b;
    }
    // All four at once: superposition, and the getters are what is applied.
    r.p = {3e6, 0.5e6, 2e6, 1e6};
    const auto F = r.applied();
    EXPECT_DOUBLE_EQ(F[0], Ap * (2e6 - 1e6));
    EXPECT_DOUBLE_EQ(F[1], At * 3e6 - Ati * 2e6);
    EXPECT_DOUBLE_EQ(F[2], Ati * 1e6 - At * 0.5e6);
    EXPECT_EQ(F[0], r.forces->getPistonForce(r.s));
    EXPECT_EQ(F[1], r.forces->getTappet1Force(r.s));
    EXPECT_EQ(F[2], r.forces->getTappet2Force(r.s));
    // Mirror: swapping left and right chambers mirrors the forces.
    r.p = {0.5e6, 3e6, 1e6, 2e6};
    const auto M = r.applied();
    EXPECT_DOUBLE_EQ(M[0], -F[0]);
    EXPECT_DOUBLE_EQ(M[1], -F[2]);
    EXPECT_DOUBLE_EQ(M[2], -F[1]);
}

TEST(ChamberPressureForces, PowerIsForceTimesSpeedSummedAndThereIsNoPotential) {
    Actuator r;
    r.p = {3e6, 0.5e6, 2e6, 1e6};
    r.set({0.1, -0.2, 0.3});
    const auto F = r.applied();
    EXPECT_DOUBLE_EQ(r.forces->getPower(r.s), F[0] * 0.1 + F[1] * -0.2 + F[2] * 0.3);
    EXPECT_EQ(r.forces->calcPotentialEnergy(r.s), 0.0);
}

namespace {
const double P0 = 1e5, W = 2 * M_PI * 25;
ChamberPressureInputs timed() {
    return {[](const State&) { return 0.4 * P0; },                          // p1
            [](const State& s) { return P0 * std::cos(W * s.getTime()); },  // p2
            [](const State& s) { return P0 * std::sin(W * s.getTime()); },  // p1i
            [](const State&) { return 0.0; }};                              // p2i
}
}  // namespace

TEST(ChamberPressureForces, PrescribedPressuresDriveTheThreeBodiesByTheirClosedForms) {
    // From rest over two periods: xp = Ap·P0·(t − sin Ωt/Ω)/(mp·Ω), x1 = x10 +
    // At·0.4·P0·t²/(2m1) − Ati·P0·(t − sin Ωt/Ω)/(m1·Ω), x2 = x20 + At·P0·(cos Ωt − 1)/(m2·Ω²);
    // the error in metres (the bodies travel 0.01 … 0.6 m).
    expectConverges(
        [](double acc) {
            Actuator r(timed());
            r.set({0.0, 0.0, 0.0});
            const double Ap = r.a.Ap, At = r.a.At, Ati = r.a.Ati, x10 = -5e-3, x20 = 5e-3;
            Simulation sim(r.plant.getSystem(), solverAt(acc, 4e-3));
            double err = 0;
            sim.run(r.s, 0.08, [&](const State& st) {
                const double t = st.getTime(), ramp = t - std::sin(W * t) / W;
                const double xp = Ap * P0 * ramp / (r.mp * W);
                const double x1 = x10 + At * 0.4 * P0 * t * t / (2 * r.m1) - Ati * P0 * ramp / (r.m1 * W);
                const double x2 = x20 + At * P0 * (std::cos(W * t) - 1) / (r.m2 * W * W);
                err = std::max({err, std::abs(r.piston.getOneQ(st, 0) - xp), std::abs(r.tappet1.getOneQ(st, 0) - x1),
                                std::abs(r.tappet2.getOneQ(st, 0) - x2)});
            });
            return err;
        },
        1e-9);
}

TEST(ChamberPressureForces, EnergyAccountClosesWithThePressurePowerAsInput) {
    // ∫Σ F·v dt = ΔKE of the three bodies; unbooked, ΔKE is the residual.
    for (double booked : {1.0, 0.0}) {
        Actuator r(timed(), booked);
        const AccountRun a = runAccount(r.plant, r.s, 0.08, solverAt(1e-9, 4e-3));
        const double dKE = a.e1.kinetic - a.e0.kinetic;
        EXPECT_GT(dKE, 1.0);
        if (booked == 1.0)
            EXPECT_LT(a.relativeResidual(), 1e-8);
        else
            EXPECT_NEAR(a.e1.residual(a.e0), -dKE, 1e-8 * dKE);
    }
}
