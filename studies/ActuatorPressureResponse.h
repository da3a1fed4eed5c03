/** @file
ActuatorPressureResponse: paper Fig. 7 on the real gearbox circuit
(model/GearboxHydraulics.h) — servovalve 1 → pipeline 1 → the four actuator
chambers → piston and tappets — with the actuator held at a mechanical stop.

The stop is the one the pressure of circuit 1 itself closes: tappet 1 on its
internal stop (x1 = 0), the piston against tappet 2 and tappet 2 on its
external stop (xp = x2 = x̄2). Pressure in chamber 1 pushes tappet 1 to +x
(At·p1 − Ati·p1i > 0) and the piston to +x (Ap·p1i), so the three contacts
piston_tappet2, tappet2_external and tappet1_internal carry the load and
nothing moves; circuit 2 is unpowered (i_2 = 0, chambers 2 and 2i dumped to
tank). Compared with the blocked-chamber bench (rigs/ValveBench.h) the
oil now also fills the inner chamber 1i (V1i0 + A1i·x̄2) through the orifice
goa, and the chamber forces act on bodies held by located unilateral
contacts. The current profile and figures are those of the bench
(studies/BenchRuns.h).

Two details keep every contact event located (UnilateralContact's Touch
witness is the gap g, and a contact released at exactly g = 0 under a zero,
round-off-signed force would never see g fall *through* zero again, letting
the bodies pass the stop unnoticed):
- a fork preload fg = kActuatorStopPreload (+x, 5 N, against ≈ 500 N of
  pressure force at 3 MPa) holds the piston on tappet 2 and tappet 2 on its
  external stop with a definite force from t = 0 (physically the detent or
  the engaged gear holding the fork); nothing moves, so it does not change
  the hydraulics;
- tappet 1 starts kActuatorStopTappetGap = 0.1 µm off its internal stop, so
  the rising p_1 brings it onto the stop through a located impact (a few
  bounces with the parameter file's restitution, then captured); the volume
  change A1·0.1 µm = 5.5e-11 m³ is negligible. */
#pragma once

#include "studies/BenchRuns.h"

namespace amt {

/** Fork preload holding the piston at x̄2 [N] (+x). */
constexpr double kActuatorStopPreload = 5.0;
/** Initial gap of tappet 1 to its internal stop [m]. */
constexpr double kActuatorStopTappetGap = 1e-7;

/** Runs the profile `o` (o.bench is ignored) on the real circuit 1 with the
actuator at the stop described above. The result has withActuator = true
(samples with p_1i and x_p); events are the contact and spool-stop events. */
PressureResponseResult runActuatorPressureResponse(const Parameters& p, const PressureResponseOptions& o = {});

}  // namespace amt
