#include "core/StateLimit.h"

#include "core/Plant.h"
#include "core/SimTKUsing.h"

#include <fmt/format.h>

namespace amt {
namespace {

/** Witness value − floor, falling through zero. */
class LimitWatch : public TriggeredEventHandler {
public:
    explicit LimitWatch(StateLimitSpec spec) : TriggeredEventHandler(Stage::Position), spec_(std::move(spec)) {
        getTriggerInfo().setTriggerOnRisingSignTransition(false);
    }
    Real getValue(const State& s) const override { return spec_.value(s) - spec_.floor; }
    void handleEvent(State& s, Real, bool&) const override {
        const double v = spec_.value(s);
        throw ImpossibleState(s.getTime(), spec_.variable,
                              fmt::format("impossible state: {} = {:.6g} {} reached its limit {:.6g} {} ({}){}",
                                          spec_.variable, v, spec_.unit, spec_.floor, spec_.unit, spec_.rule,
                                          spec_.context ? "; " + spec_.context(s) : std::string()));
    }

private:
    StateLimitSpec spec_;
};

}  // namespace

void addStateLimit(Plant& plant, StateLimitSpec spec) {
    if (!spec.value) throw std::invalid_argument("addStateLimit: no value function for " + spec.variable);
    plant.updSystem().addEventHandler(new LimitWatch(std::move(spec)));
}

}  // namespace amt
