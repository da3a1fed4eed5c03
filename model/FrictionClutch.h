/** @file
FrictionClutch: a stick-slip dry clutch between two shafts (paper eqs. 4, 5):
a lock speed constraint switched at located events plus the slipping torque. */
#pragma once

#include "core/AuxStateSubsystem.h"
#include "core/EventLog.h"
#include "core/NonCopyable.h"
#include "core/SimbodyGuard.h"
#include "core/WitnessEvent.h"
#include "core/ZenoGuard.h"
#include "forces/ClutchFriction.h"

#include <memory>
#include <string>

namespace amt {

/** Options of a FrictionClutch. */
struct FrictionClutchSpec {
    /** Breakaway factor: a locked clutch slips once |T̂c| ≥ peak·TcM; while
    slipping the torque is TcM (Modelica's `peak`; the paper's clutch uses 1). */
    double peak = 1.0;
    /** Relative hysteresis on the static excess: at a slip zero crossing the
    clutch locks if |T̂c| < TcM (no slipping direction is then consistent) or
    |T̂c| ≤ (1 − lockMargin)·peak·TcM, so a lock above TcM is never followed by
    a breakaway at the same instant (no Zeno cascade). */
    double lockMargin = 1e-3;
    /** More events than this within `zenoWindow` seconds is reported as
    chattering (a SimulationError), never silently integrated. */
    int zenoLimit = 50;
    double zenoWindow = 1e-9;  ///< [s]
    /** Event localisation window of the clutch's witnesses in Simbody's units:
    the integrator brackets each event to accuracy·timeScale·window seconds
    (Simbody's default window is 0.1). See eventWindowFor(). */
    double localizationWindow = 0.1;
};

/** Mode logic (each switch a located event):
- slipping, ω_slip crosses zero: T̂c (the multiplier the lock would need, paper
  eq. 5 for the clutch between two shafts) is computed; if |T̂c| < TcM or
  |T̂c| ≤ (1 − margin)·peak·TcM the lock constraint is enabled and the residual
  slip is removed by an inelastic impulse, else the clutch slips in the
  direction of T̂c (the slip direction flips), where friction opposes the slip;
- locked, |λ| reaches peak·TcM: the constraint is disabled and the clutch slips
  in the direction of λ, with the torque continuous (peak = 1).
The clutch reports `locked`, `slipping`, or `open` (slipping with TcM = 0). */
class FrictionClutch : private NonCopyable {
public:
    FrictionClutch(std::string name, SimTK::MultibodySystem& system, SimTK::GeneralForceSubsystem& forces,
                   AuxStateSubsystem& aux, const SimTK::MobilizedBody& a, const SimTK::MobilizedBody& b,
                   ClutchFriction::Capacity capacity, const FrictionClutchSpec& spec, EventLog* log);

    const std::string& getName() const { return name_; }
    ClutchMode getMode(const SimTK::State& s) const { return friction_->getMode(s); }
    bool isLocked(const SimTK::State& s) const { return getMode(s) == ClutchMode::Locked; }
    /** `locked`, `slipping` or `open`. */
    std::string getStateName(const SimTK::State& s) const;

    /** Subsystem name in the event log: `clutch` for the driveline's clutch
    (named "clutch"), `clutch:<name>` for any other. */
    std::string logSubsystem() const;

    /** Sets the mode and the matching constraint status (no impulse). */
    void setMode(SimTK::State& s, ClutchMode m) const;
    /** Chooses the initial mode from the slip and the torque the lock would
    need; applies the lock impulse if it locks. */
    void initializeMode(SimTK::State& s) const;

    double getCapacity(const SimTK::State& s) const { return friction_->getCapacity(s); }
    double getSlip(const SimTK::State& s) const { return friction_->getSlip(s); }
    /** Transmitted torque Tc [N·m]: the lock multiplier when locked (needs
    Acceleration stage), else TcM·dir. */
    double getTorque(const SimTK::State& s) const;
    /** Friction power |Tc·ω_slip| dissipated while slipping [W]. */
    double getSlipPower(const SimTK::State& s) const;
    /** T̂c [N·m]: the lock constraint's multiplier if the clutch were locked in
    this state (paper eq. 5 for two shafts; general for any network). */
    double calcLockTorque(const SimTK::State& s) const;

    const SimTK::Constraint& getLockConstraint() const { return lock_; }
    const ClutchFriction& getFriction() const { return *friction_; }
    const FrictionClutchSpec& getSpec() const { return spec_; }
    /** Count of slip reversals (zero crossings that did not lock). */
    int getNumReversals() const { return reversals_; }

    /** Shared with the simulation: energy lost in lock impulses [J] is added
    to this one-state Z block, if set (valid). */
    void setImpulseLossSlot(ZBlock slot) { impulseSlot_ = slot; }

private:
    /** Witness dir·ω_slip while slipping (falls through zero at a slip reversal). */
    double slipReversalWitness(const SimTK::State& s) const;
    void onSlipReversal(SimTK::State& s) const;
    /** The lock decision at zero slip (see the class comment). */
    bool shouldLock(double That, double TcM) const;
    /** Witness peak·TcM − |λ| while locked (falls through zero at breakaway). */
    double breakawayWitness(const SimTK::State& s) const;
    void onBreakaway(SimTK::State& s) const;
    void lock(SimTK::State& s) const;

    std::string name_;
    SimTK::MultibodySystem& system_;
    Mode<ClutchMode> mode_;
    ClutchFriction* friction_;  // owned by the force subsystem
    SimTK::Constraint::SpeedCoupler lock_;
    FrictionClutchSpec spec_;
    EventLog* log_;
    ZBlock impulseSlot_;
    mutable int reversals_ = 0;
    ZenoGuard zeno_;
};

}  // namespace amt
