// WitnessEvent on a body under a constant force, x(t) = v0·t + a·t²/2 with
// v0 = 1 m/s, a = −2 m/s²: the witness x − x* (x* = 0.16 m) rises through
// zero at t = 0.2 s and falls at t = 0.8 s (t − t² = 0.16). The events must
// be located there to the event tolerance, filtered by direction, and a
// handler's change of the state must take effect.
#include "core/Plant.h"
#include "core/SimTKUsing.h"
#include "core/Simulation.h"
#include "core/WitnessEvent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace amt;

namespace {

constexpr double kMass = 0.5, kForce = -1.0;  // a = F/m = −2 m/s²
constexpr double kV0 = 1.0, kX = 0.16;
constexpr double kRise = 0.2, kFall = 0.8;  // roots of t − t² = x*
constexpr double kTol = 1e-10;              // event localisation [s]
constexpr double kAccuracy = 1e-9;

/** A slider body under a constant force, released at x = 0 with v0. */
struct Fall {
    Plant plant;
    MobilizedBody::Slider body;
    Fall()
        : body(plant.updMatter().updGround(), Transform(),
               Body::Rigid(MassProperties(kMass, Vec3(0), Inertia(kMass, kMass, kMass))), Transform()) {
        Force::MobilityConstantForce(plant.updForces(), body, MobilizerUIndex(0), kForce);
    }
    double x(const State& s) const { return body.getOneQ(s, 0); }
    WitnessSpec spec(Crossing c) const {
        return {Stage::Position, c, eventWindowFor(plant.getSystem(), kTol, kAccuracy)};
    }
    State start() {
        State s = plant.finalize();
        body.setOneQ(s, 0, 0.0);
        body.setOneU(s, 0, kV0);
        return s;
    }
    void run(
        State& s, double tEnd, const Simulation::Sampler& sample = [](const State&) {}) {
        SolverOptions o;
        o.integrator = "rkmerson";
        o.accuracy = kAccuracy;
        o.maxStep = 0.05;
        o.outputDt = 0.1;
        Simulation(plant.getSystem(), o).run(s, tEnd, sample);
    }
};

}  // namespace

TEST(WitnessEvent, LocatedAtTheAnalyticCrossingsAndFilteredByDirection) {
    Fall f;
    std::vector<double> rising, falling, both;
    const auto witness = [&f](const State& s) { return f.x(s) - kX; };
    addWitnessEvent(f.plant.updSystem(), f.spec(Crossing::Rising), witness,
                    [&](State& s) { rising.push_back(s.getTime()); });
    addWitnessEvent(f.plant.updSystem(), f.spec(Crossing::Falling), witness,
                    [&](State& s) { falling.push_back(s.getTime()); });
    addWitnessEvent(f.plant.updSystem(), f.spec(Crossing::Both), witness,
                    [&](State& s) { both.push_back(s.getTime()); });
    State s = f.start();
    f.run(s, 1.0);
    ASSERT_EQ(rising.size(), 1u) << "rising only: the way up";
    ASSERT_EQ(falling.size(), 1u) << "falling only: the way down";
    ASSERT_EQ(both.size(), 2u);
    std::printf("rising at %.15g (exact %g), falling at %.15g (exact %g)\n", rising[0], kRise, falling[0], kFall);
    EXPECT_NEAR(rising[0], kRise, 2 * kTol);
    EXPECT_NEAR(falling[0], kFall, 2 * kTol);
    EXPECT_NEAR(both[0], kRise, 2 * kTol);
    EXPECT_NEAR(both[1], kFall, 2 * kTol);
}

TEST(WitnessEvent, HandlerStateChangeTakesEffect) {
    // Falling through x* the handler reverses the speed (an elastic bounce):
    // the body rises again with 0.6 m/s and returns to x* 0.6 s later.
    Fall f;
    std::vector<double> bounces;
    addWitnessEvent(
        f.plant.updSystem(), f.spec(Crossing::Falling), [&f](const State& s) { return f.x(s) - kX; },
        [&](State& s) {
            bounces.push_back(s.getTime());
            f.body.setOneU(s, 0, -f.body.getOneU(s, 0));
        });
    State s = f.start();
    double x1 = NAN;
    f.run(s, 1.6, [&](const State& st) {
        if (std::abs(st.getTime() - 1.0) < 1e-12) x1 = f.x(st);
    });
    ASSERT_EQ(bounces.size(), 2u);
    EXPECT_NEAR(bounces[0], kFall, 2 * kTol);
    EXPECT_NEAR(bounces[1], kFall + 0.6, 1e-8);
    // x(1.0) = x* + 0.6·0.2 − 0.2² after the bounce (without it, x(1.0) = 0).
    EXPECT_NEAR(x1, kX + 0.6 * 0.2 - 0.2 * 0.2, 1e-9);
    EXPECT_NEAR(f.x(s), kX + 0.6 * 0.2 - 0.2 * 0.2, 1e-8) << "bounced again at 1.4 s";
}

TEST(WitnessEvent, RejectsMissingCallables) {
    Fall f;
    EXPECT_THROW(WitnessEvent(f.spec(Crossing::Both), nullptr, [](State&) {}), std::invalid_argument);
    EXPECT_THROW(WitnessEvent(
                     f.spec(Crossing::Both), [](const State&) { return 0.0; }, nullptr),
                 std::invalid_argument);
}

namespace {
/** A scheduled event at `at` whose handler touches the speeds, so the
integrator restarts there (as a controller's sample does). */
constexpr double kAt = 0.65, kGap = 1e-13;  // the restart [s] and the height above x* there [m]

class Restart : public ScheduledEventHandler {
public:
    Restart(double at, std::function<void(State&)> set) : at_(at), set_(std::move(set)) {}
    Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
        return s.getTime() < at_ || (includeCurrentTime && s.getTime() == at_) ? at_ : SimTK::Infinity;
    }
    void handleEvent(State& s, Real, bool&) const override { set_(s); }

private:
    double at_;
    std::function<void(State&)> set_;
};
}  // namespace

TEST(WitnessEvent, CrossingInTheFirstStepAfterARestartIsSeenBesideAWitnessAtZero) {
    // Simbody 3.7's CPodes, restarted where some trigger is exactly zero, looks at
    // g(t0 + h/10) on y0 + y'(t0)/10 — y' not yet scaled by the step h — and keeps
    // that value as the start of the next search: here x* − 0.06 m below the
    // crossing, so a fall through x* within the first step went unseen (the
    // clutch's slip reversal missed at a controller sample, docs/verification.md).
    // A witness at exactly zero is read as just past its crossing (reaching zero is
    // the event, Simbody's rule), so no trigger is ever exactly zero.
    for (const char* integrator : {"cpodes", "cvode", "rkmerson"}) {
        Fall f;
        std::vector<double> falls;
        int rests = 0;
        addWitnessEvent(
            f.plant.updSystem(), f.spec(Crossing::Falling), [&f](const State& s) { return f.x(s) - kX; },
            [&](State& s) { falls.push_back(s.getTime()); });
        addWitnessEvent(  // a body at rest: its witness sits at zero
            f.plant.updSystem(), f.spec(Crossing::Falling), [](const State&) { return 0.0; }, [&](State&) { ++rests; });
        // At 0.65 s (between outputs) the handler puts the body 1e-13 m above x*, falling at 0.6 m/s.
        f.plant.updSystem().addEventHandler(new Restart(kAt, [&f](State& st) {
            f.body.setOneQ(st, 0, kX + kGap);
            f.body.setOneU(st, 0, -0.6);
        }));
        State s = f.start();
        SolverOptions o;
        o.integrator = integrator;
        o.accuracy = 1e-6;
        o.maxStep = 0.05;
        o.outputDt = 0.1;
        Simulation(f.plant.getSystem(), o).run(s, 1.0, [](const State&) {});
        ASSERT_EQ(falls.size(), 1u) << integrator << ": the fall through x* 0.1 us after the restart";
        EXPECT_NEAR(falls[0], kAt + kGap / 0.6, kTol * o.accuracy / kAccuracy) << integrator;  // the window
        EXPECT_EQ(rests, 0) << integrator << ": a witness that stays at zero never triggers";
    }
}
