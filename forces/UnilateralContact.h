/** @file
UnilateralContact: a mechanical stop or a body-on-body contact on a linear gap
of slider (or pin) coordinates, 0 ≤ g ⊥ F ≥ 0, as an event-driven rigid
constraint with Newton restitution, or as a compliant stop. */
#pragma once

#include "core/LinearGap.h"
#include "core/NonCopyable.h"
#include "core/Plant.h"
#include "core/ZenoGuard.h"
#include "forces/CompliantStop.h"

#include <string>
#include <vector>

namespace amt {

/** Options of one contact. */
struct UnilateralContactSpec {
    enum class Law { Rigid, Compliant };
    Law law = Law::Rigid;
    double restitution = 0.2;         ///< Newton coefficient e ∈ [0, 1] (rigid law)
    double captureSpeed = 1e-3;       ///< approach speed [m/s] below which an impact sticks
    CompliantStopParams compliant;    ///< stiffness and damping (compliant law)
    int zenoLimit = 50;               ///< max mode changes within zenoWindow before failing
    double zenoWindow = 1e-9;         ///< [s]
    double localizationWindow = 0.1;  ///< Simbody relative event window (see eventWindowFor)
    /** Touch hysteresis h [m] (rad for a Pin gap), rigid law: a contact that
    opens at a shut gap (g ≤ h) watches g + h until g has risen past h. Must
    exceed the position-projection error (~1e-12) and be negligible against
    the stroke. */
    double touchHysteresis = 1e-10;
    /** Release tolerance [N] (N·m for a Pin gap), rigid law: a contact
    closed with F ≤ tol (at rest under no load, F = ±round-off) opens when F
    falls through −tol, until F has risen past tol; then when F falls through
    0. Watching F alone, a start at −1e-20 would never show the sign change
    when a load pulls the bodies apart (Simbody triggers on transitions
    only). Must exceed the multiplier round-off, negligible against loads. */
    double releaseTolerance = 1e-6;
};

/** Gap g = Σ coef_i·q_i + offset over one-coordinate mobilizers; the contact
force F ≥ 0 pushes along +g (generalized force coef_i·F on q_i).

Rigid law (paper: unilateral constraints with "speed resets"):
- open, g falls through 0 with approach speed v = −ġ: if v > captureSpeed
  and e > 0 the bodies bounce, ġ⁺ = −e·ġ⁻, by an impulse that keeps every
  enabled constraint satisfied; otherwise the contact closes: the
  CoordinateCoupler g = 0 is enabled, positions are projected onto it and an
  inelastic impulse removes ġ;
- closed, the multiplier force F falls through 0: the constraint is released;
- open at a shut gap after any event (another contact's impulse, a release,
  the automaton's hold): approaching → the impact above; at rest (|ġ| within
  a round-off tolerance) or separating → left open, disarmed, no impulse
  (Plant::restoreConsistency's touch); a touch event that finds the bodies
  separating (another impulse at the same instant) applies none either.
Impulse losses go to the plant's energy account.

Zero-gap hysteresis: Simbody sees no event when a witness starts at 0 (or
at −1e-16 after a projection) and goes negative, so a contact that opened at
g = 0 would never see its next penetration. A contact opened at g ≤ h is
therefore *disarmed*: its touch witness is g + h (strictly positive at the
start, falls through 0 at a penetration of h) until it is armed at the apex
of its hop, if g > h there, from when the witness is g again. Hops higher
than h — every bounce of a restitution sequence above capture speed — are
located at g = 0 as before; a later penetration from rest is located at
g = −h and projected back onto g = 0 before it is resolved. (A constant offset g + h would locate
every impact late by h/v, and h must stay well above the ~1e-12 m left by
position projections.)

Compliant law: a CompliantStop force; the contact and release instants are
still located (they are kinks of the force) and counted. Logged in events.csv
as subsystem `contact:<name>`, states `open` / `closed`; an impact after
which the contact is open again (a bounce, or a capture the load pulls apart)
is logged `open` → `impact`. */
class UnilateralContact : private NonCopyable {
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

    /** Rigid law: whether the touch witness is g (armed) or g + h (disarmed,
    opened at a shut gap and not yet clear of it). */
    bool isArmed(const SimTK::State& s) const;

private:
    // Witnesses (positive while nothing happens) and their event handlers;
    // the events' doc is in the .cpp.
    double touchWitness(const SimTK::State& s) const;
    void onTouch(SimTK::State& s) const;
    double releaseWitness(const SimTK::State& s) const;
    void onRelease(SimTK::State& s) const;
    /** Opens a closed contact whose force fell through 0 and logs it. */
    void release(SimTK::State& s) const;
    double releaseArmWitness(const SimTK::State& s) const;
    void onReleaseArm(SimTK::State& s) const;
    double apexWitness(const SimTK::State& s) const;
    void onApex(SimTK::State& s) const;
    SimTK::Vector gapRow(const SimTK::State& s) const;
    void closeWithImpulse(SimTK::State& s) const;
    /** An open contact whose gap has shut (`located` touch event, or found
    shut after another element's event): impact if approaching (bounce, or
    close — and reopen if captured under tension); if at rest, close when
    located and the closed force is compressive; else stay open, disarmed,
    with no impulse. Returns whether it changed the mode or the speeds. */
    bool touch(SimTK::State& s, bool located) const;
    /** Opens the contact without impulse: off g < 0 onto g = 0, then arms it
    only if the gap is clearly open (g > h). */
    void open(SimTK::State& s) const;
    void setArmed(SimTK::State& s) const;
    void projectOntoContact(SimTK::State& s) const;
    /** System::projectQ to 1e-12 with the change of stored energy it makes
    (springs moved by up to the touch hysteresis) booked with the impulse
    losses, so that the account still closes. */
    void projectQBooked(SimTK::State& s) const;
    void log(double t, const char* from, const char* to) const;
    /** |ġ| [m/s] below which a shut contact counts as at rest (round-off of
    projections and impulses), a millionth of the capture speed. */
    double restSpeed() const { return 1e-6 * spec_.captureSpeed; }

    std::string name_;
    Plant& plant_;
    LinearGap gap_;
    UnilateralContactSpec spec_;
    Mode<bool> mode_;   // closed
    Mode<bool> armed_;  // see isArmed
    SimTK::Constraint::CoordinateCoupler constraint_;
    const CompliantStop* stop_ = nullptr;
    mutable int impacts_ = 0;
    mutable double peakSpeed_ = 0;
    mutable double releasedAt_ = SimTK::NaN;  // time [s] of the last release (see touch)
    ZenoGuard zeno_;
};

}  // namespace amt
