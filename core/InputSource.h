/** @file
InputSource: an imposed input of the plant (a torque, a pressure, a valve
current) as a function of time — a scenario's table — or of the state — the
held output of a sampled controller, a discrete variable that changes only at
its events (control/ControlLoop.h). Elements read it at the state they are
evaluated on, so both kinds look the same to them. */
#pragma once

#include "core/SimbodyGuard.h"

#include <functional>
#include <type_traits>
#include <utility>

namespace amt {

class InputSource {
public:
    using OfTime = std::function<double(double t)>;
    using OfState = std::function<double(const SimTK::State&)>;

    InputSource() = default;
    /** From a callable of time (a table, a lambda of t) or of the state. */
    template <class F,
              std::enable_if_t<std::is_invocable_r_v<double, F, double> && !std::is_invocable_v<F, const SimTK::State&>,
                               int> = 0>
    InputSource(F f) : ofTime_(std::move(f)) {}  // NOLINT: implicit, as the std::function it replaces
    template <class F, std::enable_if_t<std::is_invocable_r_v<double, F, const SimTK::State&>, int> = 0>
    InputSource(F f) : ofState_(std::move(f)) {}  // NOLINT

    /** The input's value at a state [its unit]. */
    double operator()(const SimTK::State& s) const { return ofState_ ? ofState_(s) : ofTime_(s.getTime()); }
    explicit operator bool() const { return bool(ofState_) || bool(ofTime_); }

private:
    OfTime ofTime_;
    OfState ofState_;
};

}  // namespace amt
