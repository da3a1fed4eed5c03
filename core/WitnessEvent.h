/** @file
WitnessEvent: the located mode changes of the model's elements (Simbody
TriggeredEventHandler witnesses) written once — a witness value and a handler
given as callables, with the stage, the trigger direction and the
localisation window as arguments — and eventWindowFor. */
#pragma once

#include "core/SimbodyGuard.h"

#include <cmath>
#include <functional>
#include <optional>

namespace amt {

/** The relative window that makes Simbody localise events to `seconds`
with integrator accuracy `accuracy` on `system` (its default time scale). */
inline double eventWindowFor(const SimTK::System& system, double seconds, double accuracy) {
    return seconds / (accuracy * system.getDefaultTimeScale());
}

/** The sign transitions of a witness that trigger its event. */
enum class Crossing { Falling, Rising, Both };

/** How a witness is watched. */
struct WitnessSpec {
    SimTK::Stage stage;                     ///< the stage its value needs (Position, Velocity, Acceleration)
    Crossing crossing = Crossing::Falling;  ///< the transitions that trigger
    /** Simbody's relative localisation window (see eventWindowFor); unset:
    Simbody's default (0.1). */
    std::optional<double> window;
};

/** A TriggeredEventHandler whose witness value and handler are callables.
The callables usually capture the element that registers them, which must
therefore stay where it is (core/NonCopyable.h). */
class WitnessEvent : public SimTK::TriggeredEventHandler {
public:
    using Witness = std::function<SimTK::Real(const SimTK::State&)>;
    using Handler = std::function<void(SimTK::State&)>;

    WitnessEvent(const WitnessSpec& spec, Witness witness, Handler handler);

    /** The witness, with an exact zero read as just past its crossing (−kAtZero
    falling, +kAtZero rising or both ways): Simbody's own rule, where reaching zero
    is the event and leaving it is not. No trigger is then ever exactly zero,
    which Simbody 3.7's CPodes mishandles at a restart: it evaluates every trigger
    once more on y0 + y'(t0)/10 (y' not yet scaled by the step) and starts its next
    root search there, so a crossing early in the first step was lost. */
    SimTK::Real getValue(const SimTK::State& s) const override;
    void handleEvent(SimTK::State& s, SimTK::Real, bool&) const override { handler_(s); }

    /** What an exact zero reads as: far below any witness's resolution, and its
    square (CPodes tests glo·ghi ≤ 0) does not underflow. */
    static constexpr SimTK::Real kAtZero = 1e-100;

private:
    Crossing crossing_;
    Witness witness_;
    Handler handler_;
};

/** The value a trigger stands for: 0 for WitnessEvent's stand-in ±kAtZero. The
project's CVODE driver keeps CVODE's own handling of a zero root function. */
inline SimTK::Real triggerValueAsZero(SimTK::Real v) { return std::abs(v) == WitnessEvent::kAtZero ? 0 : v; }

/** Adds a WitnessEvent to `system`, which owns it (the order of additions is
the order Simbody evaluates and handles the events in). */
void addWitnessEvent(SimTK::System& system, const WitnessSpec& spec, WitnessEvent::Witness witness,
                     WitnessEvent::Handler handler);

}  // namespace amt
