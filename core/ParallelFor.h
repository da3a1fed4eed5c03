/** @file
ParallelFor: runs independent jobs on a few threads — finite-difference
Jacobian columns (studies/LeastSquares), effect signatures, independent fits. */
#pragma once

#include <functional>

namespace amt {

/** Runs f(0..n−1) on up to `threads` threads (0 = all cores), each index
exactly once, in no particular order; the first exception is rethrown after
all have finished. */
void parallelFor(int n, int threads, const std::function<void(int)>& f);

}  // namespace amt
