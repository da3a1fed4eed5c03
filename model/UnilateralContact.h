/** @file
UnilateralContact: a mechanical stop or a body-on-body contact on a linear gap
of slider (or pin) coordinates, 0 ≤ g ⊥ F ≥ 0, as an event-driven rigid
constraint with Newton restitution, or as a compliant stop. */
#pragma once

#include "forces/CompliantStop.h"
#include "forces/LinearGap.h"
#include "model/Plant.h"
#include "model/ZenoGuard.h"

#include <string>
#include <vector>

namespace amt {

/** Options of one contact. */
struct UnilateralContactSpec {
    enum class Law { Rigid, Compliant };
    Law law = Law::Rigid;
    double restitution = 0.2;     ///< Newton coefficient e ∈ [0, 1] (rigid law)
    double captureSpeed = 1e-3;   ///< approach speed [m/s] below which an impact sticks
    CompliantStopParams compliant;  ///< stiffness and damping (compliant law)
    int zenoLimit = 50;           ///< max mode changes within zenoWindow before failing
    double zenoWindow = 1e-9;     ///< [s]
    double localizationWindow = 0.1;  ///< Simbody relative event window (see eventWindowFor)
};

/** Gap g = Σ coef_i·q_i + offset over one-coordinate mobilizers; the contact
force F ≥ 0 pushes along +g (generalized force coef_i·F on q_i).

Rigid law (paper: unilateral constraints with "speed resets"):
- open, g falls through 0 with approach speed v = −ġ: if v > captureSpeed
  and e > 0 the bodies bounce, ġ⁺ = −e·ġ⁻, by an impulse that keeps every
  enabled constraint satisfied; otherwise the contact closes: the
  CoordinateCoupler g = 0 is enabled, positions are projected onto it and an
  inelastic impulse removes ġ;
- closed, the multiplier force F falls through 0: the constraint is released.
Impulse losses go to the plant's energy account.

Compliant law: a CompliantStop force; the contact and release instants are
still located (they are kinks of the force) and counted. Logged in events.csv
as subsystem `contact:<name>`, states `open` / `closed`. */
class UnilateralContact {
public:
    UnilateralContact(std::string name, Plant& plant, std::vector<SimTK::MobilizedBody> bodies,
                      std::vector<double> coef, double offset, const UnilateralContactSpec& spec);

    const std::string& getName() const { return name_; }
    const UnilateralContactSpec& getSpec() const { return spec_; }
    bool isClosed(const SimTK::State& s) const;
    double getGap(const SimTK::State& s) const;      ///< g [m]
    double getGapRate(const SimTK::State& s) const;  ///< ġ [m/s]
    /** Contact force F ≥ 0 [N]: the constraint multiplier when rigid and
    closed (Acceleration stage), the penalty force when compliant. */
    double getForce(const SimTK::State& s) const;
    /** F the contact would carry if closed now (Acceleration stage of a copy). */
    double calcClosedForce(const SimTK::State& s) const;

    /** Sets the mode and the constraint status (no impulse, no projection). */
    void setClosed(SimTK::State& s, bool closed) const;
    /** Closes the contact if the gap is within `tol` and the closed force is
    compressive (projecting positions and speeds onto it); opens it otherwise. */
    void initialize(SimTK::State& s, double tol = 1e-9) const;

    /** Impact statistics since construction. */
    int getNumImpacts() const { return impacts_; }
    double getPeakImpactSpeed() const { return peakSpeed_; }
    const SimTK::Constraint& getConstraint() const { return constraint_; }

private:
    class Touch;
    class Release;
    class Apex;
    SimTK::Vector gapRow(const SimTK::State& s) const;
    AuxStateSubsystem& aux() const;
    void closeWithImpulse(SimTK::State& s) const;
    /** The impact of an open contact whose gap has shut: bounce, close, or
    stay open if captured under tension. */
    void touch(SimTK::State& s) const;
    void projectOntoContact(SimTK::State& s) const;
    void log(double t, const char* from, const char* to) const;

    std::string name_;
    Plant& plant_;
    LinearGap gap_;
    UnilateralContactSpec spec_;
    int mode_;
    SimTK::Constraint::CoordinateCoupler constraint_;
    const CompliantStop* stop_ = nullptr;
    mutable int impacts_ = 0;
    mutable double peakSpeed_ = 0;
    ZenoGuard zeno_;
};

} // namespace amt
