// UnilateralContact (forces/UnilateralContact.h): a slider falling onto a stop
// under a constant force (impact speed √(2aL), Newton bounce sequence,
// capture, closed force = applied force, multiplier sign), a two-body contact
// (force m2/(m1+m2)·F), release at the analytic instant of a reversing force,
// capture under a force that pulls away (must not stick in tension),
// compliant → rigid as k grows, energy balance with impulse losses,
// simultaneous impacts that must not leave a contact open at a shut gap
// (the piston passing through its tappet), and a release at zero gap under
// zero force followed by a landing (touch hysteresis, armed at the apex);
// the bounce sequence on the CVODE driver too, and no event from an armed
// contact in flight.
#include "core/CvodeStepper.h"
#include "core/Simulation.h"
#include "core/WitnessEvent.h"
#include "forces/UnilateralContact.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

using namespace amt;

namespace {

/** Generalized force f(s) on one slider; its power is registered as input. */
class SliderForce : public Force::Custom::Implementation {
public:
    SliderForce(const MobilizedBody& b, std::function<double(const State&)> f) : b_(b), f_(std::move(f)) {}
    double value(const State& s) const { return f_(s); }
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mf) const override {
        b_.applyOneMobilityForce(s, 0, f_(s), mf);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

private:
    MobilizedBody b_;
    std::function<double(const State&)> f_;
};

MobilizedBody::Slider addSlider(Plant& p, double m) {
    Body::Rigid body(MassProperties(m, Vec3(0), Inertia(1e-3)));
    return MobilizedBody::Slider(p.updMatter().Ground(), Transform(), body, Transform());
}

void addForce(Plant& p, const MobilizedBody& b, std::function<double(const State&)> f) {
    auto* impl = new SliderForce(b, std::move(f));
    Force::Custom(p.updForces(), impl);
    MobilizedBody bb = b;
    p.addPower(EnergyChannel::Input, [impl, bb](const State& s) { return impl->value(s) * bb.getOneU(s, 0); });
}

SolverOptions opts(const std::string& integ = "rkmerson", double acc = 1e-9) {
    SolverOptions o;
    o.integrator = integ;
    o.accuracy = acc;
    o.maxStep = 1e-3;
    o.outputDt = 1e-3;
    return o;
}

/** A slider of mass m at height L above a stop at x = 0, pulled down by F. */
struct Drop {
    double m = 0.5, F = 10.0, L = 0.01;
    Plant plant;
    MobilizedBody::Slider body;
    std::unique_ptr<UnilateralContact> stop;
    State s;
    Drop(UnilateralContactSpec spec, double accuracy = 1e-9) : body(addSlider(plant, m)) {
        spec.localizationWindow = eventWindowFor(plant.getSystem(), 1e-12, accuracy);
        stop = std::make_unique<UnilateralContact>("stop", plant, std::vector<MobilizedBody>{body},
                                                   std::vector<double>{1.0}, 0.0, spec);
        const double F_ = F;
        addForce(plant, body, [F_](const State&) { return -F_; });
        s = plant.finalize();
        body.setOneQ(s, 0, L);
        body.setOneU(s, 0, 0);
        stop->initialize(s);
        plant.updAux().applyZWeights(s);
        plant.getSystem().realize(s, Stage::Acceleration);
    }
    double a() const { return F / m; }
};

}  // namespace

namespace {
/** The drop's bounce sequence (e = 0.5) under `integrator`: impact speeds and
times against the analytic ones, then capture and the closed force. The k-th
impact time within 1e-7 s + positionTol·Σ_{j≤k} 2/v_j: a position error δx
at an impact at speed v moves it by δx/v, and every later one with it. */
void checkBounceSequence(const std::string& integrator, double positionTol) {
    UnilateralContactSpec spec;
    spec.restitution = 0.5;
    spec.captureSpeed = 1e-3;
    Drop d(spec);
    const double a = d.a(), v0 = std::sqrt(2 * a * d.L), t0 = std::sqrt(2 * d.L / a);
    Simulation sim(d.plant.getSystem(), opts(integrator));
    double minGap = 1e9, closedForceErr = 0;
    sim.run(d.s, 0.5, [&](const State& st) {
        minGap = std::min(minGap, d.stop->getGap(st));
        if (d.stop->isClosed(st)) closedForceErr = std::max(closedForceErr, std::abs(d.stop->getForce(st) - d.F));
    });
    // Analytic bounce sequence: speeds v0·e^k, impact times t0 + Σ 2·v0·e^j / a.
    int expected = 0;
    double v = v0, t = t0;
    std::vector<double> times, bounds;
    double carried = 0;
    while (true) {
        ++expected;
        times.push_back(t);
        carried += 2 * positionTol / v;
        bounds.push_back(1e-7 + carried);
        if (v <= spec.captureSpeed) break;  // this impact captures
        v *= spec.restitution;
        t += 2 * v / a;
    }
    EXPECT_EQ(d.stop->getNumImpacts(), expected);
    EXPECT_NEAR(d.stop->getPeakImpactSpeed(), v0, 1e-7 * v0);
    EXPECT_TRUE(d.stop->isClosed(d.s));
    const auto& ev = d.plant.getEventLog().getEvents();
    ASSERT_EQ(int(ev.size()), expected);
    for (int k = 0; k < expected; ++k) {
        EXPECT_NEAR(ev[k].time, times[k], bounds[k]) << "impact " << k;
        EXPECT_EQ(ev[k].subsystem, "contact:stop");
        EXPECT_EQ(ev[k].to, k + 1 < expected ? "impact" : "closed");
    }
    EXPECT_GT(minGap, -1e-9);
    // Closed: the contact carries exactly the applied force, F ≥ 0 pushing +g.
    EXPECT_LT(closedForceErr, 1e-9 * d.F);
    d.plant.getSystem().realize(d.s, Stage::Acceleration);
    EXPECT_NEAR(d.stop->getForce(d.s), d.F, 1e-9 * d.F);
    // Multiplier sign: CoordinateCoupler force on q is −λ; the stop pushes +F.
    EXPECT_NEAR(d.stop->getConstraint().getMultipliersAsVector(d.s)[0], -d.F, 1e-9 * d.F);
    EXPECT_NEAR(d.body.getOneQ(d.s, 0), 0, 1e-12);
    EXPECT_NEAR(d.body.getOneU(d.s, 0), 0, 1e-10);
}
}  // namespace

// RK-Merson integrates the parabolic hops exactly: events to 1e-7 s.
TEST(UnilateralContact, ImpactSpeedBounceSequenceAndCapture) { checkBounceSequence("rkmerson", 0); }

// The same sequence on the project's CVODE driver: each hop leaves from g = 0
// disarmed, and its apex (the only one watched) must still cut the step so
// that the next impact is located. Its absolute position tolerance, accuracy ×
// 1 m = 1e-9 m, is 1 % of the last hops' heights (~1e-7 m).
TEST(UnilateralContact, CvodeLocatesTheBounceSequenceAtTheAnalyticTimes) { checkBounceSequence("cvode", 1e-9); }

TEST(UnilateralContact, ArmedContactInFlightRaisesNoEvent) {
    // A body oscillating on a spring about 0.5 m, ±0.1 m, above a stop at 0:
    // the contact is open and armed throughout, its touch witness g ≥ 0.4 m.
    // The turning points (ġ falling through 0) are no event of the contact's:
    // only a disarmed contact's apex is watched.
    Plant plant;
    auto b = addSlider(plant, 1.0);
    UnilateralContact c("stop", plant, {b}, {1.0}, 0.0, UnilateralContactSpec{});
    Force::MobilityLinearSpring(plant.updForces(), b, MobilizerUIndex(0), 400.0, 0.5);
    State s = plant.finalize();
    b.setOneQ(s, 0, 0.6);
    c.initialize(s);
    plant.updAux().applyZWeights(s);
    ASSERT_FALSE(c.isClosed(s));
    ASSERT_TRUE(c.isArmed(s));
    CvodeOptions o;
    o.accuracy = 1e-8;
    CvodeStepper stepper(plant.getSystem(), o);
    stepper.initialize(s);
    stepper.stepTo(1.0);  // three periods of 2π/20 s
    EXPECT_EQ(stepper.getStats().rootReturns, 0);
    EXPECT_NEAR(b.getOneQ(stepper.getState(), 0), 0.5 + 0.1 * std::cos(20.0), 1e-5);
    EXPECT_EQ(plant.getEventLog().count("contact:stop"), 0);
}

TEST(UnilateralContact, PlasticImpactCapturesAtFirstTouchAndEnergyBalances) {
    for (double e : {0.0, 0.3, 1.0}) {
        UnilateralContactSpec spec;
        spec.restitution = e;
        Drop d(spec);
        const EnergyAccount e0 = d.plant.getEnergy(d.s);
        Simulation sim(d.plant.getSystem(), opts());
        double worst = 0;
        sim.run(d.s, e == 1.0 ? 0.2 : 0.3, [&](const State& st) {
            const EnergyAccount en = d.plant.getEnergy(st);
            const double bal = (en.stored() - e0.stored()) - en.inputWork + en.dissipated();
            worst = std::max(worst, std::abs(bal));
        });
        const double scale = d.F * d.L;
        EXPECT_LT(worst, 1e-8 * scale) << "e = " << e;
        const EnergyAccount en = d.plant.getEnergy(d.s);
        if (e == 0.0) {
            EXPECT_EQ(d.stop->getNumImpacts(), 1);
            EXPECT_TRUE(d.stop->isClosed(d.s));
            // All of the fall's work F·L is lost in the plastic impact.
            EXPECT_NEAR(en.impulseLoss, d.F * d.L, 1e-8 * scale);
        } else if (e == 1.0) {
            // Elastic: no loss; the body returns to its height.
            EXPECT_NEAR(en.impulseLoss, 0, 1e-10 * scale);
            EXPECT_GT(d.stop->getNumImpacts(), 1);
        } else {
            EXPECT_GT(en.impulseLoss, 0.9 * d.F * d.L);
        }
    }
}

TEST(UnilateralContact, TwoBodyContactCarriesAnalyticForce) {
    // Body 1 pushed by F against body 2 (free): g = x2 − x1 ≥ 0, closed force
    // m2/(m1 + m2)·F while both accelerate at F/(m1 + m2).
    const double m1 = 0.3, m2 = 0.7, F = 5.0;
    Plant plant;
    auto b1 = addSlider(plant, m1), b2 = addSlider(plant, m2);
    UnilateralContact c("pair", plant, {b1, b2}, {-1.0, 1.0}, 0.0, UnilateralContactSpec{});
    addForce(plant, b1, [F](const State&) { return F; });
    State s = plant.finalize();
    b1.setOneQ(s, 0, 0);
    b2.setOneQ(s, 0, 0);
    c.initialize(s);
    plant.updAux().applyZWeights(s);
    ASSERT_TRUE(c.isClosed(s));
    plant.getSystem().realize(s, Stage::Acceleration);
    EXPECT_NEAR(c.getForce(s), m2 / (m1 + m2) * F, 1e-12);
    EXPECT_NEAR(c.calcClosedForce(s), m2 / (m1 + m2) * F, 1e-12);
    Simulation sim(plant.getSystem(), opts());
    double worst = 0;
    sim.run(s, 0.1, [&](const State& st) { worst = std::max(worst, std::abs(c.getForce(st) - m2 / (m1 + m2) * F)); });
    EXPECT_LT(worst, 1e-9);
    EXPECT_TRUE(c.isClosed(s));
    EXPECT_NEAR(b2.getOneQ(s, 0), 0.5 * F / (m1 + m2) * 0.01, 1e-9);
}

TEST(UnilateralContact, ReleaseWhenSinusoidalForceReverses) {
    // Resting on the stop under F(t) = −F0·cos(ωt): the contact force F0·cos(ωt)
    // reaches zero at t* = π/(2ω) and the body leaves.
    const double m = 0.2, F0 = 3.0, w = 2 * M_PI * 5;
    Plant plant;
    auto b = addSlider(plant, m);
    UnilateralContactSpec spec;
    spec.localizationWindow = eventWindowFor(plant.getSystem(), 1e-12, 1e-9);
    UnilateralContact c("stop", plant, {b}, {1.0}, 0.0, spec);
    addForce(plant, b, [F0, w](const State& s) { return -F0 * std::cos(w * s.getTime()); });
    State s = plant.finalize();
    b.setOneQ(s, 0, 0);
    c.initialize(s);
    plant.updAux().applyZWeights(s);
    ASSERT_TRUE(c.isClosed(s));
    Simulation sim(plant.getSystem(), opts());
    double fErr = 0;
    sim.run(s, 0.06, [&](const State& st) {
        if (c.isClosed(st)) fErr = std::max(fErr, std::abs(c.getForce(st) - F0 * std::cos(w * st.getTime())));
    });
    EXPECT_LT(fErr, 1e-9);
    const double tRel = plant.getEventLog().firstTime("contact:stop", "closed", "open");
    EXPECT_NEAR(tRel, M_PI / (2 * w), 1e-8);
    EXPECT_FALSE(c.isClosed(s));
    // After release: ẍ = −F0/m·cos(wt), x(t*) = ẋ(t*) = 0.
    EXPECT_GT(b.getOneQ(s, 0), 0);
    const double t = s.getTime(), ts = M_PI / (2 * w);
    const double xExact = F0 / (m * w * w) * (std::cos(w * t) - std::cos(w * ts) + w * std::sin(w * ts) * (t - ts));
    EXPECT_NEAR(b.getOneQ(s, 0), xExact, 1e-8);
}

TEST(UnilateralContact, SlowArrivalUnderPullingForceDoesNotStick) {
    // Coasting toward the stop against a force pushing it away, the body arrives
    // below the capture speed: the contact may close, but since the closed force
    // would be tensile (−F) it must open again and the body leave the stop.
    const double m = 0.5, F = 2.0, L = 1e-3;
    Plant plant;
    auto b = addSlider(plant, m);
    UnilateralContactSpec spec;
    spec.captureSpeed = 1e-2;
    spec.restitution = 0.2;
    UnilateralContact c("stop", plant, {b}, {1.0}, 0.0, spec);
    addForce(plant, b, [F](const State&) { return F; });
    State s = plant.finalize();
    const double vArr = 5e-3;  // arrival speed < capture speed
    b.setOneQ(s, 0, L);
    b.setOneU(s, 0, -std::sqrt(vArr * vArr + 2 * F / m * L));
    c.initialize(s);
    plant.updAux().applyZWeights(s);
    Simulation sim(plant.getSystem(), opts());
    double minForce = 0;
    sim.run(s, 0.1, [&](const State& st) { minForce = std::min(minForce, c.getForce(st)); });
    EXPECT_EQ(c.getNumImpacts(), 1);
    EXPECT_NEAR(c.getPeakImpactSpeed(), vArr, 1e-7);
    EXPECT_FALSE(c.isClosed(s));
    EXPECT_GE(minForce, 0);
    // Left the stop at once from rest: x = ½·a·(t − t_arrival)².
    const double a = F / m, v0 = std::sqrt(vArr * vArr + 2 * a * L), tArr = (v0 - vArr) / a;
    EXPECT_NEAR(b.getOneQ(s, 0), 0.5 * a * (0.1 - tArr) * (0.1 - tArr), 1e-7);
}

TEST(UnilateralContact, CompliantConvergesToRigidAsStiffnessGrows) {
    // A critically damped compliant stop (c = 2√(k m), ζ = 1) clipped at zero
    // force releases at ωt = 2 with ġ = e^(−2)·v: the same bounce sequence as a
    // rigid stop with e = e^(−2) as k → ∞. The trajectories converge like
    // 1/√k (contact duration ~ 1/ω); the resting penetration is F/k and the
    // resting force F.
    const double tEnd = 0.1;
    UnilateralContactSpec rigid;
    rigid.restitution = std::exp(-2.0);
    Drop r(rigid);
    std::vector<double> xr;
    Simulation(r.plant.getSystem(), opts()).run(r.s, tEnd, [&](const State& st) {
        xr.push_back(r.body.getOneQ(st, 0));
    });
    double prevErr = 1e9;
    for (double k : {1e6, 1e7, 1e8}) {
        UnilateralContactSpec spec;
        spec.law = UnilateralContactSpec::Law::Compliant;
        spec.compliant.stiffness = k;
        spec.compliant.damping = 2 * std::sqrt(k * 0.5);
        Drop d(spec, 1e-8);
        std::vector<double> xc;
        const EnergyAccount e0 = d.plant.getEnergy(d.s);
        double bal = 0;
        Simulation(d.plant.getSystem(), opts("rkmerson", 1e-8)).run(d.s, tEnd, [&](const State& st) {
            xc.push_back(d.body.getOneQ(st, 0));
            const EnergyAccount en = d.plant.getEnergy(st);
            bal = std::max(bal, std::abs((en.stored() - e0.stored()) - en.inputWork + en.dissipated()));
        });
        ASSERT_EQ(xc.size(), xr.size());
        double err = 0;
        for (std::size_t i = 0; i < xc.size(); ++i) err = std::max(err, std::abs(xc[i] - xr[i]));
        EXPECT_LT(err, prevErr / 2) << "k = " << k;
        EXPECT_NEAR(d.body.getOneQ(d.s, 0), -d.F / k, 1e-2 * d.F / k);
        d.plant.getSystem().realize(d.s, Stage::Acceleration);
        EXPECT_NEAR(d.stop->getForce(d.s), d.F, 1e-2 * d.F);
        EXPECT_GE(d.stop->getNumImpacts(), 2);  // hops lower than F/k stay in contact
        EXPECT_LT(bal, 1e-6 * d.F * d.L) << "k = " << k;
        prevErr = err;
        std::printf("compliant k = %.0e: max |x - x_rigid| = %.3e m, impacts %d\n", k, err, d.stop->getNumImpacts());
    }
    EXPECT_LT(prevErr, 3e-5);
}

TEST(UnilateralContact, SimultaneousImpactsLeaveNoContactOpenIntoPenetration) {
    // A piston P pushed by F reaches, at x = 0, a wall A and at the same
    // instant a tappet T resting on its own stop at x = 0 (MODEL.md §4.3: the
    // tappet-1 assembly reaching its internal stop as the piston meets tappet
    // 2). Resolved one after the other, the first impact turns P back; the
    // second contact then finds the bodies separating and must apply no
    // impulse (an inelastic one would pull them together and leave P at rest
    // at a zero gap, pressed in, where a witness g starting at 0 never sees
    // the penetration). P then hops and returns until captured, pressed onto
    // x = 0 with the contact forces summing to F.
    const double mP = 0.3, mT = 0.06, F = 10, FT = 2, L = 1e-3, v0 = 0.05;
    Plant plant;
    auto P = addSlider(plant, mP), T = addSlider(plant, mT);
    UnilateralContactSpec spec;
    spec.restitution = 0.5;
    spec.localizationWindow = eventWindowFor(plant.getSystem(), 1e-12, 1e-9);
    UnilateralContact wall("wall", plant, {P}, {-1.0}, 0.0, spec);          // g = −xP
    UnilateralContact pair("pair", plant, {T, P}, {1.0, -1.0}, 0.0, spec);  // g = xT − xP
    UnilateralContact stop("stop", plant, {T}, {1.0}, 0.0, spec);           // g = xT
    addForce(plant, P, [F](const State&) { return F; });
    addForce(plant, T, [FT](const State&) { return -FT; });
    State s = plant.finalize();
    P.setOneQ(s, 0, -L);
    P.setOneU(s, 0, v0);
    T.setOneQ(s, 0, 0);
    for (const UnilateralContact* c : {&wall, &pair, &stop}) c->initialize(s);
    plant.updAux().applyZWeights(s);
    ASSERT_TRUE(stop.isClosed(s));
    ASSERT_FALSE(wall.isClosed(s) || pair.isClosed(s));
    double minGap = 0, minForce = 0;
    Simulation(plant.getSystem(), opts()).run(s, 0.1, [&](const State& st) {
        for (const UnilateralContact* c : {&wall, &pair, &stop}) {
            minGap = std::min(minGap, c->getGap(st));
            minForce = std::min(minForce, c->getForce(st));
        }
    });
    const double vArrive = std::sqrt(v0 * v0 + 2 * F / mP * L);
    EXPECT_NEAR(std::max(wall.getPeakImpactSpeed(), pair.getPeakImpactSpeed()), vArrive, 1e-6 * vArrive);
    EXPECT_GE(minGap, -1e-9);
    EXPECT_GE(minForce, -1e-9);
    EXPECT_NEAR(P.getOneQ(s, 0), 0, 1e-9);
    EXPECT_NEAR(T.getOneQ(s, 0), 0, 1e-9);
    plant.getSystem().realize(s, Stage::Acceleration);
    EXPECT_NEAR(wall.getForce(s) + pair.getForce(s), F, 1e-6 * F);
    std::printf("simultaneous impacts: wall %d, pair %d, stop %d impacts; min gap %.2e m; events %d\n",
                wall.getNumImpacts(), pair.getNumImpacts(), stop.getNumImpacts(), minGap,
                int(plant.getEventLog().getEvents().size()));
}

TEST(UnilateralContact, ReleaseAtZeroGapUnderZeroForceThenLandingIsLocated) {
    // Resting on the stop under an applied force along +g that turns away
    // for δ only: f(t) = κ·(t − t1)·(t2 − t), t2 = t1 + δ, capped at −F0. The
    // contact releases at t1 with g = ġ = 0 and F = 0 (opened disarmed); the
    // body hops g(s) = (κ/m)·(δ·s³/6 − s⁴/12), s = t − t1, to 0.21·vLand·δ =
    // 21 nm > h at s = 1.5δ, where the apex arms it, and lands at s = 2δ with
    // ġ = −vLand = −(2/3)(κ/m)δ³: located at g = 0, not h/vLand = 10 ns late.
    const double m = 0.5, t1 = 0.01, delta = 1e-5, vLand = 0.01, F0 = 5e3;
    const double kappa = 1.5 * m * vLand / (delta * delta * delta);
    Plant plant;
    auto b = addSlider(plant, m);
    UnilateralContactSpec spec;
    spec.restitution = 0;  // plastic landing: one impact, then closed
    spec.localizationWindow = eventWindowFor(plant.getSystem(), 1e-12, 1e-9);
    UnilateralContact c("stop", plant, {b}, {1.0}, 0.0, spec);
    auto f = [=](double t) { return std::max(kappa * (t - t1) * (t1 + delta - t), -F0); };
    addForce(plant, b, [f](const State& s) { return f(s.getTime()); });
    State s = plant.finalize();
    b.setOneQ(s, 0, 0);
    c.initialize(s);
    plant.updAux().applyZWeights(s);
    ASSERT_TRUE(c.isClosed(s));
    double minGap = 0;
    Simulation(plant.getSystem(), opts()).run(s, 0.02, [&](const State& st) {
        minGap = std::min(minGap, c.getGap(st));
    });
    const EventLog& log = plant.getEventLog();
    ASSERT_EQ(log.count("contact:stop"), 2) << log.toCsv();
    EXPECT_NEAR(log.firstTime("contact:stop", "closed", "open"), t1, 1e-9);
    EXPECT_NEAR(log.firstTime("contact:stop", "open", "closed"), t1 + 2 * delta, 1e-9);
    EXPECT_NEAR(c.getPeakImpactSpeed(), vLand, 1e-3 * vLand);
    EXPECT_TRUE(c.isClosed(s));
    EXPECT_GE(minGap, -1e-12);
    EXPECT_NEAR(b.getOneQ(s, 0), 0, 1e-12);
    plant.getSystem().realize(s, Stage::Acceleration);
    EXPECT_NEAR(c.getForce(s), F0, 1e-9 * F0);
}

TEST(UnilateralContact, ClosedAtRestUnderNoLoadReleasesWhenPulled) {
    // At rest on the stop with no applied force, the contact force is round-off
    // around 0; a pull f = k·(t − t0) along +g from t0 must open the contact
    // (a witness F starting at −0 shows no sign change: the release tolerance
    // catches it) and the body then follows x = k(t − t0)³/(6m).
    const double m = 0.3, k = 2e3, t0 = 0.01;
    Plant plant;
    auto b = addSlider(plant, m);
    UnilateralContactSpec spec;
    spec.localizationWindow = eventWindowFor(plant.getSystem(), 1e-12, 1e-9);
    UnilateralContact c("stop", plant, {b}, {1.0}, 0.0, spec);
    addForce(plant, b, [=](const State& s) { return std::max(0.0, k * (s.getTime() - t0)); });
    State s = plant.finalize();
    b.setOneQ(s, 0, 0);
    c.initialize(s);
    plant.updAux().applyZWeights(s);
    ASSERT_TRUE(c.isClosed(s));
    Simulation(plant.getSystem(), opts()).run(s, 0.03, [](const State&) {});
    const double tRel = plant.getEventLog().firstTime("contact:stop", "closed", "open");
    std::printf("released at %.9g s (pull from %.3g s, tolerance %.0e N reached after %.1e s)\n", tRel, t0,
                spec.releaseTolerance, spec.releaseTolerance / k);
    EXPECT_NEAR(tRel, t0, 2 * spec.releaseTolerance / k + 1e-9);
    EXPECT_FALSE(c.isClosed(s));
    const double dt = s.getTime() - t0;
    EXPECT_NEAR(b.getOneQ(s, 0), k * dt * dt * dt / (6 * m), 1e-6 * k * dt * dt * dt / (6 * m));
}
