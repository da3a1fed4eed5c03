/** @file
ChamberPressureForces: the oil pressures of the gearbox actuator's four
chambers acting on the piston and the two tappets (paper eq. 9). */
#pragma once

#include "core/ParamSpec.h"
#include "core/SimbodyGuard.h"

#include <functional>

namespace amt {

/// Pressure areas of the piston and tappets (MODEL.md §4.3, paper Table V); lines as in core/ParamSpec.h.
#define AMT_CHAMBER_FORCE_AREA_PARAMS(X)                                                                \
    X(double, Ap, 2.1e-4, "m^2", Paper, Positive, "piston area")         /* faces the inner chambers */ \
    X(double, At, 4.76e-4, "m^2", Paper, Positive, "tappet outer area")  /* faces the outer chamber */  \
    X(double, Ati, 1.32e-4, "m^2", Paper, Positive, "tappet inner area") /* faces the inner chamber */

/** Pressure areas of the piston and tappets (MODEL.md §4.3, paper Table V). */
struct ChamberPressureForcesParams {
    AMT_CHAMBER_FORCE_AREA_PARAMS(AMT_PARAM_FIELD)
};

/** The four chamber pressures the forces read [Pa] (declared inputs, wired by
the owner of the chambers; evaluated from Model stage on). */
struct ChamberPressureInputs {
    std::function<double(const SimTK::State&)> p1, p2, p1i, p2i;
};

/** Generalized forces (paper eq. 9):
    piston   Fp = Ap·(p1i − p2i)
    tappet 1 F1 = At·p1 − Ati·p1i
    tappet 2 F2 = Ati·p2i − At·p2
on the Slider coordinates x_p, x_1, x_2 (pressures read through the
ChamberPressureInputs, the chambers' Z states, so they are available from
Model stage on). No potential energy: the oil's compression energy is booked
by the chambers (hydraulics/ActuatorChambers). */
class ChamberPressureForces : public SimTK::Force::Custom::Implementation {
public:
    ChamberPressureForces(ChamberPressureInputs pressures, const SimTK::MobilizedBody& piston,
                          const SimTK::MobilizedBody& tappet1, const SimTK::MobilizedBody& tappet2,
                          const ChamberPressureForcesParams& p);

    double getPistonForce(const SimTK::State& s) const;   ///< Fp [N]
    double getTappet1Force(const SimTK::State& s) const;  ///< F1 [N]
    double getTappet2Force(const SimTK::State& s) const;  ///< F2 [N]
    /** Mechanical power Fp·vp + F1·v1 + F2·v2 [W]. */
    double getPower(const SimTK::State& s) const;
    /** The part of getPower due to chamber c ∈ {0: p1, 1: p2, 2: p1i, 3: p2i}
    [W]: the law above with the other three pressures at zero (it is linear
    in the pressures), i.e. the force that chamber applies to its walls times
    their speeds (core/CouplingAccount.h). */
    double getChamberPower(const SimTK::State& s, int c) const;
    const ChamberPressureForcesParams& getParams() const { return p_; }

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

private:
    struct Forces {
        double piston, tappet1, tappet2;
    };
    /** Paper eq. 9 at pressures p1, p2, p1i, p2i [Pa]. */
    Forces law(double p1, double p2, double p1i, double p2i) const;

    ChamberPressureInputs in_;
    SimTK::MobilizedBody piston_, tappet1_, tappet2_;
    ChamberPressureForcesParams p_;
};

}  // namespace amt
