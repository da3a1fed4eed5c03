/** @file
WitnessEvent: helpers for the located mode changes of the model's elements
(Simbody TriggeredEventHandler witnesses). */
#pragma once

#include "core/SimbodyGuard.h"

namespace amt {

/** The relative window that makes Simbody localise events to `seconds`
with integrator accuracy `accuracy` on `system` (its default time scale). */
inline double eventWindowFor(const SimTK::System& system, double seconds, double accuracy) {
    return seconds / (accuracy * system.getDefaultTimeScale());
}

}  // namespace amt
