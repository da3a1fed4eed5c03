// The project's CVODE driver (core/CvodeStepper) against analytic oracles:
// a damped oscillator (x(t) in closed form) whose error must fall as the
// accuracy tightens; witness events at the analytic crossings of a body under
// constant force; a scheduled event handled at its time; and the structured
// Jacobian (exact q' = u rows, grouped columns) giving the dense one's
// solution for fewer right-hand sides, also where a dependence was 0 where
// the pattern was learnt (a penalty stop); a root return that changes nothing
// keeps CVODE's history. JacobianStructure's grouping is checked on a known
// pattern.
#include "core/CvodeStepper.h"
#include "core/CvodeStepper_internal.h"
#include "core/Plant.h"
#include "core/SimTKUsing.h"
#include "core/Simulation.h"
#include "core/WitnessEvent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <vector>

using namespace amt;

namespace {

// m ẍ + c ẋ + k x = 0, x(0) = 1, ẋ(0) = 0: underdamped.
constexpr double kM = 1.0, kK = 100.0, kC = 2.0;

double oscillatorX(double t) {
    const double zw = kC / (2 * kM), wd = std::sqrt(kK / kM - zw * zw);
    return std::exp(-zw * t) * (std::cos(wd * t) + zw / wd * std::sin(wd * t));
}

MassProperties unitMass() { return MassProperties(kM, Vec3(0), Inertia(kM, kM, kM)); }

/** `n` independent damped oscillators on sliders. */
struct Oscillators {
    Plant plant;
    std::vector<MobilizedBody::Slider> bodies;
    explicit Oscillators(int n) {
        for (int i = 0; i < n; ++i) {
            bodies.emplace_back(plant.updMatter().updGround(), Transform(), Body::Rigid(unitMass()), Transform());
            Force::MobilityLinearSpring(plant.updForces(), bodies.back(), MobilizerUIndex(0), kK * (1 + i), 0.0);
            Force::MobilityLinearDamper(plant.updForces(), bodies.back(), MobilizerUIndex(0), kC);
        }
    }
    State start() {
        State s = plant.finalize();
        for (auto& b : bodies) b.setOneQ(s, 0, 1.0);
        return s;
    }
};

SolverOptions cvode(double accuracy, const std::string& jacobian = "structured") {
    SolverOptions o;
    o.integrator = "cvode";
    o.accuracy = accuracy;
    o.maxStep = 0.01;
    o.outputDt = 0.01;
    o.jacobian = jacobian;
    return o;
}

double oscillatorError(double accuracy) {
    Oscillators osc(1);
    State s = osc.start();
    double worst = 0;
    Simulation(osc.plant.getSystem(), cvode(accuracy)).run(s, 2.0, [&](const State& st) {
        worst = std::max(worst, std::abs(osc.bodies[0].getOneQ(st, 0) - oscillatorX(st.getTime())));
    });
    return worst;
}

}  // namespace

TEST(CvodeStepper, DampedOscillatorConvergesToTheAnalyticSolution) {
    const double e4 = oscillatorError(1e-4), e6 = oscillatorError(1e-6), e8 = oscillatorError(1e-8);
    std::printf("max |x - x_exact| [m]: 1e-4: %.3g, 1e-6: %.3g, 1e-8: %.3g\n", e4, e6, e8);
    EXPECT_LT(e6, e4 / 5);
    EXPECT_LT(e8, e6 / 5);
    EXPECT_LT(e8, 1e-6);
}

TEST(CvodeStepper, WitnessEventsAtTheAnalyticCrossings) {
    // x(t) = t − t² (v0 = 1 m/s, a = −2 m/s²) crosses 0.16 m rising at 0.2 s and falling at 0.8 s.
    Plant plant;
    MobilizedBody::Slider body(plant.updMatter().updGround(), Transform(),
                               Body::Rigid(MassProperties(0.5, Vec3(0), Inertia(0.5, 0.5, 0.5))), Transform());
    Force::MobilityConstantForce(plant.updForces(), body, MobilizerUIndex(0), -1.0);
    std::vector<double> rising, falling, xAt;
    const auto witness = [&body](const State& s) { return body.getOneQ(s, 0) - 0.16; };
    addWitnessEvent(plant.updSystem(), {Stage::Position, Crossing::Rising, {}}, witness,
                    [&](State& s) { rising.push_back(s.getTime()), xAt.push_back(body.getOneQ(s, 0)); });
    addWitnessEvent(plant.updSystem(), {Stage::Position, Crossing::Falling, {}}, witness,
                    [&](State& s) { falling.push_back(s.getTime()), xAt.push_back(body.getOneQ(s, 0)); });
    State s = plant.finalize();
    body.setOneU(s, 0, 1.0);
    SolverOptions o = cvode(1e-10);
    o.maxStep = 0.05;
    o.outputDt = 0.1;
    Simulation(plant.getSystem(), o).run(s, 1.0, [](const State&) {});
    ASSERT_EQ(rising.size(), 1u);
    ASSERT_EQ(falling.size(), 1u);
    // Located on the integrated trajectory to rounding; that trajectory is
    // within the integration error (1e-10 × 1 m, ~1 m/s) of the analytic one.
    for (double x : xAt) EXPECT_NEAR(x, 0.16, 1e-13);
    EXPECT_NEAR(rising[0], 0.2, 1e-8);
    EXPECT_NEAR(falling[0], 0.8, 1e-8);
}

namespace {
/** Stops the body at `at` (sets its speed to 0). */
class StopAt : public ScheduledEventHandler {
public:
    StopAt(const MobilizedBody& body, double at, std::vector<double>& log) : body_(body), at_(at), log_(log) {}
    Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
        return s.getTime() < at_ || (includeCurrentTime && s.getTime() == at_) ? at_ : Infinity;
    }
    void handleEvent(State& s, Real, bool&) const override {
        log_.push_back(s.getTime());
        body_.setOneU(s, 0, 0.0);
    }

private:
    const MobilizedBody& body_;
    double at_;
    std::vector<double>& log_;
};
}  // namespace

TEST(CvodeStepper, ScheduledEventHandledAtItsTimeAndTakesEffect) {
    Plant plant;
    MobilizedBody::Slider body(plant.updMatter().updGround(), Transform(), Body::Rigid(unitMass()), Transform());
    std::vector<double> log;
    plant.updSystem().addEventHandler(new StopAt(body, 0.35, log));
    State s = plant.finalize();
    body.setOneU(s, 0, 2.0);  // x = 2t until the stop, then at rest at 0.7 m
    std::vector<double> xs;
    SolverOptions o = cvode(1e-8);
    o.outputDt = 0.05;
    Simulation(plant.getSystem(), o).run(s, 0.6, [&](const State& st) { xs.push_back(body.getOneQ(st, 0)); });
    ASSERT_EQ(log.size(), 1u);
    EXPECT_DOUBLE_EQ(log[0], 0.35);
    EXPECT_NEAR(xs[3], 0.3, 1e-9);  // t = 0.15 s
    EXPECT_NEAR(xs.back(), 0.7, 1e-9);
}

TEST(CvodeStepper, StructuredJacobianGivesTheDenseSolutionForFewerRightHandSides) {
    auto run = [](const std::string& jac, std::vector<double>& x, RunStats& st) {
        Oscillators osc(6);
        State s = osc.start();
        st = Simulation(osc.plant.getSystem(), cvode(1e-7, jac)).run(s, 1.0, [&](const State& sample) {
            for (auto& b : osc.bodies) x.push_back(b.getOneQ(sample, 0));
        });
    };
    std::vector<double> xs, xd;
    RunStats ss, sd;
    run("structured", xs, ss);
    run("dense", xd, sd);
    ASSERT_EQ(xs.size(), xd.size());
    double worst = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) worst = std::max(worst, std::abs(xs[i] - xd[i]));
    std::printf("Jacobians: structured %ld (%ld rhs), dense %ld (%ld rhs); max |dx| %.3g m\n", ss.jacobianEvaluations,
                ss.jacobianRealizations, sd.jacobianEvaluations, sd.jacobianRealizations, worst);
    EXPECT_LT(worst, 1e-5);
    ASSERT_GT(ss.jacobianEvaluations, 1);
    // 12 states of 6 decoupled oscillators: the q̇ = u rows are exact and the
    // 12 columns fall into 2 groups, against 12 right-hand sides per dense Jacobian
    // (plus the energy integral's zero column, never differenced).
    EXPECT_LT(double(ss.jacobianRealizations) / ss.jacobianEvaluations,
              0.5 * double(sd.jacobianRealizations) / sd.jacobianEvaluations);
}

TEST(CvodeStepper, RootReturnThatChangesNothingKeepsTheIntegratorHistory) {
    // x = cos(ωt): a no-op witness on ẋ fires at every turning point t = kπ/ω;
    // a second witness, max(0, 0.1 − t), falls to exactly 0 at 0.1 s and stays
    // there. CVODE refuses to go on past a root return while a root function
    // it watches sits at 0; one restart masks it, and the later no-op returns
    // must not restart CVODE (order 1, a fresh step) again.
    const double w = 20.0;
    Plant plant;
    MobilizedBody::Slider body(plant.updMatter().updGround(), Transform(), Body::Rigid(unitMass()), Transform());
    Force::MobilityLinearSpring(plant.updForces(), body, MobilizerUIndex(0), w * w * kM, 0.0);
    std::vector<double> turns, zeroAt;
    addWitnessEvent(
        plant.updSystem(), {Stage::Velocity, Crossing::Both, {}},
        [&body](const State& s) { return body.getOneU(s, 0); }, [&](State& s) { turns.push_back(s.getTime()); });
    addWitnessEvent(
        plant.updSystem(), {Stage::Time, Crossing::Falling, {}},
        [](const State& s) { return std::max(0.0, 0.1 - s.getTime()); },
        [&](State& s) { zeroAt.push_back(s.getTime()); });
    State s = plant.finalize();
    body.setOneQ(s, 0, 1.0);
    CvodeOptions o;
    o.accuracy = 1e-9;
    CvodeStepper stepper(plant.getSystem(), o);
    stepper.initialize(s);
    stepper.stepTo(1.0);
    const CvodeStats st = stepper.getStats();
    ASSERT_EQ(zeroAt.size(), 1u);
    // Not a sign change: reported where CVODE first sees the exact 0 (a step's end).
    EXPECT_GE(zeroAt[0], 0.1);
    EXPECT_LE(zeroAt[0], 0.1 + o.maxStep);
    const int n = int(1.0 * w / M_PI);  // turning points in (0, 1] s
    ASSERT_EQ(int(turns.size()), n);
    for (int k = 0; k < n; ++k) EXPECT_NEAR(turns[k], (k + 1) * M_PI / w, 1e-8) << "turn " << k;
    EXPECT_NEAR(body.getOneQ(stepper.getState(), 0), std::cos(w * 1.0), 1e-6);
    EXPECT_EQ(st.rootReturns, n + 1);
    EXPECT_EQ(st.restarts, 1) << "one restart for the witness left at 0, none for the no-op returns";
    EXPECT_EQ(st.zeroWitnessRestarts, 1);
}

namespace {
/** A stop at x = 0 as a stiff penalty force k·max(0, −x) (no event, no mode):
nothing depends on x while the body is above it. */
class PenaltyStop : public Force::Custom::Implementation {
public:
    PenaltyStop(const MobilizedBody& b, double k) : b_(b), k_(k) {}
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mf) const override {
        b_.applyOneMobilityForce(s, 0, k_ * std::max(0.0, -b_.getOneQ(s, 0)), mf);
    }
    Real calcPotentialEnergy(const State& s) const override {
        const double x = std::min(0.0, b_.getOneQ(s, 0));
        return 0.5 * k_ * x * x;
    }

private:
    MobilizedBody b_;
    double k_;
};
}  // namespace

TEST(CvodeStepper, StructuredJacobianLearnsADependenceThatWasZeroWhereItWasLearnt) {
    // A body dropped from 1 m under gravity onto the penalty stop (elastic: it
    // returns to 1 m after each bounce). The pattern learnt in flight has no
    // ∂u̇/∂x; inside the stop that entry is k/m, and without it Newton's
    // iteration is wrong by γ·k/m and may converge to a wrong step, which the
    // error test does not see. Against a run at 1e-9: the structured
    // Jacobian's error no more than the dense one's (plus the accuracy).
    auto run = [](const std::string& jac, double accuracy, std::vector<double>& x) {
        Plant plant;
        MobilizedBody::Slider body(plant.updMatter().updGround(), Transform(), Body::Rigid(unitMass()), Transform());
        Force::MobilityConstantForce(plant.updForces(), body, MobilizerUIndex(0), -10.0 * kM);
        Force::Custom(plant.updForces(), new PenaltyStop(body, 1e8));
        State s = plant.finalize();
        body.setOneQ(s, 0, 1.0);
        SolverOptions o = cvode(accuracy, jac);
        o.maxStep = 1e-3;
        o.outputDt = 1e-3;
        Simulation(plant.getSystem(), o).run(s, 2.0, [&](const State& sample) {
            x.push_back(body.getOneQ(sample, 0));
        });
    };
    std::vector<double> xs, xd, xr;
    run("structured", 1e-6, xs);
    run("dense", 1e-6, xd);
    run("dense", 1e-9, xr);
    ASSERT_EQ(xs.size(), xr.size());
    ASSERT_EQ(xd.size(), xr.size());
    double errS = 0, errD = 0, peak = 0;
    for (std::size_t i = 0; i < xr.size(); ++i) {
        errS = std::max(errS, std::abs(xs[i] - xr[i]));
        errD = std::max(errD, std::abs(xd[i] - xr[i]));
    }
    for (std::size_t i = xs.size() / 2; i < xs.size(); ++i) peak = std::max(peak, xs[i]);
    std::printf("max |x - x(1e-9)|: structured %.3g m, dense %.3g m; second half's peak %.6f m\n", errS, errD, peak);
    EXPECT_LT(errS, errD + 1e-6 * 1.0);
    EXPECT_NEAR(peak, 1.0, 1e-4);
}

TEST(JacobianStructure, GroupsColumnsWithDisjointRowsAndSkipsExactAndEmptyOnes) {
    // y = [q0 q1 | u0 u1 | z0 z1]; q̇ = u exact; u0 depends on q0,u0,z0; u1 on q1,u1,z1;
    // z0 on u0, z1 on u1; nothing depends on z1's column but u1 (a chain), and
    // column q rows are set exactly.
    const int n = 6;
    std::vector<std::vector<double>> J(n, std::vector<double>(n, 0.0));  // J[column][row]
    auto set = [&](int row, int col) { J[col][row] = 1.5; };
    set(0, 2), set(1, 3);                        // q̇ = u (exact rows: ignored)
    set(2, 0), set(2, 2), set(2, 4), set(4, 2);  // block 0
    set(3, 1), set(3, 3), set(3, 5), set(5, 3);  // block 1
    internal::JacobianStructure js;
    js.reset(n, 2, {0, 1});
    std::vector<const double*> columns;
    for (const auto& c : J) columns.push_back(c.data());
    js.learn(columns);
    ASSERT_TRUE(js.valid());
    std::set<int> seen;
    for (const auto& g : js.groups()) {
        std::set<int> rows;
        for (int c : g) {
            EXPECT_TRUE(seen.insert(c).second) << "column " << c << " in two groups";
            for (int r : js.rows(c)) EXPECT_TRUE(rows.insert(r).second) << "row " << r << " shared in a group";
            for (int r : js.rows(c)) EXPECT_GE(r, 2) << "an exact q row in the pattern";
        }
    }
    EXPECT_EQ(seen.size(), 6u);  // every column has a nonzero outside the exact rows
    EXPECT_EQ(js.groups().size(), 3u) << "the two blocks share groups: {q0,q1}, {u0,u1}, {z0,z1}";
    EXPECT_EQ(js.exactRows().size(), 2u);
}
