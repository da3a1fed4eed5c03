#include "core/StateLimit.h"

#include "core/Plant.h"
#include "core/SimTKUsing.h"
#include "core/WitnessEvent.h"

#include <fmt/format.h>

#include <memory>

namespace amt {

void addStateLimit(Plant& plant, StateLimitSpec spec) {
    if (!spec.value) throw std::invalid_argument("addStateLimit: no value function for " + spec.variable);
    const auto limit = std::make_shared<const StateLimitSpec>(std::move(spec));
    // Witness value − floor, falling through zero.
    addWitnessEvent(
        plant.updSystem(), {Stage::Position, Crossing::Falling, std::nullopt},
        [limit](const State& s) -> Real { return limit->value(s) - limit->floor; },
        [limit](State& s) {
            const double v = limit->value(s);
            throw ImpossibleState(s.getTime(), limit->variable,
                                  fmt::format("impossible state: {} = {:.6g} {} reached its limit {:.6g} {} ({}){}",
                                              limit->variable, v, limit->unit, limit->floor, limit->unit, limit->rule,
                                              limit->context ? "; " + limit->context(s) : std::string()));
        });
}

}  // namespace amt
