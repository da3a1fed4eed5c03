#include "python/PyController.h"

#include "control/PluginController.h"
#include "core/InputError.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace amt::py {

namespace pyb = pybind11;

namespace {

Command commandOf(const std::string& name) {
    Command c{};
    if (commandByName(name, c)) return c;
    std::string known;
    for (int k = 0; k < kNumCommands; ++k) known += (k ? ", " : "") + std::string(commandName(Command(k)));
    throw InputError("controller", 0, "outputs", "'" + name + "' is not a command: one of " + known);
}

/** The callback's commands u (a dict by name or a sequence in outputs order) into `u`. */
void readCommands(const pyb::handle r, const std::vector<Command>& outputs, double* u) {
    if (pyb::isinstance<pyb::dict>(r)) {
        const pyb::dict d = pyb::reinterpret_borrow<pyb::dict>(r);
        for (std::size_t j = 0; j < outputs.size(); ++j)
            if (d.contains(commandName(outputs[j]))) u[j] = d[commandName(outputs[j])].cast<double>();
        for (const auto& kv : d) (void)commandOf(pyb::str(kv.first));  // a command it does not declare
        return;
    }
    const pyb::sequence s = pyb::reinterpret_borrow<pyb::sequence>(r);
    if (s.size() != outputs.size())
        throw std::invalid_argument(
            fmt::format("the callback returned {} commands; outputs has {}", s.size(), outputs.size()));
    for (std::size_t j = 0; j < outputs.size(); ++j) u[j] = s[j].cast<double>();
}

}  // namespace

PyController::PyController(const pyb::object& spec) {
    step_ = pyb::hasattr(spec, "step") ? spec.attr("step") : spec;
    if (!PyCallable_Check(step_.ptr())) throw InputError("controller", 0, "step", "must be callable");
    if (!pyb::hasattr(spec, "outputs") || !pyb::hasattr(spec, "inputs"))
        throw InputError("controller", 0, "",
                         "give an amtsim.Controller(step, inputs=[...], outputs=[...], period=...)");
    for (const pyb::handle h : spec.attr("inputs")) inputs_.push_back(pyb::str(h));
    for (const pyb::handle h : spec.attr("outputs")) outputs_.push_back(commandOf(pyb::str(h)));
    if (outputs_.empty()) throw InputError("controller", 0, "outputs", "at least one command");
    period_ = pyb::hasattr(spec, "period") ? spec.attr("period").cast<double>() : 1e-3;
    if (!(period_ > 0) || !std::isfinite(period_)) throw InputError("controller", 0, "period", "must be > 0 s");
    u0_.assign(outputs_.size(), 0.0);
    const pyb::object initial = pyb::getattr(spec, "initial", pyb::none());
    if (!initial.is_none()) readCommands(initial, outputs_, u0_.data());
    const pyb::object states = pyb::getattr(spec, "states", pyb::none());
    stateful_ = !states.is_none();
    if (stateful_)
        for (const pyb::handle h : states) x0_.push_back(h.cast<double>());
}

PyController::~PyController() {
    pyb::gil_scoped_acquire gil;  // the Python objects are released with the GIL held
    pending_.reset();
    step_ = pyb::object();
}

void PyController::initialize(double* x, double* u) const {
    std::copy(x0_.begin(), x0_.end(), x);
    std::copy(u0_.begin(), u0_.end(), u);
}

void PyController::step(double t, const double* y, double* x, double* u) const {
    pyb::gil_scoped_acquire gil;
    try {
        pyb::dict measured;
        for (std::size_t i = 0; i < inputs_.size(); ++i) measured[pyb::str(inputs_[i])] = y[i];
        if (!stateful_) {
            readCommands(step_(t, measured), outputs_, u);
            return;
        }
        pyb::list xs;
        for (int i = 0; i < numStates(); ++i) xs.append(x[i]);
        const pyb::tuple r = step_(t, measured, xs).cast<pyb::tuple>();
        if (r.size() != 2) throw std::invalid_argument("a controller with states returns (commands, states)");
        readCommands(r[0], outputs_, u);
        const pyb::sequence nx = r[1].cast<pyb::sequence>();
        if (int(nx.size()) != numStates())
            throw std::invalid_argument(
                fmt::format("the callback returned {} states; the controller has {}", nx.size(), numStates()));
        for (int i = 0; i < numStates(); ++i) x[i] = nx[i].cast<double>();
    } catch (pyb::error_already_set& e) {
        if (!pending_) pending_ = std::make_unique<pyb::error_already_set>(std::move(e));
        throw std::runtime_error("the Python controller raised an exception");
    } catch (const std::exception& e) {  // a cast or shape error: raised as a ValueError after the run
        if (!pending_) {
            PyErr_SetString(PyExc_ValueError, (std::string("controller callback: ") + e.what()).c_str());
            pending_ = std::make_unique<pyb::error_already_set>();
        }
        throw std::runtime_error(std::string("the Python controller failed: ") + e.what());
    }
}

void PyController::rethrowPending() const {
    if (!pending_) return;
    std::unique_ptr<pyb::error_already_set> e = std::move(pending_);
    throw pyb::error_already_set(*e);
}

}  // namespace amt::py
