/** @file
ZenoGuard: turns an unbounded cascade of mode changes at one instant into a
clear SimulationError instead of a hang. */
#pragma once

#include "core/SimulationError.h"

#include <string>

namespace amt {

/** Counts mode changes of one element; more than `limit` within `window`
seconds throws a SimulationError naming the element. Diagnostic state only:
it never changes the simulated trajectory. */
class ZenoGuard {
public:
    ZenoGuard(std::string element, int limit = 50, double window = 1e-9)
        : element_(std::move(element)), limit_(limit), window_(window) {}

    void check(double t) const {
        if (t - t0_ > window_) {
            t0_ = t;
            count_ = 0;
        }
        if (++count_ > limit_)
            throw SimulationError(
                t, element_,
                "more than " + std::to_string(limit_) + " mode changes within an instant (Zeno chattering)");
    }

private:
    std::string element_;
    int limit_;
    double window_;
    mutable double t0_ = -1e300;
    mutable int count_ = 0;
};

}  // namespace amt
