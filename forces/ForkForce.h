/** @file
ForkForce: the external force fg of the gearbox fork on the actuator piston
(paper eq. 9, MODEL.md §5), a state-dependent input port. */
#pragma once

#include "core/SimbodyGuard.h"

#include <functional>
#include <memory>

namespace amt {

/** Applies fg(s) [N] along +x on one Slider mobility. fg may depend on time,
positions, speeds, Z states and modes (not on accelerations or multipliers:
it is evaluated at Dynamics stage). The source is held through a shared
slot so it can be replaced after the force has been adopted by the system. */
class ForkForce : public SimTK::Force::Custom::Implementation {
public:
    using Source = std::function<double(const SimTK::State&)>;

    ForkForce(const SimTK::MobilizedBody& piston, std::shared_ptr<Source> source);

    double getForce(const SimTK::State& s) const { return *source_ ? (*source_)(s) : 0.0; }  ///< fg [N]
    double getPower(const SimTK::State& s) const;                                            ///< fg·vp [W]

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
    bool dependsOnlyOnPositions() const override { return false; }

private:
    SimTK::MobilizedBody piston_;
    std::shared_ptr<Source> source_;
};

}  // namespace amt
