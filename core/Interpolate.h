/** @file
Linear interpolation of a sampled trace, the one used wherever a recorded or
measured signal is read between its samples (replay alignment, metrics, checks,
sensor truth, the CoupledClutches reference comparison). */
#pragma once

#include <vector>

namespace amt {

/** y(tq) of the trace (t[i], y[i]): linear between samples, held at the first
    and last value outside [t.front(), t.back()]. `t` is non-decreasing (s, or
    any unit: the function is unit-agnostic); at a repeated time the later
    sample holds. NaN for an empty trace.
    @throws std::invalid_argument if t and y differ in size */
double interpolateTrace(const std::vector<double>& t, const std::vector<double>& y, double tq);

}  // namespace amt
