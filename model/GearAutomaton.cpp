#include "model/GearAutomaton.h"

#include "core/ImpulsiveProjection.h"
#include "core/SimTKUsing.h"
#include "core/WitnessEvent.h"

#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
// Mode = 10·phase + gear, + 100 for Synchro's negative slip sign, + 1000 /
// + 2000 for a disarmed left / right piston threshold (see thresholdWitness).
constexpr int kSynchroNegative = 100;
constexpr int kLeftDisarmed = 1000, kRightDisarmed = 2000;
}  // namespace

int GearAutomaton::encode(GearPhase ph, int gear, int slipSign) const {
    return 10 * int(ph) + gear + (ph == GearPhase::Synchro && slipSign < 0 ? kSynchroNegative : 0);
}

GearPhase GearAutomaton::getPhase(const State& s) const { return GearPhase((mode_.get(s) % kSynchroNegative) / 10); }

int GearAutomaton::getGear(const State& s) const { return mode_.get(s) % 10; }

int GearAutomaton::slipSign(const State& s) const { return (mode_.get(s) / kSynchroNegative) % 10 == 1 ? -1 : 1; }

std::string GearAutomaton::getStateName(const State& s) const {
    static const char* names[] = {"Neutral", "Engaged", "Disengagement", "Synchro"};
    const GearPhase ph = getPhase(s);
    return ph == GearPhase::Neutral ? "Neutral" : names[int(ph)] + std::to_string(getGear(s));
}

int GearAutomaton::pushDirection(const State& s) const {
    const bool left = getGear(s) % 2 == 1;
    // Disengaging pushes toward neutral, synchronising pushes away from it.
    if (getPhase(s) == GearPhase::Disengagement) return left ? +1 : -1;
    return left ? -1 : +1;
}

bool GearAutomaton::isHeld(const State& s) const {
    const GearPhase ph = getPhase(s);
    return ph == GearPhase::Disengagement || ph == GearPhase::Synchro;
}

double GearAutomaton::getForkForce(const State& s) const {
    if (!isHeld(s)) return 0;
    for (const auto& h : holds_)
        if (!h.isDisabled(s)) return -h.getMultipliersAsVector(s)[0];  // force on xp is −λ
    return 0;
}

void GearAutomaton::setPhase(State& s, GearPhase ph, int gear, int sign) const {
    // A threshold is armed only with the piston on its near side: entered on
    // the far side (Neutral at xD1 < xS1 after a disengagement, Engaged k at
    // xSk after a synchronisation), the witness would start negative and
    // Simbody would not see it cross; it is armed when the piston passes it.
    const double xp = piston_.getOneQ(s, 0);
    int flags = 0;
    if (ph == GearPhase::Neutral) {
        if (xp < a_.xS1) flags += kLeftDisarmed;
        if (xp > a_.xS2) flags += kRightDisarmed;
    } else if (ph == GearPhase::Engaged) {
        if (gear % 2 && xp > a_.xD1) flags += kLeftDisarmed;
        if (gear % 2 == 0 && xp < a_.xD2) flags += kRightDisarmed;
    }
    mode_.set(s, encode(ph, gear, sign) + flags);
}

bool GearAutomaton::isDisarmed(const State& s, bool left) const {
    const int m = mode_.get(s) / 1000;
    return left ? (m & 1) != 0 : (m & 2) != 0;
}

void GearAutomaton::arm(State& s, bool left) const {
    const int m = mode_.get(s);
    mode_.set(s, m - (left ? kLeftDisarmed : kRightDisarmed));
}

void GearAutomaton::hold(State& s, Hold h) const {
    for (int i = 0; i < NumHolds; ++i) {
        if (i == h)
            holds_[i].enable(s);
        else
            holds_[i].disable(s);
    }
    const MultibodySystem& sys = plant_.getSystem();
    sys.realize(s, Stage::Position);
    sys.projectQ(s, 1e-12);
    plant_.getImpulseLossSlot().upd(s)[0] += applyInelasticImpulse(sys, s, 1e-12);
}

void GearAutomaton::releaseHold(State& s) const {
    for (const auto& h : holds_) h.disable(s);
}

void GearAutomaton::log(const State& s, const std::string& from) const {
    const std::string to = getStateName(s);
    if (to != from) plant_.updEventLog().add(s.getTime(), "gearbox", from, to);
}

void GearAutomaton::notify(const State& s, const std::string& to) const {
    if (!observer_) return;
    State copy = s;
    plant_.getSystem().realize(copy, Stage::Acceleration);
    observer_(copy, getStateName(copy), to);
}

double GearAutomaton::getHoldingForceEstimate(const State& s) const {
    if (!holdEstimate_)
        throw std::logic_error("GearAutomaton: no holding-force estimate wired (setHoldingForceEstimate)");
    return isHeld(s) ? holdEstimate_(s) : 0.0;
}

double GearAutomaton::getSynchroSlip(const State& s) const {
    return getPhase(s) == GearPhase::Synchro ? gears_.getMismatch(s, getGear(s)) : 0.0;
}

// Witnesses: positive while the state persists, falling through zero at the
// transition (Acceleration stage for the two that read multipliers).
double GearAutomaton::reversalWitness(const State& s) const {
    if (!isHeld(s)) return 1;
    return -pushDirection(s) * getForkForce(s);  // > 0 while the gearbox resists the push
}

double GearAutomaton::disengageWitness(const State& s) const {
    if (getPhase(s) != GearPhase::Disengagement) return 1;
    return g_.kgD * std::abs(gears_.getTorque(s)) - std::abs(getForkForce(s));  // MODEL.md §5: |fg| ≥ kgD·|Tg|
}

double GearAutomaton::slipWitness(const State& s) const {
    if (getPhase(s) != GearPhase::Synchro) return 1;
    return slipSign(s) * gears_.getMismatch(s, getGear(s));  // paper Fig. 5: ωg1 = rk·ωg2
}

double GearAutomaton::turnWitness(const State& s) const {
    // Only between the two thresholds of a side (the far threshold disarmed):
    // positive while the piston keeps its way or rests, falling through zero
    // when it moves back at kTurnSpeed.
    const double v = piston_.getOneU(s, 0);
    switch (getPhase(s)) {
        case GearPhase::Engaged: {  // way: away from neutral
            const bool left = getGear(s) % 2 == 1;
            if (!isDisarmed(s, left)) return 1;
            return (left ? -v : v) + kTurnSpeed;
        }
        case GearPhase::Neutral:  // way: toward neutral
            if (isDisarmed(s, true)) return v + kTurnSpeed;
            if (isDisarmed(s, false)) return -v + kTurnSpeed;
            return 1;
        default: return 1;
    }
}

int GearAutomaton::sideGear(const State& s, bool left) const {
    // The selected rank's gear on that side of neutral.
    const int rank = std::max(1, std::min(3, rank_(s)));
    return left ? 2 * rank - 1 : 2 * rank;
}

void GearAutomaton::toDisengagement(State& s, int k, Hold at) const {
    const std::string from = getStateName(s);
    notify(s, "Disengagement" + std::to_string(k));
    setPhase(s, GearPhase::Disengagement, k);
    hold(s, at);  // paper Fig. 5: the piston stops at xDk (or where it turned back)
    log(s, from);
    settle(s);
}

void GearAutomaton::toSynchro(State& s, int k, Hold at) const {
    const std::string from = getStateName(s);
    notify(s, "Synchro" + std::to_string(k));
    const double slip = gears_.getMismatch(s, k);
    setPhase(s, GearPhase::Synchro, k, slip >= 0 ? 1 : -1);
    hold(s, at);  // paper Fig. 5: the piston stops at xSk (or where it turned back)
    log(s, from);
    settle(s);
}

void GearAutomaton::toNeutral(State& s) const {
    const std::string from = getStateName(s);
    notify(s, "Neutral");
    releaseHold(s);
    gears_.setGear(s, 0);  // dog teeth out (or synchro cone released): no ratio constraint
    setPhase(s, GearPhase::Neutral, 0);
    log(s, from);
    plant_.restoreConsistency(s);
}

void GearAutomaton::toEngagedFromDisengagement(State& s) const {
    const std::string from = getStateName(s);
    const int k = getGear(s);
    notify(s, "Engaged" + std::to_string(k));
    releaseHold(s);  // the ratio constraint stayed on
    setPhase(s, GearPhase::Engaged, k);
    log(s, from);
    plant_.restoreConsistency(s);
}

void GearAutomaton::toEngagedFromSynchro(State& s) const {
    const std::string from = getStateName(s);
    const int k = getGear(s);
    notify(s, "Engaged" + std::to_string(k));
    releaseHold(s);
    setPhase(s, GearPhase::Engaged, k);
    const double loss = gears_.engage(s, k);  // removes the residual (located, ~0) slip with an impulse
    (void)loss;                               // booked by GearPair in the impulse-loss slot
    log(s, from);
    plant_.restoreConsistency(s);
}

void GearAutomaton::settle(State& s) const {
    // A held state entered with its exit condition already met is left now
    // (reversal first: a hold that pulls instead of resisting never forms).
    const MultibodySystem& sys = plant_.getSystem();
    plant_.restoreConsistency(s);  // the hold's impulse may leave a contact pulling
    sys.realize(s, Stage::Acceleration);
    if (reversalWitness(s) <= 0) {
        if (getPhase(s) == GearPhase::Disengagement)
            toEngagedFromDisengagement(s);
        else
            toNeutral(s);
    } else if (disengageWitness(s) <= 0) {
        toNeutral(s);
    } else if (slipWitness(s) <= 0) {
        toEngagedFromSynchro(s);
    }
    sys.realize(s, Stage::Acceleration);
}

// The located events (each guarded by the ZenoGuard):
// - PistonThreshold (Position): Engaged → Disengagement at xDk, Neutral →
//   Synchro at xSk; also arms a disarmed threshold the piston came back to;
// - HoldRelease (Acceleration): Disengagement k → Engaged k, Synchro k →
//   Neutral when the hold force reverses;
// - Disengage (Acceleration): Disengagement k → Neutral when |fg| reaches kgD·|Tg|;
// - SynchroSlip (Velocity): Synchro k → Engaged k when ωg1 − rk·ωg2 reaches zero;
// - PistonTurn (Velocity): a stroke turning back between the thresholds of a
//   side: Engaged k → Disengagement k, Neutral → Synchro k, held where it turned.
double GearAutomaton::thresholdWitness(const State& s) const {
    const double xp = piston_.getOneQ(s, 0);
    // Armed: falls through 0 at the transition; disarmed: falls through 0
    // when the piston reaches the threshold from the far side (arming).
    const auto side = [&](bool left, double armed) { return isDisarmed(s, left) ? -armed : armed; };
    switch (getPhase(s)) {
        case GearPhase::Engaged:  // toward neutral past xDk
            return getGear(s) % 2 ? side(true, a_.xD1 - xp) : side(false, xp - a_.xD2);
        case GearPhase::Neutral:  // out of [xS1, xS2]
            return std::min(side(true, xp - a_.xS1), side(false, a_.xS2 - xp));
        default: return 1;
    }
}

void GearAutomaton::onPistonThreshold(State& s) const {
    zeno_.check(s.getTime());
    const double xp = piston_.getOneQ(s, 0);
    // Arming events: the piston came back to the near side of a threshold.
    bool armed = false;
    const GearPhase ph = getPhase(s);
    const bool engagedOdd = ph == GearPhase::Engaged && getGear(s) % 2 == 1;
    const bool engagedEven = ph == GearPhase::Engaged && getGear(s) % 2 == 0;
    const double left = engagedOdd ? a_.xD1 : a_.xS1, right = engagedEven ? a_.xD2 : a_.xS2;
    constexpr double kAt = 1e-7;  // [m] a located crossing is within ~v·event_tol of the threshold
    if ((ph == GearPhase::Neutral || engagedOdd) && isDisarmed(s, true) && std::abs(xp - left) < kAt)
        arm(s, true), armed = true;
    if ((ph == GearPhase::Neutral || engagedEven) && isDisarmed(s, false) && std::abs(xp - right) < kAt)
        arm(s, false), armed = true;
    if (armed) return;
    if (getPhase(s) == GearPhase::Engaged) {
        const int k = getGear(s);
        toDisengagement(s, k, k % 2 ? HoldD1 : HoldD2);
    } else if (getPhase(s) == GearPhase::Neutral) {
        const int k = sideGear(s, xp < 0);
        toSynchro(s, k, k % 2 ? HoldS1 : HoldS2);
    }
}

void GearAutomaton::onHoldRelease(State& s) const {
    zeno_.check(s.getTime());
    if (getPhase(s) == GearPhase::Disengagement)
        toEngagedFromDisengagement(s);
    else if (getPhase(s) == GearPhase::Synchro)
        toNeutral(s);
}

void GearAutomaton::onDisengage(State& s) const {
    zeno_.check(s.getTime());
    if (getPhase(s) == GearPhase::Disengagement) toNeutral(s);
}

void GearAutomaton::onSynchroSlip(State& s) const {
    zeno_.check(s.getTime());
    if (getPhase(s) == GearPhase::Synchro) toEngagedFromSynchro(s);
}

void GearAutomaton::onPistonTurn(State& s) const {
    zeno_.check(s.getTime());
    if (getPhase(s) == GearPhase::Engaged)
        toDisengagement(s, getGear(s), HoldHere);
    else if (getPhase(s) == GearPhase::Neutral)
        toSynchro(s, sideGear(s, isDisarmed(s, true)), HoldHere);
}

GearAutomaton::GearAutomaton(Plant& plant, const GearPair& gears, const MobilizedBody& piston, const ActuatorParams& a,
                             const GearboxParams& g, std::function<int(const State&)> rank)
    : plant_(plant),
      gears_(gears),
      piston_(piston),
      a_(a),
      g_(g),
      rank_(std::move(rank)),
      mode_(plant.updAux().addMode("gearbox:automaton", 0)) {
    for (double x : {a.xD1, a.xS1, a.xS2, a.xD2}) {
        Vector c(2);
        c[0] = 1;
        c[1] = -x;  // xp − x* = 0 while held
        Constraint::CoordinateCoupler h(plant.updMatter(), new Function::Linear(c),
                                        std::vector<MobilizedBodyIndex>{piston.getMobilizedBodyIndex()},
                                        std::vector<SimTK::MobilizerQIndex>{SimTK::MobilizerQIndex(0)});
        h.setDisabledByDefault(true);
        holds_.push_back(h);
    }
    MobilizedBody stroke = piston;  // a handle on the same piston (ConstantSpeed takes it non-const)
    Constraint::ConstantSpeed here(stroke, MobilizerUIndex(0), 0.0);  // HoldHere: u = 0
    here.setDisabledByDefault(true);
    holds_.push_back(here);
    SynchroniserParams sp;
    sp.kgS = g.kgS;
    auto* sync = new Synchroniser(
        gears.getPrimaryBody(), gears.getSecondaryBody(), sp,
        [this](const State& s) { return getPhase(s) == GearPhase::Synchro ? gears_.getRatio(getGear(s)) : 0.0; },
        [this](const State& s) { return getHoldingForceEstimate(s); },
        [this](const State& s) { return double(slipSign(s)); });
    Force::Custom(plant.updForces(), sync);
    synchro_ = sync;
    plant.addPower(EnergyChannel::Friction, [sync](const State& s) { return sync->getDissipatedPower(s); });
    // Falling witnesses at Simbody's default localisation window.
    const WitnessSpec position{Stage::Position, Crossing::Falling, std::nullopt};
    const WitnessSpec velocity{Stage::Velocity, Crossing::Falling, std::nullopt};
    const WitnessSpec acceleration{Stage::Acceleration, Crossing::Falling, std::nullopt};
    MultibodySystem& sys = plant.updSystem();
    addWitnessEvent(
        sys, position, [this](const State& s) { return thresholdWitness(s); },
        [this](State& s) { onPistonThreshold(s); });
    addWitnessEvent(
        sys, acceleration, [this](const State& s) { return reversalWitness(s); },
        [this](State& s) { onHoldRelease(s); });
    addWitnessEvent(
        sys, acceleration, [this](const State& s) { return disengageWitness(s); },
        [this](State& s) { onDisengage(s); });
    addWitnessEvent(
        sys, velocity, [this](const State& s) { return slipWitness(s); }, [this](State& s) { onSynchroSlip(s); });
    addWitnessEvent(
        sys, velocity, [this](const State& s) { return turnWitness(s); }, [this](State& s) { onPistonTurn(s); });
}

void GearAutomaton::initialize(State& s, int gear) const {
    if (gear < 0 || gear > gears_.getNumGears())
        throw std::out_of_range("GearAutomaton: no gear " + std::to_string(gear));
    releaseHold(s);
    gears_.setGear(s, gear);
    setPhase(s, gear == 0 ? GearPhase::Neutral : GearPhase::Engaged, gear);
}

}  // namespace amt
