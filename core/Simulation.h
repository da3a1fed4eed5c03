/** @file
Simulation: integrator choice, stepping to output times, statistics. */
#pragma once

#include "core/SimbodyGuard.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace amt {

/** Integrator settings (parameter section `solver`). */
struct SolverOptions {
    std::string integrator = "cpodes";  ///< cvode (own CVODE driver) | cpodes (Simbody's BDF/Newton) | rkmerson
    double accuracy = 1e-6;             ///< relative accuracy requested
    double maxStep = 1e-3;              ///< largest step [s]
    double minStep = 1e-12;             ///< smallest step before failure [s]
    double outputDt = 1e-3;             ///< sampling interval of the trace [s]
    /** cvode only: structured (exact q̇ = u rows, grouped columns) | dense
    (one right-hand side per state). Not a model parameter: benchmarks set it. */
    std::string jacobian = "structured";
};

/** Counts and timings of one run. */
struct RunStats {
    long steps = 0;         ///< accepted steps
    long attempts = 0;      ///< attempted steps
    long realizations = 0;  ///< right-hand-side evaluations (realize calls)
    long projections = 0;
    long errorTestFailures = 0;
    long convergenceFailures = 0;
    /** Newton iterations of an implicit integrator (0 for explicit ones). Simbody 3.7's
    CPodesIntegrator does not expose its Jacobian count; each difference-quotient
    Jacobian costs one right-hand side per state and is included in `realizations`. */
    long newtonIterations = 0;
    long eventsHandled = 0;  ///< triggered + scheduled events handled by Simbody
    /** Jacobians formed and the realisations they cost (cvode; −1 where the
    integrator does not say: Simbody's CPodes and RK-Merson). */
    long jacobianEvaluations = -1;
    long jacobianRealizations = -1;
    long rootRealizations = -1;  ///< realisations spent on event-trigger functions (cvode; −1 unknown)
    int restarts = 0;            ///< integrator restarts after a failed step (Simulation::kMaxRestarts at most)
    double wallSeconds = 0;
    double simulatedSeconds = 0;
    double realTimeFactor() const { return wallSeconds > 0 ? simulatedSeconds / wallSeconds : 0; }
};

/** Runs a Simbody system from a state to a final time with a TimeStepper,
calling `sample` at t0 and every outputDt (and at tEnd), or at given sample
times (replay of measured data: the file's own time column). */
class Simulation {
public:
    using Sampler = std::function<void(const SimTK::State&)>;
    using Progress = std::function<void(double t, double tEnd)>;
    /// Restarts of the integrator from the last accepted state after a failed step, per run.
    static constexpr int kMaxRestarts = 2;
    /** Describes the discrete mode of a state for failure messages. */
    using ModeDescriber = std::function<std::string(const SimTK::State&)>;

    Simulation(const SimTK::MultibodySystem& system, const SolverOptions& options);
    ~Simulation();

    void setModeDescriber(ModeDescriber d) { describe_ = std::move(d); }
    /** Describes the continuous state for failure messages (e.g. named
    signals, non-finite ones first); unset: the raw state vector y. */
    void setStateDescriber(ModeDescriber d) { describeState_ = std::move(d); }
    void setProgress(Progress p) { progress_ = std::move(p); }

    /** Integrates `state` to tEnd; on return `state` is the final state.
    Throws SimulationError (time, mode, offending state) on solver failure. */
    RunStats run(SimTK::State& state, double tEnd, const Sampler& sample);

    /** As run(), but samples exactly at `sampleTimes` [s] (strictly increasing,
    the first one >= the state's time) and ends at the last one; a sample time
    equal to the start time samples the initial state. The integrator steps to
    each sample time (TimeStepper::stepTo), so the samples are states at those
    times, not interpolations of a uniform trace. @throws std::invalid_argument
    for an empty, unsorted or early list */
    RunStats runAt(SimTK::State& state, const std::vector<double>& sampleTimes, const Sampler& sample);

    /** Valid names for SolverOptions::integrator. */
    static bool isKnownIntegrator(const std::string& name);

private:
    /** Shared loop: samples at t0 (if `sampleStart`), then at each of `times`. */
    RunStats runTimes(SimTK::State& state, const std::vector<double>& times, bool sampleStart, const Sampler& sample);
    /** runTimes with the project's CVODE driver (integrator "cvode"). */
    RunStats runCvode(SimTK::State& state, const std::vector<double>& times, bool sampleStart, const Sampler& sample);
    [[noreturn]] void fail(const SimTK::State& s, const std::string& what) const;
    const SimTK::MultibodySystem& system_;
    SolverOptions opt_;
    ModeDescriber describe_, describeState_;
    Progress progress_;
};

}  // namespace amt
