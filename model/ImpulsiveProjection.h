/** @file
Momentum-conserving velocity projection after a constraint is switched on. */
#pragma once

#include "model/SimbodyGuard.h"

namespace amt {

/** Makes the velocities satisfy every enabled velocity-level constraint with a
perfectly inelastic impulse: Δu = −M⁻¹Gᵀ(G M⁻¹ Gᵀ)⁻¹ verr. Unlike
System::projectU (a least-squares fix in the u-weight metric), this is the
physical jump of two shafts snapped together: momentum about each constraint
is kept and the kinetic-energy loss is returned [J] (≥ 0). A final projectU
cleans rounding to `tol`. The state must be realizable to Velocity stage. */
double applyInelasticImpulse(const SimTK::MultibodySystem& system, SimTK::State& s, double tol);

} // namespace amt
