/** @file
PyController: a Python callable as a control/Controller, sampled by ControlLoop like the
built-in and plugin controllers (its period, zero-order hold). It holds the GIL only while
the callback runs, so a run of its own releases it. The controller is an object with
`step`, `inputs` (measured channels), `outputs` (commands: T_e, p_cp, i_1, i_2, rank),
`period` [s], `initial` (the commands before the first sample) and `states` (an initial
state vector, or None): amtsim.Controller in python/amtsim/__init__.py.

Without states the callback is step(t, y) -> u; with states it is step(t, y, x) -> (u, x),
x then living in the plant's discrete state like a C++ controller's (a run is replayable).
y is a dict {channel: value}; u a dict {command: value} (a command left out keeps its held
value) or a sequence in outputs order. */
#pragma once

#include "control/Controller.h"

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

namespace amt::py {

class PyController : public Controller {
public:
    /** @throws InputError (controller: KEY: RULE) for a malformed controller */
    explicit PyController(const pybind11::object& spec);
    ~PyController() override;

    std::string name() const override { return "python"; }
    const std::vector<std::string>& inputs() const override { return inputs_; }
    const std::vector<Command>& outputs() const override { return outputs_; }
    int numStates() const override { return int(x0_.size()); }
    void initialize(double* x, double* u) const override;
    void step(double t, const double* y, double* x, double* u) const override;

    double period() const { return period_; }
    /** Re-raises (as the Python exception it was) an error the callback raised during a run,
    if any; call with the GIL held. */
    void rethrowPending() const;

private:
    pybind11::object step_;
    std::vector<std::string> inputs_;
    std::vector<Command> outputs_;
    std::vector<double> u0_, x0_;
    double period_ = 1e-3;
    bool stateful_ = false;
    mutable std::unique_ptr<pybind11::error_already_set> pending_;  // the callback's first error
};

}  // namespace amt::py
