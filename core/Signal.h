/** @file
Signal: a named output channel of a plant, in SI units. */
#pragma once

#include "core/SimbodyGuard.h"

#include <functional>
#include <string>

namespace amt {

/** A named output channel (MODEL.md §9); evaluated on a state realized to
Acceleration stage. Discrete channels (gear_state, clutch_state) also have a
`text` form, the state's name, which is what the trace CSV writes. */
struct Signal {
    std::string name;
    std::string unit;
    std::function<double(const SimTK::State&)> value;
    std::function<std::string(const SimTK::State&)> text = nullptr;
};

}  // namespace amt
