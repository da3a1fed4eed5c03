/** @file
Synchroniser: the cone-clutch torque that matches the main shaft to the
target gear during the Synchro state (paper Fig. 5). */
#pragma once

#include "core/SimbodyGuard.h"

#include <functional>

namespace amt {

/** Parameters of the synchroniser law. */
struct SynchroniserParams {
    double kgS = 0.15;  ///< cone torque at the primary shaft per newton of fork force [N·m/N]
};

/** While active, Tg1 = kgS·|fg|·sign(ωg1 − r·ωg2) is taken from the primary
shaft g1 and Tg2 = r·Tg1 given to the secondary g2 (paper Fig. 5, Synchro k).
The active ratio r (0 = inactive) and the fork force fg come from ports so
the automaton decides when it acts. The sign is the slip's sign when the
synchronisation starts (the `direction` port, ±1; default: the live slip
sign): it cannot change while active because the automaton engages the gear
at the located slip zero, and a frozen sign keeps the law smooth on the step
that brackets that zero, so the event is located on a C¹ witness. */
class Synchroniser : public SimTK::Force::Custom::Implementation {
public:
    using StateFunction = std::function<double(const SimTK::State&)>;

    Synchroniser(const SimTK::MobilizedBody& g1, const SimTK::MobilizedBody& g2, const SynchroniserParams& p,
                 StateFunction ratio, StateFunction forkForce, StateFunction direction = nullptr);

    /** Slip ωg1 − r·ωg2 for the active ratio [rad/s] (0 when inactive). */
    double getSlip(const SimTK::State& s) const;
    /** Tg1 [N·m] (0 when inactive). */
    double getPrimaryTorque(const SimTK::State& s) const;
    /** Tg2 = r·Tg1 [N·m] given to the secondary shaft (0 when inactive). */
    double getSecondaryTorque(const SimTK::State& s) const;
    /** Friction power Tg1·slip [W]: ≥ 0 while the frozen direction matches the
    slip; signed, so that the account stays exact if it does not. */
    double getDissipatedPower(const SimTK::State& s) const;

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    SimTK::MobilizedBody g1_, g2_;
    SynchroniserParams p_;
    StateFunction ratio_, forkForce_, direction_;
};

}  // namespace amt
