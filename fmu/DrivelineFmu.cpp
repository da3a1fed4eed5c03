#include "fmu/DrivelineFmu.h"

#include "core/InputError.h"
#include "core/SimulationError.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "studies/DrivelineSetup.h"
#include "studies/ScenarioRun.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace amt {

namespace {

const char* phaseName(DrivelineFmu::Phase p) {
    switch (p) {
        case DrivelineFmu::Phase::Instantiated: return "instantiated";
        case DrivelineFmu::Phase::Initialization: return "initialization mode";
        case DrivelineFmu::Phase::Stepping: return "step mode";
        case DrivelineFmu::Phase::Terminated: return "terminated";
        case DrivelineFmu::Phase::Failed: return "failed (after an error: only get, reset or free)";
    }
    return "?";
}

/** The scenario a `scenario` value names: empty, the embedded default; a line
break or a ':' makes it YAML text, else a file (relative: in `resources`). */
Scenario loadFmuScenario(const std::string& value, const std::string& resources) {
    if (value.empty()) return fmuDefaultScenario();
    if (value.find('\n') != std::string::npos || value.find(':') != std::string::npos)
        return Scenario::loadString(value, "<scenario parameter>");
    std::filesystem::path path(value);
    if (path.is_relative() && !resources.empty()) path = std::filesystem::path(resources) / path;
    return Scenario::loadFile(path.string());
}

}  // namespace

DrivelineFmu::DrivelineFmu(std::string resources, Log log) : resources_(std::move(resources)), log_(std::move(log)) {
    reset();
}

DrivelineFmu::~DrivelineFmu() = default;

void DrivelineFmu::reset() {
    sim_.reset();
    dl_.reset();
    params_.reset();
    outputs_.clear();
    phase_ = Phase::Instantiated;
    time_ = 0;
    toleranceDefined_ = false;
    set_.clear();
    scenario_.clear();
    for (std::size_t k = 0; k < u_.size(); ++k) {
        u_[k] = std::stod(fmuVariable(unsigned(k))->start);
        du_[k] = 0;
        inputSet_[k] = false;
    }
    dirty_ = true;
    realized_ = false;
    eventsLogged_ = 0;
}

void DrivelineFmu::needPhase(bool ok, const char* what) const {
    if (!ok) throw FmuError(fmt::format("{} is not allowed when the instance is {}", what, phaseName(phase_)));
}

const FmuVariable& DrivelineFmu::variable(unsigned vr, FmuType type, const char* call) const {
    const FmuVariable* v = fmuVariable(vr);
    if (!v)
        throw FmuError(
            fmt::format("{}: value reference {} is out of range (0..{})", call, vr, fmuVariables().size() - 1));
    if (v->type != type)
        throw FmuError(
            fmt::format("{}: value reference {} is {}, a {} variable", call, vr, v->name, fmuTypeName(v->type)));
    return *v;
}

void DrivelineFmu::setupExperiment(bool toleranceDefined, double tolerance, double startTime) {
    needPhase(phase_ == Phase::Instantiated, "fmi2SetupExperiment");
    if (!std::isfinite(startTime) || startTime != 0)
        throw FmuError(
            fmt::format("fmi2SetupExperiment: startTime {} is not 0 (the plant starts at its scenario's "
                        "t = 0)",
                        startTime));
    if (toleranceDefined && !(std::isfinite(tolerance) && tolerance > 0))
        throw FmuError(fmt::format("fmi2SetupExperiment: tolerance {} is not > 0", tolerance));
    toleranceDefined_ = toleranceDefined;
    tolerance_ = tolerance;
    dirty_ = true;
}

void DrivelineFmu::enterInitializationMode() {
    needPhase(phase_ == Phase::Instantiated, "fmi2EnterInitializationMode");
    phase_ = Phase::Initialization;
}

void DrivelineFmu::exitInitializationMode() {
    needPhase(phase_ == Phase::Initialization, "fmi2ExitInitializationMode");
    if (dirty_) build();
    phase_ = Phase::Stepping;
    if (log_) log_("logCalls", fmt::format("initialised: {} outputs, t = {}", outputs_.size(), time_));
}

void DrivelineFmu::build() {
    sim_.reset();
    dl_.reset();
    outputs_.clear();
    try {
        Scenario sc = loadFmuScenario(scenario_, resources_);
        if (sc.rig)
            throw FmuError(fmt::format("scenario: model {} is a bench; the FMU is the driveline", sc.modelName()));
        if (sc.controller) throw FmuError("scenario: a controller: block; the FMU's master is the controller");
        for (const char* other : {"T_cM", "n_c"})
            if (sc.hasInput(other))
                throw FmuError(
                    fmt::format("scenario: input {}: the FMU's clutch is the actuator driven by p_cp", other));
        if (!sc.gearSchedule.empty())
            throw FmuError("scenario: gear_schedule: the FMU's gearbox is driven by i_1, i_2");
        // The master's inputs replace the scenario's tables; an input it has not set starts at the table's t = 0 value.
        for (std::size_t k = 0; k < u_.size(); ++k) {
            const std::string& n = fmuInputNames()[k];
            if (!inputSet_[k] && sc.hasInput(n)) u_[k] = sc.input(n, 0.0);
            sc.inputs[n] = Table1D::constant(u_[k]);
        }
        auto p = std::make_unique<Parameters>(Parameters::defaults());
        sc.applyParameterOverrides(*p);
        // fmi2SetupExperiment's tolerance is the solver's accuracy unless solver.accuracy is set.
        bool accuracySet = false;
        for (const auto& kv : set_) accuracySet = accuracySet || fmuVariable(kv.first)->name == "solver.accuracy";
        if (toleranceDefined_ && !accuracySet) p->solver.accuracy = tolerance_;
        for (const auto& [vr, value] : set_) setParameter(*p, fmuVariable(vr)->name + "=" + value);
        p->validate();
        const EffectsParams& e = p->effects;
        for (const auto& [key, v] : {std::pair<const char*, double>{"effects.engine_delay", e.engine_delay},
                                     {"effects.valve_deadtime", e.valve_deadtime},
                                     {"effects.valve_hysteresis_width", e.valve_hysteresis_width}})
            if (v != 0)
                throw FmuError(
                    fmt::format("{} = {}: the FMU's inputs act on the plant as given (set it to 0; a delay "
                                "belongs to the master's side)",
                                key, v));
        params_ = std::move(p);
        const auto source = [this](int k) {
            return [this, k](const SimTK::State& s) { return u_[k] + du_[k] * (s.getTime() - time_); };
        };
        dl_ = std::make_unique<Driveline>(*params_, drivelineConfig(sc), [&source](Driveline& d) {
            d.setCommand(Command::EngineTorque, source(0));
            d.setCommand(Command::ClutchPressure, source(1));
            d.setCommand(Command::Current1, source(2));
            d.setCommand(Command::Current2, source(3));
            d.setLoadTorque(source(4));
        });
        state_ = dl_->makeInitialState();
        SolverOptions opt = solverOptionsFrom(*params_, sc);
        opt.outputDt = HUGE_VAL;  // one stop a step: at its end
        sim_ = std::make_unique<Simulation>(dl_->getNetwork().getSystem(), opt);
        const Driveline* dl = dl_.get();
        sim_->setModeDescriber([dl](const SimTK::State& st) { return dl->describeMode(st); });
        sim_->setStateDescriber([dl](const SimTK::State& st) { return describeSignals(*dl, st); });
        for (const std::string& n : fmuOutputNames()) {
            const Signal* found = nullptr;
            for (const Signal& sg : dl_->getSignals())
                if (sg.name == n) found = &sg;
            if (!found) throw FmuError("the plant has no signal " + n);
            outputs_.push_back(found);
        }
    } catch (const FmuError&) {
        dl_.reset();
        sim_.reset();
        throw;
    } catch (const std::exception& ex) {
        dl_.reset();
        sim_.reset();
        throw FmuError(ex.what());
    }
    time_ = 0;
    realized_ = false;
    eventsLogged_ = 0;
    dirty_ = false;
}

const SimTK::State& DrivelineFmu::realized() {
    if (!realized_) {
        dl_->getNetwork().getSystem().realize(state_, SimTK::Stage::Acceleration);
        realized_ = true;
    }
    return state_;
}

void DrivelineFmu::doStep(double t, double h) {
    needPhase(phase_ == Phase::Stepping, "fmi2DoStep");
    if (!std::isfinite(t) || std::abs(t - time_) > 1e-9 * std::max(1.0, std::abs(time_)))
        throw FmuError(
            fmt::format("fmi2DoStep: currentCommunicationPoint {:.17g} s is not the FMU's time {:.17g} s", t, time_));
    if (!std::isfinite(h) || !(h > 0))
        throw FmuError(fmt::format("fmi2DoStep: communicationStepSize {} is not > 0", h));
    const double tEnd = time_ + h;
    try {
        sim_->run(state_, tEnd, [](const SimTK::State&) {});
    } catch (const std::exception& ex) {  // the state is still the one at t
        phase_ = Phase::Failed;
        throw FmuError(fmt::format("fmi2DoStep from t = {:.9g} s: {}", time_, ex.what()));
    }
    for (std::size_t k = 0; k < u_.size(); ++k) u_[k] += du_[k] * h;
    time_ = tEnd;
    realized_ = false;
    const std::vector<LoggedEvent>& ev = dl_->getNetwork().getEventLog().getEvents();
    for (; eventsLogged_ < ev.size(); ++eventsLogged_)
        if (log_) {
            const LoggedEvent& e = ev[eventsLogged_];
            log_("logEvents", fmt::format("t = {:.9f} s: {} {} -> {}", e.time, e.subsystem, e.from, e.to));
        }
}

void DrivelineFmu::terminate() {
    needPhase(phase_ == Phase::Stepping || phase_ == Phase::Initialization, "fmi2Terminate");
    phase_ = Phase::Terminated;
}

double DrivelineFmu::getReal(unsigned vr) {
    const FmuVariable& v = variable(vr, FmuType::Real, "fmi2GetReal");
    if (v.input >= 0) return u_[v.input];
    if (v.output >= 0) {
        needPhase(phase_ != Phase::Instantiated, "fmi2GetReal of an output");
        if (phase_ == Phase::Initialization && dirty_) build();
        return outputs_[v.output]->value(realized());
    }
    if (params_ && !dirty_) return Parameters::registry()[v.param].scalarOf(*params_);
    const auto it = set_.find(vr);
    return std::stod(it != set_.end() ? it->second : v.start);
}

int DrivelineFmu::getInteger(unsigned vr) {
    const FmuVariable& v = variable(vr, FmuType::Integer, "fmi2GetInteger");
    needPhase(phase_ != Phase::Instantiated, "fmi2GetInteger of an output");
    if (phase_ == Phase::Initialization && dirty_) build();
    return int(std::lround(outputs_[v.output]->value(realized())));
}

std::string DrivelineFmu::getString(unsigned vr) {
    const FmuVariable& v = variable(vr, FmuType::String, "fmi2GetString");
    if (v.param < 0) return scenario_;
    if (params_ && !dirty_) return fmuParameterText(Parameters::registry()[v.param], *params_);
    const auto it = set_.find(vr);
    return it != set_.end() ? it->second : v.start;
}

void DrivelineFmu::setReal(unsigned vr, double value) {
    const FmuVariable& v = variable(vr, FmuType::Real, "fmi2SetReal");
    if (!std::isfinite(value)) throw FmuError(fmt::format("fmi2SetReal: {} = {} is not finite", v.name, value));
    if (v.output >= 0) throw FmuError(fmt::format("fmi2SetReal: {} is an output", v.name));
    if (v.input >= 0) {
        needPhase(phase_ == Phase::Instantiated || phase_ == Phase::Initialization || phase_ == Phase::Stepping,
                  "fmi2SetReal of an input");
        u_[v.input] = value;
        du_[v.input] = 0;
        inputSet_[v.input] = true;
        if (phase_ != Phase::Stepping) dirty_ = true;  // the initial state is the inputs' steady state
        realized_ = false;
        return;
    }
    needPhase(phase_ == Phase::Instantiated || phase_ == Phase::Initialization, "fmi2SetReal of a fixed parameter");
    if (const auto broken = Parameters::registry()[v.param].checkScalar(value))
        throw FmuError(fmt::format("fmi2SetReal: {} = {}: {}", v.name, value, *broken));
    set_[vr] = fmt::format("{:.17g}", value);
    dirty_ = true;
}

void DrivelineFmu::setInteger(unsigned vr, int) {
    const FmuVariable& v = variable(vr, FmuType::Integer, "fmi2SetInteger");
    throw FmuError(fmt::format("fmi2SetInteger: {} is an output", v.name));
}

void DrivelineFmu::setString(unsigned vr, const std::string& value) {
    const FmuVariable& v = variable(vr, FmuType::String, "fmi2SetString");
    needPhase(phase_ == Phase::Instantiated || phase_ == Phase::Initialization, "fmi2SetString of a fixed parameter");
    try {
        if (v.param < 0) {
            (void)loadFmuScenario(value, resources_);
            scenario_ = value;
        } else {
            Parameters trial = Parameters::defaults();
            setParameter(trial, v.name + "=" + value);
            set_[vr] = value;
        }
    } catch (const std::exception& ex) {
        throw FmuError(fmt::format("fmi2SetString: {}: {}", v.name, ex.what()));
    }
    dirty_ = true;
}

void DrivelineFmu::setRealInputDerivative(unsigned vr, int order, double value) {
    const FmuVariable& v = variable(vr, FmuType::Real, "fmi2SetRealInputDerivatives");
    if (v.input < 0) throw FmuError(fmt::format("fmi2SetRealInputDerivatives: {} is not an input", v.name));
    if (order != 1)
        throw FmuError(fmt::format("fmi2SetRealInputDerivatives: {}: order {} (only 1: inputs are linear over a step)",
                                   v.name, order));
    if (!std::isfinite(value))
        throw FmuError(fmt::format("fmi2SetRealInputDerivatives: d{}/dt = {} is not finite", v.name, value));
    du_[v.input] = value;
}

std::unique_ptr<DrivelineFmu::Snapshot> DrivelineFmu::getState() const {
    needPhase(phase_ == Phase::Stepping, "fmi2GetFMUstate");
    auto s = std::make_unique<Snapshot>();
    s->owner = this;
    s->plant = dl_.get();
    s->state = state_;
    s->u = u_;
    s->du = du_;
    s->time = time_;
    s->log = dl_->getNetwork().getEventLog();
    s->eventsLogged = eventsLogged_;
    return s;
}

bool DrivelineFmu::owns(const Snapshot& s) const { return s.owner == this; }

void DrivelineFmu::setState(const Snapshot& s) {
    if (s.owner != this) throw FmuError("fmi2SetFMUstate: the state belongs to another instance");
    if (!dl_ || s.plant != dl_.get())
        throw FmuError("fmi2SetFMUstate: the state was taken before fmi2Reset or a new initialisation");
    needPhase(phase_ == Phase::Stepping || phase_ == Phase::Failed, "fmi2SetFMUstate");
    state_ = s.state;
    u_ = s.u;
    du_ = s.du;
    time_ = s.time;
    dl_->updNetwork().updEventLog() = s.log;
    eventsLogged_ = s.eventsLogged;
    realized_ = false;
    phase_ = Phase::Stepping;
}

}  // namespace amt
