#include "core/CouplingAccount.h"

#include "core/SimTKUsing.h"

#include <cmath>

namespace amt {

CouplingAccount::CouplingAccount(std::vector<CouplingPort> ports) : ports_(std::move(ports)) {
    for (const CouplingPort& p : ports_) terms_.push_back({p.label, p.sideA, p.sideB});
    lastA_.assign(ports_.size(), 0.0);
    lastB_.assign(ports_.size(), 0.0);
}

void CouplingAccount::sample(const State& s) {
    const double t = s.getTime();
    for (std::size_t i = 0; i < ports_.size(); ++i) {
        const double a = ports_[i].powerA(s), b = ports_[i].powerB(s);
        if (started_) {
            const double h = 0.5 * (t - lastT_);
            terms_[i].workA += h * (lastA_[i] + a);
            terms_[i].workB += h * (lastB_[i] + b);
            terms_[i].residual += h * ((lastA_[i] - lastB_[i]) + (a - b));  // pointwise difference first
        }
        lastA_[i] = a;
        lastB_[i] = b;
    }
    lastT_ = t;
    started_ = true;
}

double CouplingAccount::residual() const {
    double r = 0;
    for (const Term& t : terms_) r += t.residual;
    return r;
}

double CouplingAccount::throughput() const {
    double d = 0;
    for (const Term& t : terms_) d += std::abs(t.workA) + std::abs(t.workB);
    return d;
}

double CouplingAccount::relativeResidual() const {
    const double d = throughput();
    return d > 0 ? std::abs(residual()) / d : 0.0;
}

}  // namespace amt
