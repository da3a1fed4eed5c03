#include "core/Plant.h"

#include "core/SimTKUsing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
constexpr int kChannels = int(EnergyChannel::Exchange) + 1;
}

double EnergyAccount::residual(const EnergyAccount& e0) const {
    return (inputWork - e0.inputWork) - (stored() - e0.stored()) - (dissipated() - e0.dissipated());
}

double EnergyAccount::throughput(const EnergyAccount& e0) const {
    double sum = 0;
    for (std::size_t i = 0; i < terms.size(); ++i)
        if (terms[i].kind != EnergyTerm::Kind::Store)
            sum += std::abs(terms[i].value - (i < e0.terms.size() ? e0.terms[i].value : 0.0));
    return sum;
}

double EnergyAccount::relativeResidual(const EnergyAccount& e0) const {
    const double d = throughput(e0);
    return d > 0 ? std::abs(residual(e0)) / d : 0.0;
}

/** Stops the integrator at input discontinuities (no-op handler). */
class Plant::Breakpoints : public ScheduledEventHandler {
public:
    explicit Breakpoints(const std::vector<double>& times) : times_(times) {}
    Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
        const double t = s.getTime();
        const auto it = includeCurrentTime ? std::lower_bound(times_.begin(), times_.end(), t)
                                           : std::upper_bound(times_.begin(), times_.end(), t);
        return it == times_.end() ? Infinity : *it;
    }
    void handleEvent(State&, Real, bool&) const override {}

private:
    const std::vector<double>& times_;
};

Plant::Plant(double energyScale) : matter_(system_), forces_(system_), aux_(system_), energyScale_(energyScale) {
    system_.setUseUniformBackground(true);
    // The unlabelled impulse integral: its Z block is handed out before
    // finalize (FrictionClutch, GearPair), so it is allocated now.
    impulseSlot_ = aux_.addZBlock("energy.impulse", Vector(1, 0.0), Vector(1, energyScale),
                                  [](const State&, VectorView zdot) { zdot[0] = 0; });
}

void Plant::requireOpen(const char* what) const {
    if (finalized_) throw std::logic_error(std::string("Plant: ") + what + " after finalize()");
}

int Plant::termFor(EnergyTerm::Kind kind, EnergyChannel channel, const std::string& label) {
    for (std::size_t i = 0; i < integrals_.size(); ++i)
        if (integrals_[i].kind == kind && integrals_[i].channel == channel && integrals_[i].label == label)
            return int(i);
    EnergyTerm t;
    t.label = label;
    t.kind = kind;
    t.channel = channel;
    integrals_.push_back(t);
    return int(integrals_.size()) - 1;
}

void Plant::addPower(EnergyChannel channel, StateFunction power, const std::string& label) {
    requireOpen("addPower");
    powers_.emplace_back(termFor(EnergyTerm::Kind::Power, channel, label), std::move(power));
}

void Plant::addStoredEnergy(EnergyStore store, StateFunction energy, const std::string& label) {
    requireOpen("addStoredEnergy");
    stores_.push_back({store, std::move(energy), label});
}

ImpulseTerm Plant::addImpulseTerm(const std::string& label) {
    requireOpen("addImpulseTerm");
    return ImpulseTerm(*this, termFor(EnergyTerm::Kind::Impulse, EnergyChannel::Input, label));
}

void Plant::bookImpulseLoss(State& s, const ImpulseTerm& term, double energy) const {
    const int i = term.term_;
    if (!finalized_ || term.plant_ != this || i < 0 || i >= int(integrals_.size()) ||
        integrals_[i].kind != EnergyTerm::Kind::Impulse)
        throw std::logic_error("Plant::bookImpulseLoss: no such impulse term");
    energy_.upd(s)[i] += energy;
}

void Plant::addBreakpoints(const std::vector<double>& times) {
    requireOpen("addBreakpoints");
    for (double t : times)
        if (std::isfinite(t)) breakpoints_.push_back(t);
    std::sort(breakpoints_.begin(), breakpoints_.end());
    breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
}

void Plant::addReleasable(Releasable r) {
    requireOpen("addReleasable");
    releasables_.push_back(std::move(r));
}

int Plant::restoreConsistency(State& s, double tol) const {
    int changes = 0;
    const std::size_t limit = 4 * releasables_.size() + 4;
    for (std::size_t iter = 0; iter < limit; ++iter) {
        system_.realize(s, Stage::Acceleration);
        int worst = -1;
        double fmin = -tol;
        for (std::size_t i = 0; i < releasables_.size(); ++i) {
            const double f = releasables_[i].force(s);
            if (f < fmin) fmin = f, worst = int(i);
        }
        if (worst >= 0) {
            releasables_[worst].release(s);
            ++changes;
            continue;
        }
        bool touched = false;
        for (const auto& r : releasables_)
            if (r.touch && r.touch(s)) {
                touched = true;
                ++changes;
                break;
            }
        if (!touched) break;
    }
    system_.realize(s, Stage::Acceleration);
    return changes;
}

State Plant::finalize() {
    requireOpen("finalize");
    if (!breakpoints_.empty()) system_.addEventHandler(new Breakpoints(breakpoints_));
    const int n = int(integrals_.size());
    if (n > 0)
        energy_ = aux_.addZBlock("energy", Vector(n, 0.0), Vector(n, energyScale_),
                                 [this](const State& s, VectorView zdot) { energyDerivative(s, zdot); });
    finalized_ = true;
    State s = system_.realizeTopology();
    system_.realizeModel(s);
    return s;
}

void Plant::energyDerivative(const State& s, VectorView zdot) const {
    for (int i = 0; i < zdot.size(); ++i) zdot[i] = 0;
    for (const auto& [term, power] : powers_) zdot[term] += power(s);
}

EnergyAccount Plant::getEnergy(const State& s) const {
    system_.realize(s, Stage::Dynamics);
    EnergyAccount e;
    e.kinetic = system_.calcKineticEnergy(s);
    e.elastic = system_.calcPotentialEnergy(s);
    e.impulseLoss = impulseSlot_.get(s)[0];
    {
        EnergyTerm t;
        t.kind = EnergyTerm::Kind::Impulse;
        t.value = e.impulseLoss;
        e.terms.push_back(t);
    }
    const VectorView z = energy_.isValid() ? energy_.get(s) : aux_.getZ(s)(0, 0);
    std::array<double, kChannels> channel{};
    for (std::size_t i = 0; i < integrals_.size(); ++i) {
        EnergyTerm t = integrals_[i];
        t.value = z[int(i)];
        if (t.kind == EnergyTerm::Kind::Impulse)
            e.impulseLoss += t.value;
        else
            channel[int(t.channel)] += t.value;
        e.terms.push_back(t);
    }
    e.boundaryWork = channel[int(EnergyChannel::Input)];
    e.exchangeWork = channel[int(EnergyChannel::Exchange)];
    e.inputWork = e.boundaryWork + e.exchangeWork;
    e.dampingLoss = channel[int(EnergyChannel::Damping)];
    e.clutchLoss = channel[int(EnergyChannel::ClutchSlip)];
    e.frictionLoss = channel[int(EnergyChannel::Friction)];
    e.hydraulicLoss = channel[int(EnergyChannel::Hydraulic)];
    for (const Store& st : stores_) {
        const double v = st.energy(s);
        (st.store == EnergyStore::Kinetic ? e.kinetic : st.store == EnergyStore::Elastic ? e.elastic : e.fluid) += v;
        auto it = std::find_if(e.terms.begin(), e.terms.end(), [&](const EnergyTerm& t) {
            return t.kind == EnergyTerm::Kind::Store && t.store == st.store && t.label == st.label;
        });
        if (it == e.terms.end()) {
            EnergyTerm t;
            t.label = st.label;
            t.kind = EnergyTerm::Kind::Store;
            t.store = st.store;
            e.terms.push_back(t);
            it = e.terms.end() - 1;
        }
        it->value += v;
    }
    return e;
}

}  // namespace amt
