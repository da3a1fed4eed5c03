#include "model/GearAutomaton.h"

#include "model/ImpulsiveProjection.h"
#include "model/SimTKUsing.h"

#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
// Mode = 10·phase + gear, with Synchro's slip sign in the hundreds (1: +, 2: −).
constexpr int kSynchroNegative = 100;
} // namespace

int GearAutomaton::encode(GearPhase ph, int gear, int slipSign) const {
    return 10 * int(ph) + gear + (ph == GearPhase::Synchro && slipSign < 0 ? kSynchroNegative : 0);
}

GearPhase GearAutomaton::getPhase(const State& s) const {
    return GearPhase((plant_.getAux().getMode(s, mode_) % kSynchroNegative) / 10);
}

int GearAutomaton::getGear(const State& s) const {
    return plant_.getAux().getMode(s, mode_) % 10;
}

int GearAutomaton::slipSign(const State& s) const {
    return plant_.getAux().getMode(s, mode_) >= kSynchroNegative ? -1 : 1;
}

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
    plant_.updAux().setMode(s, mode_, encode(ph, gear, sign));
}

void GearAutomaton::hold(State& s, Hold h) const {
    for (int i = 0; i < NumHolds; ++i) {
        if (i == h) holds_[i].enable(s);
        else holds_[i].disable(s);
    }
    const MultibodySystem& sys = plant_.getSystem();
    sys.realize(s, Stage::Position);
    sys.projectQ(s, 1e-12);
    plant_.updAux().updZ(s)[plant_.getImpulseLossSlot()] += applyInelasticImpulse(sys, s, 1e-12);
}

void GearAutomaton::releaseHold(State& s) const {
    for (const auto& h : holds_) h.disable(s);
}

void GearAutomaton::log(const State& s, const std::string& from) const {
    const std::string to = getStateName(s);
    if (to != from) plant_.updEventLog().add(s.getTime(), "gearbox", from, to);
}

/** Engaged → Disengagement at xDk, Neutral → Synchro at xSk (Position stage). */
class GearAutomaton::PistonThreshold : public TriggeredEventHandler {
public:
    explicit PistonThreshold(const GearAutomaton& a) : TriggeredEventHandler(Stage::Position), a_(a) {
        getTriggerInfo().setTriggerOnRisingSignTransition(false);
    }
    Real getValue(const State& s) const override {
        const double xp = a_.piston_.getOneQ(s, 0);
        switch (a_.getPhase(s)) {
        case GearPhase::Engaged:
            return a_.getGear(s) % 2 ? a_.a_.xD1 - xp : xp - a_.a_.xD2;
        case GearPhase::Neutral:
            return std::min(xp - a_.a_.xS1, a_.a_.xS2 - xp);
        default:
            return 1;
        }
    }
    void handleEvent(State& s, Real, bool&) const override {
        a_.zeno_.check(s.getTime());
        const std::string from = a_.getStateName(s);
        const double xp = a_.piston_.getOneQ(s, 0);
        if (a_.getPhase(s) == GearPhase::Engaged) {
            const int k = a_.getGear(s);
            a_.setPhase(s, GearPhase::Disengagement, k);
            a_.hold(s, k % 2 ? HoldD1 : HoldD2);
        } else if (a_.getPhase(s) == GearPhase::Neutral) {
            const int rank = std::max(1, std::min(3, a_.rank_(s.getTime())));
            const bool left = xp < 0;
            const int k = left ? 2 * rank - 1 : 2 * rank;
            const double slip = a_.gears_.getMismatch(s, k);
            a_.setPhase(s, GearPhase::Synchro, k, slip >= 0 ? 1 : -1);
            a_.hold(s, left ? HoldS1 : HoldS2);
        }
        a_.log(s, from);
    }

private:
    const GearAutomaton& a_;
};

/** Disengagement/Synchro → back when the hold force reverses (Acceleration stage). */
class GearAutomaton::HoldRelease : public TriggeredEventHandler {
public:
    explicit HoldRelease(const GearAutomaton& a) : TriggeredEventHandler(Stage::Acceleration), a_(a) {
        getTriggerInfo().setTriggerOnRisingSignTransition(false);
    }
    Real getValue(const State& s) const override {
        if (!a_.isHeld(s)) return 1;
        return -a_.pushDirection(s) * a_.getForkForce(s);  // > 0 while the gearbox resists
    }
    void handleEvent(State& s, Real, bool&) const override {
        a_.zeno_.check(s.getTime());
        const std::string from = a_.getStateName(s);
        const int k = a_.getGear(s);
        a_.releaseHold(s);
        if (a_.getPhase(s) == GearPhase::Disengagement) a_.setPhase(s, GearPhase::Engaged, k);
        else a_.setPhase(s, GearPhase::Neutral, 0);
        a_.log(s, from);
    }

private:
    const GearAutomaton& a_;
};

/** Disengagement k → Neutral when |fg| reaches kgD·|Tg| (Acceleration stage). */
class GearAutomaton::Disengage : public TriggeredEventHandler {
public:
    explicit Disengage(const GearAutomaton& a) : TriggeredEventHandler(Stage::Acceleration), a_(a) {
        getTriggerInfo().setTriggerOnRisingSignTransition(false);
    }
    Real getValue(const State& s) const override {
        if (a_.getPhase(s) != GearPhase::Disengagement) return 1;
        return a_.g_.kgD * std::abs(a_.gears_.getTorque(s)) - std::abs(a_.getForkForce(s));
    }
    void handleEvent(State& s, Real, bool&) const override {
        a_.zeno_.check(s.getTime());
        const std::string from = a_.getStateName(s);
        a_.releaseHold(s);
        a_.gears_.setGear(s, 0);  // dog teeth out: no ratio constraint
        a_.setPhase(s, GearPhase::Neutral, 0);
        a_.log(s, from);
    }

private:
    const GearAutomaton& a_;
};

/** Synchro k → Engaged k when the slip ωg1 − rk·ωg2 reaches zero (Velocity stage). */
class GearAutomaton::SynchroSlip : public TriggeredEventHandler {
public:
    explicit SynchroSlip(const GearAutomaton& a) : TriggeredEventHandler(Stage::Velocity), a_(a) {
        getTriggerInfo().setTriggerOnRisingSignTransition(false);
    }
    Real getValue(const State& s) const override {
        if (a_.getPhase(s) != GearPhase::Synchro) return 1;
        return a_.slipSign(s) * a_.gears_.getMismatch(s, a_.getGear(s));
    }
    void handleEvent(State& s, Real, bool&) const override {
        a_.zeno_.check(s.getTime());
        const std::string from = a_.getStateName(s);
        const int k = a_.getGear(s);
        a_.releaseHold(s);
        a_.setPhase(s, GearPhase::Engaged, k);
        a_.gears_.engage(s, k);  // removes the residual slip with an impulse
        a_.log(s, from);
    }

private:
    const GearAutomaton& a_;
};

GearAutomaton::GearAutomaton(Plant& plant, const GearPair& gears, const MobilizedBody& piston,
                             const ActuatorParams& a, const GearboxParams& g,
                             std::function<int(double)> rank)
    : plant_(plant), gears_(gears), piston_(piston), a_(a), g_(g), rank_(std::move(rank)),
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
    SynchroniserParams sp;
    sp.kgS = g.kgS;
    auto* sync = new Synchroniser(
        gears.getPrimaryBody(), gears.getSecondaryBody(), sp,
        [this](const State& s) {
            return getPhase(s) == GearPhase::Synchro ? gears_.getRatio(getGear(s)) : 0.0;
        },
        [this](const State& s) { return holdEstimate_ ? holdEstimate_(s) : 0.0; });
    Force::Custom(plant.updForces(), sync);
    synchro_ = sync;
    plant.addPower(EnergyChannel::Friction, [sync](const State& s) { return sync->getDissipatedPower(s); });
    plant.updSystem().addEventHandler(new PistonThreshold(*this));
    plant.updSystem().addEventHandler(new HoldRelease(*this));
    plant.updSystem().addEventHandler(new Disengage(*this));
    plant.updSystem().addEventHandler(new SynchroSlip(*this));
}

void GearAutomaton::initialize(State& s, int gear) const {
    if (gear < 0 || gear > gears_.getNumGears())
        throw std::out_of_range("GearAutomaton: no gear " + std::to_string(gear));
    releaseHold(s);
    gears_.setGear(s, gear);
    setPhase(s, gear == 0 ? GearPhase::Neutral : GearPhase::Engaged, gear);
}

} // namespace amt
