/** @file
GearPair: the gearbox ratio constraint ωa = r·ωb, switchable per gear. */
#pragma once

#include "core/AuxStateSubsystem.h"
#include "core/EventLog.h"
#include "core/NonCopyable.h"
#include "core/SimbodyGuard.h"

#include <string>
#include <vector>

namespace amt {

/** One `Constraint::SpeedCoupler` ωa − r_k·ωb = 0 per gear k = 1..n, all
disabled by default; at most one is enabled. The enabled one's multiplier is
the gear torque Tg (paper eq. 11): Tg1 = Tg on the primary shaft a and Tg2 =
r·Tg on the secondary shaft b (Tg > 0 when a drives b). Gear 0 is neutral.
Engaging at a speed mismatch applies the inelastic impulse of a dog clutch
snapping in; the kinetic energy it removes is added to the impulse-loss slot. */
class GearPair : private NonCopyable {
public:
    GearPair(std::string name, SimTK::MultibodySystem& system, AuxStateSubsystem& aux, const SimTK::MobilizedBody& a,
             const SimTK::MobilizedBody& b, std::vector<double> ratios);

    const std::string& getName() const { return name_; }
    int getNumGears() const { return int(ratios_.size()); }
    /** r_k for gear k = 1..n. */
    double getRatio(int gear) const;
    /** The engaged gear (0 = neutral). */
    int getGear(const SimTK::State& s) const;
    /** Ratio of the engaged gear, 0 in neutral. */
    double getEngagedRatio(const SimTK::State& s) const;

    /** Switches the constraint to `gear` (0 = neutral) with an inelastic
    impulse; returns the kinetic energy lost [J]. */
    double engage(SimTK::State& s, int gear) const;
    /** Sets the constraint status for `gear` without any impulse (for
    initial states that already satisfy it). */
    void setGear(SimTK::State& s, int gear) const;

    /** Gear torque Tg [N·m] (multiplier; 0 in neutral). Acceleration stage. */
    double getTorque(const SimTK::State& s) const;
    /** Torque taken from the primary shaft Tg1 = Tg and given to the
    secondary Tg2 = r·Tg [N·m]. */
    double getPrimaryTorque(const SimTK::State& s) const { return getTorque(s); }
    double getSecondaryTorque(const SimTK::State& s) const { return getEngagedRatio(s) * getTorque(s); }
    /** Speed mismatch ωa − r_k·ωb for gear k [rad/s]. */
    double getMismatch(const SimTK::State& s, int gear) const;

    /** The one-state Z block the engagement impulses' losses [J] are added to. */
    void setImpulseLossSlot(ZBlock slot) { impulseSlot_ = slot; }
    const SimTK::MobilizedBody& getPrimaryBody() const { return a_; }
    const SimTK::MobilizedBody& getSecondaryBody() const { return b_; }

private:
    std::string name_;
    SimTK::MultibodySystem& system_;
    SimTK::MobilizedBody a_, b_;
    std::vector<double> ratios_;
    std::vector<SimTK::Constraint::SpeedCoupler> couplers_;
    Mode<int> mode_;  // the engaged gear
    ZBlock impulseSlot_;
};

}  // namespace amt
