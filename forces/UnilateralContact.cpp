#include "forces/UnilateralContact.h"

#include "core/ImpulsiveProjection.h"
#include "core/SimTKUsing.h"
#include "core/SimulationError.h"
#include "core/WitnessEvent.h"

#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
Constraint::CoordinateCoupler makeCoupler(SimbodyMatterSubsystem& matter, const LinearGap& gap) {
    const std::vector<MobilizedBody>& bodies = gap.bodies();
    const std::vector<double>& coef = gap.coef();
    const double offset = gap.offset();
    Vector c(int(coef.size()) + 1);
    for (std::size_t i = 0; i < coef.size(); ++i) c[int(i)] = coef[i];
    c[int(coef.size())] = offset;  // f(q) = Σ coef·q + offset = g = 0 while closed
    std::vector<MobilizedBodyIndex> mb;
    std::vector<SimTK::MobilizerQIndex> qi;
    for (const auto& b : bodies) {
        mb.push_back(b.getMobilizedBodyIndex());
        qi.push_back(SimTK::MobilizerQIndex(0));
    }
    Constraint::CoordinateCoupler k(matter, new Function::Linear(c), mb, qi);
    k.setDisabledByDefault(true);
    return k;
}
}  // namespace

/** Open: witness g falling through zero (an impact); g + h while disarmed
(see the class comment: a witness that starts at 0 shows no transition). */
double UnilateralContact::touchWitness(const State& s) const {
    if (isClosed(s)) return 1.0;
    return isArmed(s) ? getGap(s) : getGap(s) + spec_.touchHysteresis;
}

void UnilateralContact::onTouch(State& s) const {
    if (isClosed(s)) return;
    zeno_.check(s.getTime());
    touch(s, true);
    // The impulse may leave another contact inconsistent (MODEL.md §4.3: a
    // tappet stopped while it carried the piston): see Plant::restoreConsistency.
    plant_.restoreConsistency(s);
}

/** Closed: witness F falling through zero (rigid), F + tol while disarmed —
closed at |F| ≤ tol, see UnilateralContactSpec::releaseTolerance — or g
rising through zero (compliant): the contact separates. */
double UnilateralContact::releaseWitness(const State& s) const {
    if (!isClosed(s)) return 1.0;
    if (spec_.law != UnilateralContactSpec::Law::Rigid) return -getGap(s);
    return isArmed(s) ? getForce(s) : getForce(s) + spec_.releaseTolerance;
}

void UnilateralContact::onRelease(State& s) const {
    if (!isClosed(s)) return;
    zeno_.check(s.getTime());
    release(s);
    plant_.restoreConsistency(s);
}

void UnilateralContact::release(State& s) const {
    open(s);
    releasedAt_ = s.getTime();
    log(s.getTime(), "closed", "open");
}

/** Closed and disarmed (rigid): witness F − tol rising through zero arms the
release witness F (the mirror of the open side's hysteresis). */
double UnilateralContact::releaseArmWitness(const State& s) const {
    if (!isClosed(s) || isArmed(s)) return -1.0;
    return getForce(s) - spec_.releaseTolerance;
}

void UnilateralContact::onReleaseArm(State& s) const {
    if (isClosed(s) && !isArmed(s)) armed_.set(s, true);
}

/** Open and disarmed: witness ġ falling through zero, i.e. the apex of a hop.
Without it a hop shorter than one integrator step — the late bounces of a
restitution sequence, each leaving from g = 0 disarmed — is stepped over and
the bodies pass through each other: the apex event cuts the step there, so the
witness g of the touch event is positive at the start of the descent and its
zero crossing is seen. Every return to contact passes an apex, so this is also
where a disarmed contact that has cleared the hysteresis (g > h) is armed. (A
separate witness h − g would come and go unseen inside the one step that spans
a short hop.) An armed contact's touch witness is g itself, positive at every
step's start, so its apex cuts nothing that matters; watching it made an event
of every sign change of ġ's round-off on a body at rest far from its stop. */
double UnilateralContact::apexWitness(const State& s) const { return isClosed(s) || isArmed(s) ? 1.0 : getGapRate(s); }

void UnilateralContact::onApex(State& s) const {
    if (stop_ || isClosed(s) || isArmed(s)) return;
    setArmed(s);
}

UnilateralContact::UnilateralContact(std::string name, Plant& plant, std::vector<MobilizedBody> bodies,
                                     std::vector<double> coef, double offset, const UnilateralContactSpec& spec)
    : name_(std::move(name)),
      plant_(plant),
      gap_(std::move(bodies), std::move(coef), offset),
      spec_(spec),
      mode_(plant.updAux().addMode("contact:" + name_, false)),
      armed_(plant.updAux().addMode("contact:" + name_ + ":armed", true)),
      constraint_(makeCoupler(plant.updMatter(), gap_)),
      zeno_("contact " + name_, spec.zenoLimit, spec.zenoWindow) {
    if (!(spec_.restitution >= 0 && spec_.restitution <= 1))
        throw std::invalid_argument("contact " + name_ + ": restitution must be in [0, 1]");
    if (!(spec_.captureSpeed >= 0)) throw std::invalid_argument("contact " + name_ + ": capture speed must be >= 0");
    if (!(spec_.touchHysteresis > 0))
        throw std::invalid_argument("contact " + name_ + ": touch hysteresis must be > 0");
    if (!(spec_.releaseTolerance > 0))
        throw std::invalid_argument("contact " + name_ + ": release tolerance must be > 0");
    if (spec_.law == UnilateralContactSpec::Law::Compliant) {
        auto* f = new CompliantStop(gap_.bodies(), gap_.coef(), gap_.offset(), spec_.compliant);
        Force::Custom(plant.updForces(), f);
        stop_ = f;
        plant.addPower(EnergyChannel::Damping, [f](const State& s) { return f->getDissipatedPower(s); });
    }
    if (spec_.law == UnilateralContactSpec::Law::Rigid) {
        plant.addReleasable({[this](const State& s) { return isClosed(s) ? getForce(s) : SimTK::Infinity; },
                             [this](State& s) { release(s); },
                             // Left open at a shut gap by another element's event (e.g. a
                             // piston stopped at its tappet by the tappet's own stop): its
                             // witness cannot see the penetration, so resolve it now.
                             [this](State& s) {
                                 if (isClosed(s) || getGap(s) > spec_.touchHysteresis) return false;
                                 return touch(s, false);
                             }});
    }
    const bool rigid = spec_.law == UnilateralContactSpec::Law::Rigid;
    const double window = spec_.localizationWindow;
    MultibodySystem& sys = plant.updSystem();
    addWitnessEvent(
        sys, {Stage::Position, Crossing::Falling, window}, [this](const State& s) { return touchWitness(s); },
        [this](State& s) { onTouch(s); });
    addWitnessEvent(
        sys, {rigid ? Stage::Acceleration : Stage::Position, Crossing::Falling, window},
        [this](const State& s) { return releaseWitness(s); }, [this](State& s) { onRelease(s); });
    addWitnessEvent(
        sys, {Stage::Velocity, Crossing::Falling, window}, [this](const State& s) { return apexWitness(s); },
        [this](State& s) { onApex(s); });
    if (rigid)
        addWitnessEvent(
            sys, {Stage::Acceleration, Crossing::Rising, window},
            [this](const State& s) { return releaseArmWitness(s); }, [this](State& s) { onReleaseArm(s); });
}

bool UnilateralContact::isClosed(const State& s) const { return mode_.get(s); }

bool UnilateralContact::isArmed(const State& s) const { return armed_.get(s); }

void UnilateralContact::setArmed(State& s) const {
    const bool armed = getGap(s) > spec_.touchHysteresis;
    if (armed_.get(s) != armed) armed_.set(s, armed);
}

double UnilateralContact::getGap(const State& s) const { return gap_.value(s); }

double UnilateralContact::getGapRate(const State& s) const { return gap_.rate(s); }

double UnilateralContact::getForce(const State& s) const {
    if (stop_) return stop_->getForce(s);
    if (!isClosed(s)) return 0;
    // Constraint force on q_i is −coef_i·λ; the contact pushes +coef_i·F.
    return -constraint_.getMultipliersAsVector(s)[0];
}

double UnilateralContact::calcClosedForce(const State& s) const {
    if (stop_) return stop_->getForce(s);
    State tmp = s;
    mode_.set(tmp, true);
    constraint_.enable(tmp);
    plant_.getSystem().realize(tmp, Stage::Acceleration);
    return -constraint_.getMultipliersAsVector(tmp)[0];
}

void UnilateralContact::setClosed(State& s, bool closed) const {
    mode_.set(s, closed);
    if (stop_) return;  // the compliant law has no constraint
    if (closed) {
        constraint_.enable(s);
    } else {
        constraint_.disable(s);
        setArmed(s);
    }
}

void UnilateralContact::open(State& s) const {
    setClosed(s, false);
    if (stop_ || getGap(s) >= 0) return;
    // Released inside the constraint tolerance on the penetrating side: a
    // witness g + h that starts below h would see less than h of a later
    // penetration, so start from the surface.
    projectOntoContact(s);
    setArmed(s);
}

Vector UnilateralContact::gapRow(const State& s) const { return gap_.row(s); }

void UnilateralContact::closeWithImpulse(State& s) const {
    setClosed(s, true);
    const MultibodySystem& sys = plant_.getSystem();
    projectQBooked(s);  // the event leaves g ≈ −ε: put it on g = 0
    const double loss = applyInelasticImpulse(sys, s, 1e-12);
    plant_.getImpulseLossSlot().upd(s)[0] += loss;
    // Release armed only if the contact force clearly pushes (else F + tol).
    sys.realize(s, Stage::Acceleration);
    armed_.set(s, getForce(s) > spec_.releaseTolerance);
}

void UnilateralContact::projectOntoContact(State& s) const {
    // Least-squares position projection onto g = 0 (with every enabled
    // constraint kept), through the contact's own constraint enabled briefly.
    const MultibodySystem& sys = plant_.getSystem();
    constraint_.enable(s);
    projectQBooked(s);
    constraint_.disable(s);
    sys.realize(s, Stage::Velocity);
}

void UnilateralContact::projectQBooked(State& s) const {
    const MultibodySystem& sys = plant_.getSystem();
    const double before = plant_.getEnergy(s).stored();
    sys.realize(s, Stage::Position);
    sys.projectQ(s, 1e-12);
    // A projection is not physics: it moves springs by up to h (1e-10 m).
    // Booking the change with the impact losses keeps the balance exact
    // (a term of its own would add a state to the integrator's error norm).
    plant_.getImpulseLossSlot().upd(s)[0] += before - plant_.getEnergy(s).stored();
}

void UnilateralContact::initialize(State& s, double tol) const {
    const MultibodySystem& sys = plant_.getSystem();
    sys.realize(s, Stage::Velocity);
    if (stop_) {
        setClosed(s, getGap(s) < 0);
        return;
    }
    if (getGap(s) <= tol && calcClosedForce(s) >= 0)
        closeWithImpulse(s);
    else
        setClosed(s, false);
}

bool UnilateralContact::touch(State& s, bool located) const {
    plant_.getSystem().realize(s, Stage::Velocity);
    const double v = -getGapRate(s);  // approach speed
    if (spec_.law == UnilateralContactSpec::Law::Compliant) {
        ++impacts_;
        peakSpeed_ = std::max(peakSpeed_, v);
        mode_.set(s, true);
        plant_.updEventLog().add(s.getTime(), "contact:" + name_, "open", "closed", v, std::nan(""));
        return true;
    }
    // Just released (F fell through 0 at this instant): the bodies were held
    // together, so an approach below the capture speed is the constraint's
    // velocity round-off, and a capture would only restore the F ≈ 0 whose
    // sign the release found — the re-closed contact's release crossing then
    // lies at the event instant, where Simbody does not see it, and the
    // contact pulls (n_c < 0). A real push shows as a penetration of h soon
    // after (the disarmed witness g + h).
    const bool justReleased = !located && s.getTime() == releasedAt_ && v <= spec_.captureSpeed;
    if (v <= restSpeed() || justReleased) {
        // Not approaching: the gap shut at (near) zero relative speed, or
        // another impulse at the same instant already turned the bodies apart
        // (e.g. a tappet reaching its stop just as the piston it carries
        // bounces off the other tappet). An inelastic impulse here would pull
        // them together. A located penetration at rest closes if pressed
        // together; a merely shut gap after some other event stays open and
        // disarmed — its closed force is round-off there (a contact just
        // released at F = 0, re-projected against a stiff spring, would flip
        // back), and a real push shows as a penetration of h soon after.
        if (located && v >= -restSpeed() && calcClosedForce(s) > 0) {
            closeWithImpulse(s);
            log(s.getTime(), "open", "closed");
            return true;
        }
        if (getGap(s) < 0) projectOntoContact(s);  // located at g = −h when disarmed
        setArmed(s);
        return false;
    }
    ++impacts_;
    peakSpeed_ = std::max(peakSpeed_, v);
    // The impulse from the kinetic energy ΔE the impact removes: with every
    // other constraint kept the gap is one effective mass m, ΔE = m·v²(1 − e²)/2
    // and J = m·v(1 + e), so J = 2ΔE/(v(1 − e)) (events, studies/ShiftMetrics).
    const ZBlock& lossSlot = plant_.getImpulseLossSlot();
    const double loss0 = lossSlot.get(s)[0];
    auto logImpact = [&](const char* to, double e) {
        const double J = e < 1 ? 2 * (lossSlot.get(s)[0] - loss0) / (v * (1 - e)) : std::nan("");
        plant_.updEventLog().add(s.getTime(), "contact:" + name_, "open", to, v, J);
    };
    if (v > spec_.captureSpeed && spec_.restitution > 0) {
        // Newton restitution: ġ⁺ = −e·ġ⁻ with every enabled constraint kept.
        // The event leaves g ≈ −ε: put it on g = 0 first, or a small hop
        // (rebound height ~ ε) would never bring the witness above zero.
        projectOntoContact(s);
        const double loss = applyImpulse(plant_.getSystem(), s, 1e-12, {{gapRow(s), spec_.restitution * v}});
        lossSlot.upd(s)[0] += loss;
        setArmed(s);                             // leaves from g = 0: disarmed until clear of h
        logImpact("impact", spec_.restitution);  // closed and reopened at one instant
        return true;
    }
    closeWithImpulse(s);
    // Captured under a force that pulls the bodies apart: the contact
    // cannot hold it (F < 0), so it stays open with ġ = 0, g = 0.
    plant_.getSystem().realize(s, Stage::Acceleration);
    if (getForce(s) < 0) {
        open(s);
        logImpact("impact", 0.0);
        return true;
    }
    logImpact("closed", 0.0);
    return true;
}

void UnilateralContact::log(double t, const char* from, const char* to) const {
    plant_.updEventLog().add(t, "contact:" + name_, from, to);
}

}  // namespace amt
