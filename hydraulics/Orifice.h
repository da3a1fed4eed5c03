/** @file
Orifice: the turbulent (square-root) orifice law of the servovalve's metering
edges and sensing orifice (paper eqs. 7, 8), regularised near Δp = 0 for the
implicit integrator. */
#pragma once

namespace amt {

/** Flow through a sharp-edged orifice [m³/s] for a pressure drop dp [Pa]
(positive from upstream to downstream):

    q = K·sign(dp)·√|dp|                       for |dp| ≥ dpt   (paper eqs. 7, 8)
    q = K·√dpt·(5x/4 − x³/4),  x = dp/dpt      for |dp| <  dpt  (laminar region)

with K = n·cd·A·√(2/ρ) [m³/(s·√Pa)]. The cubic matches the square-root law's
value and slope at |dp| = dpt (C¹) and is odd and strictly increasing, so the
law is monotone everywhere; its slope at dp = 0 is the finite laminar
conductance 1.25·K/√dpt instead of the square root's infinite one, which
would make the Newton iteration of the BDF integrator singular. Physically the
orifice flow does turn laminar at small Reynolds numbers (Merritt 1967, §3.2:
cd ∝ √Re below Re ≈ 10), which fixes the order of magnitude of dpt.
@param dpt transition pressure drop [Pa], > 0 */
double orificeFlow(double K, double dp, double dpt);

/** ∂q/∂dp of orificeFlow [m³/(s·Pa)] (for linearisations and tests). */
double orificeConductance(double K, double dp, double dpt);

/** Pressure drop at which an orifice of area A [m²] with discharge
coefficient cd passes the critical Reynolds number Re = cd·v·d/ν (d the
diameter of a round hole of area A, v = √(2Δp/ρ)) [Pa]. */
double laminarTransitionDrop(double area, double cd, double rho, double nu, double reCritical);

}  // namespace amt
