#include "core/WitnessEvent.h"

#include <stdexcept>

namespace amt {

WitnessEvent::WitnessEvent(const WitnessSpec& spec, Witness witness, Handler handler)
    : SimTK::TriggeredEventHandler(spec.stage),
      crossing_(spec.crossing),
      witness_(std::move(witness)),
      handler_(std::move(handler)) {
    if (!witness_ || !handler_) throw std::invalid_argument("WitnessEvent: no witness or no handler");
    if (spec.crossing == Crossing::Falling) getTriggerInfo().setTriggerOnRisingSignTransition(false);
    if (spec.crossing == Crossing::Rising) getTriggerInfo().setTriggerOnFallingSignTransition(false);
    if (spec.window) getTriggerInfo().setRequiredLocalizationTimeWindow(*spec.window);
}

SimTK::Real WitnessEvent::getValue(const SimTK::State& s) const {
    const SimTK::Real v = witness_(s);
    if (v != 0) return v;
    return crossing_ == Crossing::Falling ? -kAtZero : kAtZero;
}

void addWitnessEvent(SimTK::System& system, const WitnessSpec& spec, WitnessEvent::Witness witness,
                     WitnessEvent::Handler handler) {
    system.addEventHandler(new WitnessEvent(spec, std::move(witness), std::move(handler)));
}

}  // namespace amt
