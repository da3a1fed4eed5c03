/** @file
ExternalTorque: a prescribed torque input on one shaft (engine torque Te,
load torque Tw, or any source of a shaft network). */
#pragma once

#include "core/InputSource.h"
#include "core/SimbodyGuard.h"

namespace amt {

/** Applies T(t) [N·m] to one Pin mobility, positive along the shaft's spin.
The engine torque Te enters as +Te on the engine (paper eq. 1) and the load as
−Tw on the wheels, i.e. an ExternalTorque with sign −1. T depends on time only,
(or on a controller's held output, core/InputSource.h), so the integrator sees it as a Time-stage input; its kinks are declared to the
simulation as scheduled events so no step straddles one. */
class ExternalTorque : public SimTK::Force::Custom::Implementation {
public:
    using Source = InputSource;

    ExternalTorque(const SimTK::MobilizedBody& body, Source torque, double sign = 1.0);

    /** Signed torque applied to the body at the state's time [N·m]. */
    double getAppliedTorque(const SimTK::State& s) const;
    /** The source's own value (before the sign), e.g. Tw for the load [N·m]. */
    double getSourceValue(const SimTK::State& s) const { return torque_(s); }
    /** Power delivered to the network [W] (negative for a load). */
    double getPower(const SimTK::State& s) const;

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }

private:
    SimTK::MobilizedBody body_;
    Source torque_;
    double sign_;
};

}  // namespace amt
