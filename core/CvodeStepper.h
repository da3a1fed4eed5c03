/** @file
CvodeStepper: the project's own integration driver — SUNDIALS CVODE (BDF,
Newton, dense direct solver) with a Simbody System as its right-hand side,
root functions and event handler, and a Jacobian that knows the system's
structure.

What it does that Simbody's CPodesIntegrator does not:
- per-state absolute tolerances from the System's own unit weights (Simbody's
  u and z weights: a pressure's 1e6 Pa scale, the energy integrals' kJ), where
  CPodesIntegrator uses one scalar tolerance for every state;
- a Jacobian by column groups: the rows q̇ = u of the one-coordinate mobilisers
  are set exactly, and the other columns are differenced in groups whose rows
  do not overlap (a column colouring of the pattern found by full difference
  quotients; a new mode starts from the union of every mode's), so one
  right-hand side serves several columns. A pattern that lacks a dependence
  (one that was 0 where it was learnt) can let Newton converge to a wrong
  step, which the error test does not see: every structured Jacobian is
  checked by one more right-hand side along a fixed direction, and the
  pattern relearnt where it fails, and every few Jacobians.
- the Jacobian kept across an event that changes nothing at Instance stage or
  below (an input breakpoint, a scheduled no-op), and a counted account of the
  realisations the Jacobian costs.
Event protocol (as Simbody's TimeStepper): scheduled events stop the
integrator at their time (CVODE stop time); event triggers are CVODE root
functions with Simbody's rising/falling directions, handled on the state just
after the sign change; after a handler changes the state below Report stage
the integrator restarts from the handled state (after a root return that
changed nothing, only if CVODE then refuses a root function left at exactly
0). Output states are CVODE's interpolant, projected onto the constraints. */
#pragma once

#include "core/NonCopyable.h"
#include "core/SimbodyGuard.h"

#include <functional>
#include <memory>
#include <string>

namespace amt {

/** Settings of CvodeStepper (units as in SolverOptions). */
struct CvodeOptions {
    double accuracy = 1e-6;             ///< relative tolerance; absolute tolerance per state = accuracy × unit [-]
    double constraintTolerance = 1e-8;  ///< projection tolerance (Simbody's weighted constraint norm) [-]
    double maxStep = 1e-3;              ///< [s]
    double minStep = 1e-12;             ///< [s]
    /** structured: exact q̇ = u rows and column groups from the learnt pattern;
    dense: one right-hand side per state (a difference quotient like CPodes'). */
    std::string jacobian = "structured";
    /** Restart CVODE (order 1) at scheduled events whose handlers change
    nothing below Report stage (input breakpoints), rather than step across. */
    bool restartAtBreakpoints = true;
    /** Appends to the mode key (what selects the right-hand side's sparsity;
    each mode learns its own Jacobian pattern) the choices the system makes
    beyond which constraints are enabled, e.g. its discrete modes. */
    std::function<void(const SimTK::State&, std::vector<int>&)> appendModeKey;
};

/** Counts of one CvodeStepper run. */
struct CvodeStats {
    long steps = 0, errorTestFailures = 0, convergenceFailures = 0, newtonIterations = 0;
    long realizations = 0;          ///< Acceleration-stage realisations (every kind below)
    long jacobianRealizations = 0;  ///< of which spent on Jacobians
    long rootRealizations = 0;      ///< of which spent on root functions
    long jacobianEvaluations = 0;   ///< Jacobians formed
    long jacobianReuses = 0;        ///< restarts served by the Jacobian of the mode they restart in
    long linearSolverSetups = 0;    ///< Newton matrix factorisations
    long projections = 0;           ///< projections onto the constraints
    long restarts = 0;              ///< CVODE re-initialisations (events, breakpoints, recoveries)
    long zeroWitnessRestarts = 0;   ///< of which for a root function left at exactly 0 after a root return
    long rootReturns = 0, scheduledEvents = 0;
    long patternsLearnt = 0;      ///< full difference quotients that (re)learnt the sparsity pattern
    long patternMisses = 0;       ///< of which because a structured Jacobian missed a dependence
    double meanColumnGroups = 0;  ///< right-hand sides per structured Jacobian, on average
};

class CvodeStepper : private NonCopyable {
public:
    CvodeStepper(const SimTK::System& system, const CvodeOptions& options);
    ~CvodeStepper();

    /** Starts from `initial` as Simbody's Integrator::initialize does: realise,
    project onto the constraints, the Initialization events, derivatives. */
    void initialize(const SimTK::State& initial);

    /** Integrates to `tOut`, handling every scheduled and triggered event on
    the way; afterwards getState() is the state at tOut. Throws
    std::runtime_error naming the time and CVODE's reason on failure. */
    void stepTo(double tOut);

    /** The state at the last time stepTo reached, realised to Acceleration. */
    const SimTK::State& getState() const;
    /** The integrator's own state after the last accepted step or event
    (time ≥ getState()'s), realised to Acceleration: the last good state to
    report or restart from after a failure. */
    const SimTK::State& getAdvancedState() const;
    /** The state CVODE last evaluated the right-hand side at (not realised):
    after a failure, the iterate it failed on — what a failure message names. */
    const SimTK::State& getLastTrialState() const;
    double getTime() const;
    CvodeStats getStats() const;

    class Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace amt
