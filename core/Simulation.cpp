#include "core/Simulation.h"
#include "core/SimTKUsing.h"

#include "core/AuxStateSubsystem.h"
#include "core/CvodeStepper.h"

#include "core/SimulationError.h"
#include "core/StateLimit.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace amt {

Simulation::Simulation(const MultibodySystem& system, const SolverOptions& options) : system_(system), opt_(options) {
    if (!isKnownIntegrator(opt_.integrator))
        throw std::invalid_argument("unknown integrator '" + opt_.integrator +
                                    "' (expected cvode, cpodes or rkmerson)");
}

Simulation::~Simulation() = default;

bool Simulation::isKnownIntegrator(const std::string& name) {
    return name == "cvode" || name == "cpodes" || name == "rkmerson";
}

namespace {
std::unique_ptr<Integrator> makeIntegrator(const MultibodySystem& sys, const SolverOptions& o) {
    std::unique_ptr<Integrator> integ;
    if (o.integrator == "cpodes")
        integ = std::make_unique<CPodesIntegrator>(sys, CPodes::BDF, CPodes::Newton);
    else
        integ = std::make_unique<RungeKuttaMersonIntegrator>(sys);
    integ->setAccuracy(o.accuracy);
    integ->setConstraintTolerance(std::min(1e-8, o.accuracy * 1e-2));
    integ->setMaximumStepSize(o.maxStep);
    integ->setMinimumStepSize(o.minStep);
    integ->setReturnEveryInternalStep(false);
    integ->setProjectInterpolatedStates(true);
    return integ;
}

std::string describeState(const State& s) {
    std::ostringstream os;
    os.precision(9);
    os << "y = " << s.getY();
    std::string text = os.str();
    if (text.size() > 600) text = text.substr(0, 600) + "...";
    return text;
}
}  // namespace

RunStats Simulation::run(State& state, double tEnd, const Sampler& sample) {
    const double t0 = state.getTime();
    const long nOut = std::max(1L, long(std::ceil((tEnd - t0) / opt_.outputDt - 1e-9)));
    std::vector<double> times;
    times.reserve(nOut);
    for (long k = 1; k <= nOut; ++k) times.push_back(std::min(tEnd, t0 + k * opt_.outputDt));
    return runTimes(state, times, true, sample);
}

RunStats Simulation::runAt(State& state, const std::vector<double>& sampleTimes, const Sampler& sample) {
    const double t0 = state.getTime();
    if (sampleTimes.empty()) throw std::invalid_argument("no sample times");
    for (std::size_t k = 0; k < sampleTimes.size(); ++k)
        if (!std::isfinite(sampleTimes[k]) || (k > 0 && !(sampleTimes[k] > sampleTimes[k - 1])))
            throw std::invalid_argument("sample times must be finite and strictly increasing");
    if (sampleTimes.front() < t0 - 1e-12) throw std::invalid_argument("the first sample time precedes the start time");
    // A first sample at the start time is the initial state itself.
    const bool atStart = std::abs(sampleTimes.front() - t0) <= 1e-12;
    std::vector<double> rest(sampleTimes.begin() + (atStart ? 1 : 0), sampleTimes.end());
    return runTimes(state, rest, atStart, sample);
}

void Simulation::fail(const State& s, const std::string& what) const {
    // The describers realise the state; one that cannot be (a failed
    // initialisation) is named by its raw state vector.
    std::string mode = "?", state;
    try {
        if (describe_) mode = describe_(s);
        state = describeState_ ? describeState_(s) : describeState(s);
    } catch (const std::exception&) {
        state = describeState(s);
    }
    throw SimulationError(s.getTime(), mode, what + "; offending state " + state);
}

RunStats Simulation::runCvode(State& state, const std::vector<double>& times, bool sampleStart, const Sampler& sample) {
    const double tEnd = times.empty() ? state.getTime() : times.back();
    CvodeOptions co;
    co.accuracy = opt_.accuracy;
    co.constraintTolerance = std::min(1e-8, opt_.accuracy * 1e-2);
    co.maxStep = opt_.maxStep;
    co.minStep = opt_.minStep;
    co.jacobian = opt_.jacobian;
    co.appendModeKey = [this](const State& s, std::vector<int>& key) {  // the plant's discrete modes
        for (SimTK::SubsystemIndex i(0); i < system_.getNumSubsystems(); ++i)
            if (AuxStateSubsystem::isInstanceOf(system_.getSubsystem(i))) {
                const AuxStateSubsystem& aux = AuxStateSubsystem::downcast(system_.getSubsystem(i));
                for (int m = 0; m < aux.getNumModes(); ++m) key.push_back(aux.getModeValue(s, m));
            }
    };
    CvodeStepper stepper(system_, co);
    const auto wall0 = std::chrono::steady_clock::now();
    const double t0 = state.getTime();
    try {
        stepper.initialize(state);
    } catch (const SimulationError&) {
        throw;
    } catch (const std::exception& e) {
        fail(state, std::string("initialisation failed: ") + e.what());
    }
    if (sampleStart) sample(stepper.getState());
    RunStats r;
    double lastRestart = -HUGE_VAL;
    for (const double tOut : times) {
        for (;;) {
            try {
                stepper.stepTo(tOut);
                break;
            } catch (const SimulationError&) {
                throw;
            } catch (const ImpossibleState& e) {
                throw SimulationError(e.getTime(), describe_ ? describe_(stepper.getAdvancedState()) : "?", e.what());
            } catch (const std::exception& e) {
                // As for CPodes: one restart at order 1 from the last accepted state.
                const State last = stepper.getAdvancedState();
                if (r.restarts >= kMaxRestarts || !(last.getTime() > lastRestart))
                    fail(stepper.getLastTrialState(), e.what());
                lastRestart = last.getTime();
                ++r.restarts;
                try {
                    stepper.initialize(last);
                } catch (const std::exception& e2) {
                    fail(last, std::string(e.what()) + "; restart failed: " + e2.what());
                }
            }
        }
        sample(stepper.getState());
        if (progress_) progress_(stepper.getTime(), tEnd);
    }
    state = stepper.getState();
    const CvodeStats c = stepper.getStats();
    r.steps = c.steps;
    r.attempts = c.steps + c.errorTestFailures + c.convergenceFailures;
    r.realizations = c.realizations;
    r.projections = c.projections;
    r.errorTestFailures = c.errorTestFailures;
    r.convergenceFailures = c.convergenceFailures;
    r.newtonIterations = c.newtonIterations;
    r.jacobianEvaluations = c.jacobianEvaluations;
    r.jacobianRealizations = c.jacobianRealizations;
    r.rootRealizations = c.rootRealizations;
    r.simulatedSeconds = stepper.getTime() - t0;
    r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return r;
}

RunStats Simulation::runTimes(State& state, const std::vector<double>& times, bool sampleStart, const Sampler& sample) {
    if (opt_.integrator == "cvode") return runCvode(state, times, sampleStart, sample);
    const double tEnd = times.empty() ? state.getTime() : times.back();
    auto integ = makeIntegrator(system_, opt_);
    TimeStepper ts(system_, *integ);
    ts.setReportAllSignificantStates(false);
    const auto wall0 = std::chrono::steady_clock::now();
    const double t0 = state.getTime();
    auto fail = [&](const State& s, const std::string& what) {
        throw SimulationError(s.getTime(), describe_ ? describe_(s) : "?",
                              what + "; offending state " + (describeState_ ? describeState_(s) : describeState(s)));
    };
    try {
        ts.initialize(state);
    } catch (const SimulationError&) {
        throw;
    } catch (const std::exception& e) {
        fail(state, std::string("initialisation failed: ") + e.what());
    }
    auto emit = [&]() {
        State s = ts.getState();
        system_.realize(s, Stage::Acceleration);
        sample(s);
    };
    if (sampleStart) emit();
    RunStats done;  // statistics of the integrator runs before a restart
    auto bank = [&]() {
        done.steps += integ->getNumStepsTaken();
        done.attempts += integ->getNumStepsAttempted();
        done.realizations += integ->getNumRealizations();
        done.projections += integ->getNumProjections();
        done.errorTestFailures += integ->getNumErrorTestFailures();
        done.convergenceFailures += integ->getNumConvergenceTestFailures();
        done.newtonIterations += integ->getNumIterations();
    };
    double lastRestart = -HUGE_VAL;
    for (const double tOut : times) {
        for (;;) {
            try {
                while (ts.getTime() < tOut) {
                    const Integrator::SuccessfulStepStatus st = ts.stepTo(tOut);
                    if (st == Integrator::EndOfSimulation) break;
                }
                break;
            } catch (const SimulationError&) {
                throw;
            } catch (const ImpossibleState& e) {  // names its variable itself
                throw SimulationError(e.getTime(), describe_ ? describe_(integ->getState()) : "?", e.what());
            } catch (const std::exception& e) {
                // A BDF step that fails at the minimum step size (CPodes'
                // error test, usually on the order and step history it
                // carried into a kink of the right-hand side) is retried once
                // from the last accepted state with the history cleared: the
                // integrator restarts at order 1 with its initial step. A
                // second failure without progress is reported.
                const State last = integ->getState();
                if (done.restarts >= kMaxRestarts || !(last.getTime() > lastRestart)) fail(last, e.what());
                lastRestart = last.getTime();
                bank();
                ++done.restarts;
                try {
                    ts.initialize(last);
                } catch (const std::exception& e2) {
                    fail(last, std::string(e.what()) + "; restart failed: " + e2.what());
                }
            }
        }
        if (ts.getTime() < tOut - 1e-12) fail(integ->getState(), "integration ended early");
        emit();
        if (progress_) progress_(ts.getTime(), tEnd);
    }
    state = ts.getState();
    bank();
    RunStats r = done;
    r.simulatedSeconds = ts.getTime() - t0;
    r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return r;
}

}  // namespace amt
