/** @file
Controller: a sampled controller in the loop of the plant. The plant samples
it every period with zero-order-hold outputs (control/ControlLoop.h): at each
sample time it reads the measured channels y, updates its state x and writes
its commands u. Its whole state is x, which the loop keeps in the plant's
discrete state, so a run is deterministic and an integrator restart replays it
exactly; an implementation keeps nothing mutable of its own. */
#pragma once

#include "model/DrivelineConfig.h"

#include <string>
#include <vector>

namespace amt {

class Controller {
public:
    virtual ~Controller() = default;
    virtual std::string name() const = 0;
    /** The measured channels it reads, by signal name (MODEL.md §9), SI. */
    virtual const std::vector<std::string>& inputs() const = 0;
    /** The commands it writes (the others come from the scenario's tables). */
    virtual const std::vector<Command>& outputs() const = 0;
    virtual int numStates() const = 0;
    /** The state x (numStates()) and outputs u (outputs().size()) before the first sample. */
    virtual void initialize(double* x, double* u) const = 0;
    /** One sample at time t [s]: reads y (inputs()), updates x, writes u. */
    virtual void step(double t, const double* y, double* x, double* u) const = 0;
    /** The discrete mode of x, recorded as ctrl_mode, and its name. */
    virtual int mode(const double* x) const { return 0; }
    virtual std::string modeName(int mode) const { return std::to_string(mode); }
};

}  // namespace amt
