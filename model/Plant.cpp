#include "model/Plant.h"

#include "model/SimTKUsing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
constexpr int kChannels = int(EnergyChannel::Hydraulic) + 1;  // + 1 slot for impulses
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

Plant::Plant(double energyScale) : matter_(system_), forces_(system_), aux_(system_) {
    system_.setUseUniformBackground(true);
    energyFirst_ = aux_.addZBlock("energy", Vector(kChannels + 1, 0.0),
                                  Vector(kChannels + 1, energyScale),
                                  [this](const State& s, VectorView zdot) { energyDerivative(s, zdot); });
}

void Plant::requireOpen(const char* what) const {
    if (finalized_) throw std::logic_error(std::string("Plant: ") + what + " after finalize()");
}

void Plant::addPower(EnergyChannel channel, StateFunction power) {
    requireOpen("addPower");
    powers_.emplace_back(channel, std::move(power));
}

void Plant::addFluidEnergy(StateFunction energy) {
    requireOpen("addFluidEnergy");
    fluid_.push_back(std::move(energy));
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
    finalized_ = true;
    State s = system_.realizeTopology();
    system_.realizeModel(s);
    return s;
}

void Plant::energyDerivative(const State& s, VectorView zdot) const {
    for (int i = 0; i < zdot.size(); ++i) zdot[i] = 0;
    for (const auto& [channel, power] : powers_) zdot[int(channel)] += power(s);
}

EnergyAccount Plant::getEnergy(const State& s) const {
    system_.realize(s, Stage::Dynamics);
    EnergyAccount e;
    e.kinetic = system_.calcKineticEnergy(s);
    e.elastic = system_.calcPotentialEnergy(s);
    for (const auto& f : fluid_) e.fluid += f(s);
    const VectorView z = aux_.getZBlock(s, energyFirst_, kChannels + 1);
    e.inputWork = z[int(EnergyChannel::Input)];
    e.dampingLoss = z[int(EnergyChannel::Damping)];
    e.clutchLoss = z[int(EnergyChannel::ClutchSlip)];
    e.frictionLoss = z[int(EnergyChannel::Friction)];
    e.hydraulicLoss = z[int(EnergyChannel::Hydraulic)];
    e.impulseLoss = z[kChannels];
    return e;
}

} // namespace amt
