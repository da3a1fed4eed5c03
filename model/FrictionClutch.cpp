#include "model/FrictionClutch.h"
#include "core/SimTKUsing.h"

#include "core/ImpulsiveProjection.h"
#include "core/SimulationError.h"

#include <cmath>

namespace amt {

namespace {
Constraint::SpeedCoupler makeLock(SimbodyMatterSubsystem& matter, const MobilizedBody& a, const MobilizedBody& b) {
    Vector c(3);
    c[0] = 1;
    c[1] = -1;
    c[2] = 0;  // ωa − ωb = 0; multiplier λ = Tc (torque from a to b)
    Constraint::SpeedCoupler lock(matter, new Function::Linear(c),
                                  std::vector<MobilizedBodyIndex>{a.getMobilizedBodyIndex(), b.getMobilizedBodyIndex()},
                                  std::vector<MobilizerUIndex>{MobilizerUIndex(0), MobilizerUIndex(0)});
    lock.setDisabledByDefault(true);
    return lock;
}
}  // namespace

double FrictionClutch::slipReversalWitness(const State& s) const {
    const ClutchMode m = getMode(s);
    if (m == ClutchMode::Locked) return 1;
    return static_cast<int>(m) * getSlip(s);
}

bool FrictionClutch::shouldLock(double That, double TcM) const {
    if (!(TcM > 0)) return false;
    // At zero slip the slip accelerates as (T̂c − Tc): with |T̂c| < TcM either
    // slipping direction, Tc = ±TcM, would make the slip run against its
    // friction (friction driving the slip), so only the lock is consistent —
    // inside the lock margin too. The margin applies to the static excess
    // peak·TcM above TcM (paper eq. 4; MODEL.md §2).
    const double a = std::abs(That);
    return a < TcM || a <= (1 - spec_.lockMargin) * spec_.peak * TcM;
}

void FrictionClutch::onSlipReversal(State& s) const {
    if (getMode(s) == ClutchMode::Locked) return;
    zeno_.check(s.getTime());
    const double TcM = getCapacity(s);
    const double That = calcLockTorque(s);
    const std::string from = getStateName(s);
    if (shouldLock(That, TcM)) {
        lock(s);  // paper eq. 4, first branch
        if (std::abs(That) > (1 - spec_.lockMargin) * spec_.peak * TcM) {
            // Locked inside the margin: if the impulse left |λ| at or past
            // peak·TcM, the breakaway witness could not fall through zero.
            system_.realize(s, Stage::Acceleration);
            if (breakawayWitness(s) <= 0)
                setMode(s, getTorque(s) >= 0 ? ClutchMode::SlipForward : ClutchMode::SlipBackward);
        }
    } else {
        // |T̂c| ≥ TcM: the slip carries on in the direction of T̂c, where the
        // friction TcM·dir opposes it (a genuine reversal flips dir).
        setMode(s, That >= 0 ? ClutchMode::SlipForward : ClutchMode::SlipBackward);
        ++reversals_;
    }
    const std::string to = getStateName(s);
    if (log_ && to != from) log_->add(s.getTime(), logSubsystem(), from, to);
}

double FrictionClutch::breakawayWitness(const State& s) const {
    if (getMode(s) != ClutchMode::Locked) return 1;
    return spec_.peak * getCapacity(s) - std::abs(getTorque(s));
}

void FrictionClutch::onBreakaway(State& s) const {
    if (getMode(s) != ClutchMode::Locked) return;
    zeno_.check(s.getTime());
    const double lambda = getTorque(s);
    // Slip starts in the direction the constraint was resisting, so the
    // friction torque TcM·dir continues the multiplier's sign.
    setMode(s, lambda >= 0 ? ClutchMode::SlipForward : ClutchMode::SlipBackward);
    if (log_) log_->add(s.getTime(), logSubsystem(), "locked", getStateName(s));
}

FrictionClutch::FrictionClutch(std::string name, MultibodySystem& system, GeneralForceSubsystem& forces,
                               AuxStateSubsystem& aux, const MobilizedBody& a, const MobilizedBody& b,
                               ClutchFriction::Capacity capacity, const FrictionClutchSpec& spec, EventLog* log)
    : name_(std::move(name)),
      system_(system),
      mode_(aux.addMode("clutch:" + name_, ClutchMode::SlipForward)),
      friction_(new ClutchFriction(a, b, mode_, std::move(capacity))),
      lock_(makeLock(system.updMatterSubsystem(), a, b)),
      spec_(spec),
      log_(log),
      zeno_("clutch " + name_, spec.zenoLimit, spec.zenoWindow) {
    Force::Custom(forces, friction_);
    addWitnessEvent(
        system, {Stage::Velocity, Crossing::Falling, spec_.localizationWindow},
        [this](const State& s) { return slipReversalWitness(s); }, [this](State& s) { onSlipReversal(s); });
    addWitnessEvent(
        system, {Stage::Acceleration, Crossing::Falling, spec_.localizationWindow},
        [this](const State& s) { return breakawayWitness(s); }, [this](State& s) { onBreakaway(s); });
}

std::string FrictionClutch::logSubsystem() const { return name_ == "clutch" ? name_ : "clutch:" + name_; }

std::string FrictionClutch::getStateName(const State& s) const {
    if (isLocked(s)) return "locked";
    return getCapacity(s) > 0 ? "slipping" : "open";
}

void FrictionClutch::setMode(State& s, ClutchMode m) const {
    mode_.set(s, m);
    if (m == ClutchMode::Locked)
        lock_.enable(s);
    else
        lock_.disable(s);
}

void FrictionClutch::lock(State& s) const {
    setMode(s, ClutchMode::Locked);
    const double loss = applyInelasticImpulse(system_, s, 1e-12);
    if (impulseSlot_.isValid()) impulseSlot_.upd(s)[0] += loss;
}

void FrictionClutch::initializeMode(State& s) const {
    system_.realize(s, Stage::Velocity);
    const double slip = getSlip(s);
    const double scale = 1e-9 * (1 + std::abs(system_.getMatterSubsystem().getU(s).normInf()));
    if (std::abs(slip) > scale) {
        setMode(s, slip > 0 ? ClutchMode::SlipForward : ClutchMode::SlipBackward);
        return;
    }
    const double TcM = getCapacity(s);
    const double That = calcLockTorque(s);
    if (shouldLock(That, TcM))
        lock(s);
    else
        setMode(s, That >= 0 ? ClutchMode::SlipForward : ClutchMode::SlipBackward);
}

double FrictionClutch::getTorque(const State& s) const {
    if (!isLocked(s)) return friction_->getSlipTorque(s);
    return lock_.getMultipliersAsVector(s)[0];  // paper eq. 5 (T̂c) as a multiplier
}

double FrictionClutch::getSlipPower(const State& s) const {
    if (isLocked(s)) return 0;
    return friction_->getSlipTorque(s) * friction_->getSlip(s);
}

double FrictionClutch::calcLockTorque(const State& s) const {
    if (isLocked(s)) {
        system_.realize(s, Stage::Acceleration);
        return getTorque(s);
    }
    State tmp = s;
    mode_.set(tmp, ClutchMode::Locked);
    lock_.enable(tmp);
    system_.realize(tmp, Stage::Acceleration);
    return lock_.getMultipliersAsVector(tmp)[0];
}

}  // namespace amt
