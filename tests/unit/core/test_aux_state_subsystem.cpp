// The auxiliary-state subsystem on its own (no physics): Z blocks and their
// handles, the derivative slices, the error weights, the modes and their
// handles, and the misuse that must throw; plus the Plant's impulse-term handle.
#include "core/AuxStateSubsystem.h"
#include "core/Plant.h"
#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

using namespace amt;

namespace {

/** A bare system: matter (Simbody needs one) and the aux subsystem. */
struct Rig {
    MultibodySystem system;
    SimbodyMatterSubsystem matter{system};
    AuxStateSubsystem aux{system};

    State finalize() {
        State s = system.realizeTopology();
        system.realizeModel(s);
        aux.applyZWeights(s);
        return s;
    }
};

Vector values(std::initializer_list<double> v) {
    Vector out(int(v.size()));
    int i = 0;
    for (double x : v) out[i++] = x;
    return out;
}

std::vector<double> list(const Vector& v) {
    std::vector<double> out;
    for (int i = 0; i < v.size(); ++i) out.push_back(v[i]);
    return out;
}

enum class Phase { Low = -1, Mid = 0, High = 2 };

}  // namespace

TEST(AuxStateSubsystem, BlocksTakeConsecutiveRangesWithTheirNames) {
    Rig r;
    const auto none = [](const State&, VectorView zdot) { zdot = 0; };
    const ZBlock a = r.aux.addZBlock("a", values({1, 2}), values({1, 1}), none);
    const ZBlock p = r.aux.addZBlock("p", values({3}), values({1}), none);
    const ZBlock c = r.aux.addZBlock("c", values({4, 5, 6}), values({1, 1, 1}), none);
    EXPECT_TRUE(a.isValid() && p.isValid() && c.isValid());
    EXPECT_EQ(a.first(), 0);
    EXPECT_EQ(a.size(), 2);
    EXPECT_EQ(p.first(), 2);
    EXPECT_EQ(p.size(), 1);
    EXPECT_EQ(c.first(), 3);
    EXPECT_EQ(c.size(), 3);
    ASSERT_EQ(r.aux.getNumZ(), 6);
    const std::vector<std::string> names{"a[0]", "a[1]", "p", "c[0]", "c[1]", "c[2]"};
    for (int i = 0; i < 6; ++i) EXPECT_EQ(r.aux.getZName(i), names[i]);

    State s = r.finalize();
    EXPECT_EQ(list(r.aux.getZ(s)), (std::vector<double>{1, 2, 3, 4, 5, 6})) << "the initial values, block by block";
    EXPECT_EQ(c.get(s)[2], 6);
    p.upd(s)[0] = 30;
    c.upd(s)[0] = 40;
    EXPECT_EQ(list(r.aux.getZ(s)), (std::vector<double>{1, 2, 30, 40, 5, 6})) << "upd writes its own slice only";
    EXPECT_EQ(p.get(s).size(), 1);
}

TEST(AuxStateSubsystem, DerivativeWritesItsSliceOfZDot) {
    Rig r;
    const double k = 3;
    int sizeA = -1, sizeB = -1;
    r.aux.addZBlock("ramp", values({0, 10}), values({1, 1}), [&](const State&, VectorView zdot) {
        sizeA = zdot.size();
        zdot[0] = 1;
        zdot[1] = 2;
    });
    ZBlock decay;
    decay = r.aux.addZBlock("decay", values({2}), values({1}), [&](const State& s, VectorView zdot) {
        sizeB = zdot.size();
        zdot[0] = -k * decay.get(s)[0];
    });
    State s = r.finalize();
    r.system.realize(s, Stage::Acceleration);
    EXPECT_EQ(sizeA, 2);
    EXPECT_EQ(sizeB, 1);
    EXPECT_EQ(list(r.aux.getZDot(s)), (std::vector<double>{1, 2, -6}));
}

TEST(AuxStateSubsystem, DecayIntegratesToTheExponentialUnderTighteningAccuracy) {
    const double k = 3, z0 = 2, T = 1;
    double previous = 1;
    for (double accuracy : {1e-4, 1e-6, 1e-8}) {
        Rig r;
        r.aux.addZBlock("ramp", values({0}), values({1}), [](const State&, VectorView zdot) { zdot[0] = 1; });
        ZBlock z;
        z = r.aux.addZBlock("z", values({z0}), values({1}),
                            [&](const State& s, VectorView zdot) { zdot[0] = -k * z.get(s)[0]; });
        State s = r.finalize();
        RungeKuttaMersonIntegrator integ(r.system);
        integ.setAccuracy(accuracy);
        TimeStepper ts(r.system, integ);
        ts.initialize(s);
        ts.stepTo(T);
        const State& end = integ.getState();
        const double exact = z0 * std::exp(-k * T);
        // Scale 1: the error weight is 1, so the accuracy bounds the absolute
        // error per step; the global error stays within a few times it.
        const double err = std::abs(z.get(end)[0] - exact);
        std::printf("accuracy %.0e: z(1) = %.15g, exact %.15g, error %.3g\n", accuracy, z.get(end)[0], exact, err);
        EXPECT_LT(err, 10 * accuracy);
        EXPECT_LT(err, previous / 10) << "the error falls with the accuracy";
        EXPECT_NEAR(r.aux.getZ(end)[0], T, 1e-12) << "the other block integrates its own derivative";
        previous = err;
    }
}

TEST(AuxStateSubsystem, ApplyZWeightsGivesInverseScale) {
    Rig r;
    const auto none = [](const State&, VectorView zdot) { zdot = 0; };
    r.aux.addZBlock("x", values({0, 0}), values({1e-3, 0.1}), none);
    r.aux.addZBlock("p", values({0}), values({1e6}), none);
    const State s = r.finalize();
    const Vector& w = s.getZWeights(r.aux.getMySubsystemIndex());
    ASSERT_EQ(w.size(), 3);
    EXPECT_EQ(w[0], 1.0 / 1e-3);
    EXPECT_EQ(w[1], 1.0 / 0.1);
    EXPECT_EQ(w[2], 1.0 / 1e6);
}

TEST(AuxStateSubsystem, ModesDefaultSetAndInvalidateInstance) {
    Rig r;
    const Mode<Phase> phase = r.aux.addMode("phase", Phase::High);
    const Mode<bool> flag = r.aux.addMode("flag", true);
    const Mode<int> count = r.aux.addMode("count", 7);
    const ZBlock z = r.aux.addZBlock("z", values({5}), values({1}), [](const State&, VectorView zdot) { zdot = 0; });
    EXPECT_EQ(phase.index(), 0);
    EXPECT_EQ(flag.index(), 1);
    EXPECT_EQ(count.index(), 2);
    ASSERT_EQ(r.aux.getNumModes(), 3);
    EXPECT_EQ(r.aux.getModeName(0), "phase");
    EXPECT_EQ(r.aux.getModeName(2), "count");

    State s = r.finalize();
    EXPECT_EQ(phase.get(s), Phase::High);
    EXPECT_TRUE(flag.get(s));
    EXPECT_EQ(count.get(s), 7);

    const State before = s;
    r.system.realize(s, Stage::Acceleration);
    phase.set(s, Phase::Low);
    EXPECT_TRUE(s.getSystemStage() < Stage::Instance) << "a mode change invalidates Instance stage";
    flag.set(s, false);
    count.set(s, -3);
    EXPECT_EQ(phase.get(s), Phase::Low);
    EXPECT_EQ(r.aux.getModeValue(s, 0), -1) << "stored as the enum's int value";
    EXPECT_FALSE(flag.get(s));
    EXPECT_EQ(r.aux.getModeValue(s, 1), 0);
    EXPECT_EQ(count.get(s), -3);
    EXPECT_EQ(z.get(s)[0], 5) << "modes are not Z states";
    EXPECT_EQ(phase.get(before), Phase::High) << "a copy of the state keeps its own modes";
    r.aux.setModeValue(s, 0, int(Phase::Mid));
    EXPECT_EQ(phase.get(s), Phase::Mid);
}

TEST(AuxStateSubsystem, IsFoundAmongTheSystemsSubsystemsAndDowncast) {
    // The integration driver walks a System's subsystems for the modes of
    // its Jacobian pattern key (core/Simulation.cpp).
    Rig r;
    r.aux.addMode("phase", Phase::Mid);
    State s = r.finalize();
    int found = 0;
    for (SimTK::SubsystemIndex i(0); i < r.system.getNumSubsystems(); ++i) {
        const SimTK::Subsystem& sub = r.system.getSubsystem(i);
        if (!AuxStateSubsystem::isInstanceOf(sub)) continue;
        ++found;
        const AuxStateSubsystem& aux = AuxStateSubsystem::downcast(sub);
        EXPECT_EQ(aux.getNumModes(), 1);
        r.aux.setModeValue(s, 0, int(Phase::High));
        EXPECT_EQ(aux.getModeValue(s, 0), int(Phase::High)) << "the same subsystem as the handle";
    }
    EXPECT_EQ(found, 1);
    EXPECT_FALSE(AuxStateSubsystem::isInstanceOf(r.matter));
}

TEST(AuxStateSubsystem, MisuseThrows) {
    Rig r;
    const auto none = [](const State&, VectorView zdot) { zdot = 0; };
    EXPECT_THROW(r.aux.addZBlock("bad", values({1, 2}), values({1}), none), std::invalid_argument);
    EXPECT_THROW(r.aux.addZBlock("bad", values({1}), values({0}), none), std::invalid_argument);
    r.aux.addMode("only", 0);
    State s = r.finalize();
    EXPECT_THROW(r.aux.getModeValue(s, 1), std::out_of_range);
    EXPECT_THROW(r.aux.getModeValue(s, -1), std::out_of_range);
    EXPECT_THROW(r.aux.setModeValue(s, 1, 0), std::out_of_range);
    EXPECT_THROW(r.aux.getModeName(1), std::out_of_range);
    EXPECT_THROW(Mode<int>().get(s), std::logic_error) << "a default handle names no mode";
    EXPECT_THROW(Mode<int>().set(s, 1), std::logic_error);
    EXPECT_THROW(ZBlock().get(s), std::logic_error) << "a default handle names no block";
    EXPECT_THROW(ZBlock().upd(s), std::logic_error);
    EXPECT_FALSE(ZBlock().isValid());
    EXPECT_FALSE(Mode<bool>().isValid());
    EXPECT_THROW(r.aux.addZBlock("late", values({1}), values({1}), none), std::logic_error);
    EXPECT_THROW(r.aux.addMode("late", 0), std::logic_error);
    EXPECT_EQ(r.aux.getNumZ(), 0) << "nothing registered late";
    EXPECT_EQ(r.aux.getNumModes(), 1);
}

TEST(PlantImpulseTerm, BooksIntoItsOwnTermOnly) {
    Plant a, b;
    const ImpulseTerm ta = a.addImpulseTerm("impact");
    EXPECT_TRUE(ta.isValid());
    EXPECT_FALSE(ImpulseTerm().isValid());
    State sa = a.finalize();
    State sb = b.finalize();
    EXPECT_THROW(b.bookImpulseLoss(sb, ta, 1.0), std::logic_error) << "another plant's term";
    EXPECT_THROW(a.bookImpulseLoss(sa, ImpulseTerm(), 1.0), std::logic_error) << "a default handle";
    a.bookImpulseLoss(sa, ta, 2.5);
    a.bookImpulseLoss(sa, ta, 0.5);
    a.getImpulseLossSlot().upd(sa)[0] += 1.0;  // the unlabelled term
    const EnergyAccount e = a.getEnergy(sa);
    EXPECT_EQ(e.impulseLoss, 4.0);
    double impact = 0;
    for (const EnergyTerm& t : e.terms)
        if (t.label == "impact") impact = t.value;
    EXPECT_EQ(impact, 3.0);
    EXPECT_EQ(a.getImpulseLossSlot().size(), 1);
}
