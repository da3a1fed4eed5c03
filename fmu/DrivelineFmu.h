/** @file
DrivelineFmu: one instance of the driveline FMU (FMI 2.0 co-simulation,
docs/fmu.md) as a C++ object — the state machine of the standard's calling
sequence, the variables by value reference and the plant of a `model:
driveline` scenario (studies/ScenarioRun.h's run) whose inputs T_e, p_cp,
i_1, i_2 and T_w come from the master. fmu/Fmi2Api.cpp wraps it in the C
functions; every refused call throws FmuError, which they turn into fmi2Error
with the message logged. An instance holds everything it needs (no globals),
so several live in one process. */
#pragma once

#include "core/EventLog.h"
#include "core/NonCopyable.h"
#include "core/Simulation.h"
#include "fmu/FmuVariables.h"
#include "model/Driveline.h"

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace amt {

/** A refused call or a failed step: what fmi2Error logs. */
class FmuError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class DrivelineFmu : private NonCopyable {
public:
    /** Receives the plant's events (category logEvents) and call traces (logCalls). */
    using Log = std::function<void(const char* category, const std::string& message)>;

    /** The calling sequence of FMI 2.0 co-simulation (section 4.2.4). */
    enum class Phase { Instantiated, Initialization, Stepping, Terminated, Failed };

    /** `resources`: the unpacked FMU's resources folder (a relative scenario file
    is read from it), may be empty. */
    DrivelineFmu(std::string resources, Log log);
    ~DrivelineFmu();

    Phase phase() const { return phase_; }
    double time() const { return time_; }

    void setupExperiment(bool toleranceDefined, double tolerance, double startTime);
    void enterInitializationMode();
    /** Builds the plant and its initial state (if not yet done for the values set). */
    void exitInitializationMode();
    /** Advances the plant from `t` (the current time) by h > 0 with the inputs
    held (linear with their derivatives, fmi2SetRealInputDerivatives) over the step;
    every mode switch is located inside it. @throws FmuError (the instance is then
    Failed on a solver failure; its state stays at t) */
    void doStep(double t, double h);
    void terminate();
    /** Back to Instantiated with every variable at its start value. */
    void reset();

    double getReal(unsigned vr);
    int getInteger(unsigned vr);
    std::string getString(unsigned vr);
    /** @throws FmuError for an unknown reference, a variable of another type, an
    output, a non-finite value, a parameter after initialisation, a rule broken */
    void setReal(unsigned vr, double v);
    void setInteger(unsigned vr, int v);
    void setString(unsigned vr, const std::string& v);
    /** The first time derivative of input `vr` over the next step [unit/s]. */
    void setRealInputDerivative(unsigned vr, int order, double value);

    /** A copy of everything the run holds (the Simbody state, the inputs, the
    time, the event log), for fmi2GetFMUstate/fmi2SetFMUstate. */
    struct Snapshot {
        const DrivelineFmu* owner = nullptr;
        const Driveline* plant = nullptr;  // the plant the state belongs to (a rebuild makes a new one)
        SimTK::State state;
        std::array<double, 5> u{}, du{};
        double time = 0;
        EventLog log;
        std::size_t eventsLogged = 0;
    };
    std::unique_ptr<Snapshot> getState() const;
    void setState(const Snapshot& s);
    /** Whether `s` was taken from this instance. */
    bool owns(const Snapshot& s) const;

private:
    void build();
    const FmuVariable& variable(unsigned vr, FmuType type, const char* call) const;
    void needPhase(bool ok, const char* what) const;
    const SimTK::State& realized();

    std::string resources_;
    Log log_;
    Phase phase_ = Phase::Instantiated;
    double time_ = 0;
    bool toleranceDefined_ = false;
    double tolerance_ = 0;
    std::array<double, 5> u_{}, du_{};     // the inputs and their slopes, in fmuInputNames() order
    std::array<bool, 5> inputSet_{};       // set by the master (else the scenario's value at t = 0)
    std::map<unsigned, std::string> set_;  // parameters set by the master: vr -> value ("%.17g" for Reals)
    std::string scenario_;                 // the scenario parameter
    bool dirty_ = true;                    // a value changed since build()
    std::unique_ptr<Driveline> dl_;
    std::unique_ptr<Simulation> sim_;
    std::unique_ptr<Parameters> params_;  // the effective set of the plant built
    SimTK::State state_;
    bool realized_ = false;
    std::vector<const Signal*> outputs_;  // fmuOutputNames() order
    std::size_t eventsLogged_ = 0;
};

}  // namespace amt
