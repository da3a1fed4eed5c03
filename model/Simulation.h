/** @file
Simulation: integrator choice, stepping to output times, statistics. */
#pragma once

#include "model/SimbodyGuard.h"

#include <functional>
#include <memory>
#include <string>

namespace amt {

/** Integrator settings (parameter section `solver`). */
struct SolverOptions {
    std::string integrator = "cpodes";  ///< cpodes (BDF/Newton) | rkmerson
    double accuracy = 1e-6;             ///< relative accuracy requested
    double maxStep = 1e-3;              ///< largest step [s]
    double minStep = 1e-12;             ///< smallest step before failure [s]
    double outputDt = 1e-3;             ///< sampling interval of the trace [s]
};

/** Counts and timings of one run. */
struct RunStats {
    long steps = 0;          ///< accepted steps
    long attempts = 0;       ///< attempted steps
    long realizations = 0;   ///< right-hand-side evaluations (realize calls)
    long projections = 0;
    long errorTestFailures = 0;
    long convergenceFailures = 0;
    long eventsHandled = 0;  ///< triggered + scheduled events handled by Simbody
    double wallSeconds = 0;
    double simulatedSeconds = 0;
    double realTimeFactor() const { return wallSeconds > 0 ? simulatedSeconds / wallSeconds : 0; }
};

/** Runs a Simbody system from a state to a final time with a TimeStepper,
calling `sample` at t0 and every outputDt (and at tEnd). */
class Simulation {
public:
    using Sampler = std::function<void(const SimTK::State&)>;
    using Progress = std::function<void(double t, double tEnd)>;
    /** Describes the discrete mode of a state for failure messages. */
    using ModeDescriber = std::function<std::string(const SimTK::State&)>;

    Simulation(const SimTK::MultibodySystem& system, const SolverOptions& options);
    ~Simulation();

    void setModeDescriber(ModeDescriber d) { describe_ = std::move(d); }
    void setProgress(Progress p) { progress_ = std::move(p); }

    /** Integrates `state` to tEnd; on return `state` is the final state.
    Throws SimulationError (time, mode, offending state) on solver failure. */
    RunStats run(SimTK::State& state, double tEnd, const Sampler& sample);

    /** Valid names for SolverOptions::integrator. */
    static bool isKnownIntegrator(const std::string& name);

private:
    const SimTK::MultibodySystem& system_;
    SolverOptions opt_;
    ModeDescriber describe_;
    Progress progress_;
};

} // namespace amt
