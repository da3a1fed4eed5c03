/** @file
CouplingAccount: an energy check of the plant's internal couplings that the
energy account cannot make. The account books a coupling's exchange (the
chambers' area mismatch, the clutch lever) from the very forces it balances,
so a sign error in such a force still closes the balance. Here each coupling
is a port with two sides whose powers are computed independently — e.g. a
chamber's hydraulic side p·V̇ (its pressure and its own volume law at the
walls' pressure areas) and its mechanical side F·v (the force the chamber
applies to its walls, times their speeds) — and agree at every instant in a
consistent model. Their works are integrated by the trapezoidal rule over the
states the caller samples (the output times), outside the integrator, so the
run is unchanged by the check; since the two sides agree pointwise, the
residual does not depend on the sampling, while each side's work is as
accurate as the sampling. */
#pragma once

#include "core/SimbodyGuard.h"

#include <functional>
#include <string>
#include <vector>

namespace amt {

/** One coupling of two elements: the power [W] each side says crosses it. */
struct CouplingPort {
    std::string label;  ///< e.g. "chamber_p_1", "clutch_lever"
    std::string sideA;  ///< e.g. "hydraulic"
    std::string sideB;  ///< e.g. "mechanical"
    std::function<double(const SimTK::State&)> powerA, powerB;
};

class CouplingAccount {
public:
    struct Term {
        std::string label, sideA, sideB;
        double workA = 0, workB = 0;  ///< ∫ power dt of each side [J]
        double residual = 0;          ///< ∫ (powerA − powerB) dt [J]
    };
    explicit CouplingAccount(std::vector<CouplingPort> ports);
    /** Adds the interval since the previous sample (trapezoidal rule); the
    state must be realized to Velocity stage at least. */
    void sample(const SimTK::State& s);
    const std::vector<Term>& getTerms() const { return terms_; }
    double residual() const;          ///< Σ term residuals [J]
    double throughput() const;        ///< Σ (|workA| + |workB|) [J]
    double relativeResidual() const;  ///< |residual| / throughput (0 if nothing flowed)
    bool empty() const { return ports_.empty(); }

private:
    std::vector<CouplingPort> ports_;
    std::vector<Term> terms_;
    std::vector<double> lastA_, lastB_;
    double lastT_ = 0;
    bool started_ = false;
};

}  // namespace amt
