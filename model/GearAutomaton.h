/** @file
GearAutomaton: the gear-engagement automaton of the paper's Fig. 5 for the
three ranks of the six-speed box, driving the gear constraints, the piston
hold and the synchroniser. */
#pragma once

#include "core/NonCopyable.h"
#include "core/Plant.h"
#include "core/ZenoGuard.h"
#include "forces/Synchroniser.h"
#include "model/GearPair.h"
#include "model/Parameters.h"

#include <functional>
#include <string>
#include <vector>

namespace amt {

/** Automaton states (MODEL.md §5). */
enum class GearPhase { Neutral = 0, Engaged = 1, Disengagement = 2, Synchro = 3 };

/** States and transitions (k odd on the left, xp < 0; k even on the right):
- Engaged k → Disengagement k when xp crosses xDk toward neutral: the piston
  is held at xDk by a coordinate constraint whose multiplier is the fork force fg;
- Disengagement k → Neutral when |fg| ≥ kgD·|Tg| (hold and ratio released);
- Disengagement k → Engaged k when fg reverses (the hold pushes back);
- Neutral → Synchro k when xp leaves [xS1, xS2] (k from the side and the
  selected rank): held at xSk, synchroniser torque kgS·|fg|;
- Synchro k → Engaged k when ωg1 − rk·ωg2 crosses zero (ratio on, hold off);
- Synchro k → Neutral when fg reverses.
Every transition is a located event logged as subsystem `gearbox`. A state
entered with its exit condition already met (the hold force already reversed
or above kgD·|Tg|, the slip already zero) is left at once, in the same
handler: a witness that starts on the wrong side would never cross.

Strokes that turn back between the two thresholds of a side (MODEL.md §5 is
silent; a measured current may do it): the sleeve is then part-way in, so
- Engaged k entered at xSk whose piston turns back toward neutral before it
  reaches xDk → Disengagement k, held where it turned (the dog teeth resist
  from there on, released as at xDk);
- Neutral entered at xDk whose piston turns back away from neutral before it
  reaches xSk → Synchro k, held where it turned (the cone meets the ring).
"Turned" is the piston speed past kTurnSpeed the other way, a hysteresis
that keeps a piston at rest from chattering between the two states. */
class GearAutomaton : private NonCopyable {
public:
    using StateFunction = std::function<double(const SimTK::State&)>;

    /** Piston speed [m/s] the other way that counts as a stroke turning back
    between the thresholds of a side (about 0.4 % of a stroke's 0.25 m/s). */
    static constexpr double kTurnSpeed = 1e-3;

    /** @param rank selected rank 1..3 at a state: the rank table of time, or
    a controller's held command (gears 2·rank−1, 2·rank) */
    GearAutomaton(Plant& plant, const GearPair& gears, const SimTK::MobilizedBody& piston, const ActuatorParams& a,
                  const GearboxParams& g, std::function<int(const SimTK::State&)> rank);

    /** Quasi-static fork force [N] used by the synchroniser at Dynamics stage:
    minus the applied force on the held piston assembly (the multiplier is only
    known at Acceleration stage; both agree while the piston is held). */
    void setHoldingForceEstimate(StateFunction f) { holdEstimate_ = std::move(f); }
    /** The estimate at Dynamics stage [N] (0 when not held). Throws
    std::logic_error if no estimate was wired. */
    double getHoldingForceEstimate(const SimTK::State& s) const;

    /** Called at every transition with the state just before the change
    (realized to Acceleration stage) and the from/to names: for tests and
    diagnostics (the trajectory does not depend on it). */
    using TransitionObserver =
        std::function<void(const SimTK::State& before, const std::string& from, const std::string& to)>;
    void setTransitionObserver(TransitionObserver o) { observer_ = std::move(o); }

    GearPhase getPhase(const SimTK::State& s) const;
    /** Gear of the phase (0 in Neutral). */
    int getGear(const SimTK::State& s) const;
    /** MODEL.md §9 name: Engaged1, Disengagement1, Neutral, Synchro2, … */
    std::string getStateName(const SimTK::State& s) const;
    /** Fork force fg [N] along +x: the hold multiplier while held, else 0
    (Acceleration stage). */
    double getForkForce(const SimTK::State& s) const;
    bool isHeld(const SimTK::State& s) const;
    /** Slip ωg1 − rk·ωg2 [rad/s] of the target gear in Synchro, else 0. */
    double getSynchroSlip(const SimTK::State& s) const;
    const Synchroniser& getSynchroniser() const { return *synchro_; }

    /** Sets the initial phase: Engaged `gear` (1..6) or Neutral (0). */
    void initialize(SimTK::State& s, int gear) const;

private:
    /** Holds at the four thresholds, and `HoldHere` (piston speed zero) where a
    stroke turned back between them. */
    enum Hold { HoldD1 = 0, HoldS1, HoldS2, HoldD2, HoldHere, NumHolds };

    int encode(GearPhase ph, int gear, int slipSign = 1) const;
    void setPhase(SimTK::State& s, GearPhase ph, int gear, int slipSign = 1) const;
    bool isDisarmed(const SimTK::State& s, bool left) const;
    void arm(SimTK::State& s, bool left) const;
    int slipSign(const SimTK::State& s) const;
    /** Direction the piston pushes while held in this phase (+1 right). */
    int pushDirection(const SimTK::State& s) const;
    void hold(SimTK::State& s, Hold h) const;
    void releaseHold(SimTK::State& s) const;
    void log(const SimTK::State& s, const std::string& from) const;
    void notify(const SimTK::State& s, const std::string& to) const;
    // Transitions (each logs itself); `settle` leaves a held state whose exit
    // condition already holds on entry.
    void toDisengagement(SimTK::State& s, int k, Hold at) const;
    void toSynchro(SimTK::State& s, int k, Hold at) const;
    void toNeutral(SimTK::State& s) const;
    void toEngagedFromDisengagement(SimTK::State& s) const;
    void toEngagedFromSynchro(SimTK::State& s) const;
    void settle(SimTK::State& s) const;
    double thresholdWitness(const SimTK::State& s) const;
    double reversalWitness(const SimTK::State& s) const;
    double disengageWitness(const SimTK::State& s) const;
    double slipWitness(const SimTK::State& s) const;
    double turnWitness(const SimTK::State& s) const;
    // Event handlers, one per witness (the events' doc is in the .cpp).
    void onPistonThreshold(SimTK::State& s) const;
    void onHoldRelease(SimTK::State& s) const;
    void onDisengage(SimTK::State& s) const;
    void onSynchroSlip(SimTK::State& s) const;
    void onPistonTurn(SimTK::State& s) const;
    /** The selected rank's gear on the left (odd) or right (even) side. */
    int sideGear(const SimTK::State& s, bool left) const;

    Plant& plant_;
    const GearPair& gears_;
    SimTK::MobilizedBody piston_;
    ActuatorParams a_;
    GearboxParams g_;
    std::function<int(const SimTK::State&)> rank_;
    Mode<int> mode_;                        // phase, gear, slip sign and disarmed flags, encoded (see the .cpp)
    std::vector<SimTK::Constraint> holds_;  // one per Hold
    StateFunction holdEstimate_;
    TransitionObserver observer_;
    const Synchroniser* synchro_ = nullptr;
    ZenoGuard zeno_{"gearbox automaton"};
};

}  // namespace amt
