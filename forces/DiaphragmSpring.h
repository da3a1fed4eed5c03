/** @file
DiaphragmSpring: the clutch's Belleville (diaphragm) spring between the release
bearing / piston and the pressure plate, with its lever ratio (paper eq. 3). */
#pragma once

#include "core/SimbodyGuard.h"
#include "core/Table.h"

#include <vector>

namespace amt {

/** Parameters of the diaphragm spring (MODEL.md §3). */
struct DiaphragmSpringParams {
    /** fcb(x) = c1·x + c2·x² + c3·x³ … [N] with x = xc1 in m; coefficient k
    has unit N/m^k. Used when `table` is empty. */
    std::vector<double> coeffs{6.0e5, -6.0e7, 2.5e9};
    /** Optional curve xc1 [m] -> fcb [N] (piecewise linear, held constant
    outside its range); overrides `coeffs` when non-empty. */
    Table1D table;
    double cr0 = 4.0;  ///< lever ratio at xc1 = 0 [-]: cr(x) = cr0·(1 + cr1·x)
    double cr1 = 20;   ///< lever ratio slope [1/m]
};

/** The piston sees −fcb(xc1) and the plate +cr(xc1)·fcb(xc1) (paper eq. 3):
the spring is loaded by the piston and lifts the plate through the finger
lever. The element is not conservative (the lever ratio varies and the plate
force does not derive from a potential of both coordinates):
- its potential energy is V(xc1) = ∫₀^xc1 fcb(x) dx, the work the piston
  does on it (the piston side is conservative);
- the plate side delivers the power cr·fcb·ẋc2 (getLeverPower), which the
  owner registers with the plant as an input so the energy balance closes.
While the plate is in contact (ẋc2 = 0) the element is conservative. */
class DiaphragmSpring : public SimTK::Force::Custom::Implementation {
public:
    DiaphragmSpring(const SimTK::MobilizedBody& piston, const SimTK::MobilizedBody& plate,
                    const DiaphragmSpringParams& p);

    /** fcb(x) [N] at piston position x [m]. */
    double springForce(double x) const;
    /** cr(x) [-] at piston position x [m]. */
    double leverRatio(double x) const { return p_.cr0 * (1.0 + p_.cr1 * x); }
    /** V(x) = ∫₀^x fcb [J], exact for the polynomial and the table. */
    double springEnergy(double x) const;

    /** Force on the plate cr·fcb [N] (lifting it). */
    double getPlateForce(const SimTK::State& s) const;
    /** Force on the piston −fcb [N] (pushing it home). */
    double getPistonForce(const SimTK::State& s) const;
    /** Power of the plate side cr·fcb·ẋc2 [W] (not covered by V). */
    double getLeverPower(const SimTK::State& s) const;
    const DiaphragmSpringParams& getParams() const { return p_; }

    void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

private:
    SimTK::MobilizedBody piston_, plate_;
    DiaphragmSpringParams p_;
};

}  // namespace amt
