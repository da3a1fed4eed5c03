// CompliantStop (forces/CompliantStop.h): F = max(0, k·δ + c·δ̇), δ = −g, along
// a linear gap — the law with its clip and its generalized forces coef_i·F on
// one- and two-body gaps; ½·k·δ² against the forces and the damper's power
// (≥ 0, also where the clip acts); an undamped impact lasting π/ω and
// rebounding at the impact speed, against the piecewise closed form under
// tightening accuracy; and a damped impact whose loss the account books.
#include "forces/CompliantStop.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** A body of mass m approaching a stop at x = 0 (gap g = x) at speed v0 from x0,
and a second slider b with the two-body gap xa − xb (only for the law). */
struct Impact {
    const double m = 1.0, v0 = 0.1, x0 = 1e-3;
    Plant plant{1e-3};  // energies of mJ: the account's integrals are weighted at that scale
    MobilizedBody::Slider a, b;
    const CompliantStop *stop, *pair;
    State s;
    Impact(const CompliantStopParams& p, bool book = true)
        : a(addSlider(plant, m)),
          b(addSlider(plant, 2.0)),
          stop(adopt(plant, new CompliantStop({a}, {1.0}, 0.0, p))),
          pair(adopt(plant, new CompliantStop({a, b}, {2.0, -2.0}, 5.0, p))) {
        const CompliantStop* f = stop;
        if (book) plant.addPower(EnergyChannel::Damping, [f](const State& st) { return f->getDissipatedPower(st); });
        s = plant.finalize();
        set(x0, -v0, -10.0, 0.0);  // b far behind: the pair's gap 2·(xa − xb) + 5 stays open
    }
    void set(double xa, double va, double xb, double vb) { setState(plant, s, {a, b}, {xa, xb}, {va, vb}); }
};

}  // namespace

TEST(CompliantStop, ForceIsClippedKelvinVoigtAndActsAlongTheGap) {
    const double k = 1e4, c = 50;
    Impact r({k, c});
    r.set(1e-4, -1.0, -10.0, 0.0);  // open: nothing, whatever the speed
    EXPECT_EQ(r.stop->getForce(r.s), 0.0);
    EXPECT_EQ(appliedForce(r.plant, *r.stop, r.s, r.a), 0.0);
    r.set(-1e-3, -0.2, -10.0, 0.0);  // penetrating and closing: k·δ + c·δ̇, pushing +g
    EXPECT_DOUBLE_EQ(r.stop->getForce(r.s), k * 1e-3 + c * 0.2);
    EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.stop, r.s, r.a), k * 1e-3 + c * 0.2);
    r.set(-1e-3, 0.1, -10.0, 0.0);  // separating slowly: the damper relieves the spring
    EXPECT_DOUBLE_EQ(r.stop->getForce(r.s), k * 1e-3 - c * 0.1);
    r.set(-1e-3, 0.3, -10.0, 0.0);  // separating fast: clipped, the stop never pulls
    EXPECT_EQ(r.stop->getForce(r.s), 0.0);
    // Two bodies, g = 2·xa − 2·xb + 5 = −0.01 closing at 0.4: +2F on a, −2F on b.
    r.set(0.0, 0.0, 2.505, 0.2);
    const double F = k * 0.01 + c * 0.4;
    EXPECT_NEAR(r.pair->getGap(r.s), -0.01, 1e-14);
    EXPECT_NEAR(r.pair->getForce(r.s), F, 1e-12 * F);
    EXPECT_NEAR(appliedForce(r.plant, *r.pair, r.s, r.a), 2 * F, 1e-12 * F);
    EXPECT_NEAR(appliedForce(r.plant, *r.pair, r.s, r.b), -2 * F, 1e-12 * F);
    // Touch-down: undamped the force starts from zero; damped it jumps to c·δ̇.
    r.set(-1e-12, -0.2, -10.0, 0.0);
    EXPECT_NEAR(r.stop->getForce(r.s), c * 0.2, 1e-6);
    Impact u({k, 0.0});
    u.set(-1e-12, -0.2, -10.0, 0.0);
    EXPECT_NEAR(u.stop->getForce(u.s), 0.0, 1e-7);
}

TEST(CompliantStop, PotentialGivesTheSpringForcesAndTheDamperPowerIsNonNegative) {
    // c = 0: Q_i = −∂(½kδ²)/∂q_i on both bodies of the pair; open: V = 0.
    // c > 0: getDissipatedPower = F·δ̇ − k·δ·δ̇ (c·δ̇² unclipped), ≥ 0 also where clipped.
    const double k = 1e4;
    Impact r({k, 0.0});
    for (double xb : {2.503, 2.51, 2.4}) {
        r.set(0.0, 0.0, xb, 0.0);
        for (const MobilizedBody& body : {MobilizedBody(r.a), MobilizedBody(r.b)})
            EXPECT_NEAR(potentialSlope(r.plant, *r.pair, r.s, body, 1e-8), -appliedForce(r.plant, *r.pair, r.s, body),
                        1e-6 * k * 0.02)
                << xb;
    }
    EXPECT_EQ(r.pair->calcPotentialEnergy(r.s), 0.0);  // xb = 2.4: open
    const double c = 50;
    Impact d({k, c});
    for (double g : {-2e-3, -1e-4, 1e-4})
        for (double gdot : {-0.5, -0.01, 0.0, 0.1, 0.3, 2.0}) {
            d.set(g, gdot, -10.0, 0.0);
            const double P = d.stop->getDissipatedPower(d.s), F = d.stop->getForce(d.s);
            EXPECT_GE(P, 0.0) << g << " " << gdot;
            EXPECT_NEAR(P, g < 0 ? F * -gdot - k * -g * -gdot : 0.0, 1e-12) << g << " " << gdot;
            if (g < 0 && F > 0) EXPECT_NEAR(P, c * gdot * gdot, 1e-12);
        }
}

TEST(CompliantStop, UndampedImpactLastsHalfAPeriodAndReboundsAtTheImpactSpeed) {
    // Free flight to t0 = x0/v0, then x = −(v0/ω)·sin ω(t − t0) for π/ω (ω = √(k/m)),
    // then flight back at +v0: the piecewise closed form, pointwise.
    const double k = 1e4;
    expectConverges(
        [k](double acc) {
            Impact r({k, 0.0});
            const double w = std::sqrt(k / r.m), t0 = r.x0 / r.v0, t1 = t0 + M_PI / w;
            auto x = [&](double t) {
                return t < t0 ? r.x0 - r.v0 * t : t < t1 ? -r.v0 / w * std::sin(w * (t - t0)) : r.v0 * (t - t1);
            };
            Simulation sim(r.plant.getSystem(), solverAt(acc, 2.5e-3));
            double err = 0;
            sim.run(r.s, 0.06,
                    [&](const State& st) { err = std::max(err, std::abs(r.a.getOneQ(st, 0) - x(st.getTime()))); });
            EXPECT_NEAR(r.a.getOneU(r.s, 0), r.v0, 100 * acc);
            return err / (r.v0 / w);
        },
        1e-5);
}

TEST(CompliantStop, DampedImpactLosesEnergyReleasesBeforeTheSurfaceAndTheAccountCloses) {
    // The clip releases the body while still penetrated (F = 0 at g < 0); its
    // rebound is slower; the account books the loss ½m(v0² − v1²), or misses it.
    for (bool book : {true, false}) {
        Impact r({1e4, 30.0}, book);
        bool released = false;
        const EnergyAccount e0 = r.plant.getEnergy(r.s);
        Simulation sim(r.plant.getSystem(), solverAt(1e-10, 1e-4));
        sim.run(r.s, 0.06, [&](const State& st) {
            released |= r.stop->getGap(st) < 0 && r.stop->getForce(st) == 0 && r.stop->getGapRate(st) > 0;
        });
        const EnergyAccount e1 = r.plant.getEnergy(r.s);
        const double v1 = r.a.getOneU(r.s, 0), lost = 0.5 * r.m * (r.v0 * r.v0 - v1 * v1);
        EXPECT_TRUE(released);
        EXPECT_GT(v1, 0.5 * r.v0);
        EXPECT_GT(lost, 0.05 * e0.kinetic);
        // The force's jump c·v0 at touch-down costs the integrator accuracy there:
        // the residual is ~1e-7 of the loss at accuracy 1e-10 (1e-8 at 1e-12).
        if (book) EXPECT_NEAR(e1.dampingLoss, lost, 1e-6 * lost);
        EXPECT_NEAR(e1.residual(e0), book ? 0.0 : lost, 1e-6 * lost);
    }
}
