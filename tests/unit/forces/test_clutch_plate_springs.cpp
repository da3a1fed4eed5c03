// ClutchPlateSprings (forces/ClutchPlateSprings.h): −kc·xc2 − fc0 on the
// pressure plate (paper eq. 3) — the preload pushing it onto the disks at and
// beyond home and the lift stiffness, zero at xc2 = −fc0/kc; its potential
// ½·kc·x² + fc0·x against the force by central differences and as the plant's
// elastic store; a free plate oscillating about −fc0/kc at √(kc/m) with the
// mechanical energy kept, under tightening accuracy.
#include "forces/ClutchPlateSprings.h"
#include "support/ForceRig.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {

/** The pressure plate (mass m) on its springs (MODEL.md §3 values). */
struct Plate {
    const double m = 0.8;
    const ClutchPlateSpringsParams p{4.0e5, 8000};
    Plant plant;
    MobilizedBody::Slider plate;
    const ClutchPlateSprings* springs;
    State s;
    Plate() : plate(addSlider(plant, m)), springs(adopt(plant, new ClutchPlateSprings(plate, p))) {
        s = plant.finalize();
        setState(plant, s, {plate}, {0.0}, {0.0});
    }
};

}  // namespace

TEST(ClutchPlateSprings, PreloadAndLiftStiffnessPushThePlateOntoTheDisks) {
    // F = −kc·x − fc0 on the plate: −fc0 at home, stiffer the further it lifts,
    // zero at the springs' free length x = −fc0/kc; independent of the speed.
    Plate r;
    const double free = -r.p.fc0 / r.p.kc;
    for (double x : {free - 1e-3, free, -1e-3, 0.0, 1e-3, 2.5e-3}) {
        setState(r.plant, r.s, {r.plate}, {x}, {0.7});
        EXPECT_DOUBLE_EQ(r.springs->getForce(r.s), -r.p.kc * x - r.p.fc0) << x;
        EXPECT_DOUBLE_EQ(appliedForce(r.plant, *r.springs, r.s, r.plate), -r.p.kc * x - r.p.fc0) << x;
        if (x >= 0) EXPECT_LE(r.springs->getForce(r.s), -r.p.fc0);
    }
    setState(r.plant, r.s, {r.plate}, {free}, {0.0});
    EXPECT_NEAR(r.springs->getForce(r.s), 0.0, 1e-12 * r.p.fc0);
}

TEST(ClutchPlateSprings, PotentialSlopeIsMinusTheForceAndIsThePlantsElasticStore) {
    // ∂V/∂x = kc·x + fc0 = −F; V(0) = 0; Plant::getEnergy reports V as elastic.
    Plate r;
    for (double x : {-0.03, -0.02, -1e-3, 0.0, 1.7e-3}) {
        setState(r.plant, r.s, {r.plate}, {x}, {0.0});
        const double slope = potentialSlope(r.plant, *r.springs, r.s, r.plate, 1e-6);
        EXPECT_NEAR(slope, -r.springs->getForce(r.s), 1e-6 * r.p.fc0);
        EXPECT_DOUBLE_EQ(r.springs->calcPotentialEnergy(r.s), 0.5 * r.p.kc * x * x + r.p.fc0 * x);
        EXPECT_DOUBLE_EQ(r.plant.getEnergy(r.s).elastic, r.springs->calcPotentialEnergy(r.s));
    }
    setState(r.plant, r.s, {r.plate}, {0.0}, {0.0});
    EXPECT_EQ(r.springs->calcPotentialEnergy(r.s), 0.0);
}

TEST(ClutchPlateSprings, FreePlateOscillatesAboutTheFreeLengthAndKeepsItsEnergy) {
    // m·ẍ = −kc·x − fc0 from x0 = 1 mm at rest: x = xf + (x0 − xf)·cos ω·t with
    // xf = −fc0/kc, ω = √(kc/m); kinetic + elastic stays at its initial value.
    const double x0 = 1e-3;
    expectConverges(
        [x0](double acc) {
            Plate r;
            const double xf = -r.p.fc0 / r.p.kc, w = std::sqrt(r.p.kc / r.m), A = x0 - xf;
            setState(r.plant, r.s, {r.plate}, {x0}, {0.0});
            const double E0 = r.plant.getEnergy(r.s).stored(), scale = 0.5 * r.p.kc * A * A;
            Simulation sim(r.plant.getSystem(), solverAt(acc, 1e-3));
            double err = 0;
            sim.run(r.s, 0.05, [&](const State& st) {
                const double x = xf + A * std::cos(w * st.getTime());
                err = std::max({err, std::abs(r.plate.getOneQ(st, 0) - x) / A,
                                std::abs(r.plant.getEnergy(st).stored() - E0) / scale});
            });
            return err;
        },
        1e-5);
}
