#include "model/GearActuator.h"

#include "core/SimTKUsing.h"
#include "forces/ForkForce.h"
#include "model/ElementParams.h"

#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
MobilizedBody::Slider addSlider(Plant& plant, double mass) {
    Body::Rigid body(MassProperties(mass, Vec3(0), Inertia(1e-6)));
    return MobilizedBody::Slider(plant.updMatter().Ground(), Transform(), body, Transform());
}
}  // namespace

const char* GearActuatorSpec::contactName(int c) {
    static const char* n[] = {"piston_tappet1",   "piston_tappet2",   "tappet1_internal",
                              "tappet2_internal", "tappet1_external", "tappet2_external"};
    if (c < 0 || c >= NumContacts) throw std::out_of_range("GearActuatorSpec: no contact " + std::to_string(c));
    return n[c];
}

GearActuatorSpec GearActuatorSpec::from(const ActuatorParams& a) {
    // Parameters::validate admits only these two names.
    return from(a,
                a.stop_law == "compliant" ? UnilateralContactSpec::Law::Compliant : UnilateralContactSpec::Law::Rigid);
}

GearActuatorSpec GearActuatorSpec::from(const ActuatorParams& a, UnilateralContactSpec::Law law) {
    GearActuatorSpec g;
    for (auto& c : g.contacts) {
        c.law = law;
        c.restitution = a.restitution;
        c.captureSpeed = a.capture_speed;
        c.compliant.stiffness = a.stop_stiffness;
        c.compliant.damping = a.stop_damping;
    }
    return g;
}

GearActuator::GearActuator(Plant& plant, const Parameters& p, const GearActuatorSpec& spec)
    : GearActuator(plant, p.actuator, actuatorChambersParams(p), makeChamberOil(OilModel(p.oil)), spec) {}

GearActuator::GearActuator(Plant& plant, const ActuatorParams& a, const ActuatorChambersParams& cp,
                           const ChamberOil& oil, const GearActuatorSpec& spec)
    : plant_(plant),
      a_(a),
      piston_(addSlider(plant, a.mp)),
      tappet1_(addSlider(plant, a.m1)),
      tappet2_(addSlider(plant, a.m2)),
      fgHolder_(std::make_shared<StateFunction>()) {
    plant.requireOpen("GearActuator");
    // Oil chambers (paper eq. 10) and their pressure forces (paper eq. 9).
    chambers_ = std::make_unique<ActuatorChambers>(plant, cp, oil, piston_, tappet1_, tappet2_, spec.initialPressures);
    const ActuatorChambers* ch = chambers_.get();
    auto pressure = [ch](ActuatorChambers::Chamber c) {
        return [ch, c](const State& s) { return ch->getPressure(s, c); };
    };
    auto* pf = new ChamberPressureForces({pressure(ActuatorChambers::P1), pressure(ActuatorChambers::P2),
                                          pressure(ActuatorChambers::P1i), pressure(ActuatorChambers::P2i)},
                                         piston_, tappet1_, tappet2_, chamberPressureForcesParams(a));
    Force::Custom(plant.updForces(), pf);
    pressureForces_ = pf;
    chambers_->setForcePower([pf](const State& s) { return pf->getPower(s); });
    // Coupling check (core/CouplingAccount.h): each chamber's work on its
    // walls from the hydraulics against the work of its force on the bodies.
    for (int j = 0; j < 4; ++j) {
        const auto c = ActuatorChambers::Chamber(j);
        plant.addCouplingPort({std::string("chamber_") + ActuatorChambers::name(c), "hydraulic", "mechanical",
                               [ch, c](const State& s) { return ch->getWallPower(s, c); },
                               [pf, j](const State& s) { return pf->getChamberPower(s, j); }});
    }

    // Viscous friction −bvp·ẋp, −bvk·ẋk (paper eq. 9).
    const std::array<std::pair<MobilizedBody, double>, 3> dampers{
        {{piston_, a.bvp}, {tappet1_, a.bvk}, {tappet2_, a.bvk}}};
    for (int j = 0; j < 3; ++j) {
        auto* d = new ViscousLoss(dampers[j].first, dampers[j].second);
        dampers_[j] = d;
        Force::Custom(plant.updForces(), d);
        plant.addPower(EnergyChannel::Damping, [d](const State& s) { return d->getDissipatedPower(s); });
    }

    // `seal_friction` effect: Coulomb friction of the piston seals (not in eq. 9).
    if (spec.sealFriction != 0) {
        if (!(spec.sealFriction > 0) || !(spec.sealSmoothing > 0))
            throw std::invalid_argument("GearActuator: seal friction and its smoothing speed must be > 0");
        auto* f = new ActuatorFriction(piston_, {0.0, spec.sealFriction, spec.sealSmoothing});
        Force::Custom(plant.updForces(), f);
        seal_ = f;
        plant.addPower(
            EnergyChannel::Friction, [f](const State& s) { return f->getCoulombPower(s); }, "seal_friction_loss");
    }

    // Fork force fg (+fg on the piston, paper eq. 9).
    auto* fork = new ForkForce(piston_, fgHolder_);
    Force::Custom(plant.updForces(), fork);
    plant.addPower(EnergyChannel::Input, [fork](const State& s) { return fork->getPower(s); });

    // The six unilateral contacts (MODEL.md §4.3): gap g = Σ coef·q + offset ≥ 0.
    using C = GearActuatorSpec;
    struct Gap {
        std::vector<MobilizedBody> bodies;
        std::vector<double> coef;
        double offset;
    };
    const std::array<Gap, C::NumContacts> gaps{{
        {{piston_, tappet1_}, {1.0, -1.0}, 0.0},  // xp − x1 ≥ 0  ⊥ λ1p
        {{tappet2_, piston_}, {1.0, -1.0}, 0.0},  // x2 − xp ≥ 0  ⊥ λ2p
        {{tappet1_}, {-1.0}, 0.0},                // −x1 ≥ 0      ⊥ λ1i
        {{tappet2_}, {1.0}, 0.0},                 // x2 ≥ 0       ⊥ λ2i
        {{tappet1_}, {1.0}, -a.x1_min},           // x1 − x̲1 ≥ 0  ⊥ λ1e
        {{tappet2_}, {-1.0}, a.x2_max},           // x̄2 − x2 ≥ 0  ⊥ λ2e
    }};
    for (int c = 0; c < C::NumContacts; ++c)
        contacts_[c] = std::make_unique<UnilateralContact>(C::contactName(c), plant, gaps[c].bodies, gaps[c].coef,
                                                           gaps[c].offset, spec.contacts[c]);
}

void GearActuator::setForkForce(StateFunction fg) { *fgHolder_ = std::move(fg); }

double GearActuator::calcPistonAssemblyForce(const State& s) const {
    // Paper eq. 9, piston row: Ap(p1i − p2i) − bvp·ẋp + fg; a tappet joined to
    // the piston adds its row (At·p1 − Ati·p1i − bvk·ẋ1, or Ati·p2i − At·p2 − bvk·ẋ2),
    // its contact force λkp being internal to the assembly.
    const ChamberPressureForces& pf = *pressureForces_;
    double f = pf.getPistonForce(s) + dampers_[0]->getTorque(s) + getForkForce(s);
    if (seal_) f += seal_->getForce(s);
    if (contacts_[GearActuatorSpec::PistonTappet1]->isClosed(s)) f += pf.getTappet1Force(s) + dampers_[1]->getTorque(s);
    if (contacts_[GearActuatorSpec::PistonTappet2]->isClosed(s)) f += pf.getTappet2Force(s) + dampers_[2]->getTorque(s);
    return f;
}

void GearActuator::initialize(State& s, double xp, double x1, double x2, std::array<double, 4> pressures,
                              double tol) const {
    piston_.setOneQ(s, 0, xp);
    tappet1_.setOneQ(s, 0, x1);
    tappet2_.setOneQ(s, 0, x2);
    for (const auto& b : {piston_, tappet1_, tappet2_}) b.setOneU(s, 0, 0.0);
    for (int j = 0; j < 4; ++j) chambers_->setPressure(s, ActuatorChambers::Chamber(j), pressures[j]);
    for (const auto& c : contacts_) c->setClosed(s, false);
    settleContacts(s, tol);
}

void GearActuator::settleContacts(State& s, double tol) const {
    const MultibodySystem& sys = plant_.getSystem();
    for (int iter = 0; iter < 4 * GearActuatorSpec::NumContacts; ++iter) {
        bool changed = false;
        // Close every open contact whose gap is (nearly) shut and whose closed
        // force, with the others as they are, is compressive.
        for (const auto& c : contacts_) {
            sys.realize(s, Stage::Velocity);
            if (c->isClosed(s)) continue;
            if (c->getSpec().law == UnilateralContactSpec::Law::Compliant) {
                if (c->getGap(s) < 0) c->setClosed(s, true), changed = true;
                continue;
            }
            if (c->getGap(s) <= tol) {
                c->initialize(s, tol);
                changed |= c->isClosed(s);
            }
        }
        // Open the most tensile closed contact, if any.
        sys.realize(s, Stage::Acceleration);
        int worst = -1;
        double fmin = -1e-9;
        for (int c = 0; c < GearActuatorSpec::NumContacts; ++c) {
            const auto& k = *contacts_[c];
            if (!k.isClosed(s) || k.getSpec().law != UnilateralContactSpec::Law::Rigid) continue;
            const double f = k.getForce(s);
            if (f < fmin) fmin = f, worst = c;
        }
        if (worst >= 0) {
            contacts_[worst]->setClosed(s, false);
            changed = true;
        }
        if (!changed) break;
    }
    sys.realize(s, Stage::Acceleration);
}

std::string GearActuator::describeContacts(const State& s) const {
    std::string d;
    for (int c = 0; c < GearActuatorSpec::NumContacts; ++c)
        d += std::string(c ? ", " : "") + GearActuatorSpec::contactName(c) +
             (contacts_[c]->isClosed(s) ? " closed" : " open");
    return d;
}

}  // namespace amt
