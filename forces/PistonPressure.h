/** @file
PistonPressure: a prescribed pressure acting on a piston area, A·p(t), on one
slider (the clutch actuator's Acp·pcp, paper eq. 3). */
#pragma once

#include "core/InputSource.h"
#include "core/SimbodyGuard.h"

namespace amt {

/** Parameters of one pressurised piston. */
struct PistonPressureParams {
    double area = 665e-6;  ///< piston area A [m²], > 0
};

/** Force A·p(t) [N] along the slider's +x (toward disengagement for the
clutch piston); p [Pa, gauge] is a function of time only. Its power A·p·v is
an input of the energy account. */
class PistonPressure : public SimTK::Force::Custom::Implementation {
public:
    using Source = InputSource;  ///< p(t), or a controller's held output

    PistonPressure(const SimTK::MobilizedBody& piston, Source pressure, const PistonPressureParams& p);

    double getPressure(const SimTK::State& s) const { return pressure_(s); }  ///< p [Pa]
    double getForce(const SimTK::State& s) const;                             ///< A·p [N]
    double getPower(const SimTK::State& s) const;                             ///< A·p·v [W]

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }

private:
    SimTK::MobilizedBody piston_;
    Source pressure_;
    PistonPressureParams p_;
};

}  // namespace amt
