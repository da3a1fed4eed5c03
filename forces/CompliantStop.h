/** @file
CompliantStop: a penalty (Kelvin–Voigt, clipped) stop on a linear gap, the
compliant alternative to the rigid event-driven UnilateralContact. */
#pragma once

#include "core/LinearGap.h"
#include "core/SimbodyGuard.h"

#include <vector>

namespace amt {

/** Gap g = Σ coef_i·q_i + offset over one-coordinate mobilizers (Slider/Pin),
open when g > 0. With penetration δ = −g > 0 the stop pushes back with
F = max(0, k·δ + c·δ̇) along the gap (generalized force coef_i·F on q_i); the
clip keeps it from pulling on separation. Zero when g ≥ 0. */
struct CompliantStopParams {
    double stiffness = 1e8;  ///< k [N/m] (or N·m/rad for a rotational gap), > 0
    double damping = 2e3;    ///< c [N·s/m], >= 0
};

class CompliantStop : public SimTK::Force::Custom::Implementation {
public:
    CompliantStop(std::vector<SimTK::MobilizedBody> bodies, std::vector<double> coef, double offset,
                  const CompliantStopParams& p);

    double getGap(const SimTK::State& s) const;      ///< g [m]
    double getGapRate(const SimTK::State& s) const;  ///< ġ [m/s]
    double getForce(const SimTK::State& s) const;    ///< F ≥ 0 [N]
    /** Power dissipated in contact [W]: F·δ̇ − k·δ·δ̇, the damper part c·δ̇·δ̇
    while it pushes and, where the force is clipped to 0, the spring's
    stored-energy rate as well. */
    double getDissipatedPower(const SimTK::State& s) const;

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    /** ½kδ² while penetrating: the clipped part is not conservative, the
    damper accounts for the difference (see getDissipatedPower). */
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

private:
    LinearGap gap_;
    CompliantStopParams p_;
};

}  // namespace amt
