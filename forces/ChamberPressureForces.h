/** @file
ChamberPressureForces: the oil pressures of the gearbox actuator's four
chambers acting on the piston and the two tappets (paper eq. 9). */
#pragma once

#include "model/SimbodyGuard.h"

#include <functional>

namespace amt {

class ActuatorChambers;

/** Pressure areas of the piston and tappets (MODEL.md §4.3, paper Table V). */
struct ChamberPressureForcesParams {
    double Ap = 2.1e-4;    ///< piston area (inner chambers) [m²]
    double At = 4.76e-4;   ///< tappet outer area (outer chamber) [m²]
    double Ati = 1.32e-4;  ///< tappet inner area (inner chamber) [m²]
};

/** Generalized forces (paper eq. 9):
    piston   Fp = Ap·(p1i − p2i)
    tappet 1 F1 = At·p1 − Ati·p1i
    tappet 2 F2 = Ati·p2i − At·p2
on the Slider coordinates x_p, x_1, x_2 (pressures read from the chambers'
Z states, so they are available from Model stage on). No potential energy:
the oil's compression energy is booked by ActuatorChambers. */
class ChamberPressureForces : public SimTK::Force::Custom::Implementation {
public:
    ChamberPressureForces(const ActuatorChambers& chambers, const SimTK::MobilizedBody& piston,
                          const SimTK::MobilizedBody& tappet1, const SimTK::MobilizedBody& tappet2,
                          const ChamberPressureForcesParams& p);

    double getPistonForce(const SimTK::State& s) const;   ///< Fp [N]
    double getTappet1Force(const SimTK::State& s) const;  ///< F1 [N]
    double getTappet2Force(const SimTK::State& s) const;  ///< F2 [N]
    /** Mechanical power Fp·vp + F1·v1 + F2·v2 [W]. */
    double getPower(const SimTK::State& s) const;
    const ChamberPressureForcesParams& getParams() const { return p_; }

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces,
                   SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    const ActuatorChambers& chambers_;
    SimTK::MobilizedBody piston_, tappet1_, tappet2_;
    ChamberPressureForcesParams p_;
};

}  // namespace amt
