/** @file
Helpers of CvodeStepper: the Jacobian's structure (exact q̇ = u rows, the learnt
sparsity pattern of the other rows and its column groups). */
#pragma once

#include "core/SimbodyGuard.h"

#include <utility>
#include <vector>

namespace amt::internal {

/** For each q of `system`'s matter in `s`: the index of the u with q̇ = u
exactly (a one-coordinate mobiliser whose N block is 1), or −1. A system that
is not a MultibodySystem gets −1 everywhere. */
std::vector<int> exactRateOfQ(const SimTK::System& system, const SimTK::State& s);

/** Which constraints of `system`'s matter are enabled in `s` (1) or not (0):
the part of a mode key every multibody system has (CvodeOptions::appendModeKey). */
std::vector<int> enabledConstraints(const SimTK::System& system, const SimTK::State& s);

/** The pattern of ∂f/∂y learnt from a full difference quotient, and a
column grouping of it: two columns share a group when no row depends on
both, so one right-hand side differences the whole group (Curtis, Powell and
Reid). Rows with an exact rate (q̇ = u) are left out of the pattern and set
to their known 1. */
class JacobianStructure {
public:
    void reset(int ny, int nq, const std::vector<int>& qRate);
    /** Adds the nonzeros of a full difference-quotient Jacobian, given by its
    columns (each ny long), to the pattern (the union of every pattern
    learnt so far: a superset is still right) and regroups. */
    void learn(const std::vector<const double*>& columns);
    void invalidate() { valid_ = false; }
    bool valid() const { return valid_; }
    const std::vector<std::vector<int>>& groups() const { return groups_; }
    const std::vector<int>& rows(int column) const { return rows_[column]; }
    /** (q row, u column) pairs of the exact rows. */
    const std::vector<std::pair<int, int>>& exactRows() const { return exact_; }

private:
    int ny_ = 0;
    bool valid_ = false;
    std::vector<char> isExactRow_;
    std::vector<std::pair<int, int>> exact_;
    std::vector<std::vector<char>> seen_;   // seen_[column][row]: a nonzero in some learnt pattern of this mode
    std::vector<std::vector<int>> rows_;    // nonzero rows of each column
    std::vector<std::vector<int>> groups_;  // columns differenced together (empty columns are in none)
};

}  // namespace amt::internal
