/** @file
Momentum-conserving velocity jumps: inelastic constraint engagement and
restitution impacts. */
#pragma once

#include "core/SimbodyGuard.h"

#include <vector>

namespace amt {

/** One extra velocity condition imposed by an impulse: Σ coef_i·u_i = target
over the whole generalized-speed vector (a contact's gap rate after an impact). */
struct VelocityTarget {
    SimTK::Vector coef;  ///< length nu
    double target = 0;   ///< wanted value of coef·u after the jump
};

/** Makes the velocities satisfy every enabled velocity-level constraint (and
the extra targets) with the impulse of least kinetic-energy change:
Δu = −M⁻¹Aᵀ(A M⁻¹ Aᵀ)⁺(A u − b), A = [G; extra coefs], b = [0; targets].
Unlike System::projectU (least squares in the u-weight metric) this is the
physical jump: shafts snapped together keep their momentum. Returns the
kinetic energy removed [J] (≥ 0 for inelastic engagement, smaller for a
restitution bounce). A final projectU cleans rounding to `tol` when there
are no extra targets. */
double applyImpulse(const SimTK::MultibodySystem& system, SimTK::State& s, double tol,
                    const std::vector<VelocityTarget>& extra = {});

/** applyImpulse without extra targets: a perfectly inelastic engagement. */
inline double applyInelasticImpulse(const SimTK::MultibodySystem& system, SimTK::State& s, double tol) {
    return applyImpulse(system, s, tol);
}

}  // namespace amt
