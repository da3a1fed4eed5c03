// PistonPressure (forces/PistonPressure.h): the imposed Acp·pcp(t) of paper
// eq. 3 on one slider — its direction (+x for a positive gauge pressure, a
// pull under vacuum) and power at chosen times, a free piston driven by an
// oscillating pressure against its closed form under tightening accuracy, and
// the energy account closing with A·p·v booked as the input it is.
#include "forces/PistonPressure.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** A free piston of mass m under p(t) = p0·sin(Ω·t) on the area A (and a second,
unpressurised slider that must feel nothing); `booked` scales the input work. */
struct Piston {
    const double m = 0.5, A = 665e-6, p0 = 2e5, W = 2 * M_PI * 20;
    Plant plant;
    MobilizedBody::Slider piston, other;
    const PistonPressure* pressure;
    State s;
    explicit Piston(double booked = 1.0)
        : piston(addSlider(plant, m)),
          other(addSlider(plant, 1.0)),
          pressure(
              adopt(plant, new PistonPressure(
                               piston, [this](double t) { return p0 * std::sin(W * t); }, PistonPressureParams{A}))) {
        const PistonPressure* f = pressure;
        plant.addPower(EnergyChannel::Input, [f, booked](const State& st) { return booked * f->getPower(st); });
        s = plant.finalize();
        setState(plant, s, {piston, other}, {0.0, 0.0}, {0.0, 0.0});
    }
};

}  // namespace

TEST(PistonPressure, ForceIsAreaTimesPressureAlongPlusX) {
    // A·p(t) on the piston's +x (toward disengagement), negative under vacuum;
    // nothing on any other body; power A·p·v; no potential.
    Piston r;
    for (double t : {0.0125, 0.0375, 0.05}) {
        r.s.setTime(t);
        setState(r.plant, r.s, {r.piston, r.other}, {1e-3, 0.0}, {-0.2, 3.0});
        const double p = r.p0 * std::sin(r.W * t);
        EXPECT_EQ(r.pressure->getPressure(r.s), p);
        EXPECT_EQ(r.pressure->getForce(r.s), r.A * p);
        EXPECT_EQ(appliedForce(r.plant, *r.pressure, r.s, r.piston), r.A * p);
        EXPECT_EQ(appliedForce(r.plant, *r.pressure, r.s, r.other), 0.0);
        EXPECT_DOUBLE_EQ(r.pressure->getPower(r.s), r.A * p * -0.2);
        EXPECT_EQ(r.pressure->calcPotentialEnergy(r.s), 0.0);
    }
    r.s.setTime(0.0125);  // quarter period: full pressure pushes +x
    r.plant.getSystem().realize(r.s, Stage::Velocity);
    EXPECT_GT(r.pressure->getForce(r.s), 0.0);
    r.s.setTime(0.0375);  // three quarters: vacuum pulls −x
    r.plant.getSystem().realize(r.s, Stage::Velocity);
    EXPECT_LT(r.pressure->getForce(r.s), 0.0);
}

TEST(PistonPressure, OscillatingPressureDrivesTheFreePistonByItsClosedForm) {
    // m·ẍ = A·p0·sin Ω·t from rest: v = A·p0·(1 − cos Ω·t)/(m·Ω),
    // x = A·p0·(t − sin(Ω·t)/Ω)/(m·Ω); over five periods.
    expectConverges(
        [](double acc) {
            Piston r;
            const double V = r.A * r.p0 / (r.m * r.W);
            Simulation sim(r.plant.getSystem(), solverAt(acc, 0.005));
            double err = 0;
            sim.run(r.s, 0.25, [&](const State& st) {
                const double t = st.getTime();
                err = std::max({err, std::abs(r.piston.getOneU(st, 0) - V * (1 - std::cos(r.W * t))) / V,
                                std::abs(r.piston.getOneQ(st, 0) - V * (t - std::sin(r.W * t) / r.W)) / (V * 0.25),
                                std::abs(r.other.getOneU(st, 0))});
            });
            return err;
        },
        1e-8);
}

TEST(PistonPressure, EnergyAccountClosesWithThePressureWorkAsInput) {
    // At each odd half period the piston is at its top speed 2V = 2·A·p0/(m·Ω): the
    // pressure's work ∫A·p·v dt is then ½·m·(2V)², booked as boundary work, and the
    // account closes at every sample; booking half of it leaves the other half as residual.
    Piston r;
    const double V = r.A * r.p0 / (r.m * r.W), top = 2 * r.m * V * V, halfPeriod = M_PI / r.W;
    const EnergyAccount e0 = r.plant.getEnergy(r.s);
    Simulation sim(r.plant.getSystem(), solverAt(1e-9, halfPeriod));
    int tops = 0;
    double worst = 0;
    sim.run(r.s, 9 * halfPeriod, [&](const State& st) {
        const EnergyAccount e = r.plant.getEnergy(st);
        worst = std::max(worst, std::abs(e.residual(e0)) / top);
        if (std::lround(st.getTime() / halfPeriod) % 2 == 1) {
            EXPECT_NEAR(e.boundaryWork, top, 1e-7 * top) << "t " << st.getTime();
            ++tops;
        }
    });
    EXPECT_EQ(tops, 5);
    EXPECT_LT(worst, 1e-8);
    Piston half(0.5);
    const AccountRun a = runAccount(half.plant, half.s, halfPeriod, solverAt(1e-9, halfPeriod));
    EXPECT_NEAR(a.e1.residual(a.e0), -0.5 * top, 1e-7 * top);
}
