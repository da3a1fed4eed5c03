#include "core/CvodeStepper_internal.h"
#include "core/SimTKUsing.h"

#include <algorithm>
#include <numeric>

namespace amt::internal {

using SimTK::ConstraintIndex;
using SimTK::System;

std::vector<int> exactRateOfQ(const System& system, const State& s) {
    std::vector<int> rate(s.getNQ(), -1);
    if (!MultibodySystem::isInstanceOf(system) || s.getNQ() != s.getNU()) return rate;
    const SimbodyMatterSubsystem& matter = MultibodySystem::downcast(system).getMatterSubsystem();
    const int n = s.getNU();
    // Column j of N from N·e_j; q̇ = u_j exactly when that column is e_i with
    // a 1, for a one-coordinate mobiliser (constant N: pins and sliders).
    Vector u(n, 0.0), qdot(n);
    std::vector<int> owner(n, -1);
    for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
        const MobilizedBody& mb = matter.getMobilizedBody(b);
        if (mb.getNumQ(s) != 1 || mb.getNumU(s) != 1) continue;
        owner[mb.getFirstUIndex(s)] = mb.getFirstQIndex(s);
    }
    for (int j = 0; j < n; ++j) {
        u = 0;
        u[j] = 1;
        matter.multiplyByN(s, false, u, qdot);
        int hit = -1, nonzero = 0;
        for (int i = 0; i < n; ++i)
            if (qdot[i] != 0) ++nonzero, hit = i;
        if (nonzero == 1 && qdot[hit] == 1.0 && owner[j] == hit) rate[hit] = j;
    }
    return rate;
}

std::vector<int> enabledConstraints(const System& system, const State& s) {
    std::vector<int> key;
    if (!MultibodySystem::isInstanceOf(system)) return key;
    const SimbodyMatterSubsystem& matter = MultibodySystem::downcast(system).getMatterSubsystem();
    for (ConstraintIndex c(0); c < matter.getNumConstraints(); ++c)
        key.push_back(matter.getConstraint(c).isDisabled(s) ? 0 : 1);
    return key;
}

void JacobianStructure::reset(int ny, int nq, const std::vector<int>& qRate) {
    ny_ = ny;
    valid_ = false;
    isExactRow_.assign(ny, 0);
    exact_.clear();
    for (int i = 0; i < nq; ++i)
        if (qRate[i] >= 0) isExactRow_[i] = 1, exact_.emplace_back(i, nq + qRate[i]);
    seen_.assign(ny, std::vector<char>(ny, 0));
    rows_.assign(ny, {});
    groups_.clear();
}

void JacobianStructure::learn(const std::vector<const double*>& columns) {
    for (int j = 0; j < ny_; ++j) {
        const double* col = columns[j];
        for (int i = 0; i < ny_; ++i)
            if (!isExactRow_[i] && col[i] != 0) seen_[j][i] = 1;
    }
    for (int j = 0; j < ny_; ++j) {
        rows_[j].clear();
        for (int i = 0; i < ny_; ++i)
            if (seen_[j][i]) rows_[j].push_back(i);
    }
    // Greedy colouring, densest columns first.
    std::vector<int> order(ny_);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rows_[a].size() > rows_[b].size(); });
    groups_.clear();
    std::vector<std::vector<char>> used;  // rows taken by each group
    for (int j : order) {
        if (rows_[j].empty()) continue;
        std::size_t g = 0;
        for (; g < groups_.size(); ++g)
            if (std::none_of(rows_[j].begin(), rows_[j].end(), [&](int i) { return used[g][i]; })) break;
        if (g == groups_.size()) groups_.emplace_back(), used.emplace_back(ny_, 0);
        groups_[g].push_back(j);
        for (int i : rows_[j]) used[g][i] = 1;
    }
    valid_ = true;
}

}  // namespace amt::internal
