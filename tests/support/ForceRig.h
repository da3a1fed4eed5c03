// Small Simbody rigs for the force-element tests (tests/unit/forces): Pin and
// Slider bodies on a core/Plant, an element adopted into it, the generalized
// forces it applies, central differences of its potential, and the sweep of
// integrator accuracies the convergence checks share.
#pragma once

#include "core/Plant.h"
#include "core/Simulation.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <vector>

namespace amt::testing {

/** A shaft of inertia J [kg·m²] on a Pin (about z) to ground. */
inline SimTK::MobilizedBody::Pin addPin(Plant& p, double J) {
    const SimTK::Body::Rigid body(SimTK::MassProperties(J, SimTK::Vec3(0), SimTK::Inertia(J, J, J)));
    return SimTK::MobilizedBody::Pin(p.updMatter().updGround(), SimTK::Transform(), body, SimTK::Transform());
}

/** A body of mass m [kg] on a Slider (along x) to ground. */
inline SimTK::MobilizedBody::Slider addSlider(Plant& p, double m) {
    const SimTK::Body::Rigid body(SimTK::MassProperties(m, SimTK::Vec3(0), SimTK::Inertia(1e-3)));
    return SimTK::MobilizedBody::Slider(p.updMatter().updGround(), SimTK::Transform(), body, SimTK::Transform());
}

/** Adopts `impl` into the plant's force subsystem (which owns it from here on). */
template <class F>
F* adopt(Plant& p, F* impl) {
    SimTK::Force::Custom(p.updForces(), impl);
    return impl;
}

/** rkmerson at `accuracy`, sampling every dt [s], stepping at most maxStep (default dt). */
inline SolverOptions solverAt(double accuracy, double dt = 1e-3, double maxStep = 0) {
    SolverOptions o;
    o.integrator = "rkmerson";
    o.accuracy = accuracy;
    o.maxStep = maxStep > 0 ? maxStep : dt;
    o.outputDt = dt;
    return o;
}

/** The generalized force one element's calcForce puts on body b's first
mobility at `s` (realized to Velocity), alone, not summed with the others. */
inline double appliedForce(const Plant& p, const SimTK::Force::Custom::Implementation& f, const SimTK::State& s,
                           const SimTK::MobilizedBody& b) {
    const SimTK::SpatialVec zero(SimTK::Vec3(0), SimTK::Vec3(0));
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(p.getMatter().getNumBodies(), zero);
    SimTK::Vector_<SimTK::Vec3> particleForces(0);
    SimTK::Vector mobilityForces(s.getNU(), 0.0);
    f.calcForce(s, bodyForces, particleForces, mobilityForces);
    return mobilityForces[int(b.getFirstUIndex(s))];
}

/** ∂V/∂q of the element's calcPotentialEnergy along body b's coordinate by a
central difference of step h. */
inline double potentialSlope(const Plant& p, const SimTK::Force::Custom::Implementation& f, const SimTK::State& s,
                             const SimTK::MobilizedBody& b, double h) {
    SimTK::State t = s;
    const double q = b.getOneQ(s, 0);
    auto V = [&](double x) {
        b.setOneQ(t, 0, x);
        p.getSystem().realize(t, SimTK::Stage::Position);
        return f.calcPotentialEnergy(t);
    };
    return (V(q + h) - V(q - h)) / (2 * h);
}

/** Sets the one coordinate and speed of each body, then realizes to Velocity. */
inline void setState(const Plant& p, SimTK::State& s, const std::vector<SimTK::MobilizedBody>& bodies,
                     const std::vector<double>& q, const std::vector<double>& u) {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        bodies[i].setOneQ(s, 0, q[i]);
        bodies[i].setOneU(s, 0, u[i]);
    }
    p.getSystem().realize(s, SimTK::Stage::Velocity);
}

/** The energy accounts of `s` and of its state after a run to tEnd. */
struct AccountRun {
    EnergyAccount e0, e1;
    double relativeResidual() const { return e1.relativeResidual(e0); }
};
inline AccountRun runAccount(const Plant& p, SimTK::State& s, double tEnd, const SolverOptions& o) {
    AccountRun r;
    r.e0 = p.getEnergy(s);
    Simulation sim(p.getSystem(), o);
    sim.run(s, tEnd, [](const SimTK::State&) {});
    r.e1 = p.getEnergy(s);
    return r;
}

/** Runs `errorAt` (the worst error against the closed form of one run at a
given accuracy) over tightening accuracies: the error must shrink by at least
`factor` from each accuracy to the next and end below `finalBound`. */
inline void expectConverges(const std::function<double(double accuracy)>& errorAt, double finalBound,
                            const std::vector<double>& accuracies = {1e-4, 1e-6, 1e-8}, double factor = 3) {
    double prev = 0;
    for (std::size_t i = 0; i < accuracies.size(); ++i) {
        const double err = errorAt(accuracies[i]);
        std::printf("  accuracy %.0e: error %.3e\n", accuracies[i], err);
        if (i > 0) EXPECT_LT(err * factor, prev) << "accuracy " << accuracies[i];
        prev = err;
    }
    EXPECT_LT(prev, finalBound);
}

}  // namespace amt::testing
