#include "model/Driveline.h"

#include "core/InputError.h"
#include "core/SimTKUsing.h"
#include "model/Effects.h"
#include "model/InputEffects.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace amt {

/** Applies the configuration's gear schedule at its times. */
class Driveline::GearSchedule : public ScheduledEventHandler {
public:
    GearSchedule(const Driveline& d, EventLog& log) : d_(d), log_(log) {}
    Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
        for (const auto& [t, g] : d_.config_.gearSchedule)
            if (t > s.getTime() || (includeCurrentTime && t == s.getTime())) return t;
        return Infinity;
    }
    void handleEvent(State& s, Real, bool&) const override {
        for (const auto& [t, g] : d_.config_.gearSchedule) {
            if (std::abs(t - s.getTime()) > 1e-12) continue;
            const std::string from = d_.gearStateName(s);
            d_.gears_->engage(s, g);
            const std::string to = d_.gearStateName(s);
            if (from != to) log_.add(s.getTime(), "gearbox", from, to);
        }
    }

private:
    const Driveline& d_;
    EventLog& log_;
};

namespace {

/** The configuration as the plant sees it (model/InputEffects): Te delayed, the currents delayed and played. */
DrivelineConfig actingConfig(const DrivelineConfig& c, const EffectsParams& e) {
    DrivelineConfig a = c;
    if (!a.engineTorque.empty()) a.engineTorque = actingEngineTorque(a.engineTorque, e);
    for (Table1D* i : {&a.current1, &a.current2})
        if (!i->empty()) *i = actingValveCurrent(*i, e);
    return a;
}

/** The configuration's tables a topology reads must be given. */
void checkConfig(const DrivelineConfig& c) {
    if (c.clutch != ClutchDrive::FullClamp && c.clutchInput.empty())
        throw std::invalid_argument("Driveline: the clutch drive needs its clutchInput table");
    if (c.gearbox == GearboxDrive::Automaton && (c.current1.empty() || c.current2.empty()))
        throw std::invalid_argument("Driveline: the gear automaton needs both valve currents");
}

}  // namespace

Driveline::Driveline(const Parameters& params, const DrivelineConfig& config, const Attach& attach)
    : p_(params),
      config_(config),
      acting_(actingConfig(config, params.effects)),
      plant_(std::make_unique<Plant>()),
      net_(*plant_) {
    checkConfig(config_);
    const DrivetrainParams& d = p_.drivetrain;
    const EffectsParams& fx = p_.effects;
    // `tyre` effect (MODEL.md §8): the wheels keep a share of Jw, the rest is
    // the vehicle behind the tyre/road compliance; off, Jw is one body.
    const bool tyre = fx.tyre_stiffness > 0;
    const double Jwheel = tyre ? fx.tyre_wheel_fraction * d.Jw : d.Jw;
    const int e = net_.addInertia("e", d.Je), c1 = net_.addInertia("c1", d.Jc1), c2 = net_.addInertia("c2", d.Jc2),
              g1 = net_.addInertia("g1", d.Jg1), g2 = net_.addInertia("g2", d.Jg2), w = net_.addInertia("w", Jwheel);
    ec_ = &net_.addShaft("ec", e, c1, {d.kec, d.bec});   // crankshaft, paper eq. 2
    cg_ = &net_.addShaft("cg", c2, g1, {d.kcg, d.bcg});  // main shaft
    // Secondary + axle shafts, with the `backlash` free play (0: paper eq. 2).
    gw_ = &net_.addShaft("gw", g2, w, {d.kgw, d.bgw, fx.backlash_lash});
    bg_ = &net_.addViscousLoss("bg", g1, d.bg);  // paper eq. 1: −bg·ωg1
    int load = w;
    if (tyre) {
        vehicle_ = net_.addInertia("v", (1 - fx.tyre_wheel_fraction) * d.Jw);
        tyre_ = &net_.addShaft("tyre", w, vehicle_, {fx.tyre_stiffness, fx.tyre_damping});
        load = vehicle_;  // the road load acts on the vehicle
    }
    const DrivelineConfig* in = &acting_;  // the inputs as the plant sees them (model/InputEffects)
    // A commanded input (setCommand) replaces its table; the table otherwise.
    const auto* cmd = &commands_;
    auto input = [cmd](Command c, const Table1D* table, double absent) {
        return [cmd, c, table, absent](const State& s) {
            const InputSource::OfState& u = (*cmd)[int(c)];
            return u ? u(s) : (table->empty() ? absent : (*table)(s.getTime()));
        };
    };
    Te_ = &net_.addTorque("T_e", e, input(Command::EngineTorque, &in->engineTorque, 0.0));
    Tw_ = &net_.addTorque(
        "T_w", load,
        [in, u = &load_](const State& s) {
            return *u ? (*u)(s) : in->loadTorque.empty() ? 0.0 : in->loadTorque(s.getTime());
        },
        -1.0);
    FrictionClutchSpec spec;
    spec.peak = p_.clutch.peak;
    spec.lockMargin = p_.clutch.lock_margin;
    spec.localizationWindow = eventWindowFor(net_.getSystem(), p_.solver.event_tol, p_.solver.accuracy);
    clutch_ = &net_.addClutch(
        "clutch", c1, c2, [this](const State& s) { return capacity(s); }, spec);
    gears_ = &net_.addGearPair(
        "gearbox", g1, g2, {p_.gearbox.r1, p_.gearbox.r2, p_.gearbox.r3, p_.gearbox.r4, p_.gearbox.r5, p_.gearbox.r6});
    if (config_.clutch == ClutchDrive::ActuatorPressure) {
        // MODEL.md §3: the actuator's clamp load nc sets TcM (one Plant for both).
        actuator_ =
            std::make_unique<ClutchActuator>(*plant_, p_, input(Command::ClutchPressure, &in->clutchInput, 0.0));
    }
    if (config_.gearbox == GearboxDrive::Automaton) {
        // MODEL.md §4: valves → lines → chambers → piston and tappets (one Plant).
        hydraulics_ = std::make_unique<GearboxHydraulics>(*plant_, p_, input(Command::Current1, &in->current1, 0.0),
                                                          input(Command::Current2, &in->current2, 0.0),
                                                          GearboxHydraulicsSpec::from(p_));
        // MODEL.md §5 / paper Fig. 5: the automaton on the same piston and gear pair.
        const GearActuator* act = &hydraulics_->actuator();
        // `sync_mu` effect: the cone friction, hence kgS, scaled (1: nominal).
        GearboxParams gb = p_.gearbox;
        gb.kgS *= p_.effects.sync_mu_factor;
        automaton_ = std::make_unique<GearAutomaton>(
            *plant_, *gears_, act->getPiston(), p_.actuator, gb,
            [r = input(Command::Rank, &in->rank, 1.0)](const State& s) { return int(std::lround(r(s))); });
        // Quasi-static fork force: the held piston assembly does not accelerate,
        // so fg = −(applied forces on the piston and the tappet joined to it).
        automaton_->setHoldingForceEstimate([act](const State& s) { return -act->calcPistonAssemblyForce(s); });
    }
    std::vector<double> bps;
    for (const Table1D* table : {&acting_.engineTorque, &acting_.loadTorque, &acting_.clutchInput, &acting_.current1,
                                 &acting_.current2, &acting_.rank})
        for (double t : table->x()) bps.push_back(t);
    net_.addBreakpoints(bps);
    if (config_.gearbox == GearboxDrive::Schedule && !config_.gearSchedule.empty())
        net_.updSystem().addEventHandler(new GearSchedule(*this, net_.updEventLog()));
    buildSignals();
    if (attach) {
        attaching_ = true;
        attach(*this);
        attaching_ = false;
    }
    default_ = net_.finalize();
}

void Driveline::setCommand(Command c, InputSource::OfState source) {
    if (!attaching_) throw std::logic_error("Driveline::setCommand outside the Attach callback");
    const bool has = c == Command::EngineTorque || (c == Command::ClutchPressure && actuator_) ||
                     ((c == Command::Current1 || c == Command::Current2 || c == Command::Rank) && hydraulics_);
    if (!has) throw std::logic_error(std::string("Driveline: no input ") + commandName(c) + " in this topology");
    commands_[int(c)] = std::move(source);
}

void Driveline::setLoadTorque(InputSource::OfState source) {
    if (!attaching_) throw std::logic_error("Driveline::setLoadTorque outside the Attach callback");
    load_ = std::move(source);
}

void Driveline::addSignal(Signal signal) {
    if (!attaching_) throw std::logic_error("Driveline::addSignal outside the Attach callback");
    signals_.push_back(std::move(signal));
}

double Driveline::capacity(const State& s) const {
    const double t = s.getTime();
    double T;
    switch (config_.clutch) {
        case ClutchDrive::CapacityTable: T = config_.clutchInput(t); break;
        case ClutchDrive::NormalForceTable: T = p_.clutchCapacity(config_.clutchInput(t)); break;  // MODEL.md §2
        case ClutchDrive::ActuatorPressure: T = actuator_->getCapacity(s); break;  // TcM(nc), MODEL.md §2–3
        case ClutchDrive::FullClamp:
        default: T = p_.clutchCapacity(p_.clutch.fc0); break;
    }
    // `clutch_mu_slip` effect: TcM scales with μ(Δω)/μc (muSlipFactor).
    return T * muSlipFactor(p_.effects.clutch_mu_slip_slope, net_.getSpeed(s, C1) - net_.getSpeed(s, C2));
}

State Driveline::makeInitialState() {
    State s = default_;
    s.setTime(0);
    const DrivelineInitial& init = config_.initial;
    const double we = init.omegaE;
    const int g = init.gear;
    const bool locked = init.clutch == InitialClutch::Locked;
    // Secondary side: the configured vehicle speed, else what gear g (first in
    // neutral) gives at ωe. Main shaft: ωe through a locked clutch, else r·ωw
    // through the engaged gear (ωe in neutral).
    const double r = g > 0 ? gears_->getRatio(g) : gears_->getRatio(1);
    const double ww = init.omegaW ? *init.omegaW : we / r;
    const double wg1 = (locked || g == 0) ? we : r * ww;
    net_.setSpeed(s, E, we);
    net_.setSpeed(s, C1, we);
    net_.setSpeed(s, C2, wg1);
    net_.setSpeed(s, G1, wg1);
    net_.setSpeed(s, G2, ww);
    net_.setSpeed(s, W, ww);
    if (vehicle_ >= 0) net_.setSpeed(s, vehicle_, ww);
    gears_->setGear(s, g);
    if (locked)
        clutch_->setMode(s, ClutchMode::Locked);
    else
        clutch_->setMode(s, we >= wg1 ? ClutchMode::SlipForward : ClutchMode::SlipBackward);  // eq. 4: slip sign
    if (actuator_) actuator_->settle(s);  // static at pcp(0): Acp·pcp = fcb(xc1) or a stop
    if (hydraulics_) {
        // Gear k engaged: piston at its engaged end on the tappet at its external
        // stop (odd gears left, even right, MODEL.md §4.3, §5); neutral: centred.
        // Pressures: the steady state of the currents at t = 0 (paper Fig. 6).
        const ActuatorParams& a = p_.actuator;
        if (g == 0)
            hydraulics_->initializeAtCurrents(s, 0.0, 0.0, 0.0);
        else if (g % 2)
            hydraulics_->initializeAtCurrents(s, a.x1_min, a.x1_min, 0.0);
        else
            hydraulics_->initializeAtCurrents(s, a.x2_max, 0.0, a.x2_max);
        automaton_->initialize(s, g);  // after the piston is placed: arms its thresholds
    }
    if (init.steady) net_.settleShafts(s);
    if (init.clutch == InitialClutch::Open) {
        // "open" is a clutch that transmits nothing at t = 0 (FrictionClutch::getStateName).
        net_.getSystem().realize(s, Stage::Dynamics);
        if (capacity(s) > 0)
            throw InputError(config_.origin, 0, "initial.clutch",
                             fmt::format("an open start needs TcM = 0 at t = 0, but the inputs give TcM = {:.4g} N*m "
                                         "(lift the plate with p_cp(0), or T_cM(0) = 0 / n_c(0) = 0)",
                                         capacity(s)));
    }
    if (locked) {
        // Keep the lock only if the capacity holds the torque it needs.
        net_.getSystem().realize(s, Stage::Acceleration);
        const double That = clutch_->calcLockTorque(s);
        if (std::abs(That) > clutch_->getSpec().peak * capacity(s))
            throw InputError(config_.origin, 0, "initial.clutch",
                             fmt::format("a locked start needs |T^c| <= TcM, but the inputs at "
                                         "t = 0 need T^c = {:.4g} N*m > TcM = {:.4g} N*m",
                                         That, capacity(s)));
    }
    net_.updAux().applyZWeights(s);
    net_.getSystem().realize(s, Stage::Acceleration);
    return s;
}

std::string Driveline::gearStateName(const State& s) const {
    if (automaton_) return automaton_->getStateName(s);
    const int g = gears_->getGear(s);
    return g == 0 ? "Neutral" : "Engaged" + std::to_string(g);
}

std::string Driveline::describeMode(const State& s) const {
    std::string m = "gear=" + gearStateName(s) + " clutch=" + clutch_->getStateName(s);
    if (actuator_) m += std::string(" plate=") + (actuator_->getPlateContact().isClosed(s) ? "closed" : "open");
    if (hydraulics_) m += " actuator: " + hydraulics_->actuator().describeContacts(s);
    return m;
}

void Driveline::buildSignals() {
    auto speed = [this](int b) { return [this, b](const State& s) { return net_.getSpeed(s, b); }; };
    signals_ = {
        {"omega_e", "rad/s", speed(E)},
        {"omega_c1", "rad/s", speed(C1)},
        {"omega_c2", "rad/s", speed(C2)},
        {"omega_g1", "rad/s", speed(G1)},
        {"omega_g2", "rad/s", speed(G2)},
        {"omega_w", "rad/s", speed(W)},
        {"T_e", "N*m", [this](const State& s) { return Te_->getSourceValue(s); }},
        {"T_w", "N*m", [this](const State& s) { return Tw_->getSourceValue(s); }},
        {"T_ec", "N*m", [this](const State& s) { return ec_->getTorque(s); }},
        {"T_c", "N*m", [this](const State& s) { return clutch_->getTorque(s); }},
        {"T_cM", "N*m", [this](const State& s) { return clutch_->getCapacity(s); }},
        {"T_cg", "N*m", [this](const State& s) { return cg_->getTorque(s); }},
        // Tg1/Tg2: the ratio constraint's torque, plus the synchroniser's in Synchro (MODEL.md §5).
        {"T_g1", "N*m",
         [this](const State& s) {
             return gears_->getPrimaryTorque(s) +
                    (automaton_ ? automaton_->getSynchroniser().getPrimaryTorque(s) : 0.0);
         }},
        {"T_g2", "N*m",
         [this](const State& s) {
             return gears_->getSecondaryTorque(s) +
                    (automaton_ ? automaton_->getSynchroniser().getSecondaryTorque(s) : 0.0);
         }},
        {"T_gw", "N*m", [this](const State& s) { return gw_->getTorque(s); }},
        // Numeric form: the engaged gear; with the automaton 10·phase + gear
        // (0 Neutral, 1k Engaged k, 2k Disengagement k, 3k Synchro k).
        {"gear_state", "-",
         [this](const State& s) {
             if (!automaton_) return double(gears_->getGear(s));
             return double(10 * int(automaton_->getPhase(s)) + automaton_->getGear(s));
         },
         [this](const State& s) { return gearStateName(s); }},
        {"clutch_state", "-", [this](const State& s) { return double(clutch_->getMode(s)); },
         [this](const State& s) { return clutch_->getStateName(s); }},
    };
    if (tyre_) {  // `tyre` effect: the vehicle behind the tyre compliance
        signals_.push_back({"omega_v", "rad/s", speed(vehicle_)});
        signals_.push_back({"T_t", "N*m", [this](const State& s) { return tyre_->getTorque(s); }});
    }
    if (const ClutchActuator* a = actuator_.get()) {  // MODEL.md §9 clutch signals
        signals_.push_back({"p_cp", "Pa", [a](const State& s) { return a->getPressure(s); }});
        signals_.push_back({"x_c1", "m", [a](const State& s) { return a->getPistonPosition(s); }});
        signals_.push_back({"x_c2", "m", [a](const State& s) { return a->getPlateLift(s); }});
        signals_.push_back({"n_c", "N", [a](const State& s) { return a->getNormalForce(s); }});
    }
    if (const GearboxHydraulics* h = hydraulics_.get()) {  // MODEL.md §9 valve, line and actuator signals
        const GearActuator* act = &h->actuator();
        const GearAutomaton* ga = automaton_.get();
        for (int k = 1; k <= 2; ++k) {
            const PressureControlValve* v = &h->valve(k);
            signals_.push_back({"i_" + std::to_string(k), "A", [v](const State& s) { return v->getCurrent(s); }});
        }
        for (int k = 1; k <= 2; ++k) {
            const PressureControlValve* v = &h->valve(k);
            signals_.push_back({"x_v" + std::to_string(k), "m", [v](const State& s) { return v->getXv(s); }});
        }
        for (int k = 1; k <= 2; ++k) {
            const PressureControlValve* v = &h->valve(k);
            signals_.push_back({"p_c" + std::to_string(k), "Pa", [v](const State& s) { return v->getPc(s); }});
        }
        for (int k = 1; k <= 2; ++k) {
            const Pipeline* l = &h->pipeline(k);
            signals_.push_back({"p_u" + std::to_string(k), "Pa", [l](const State& s) { return l->getPu(s); }});
        }
        for (int k = 1; k <= 2; ++k) {
            const Pipeline* l = &h->pipeline(k);
            signals_.push_back({"q_" + std::to_string(k), "m^3/s", [l](const State& s) { return l->getQ(s); }});
        }
        for (auto c : {ActuatorChambers::P1, ActuatorChambers::P2, ActuatorChambers::P1i, ActuatorChambers::P2i})
            signals_.push_back(
                {ActuatorChambers::name(c), "Pa", [act, c](const State& s) { return act->getPressure(s, c); }});
        signals_.push_back({"x_p", "m", [act](const State& s) { return act->getPistonPosition(s); }});
        signals_.push_back({"x_1", "m", [act](const State& s) { return act->getTappet1Position(s); }});
        signals_.push_back({"x_2", "m", [act](const State& s) { return act->getTappet2Position(s); }});
        signals_.push_back({"v_p", "m/s", [act](const State& s) { return act->getPistonSpeed(s); }});
        // f_g: the automaton's hold force (constraint multiplier; 0 when not held).
        signals_.push_back({"f_g", "N", [ga](const State& s) { return ga->getForkForce(s); }});
    }
}

}  // namespace amt
