#include "model/ClutchActuator.h"

#include "core/SimTKUsing.h"
#include "core/WitnessEvent.h"

#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
MobilizedBody::Slider makeSlider(SimbodyMatterSubsystem& matter, double m) {
    // A point mass on an x-axis slider; the rotational inertia never enters.
    const Body::Rigid body(MassProperties(m, Vec3(0), Inertia(m, m, m)));
    return MobilizedBody::Slider(matter.updGround(), Transform(), body, Transform());
}

UnilateralContactSpec contactSpec(const Parameters& p, const MultibodySystem& sys) {
    UnilateralContactSpec spec;
    spec.law = UnilateralContactSpec::Law::Rigid;
    spec.restitution = p.clutch.restitution;
    spec.captureSpeed = p.clutch.capture_speed;
    spec.localizationWindow = eventWindowFor(sys, p.solver.event_tol, p.solver.accuracy);
    return spec;
}
}  // namespace

ClutchActuator::ClutchActuator(Plant& plant, const Parameters& params, Pressure pcp)
    : plant_(plant),
      p_(params),
      piston_(makeSlider(plant.updMatter(), params.clutch.mc1)),
      plate_(makeSlider(plant.updMatter(), params.clutch.mc2)) {
    plant.requireOpen("ClutchActuator");
    if (!pcp) throw std::invalid_argument("ClutchActuator: no clutch pressure input pcp(t)");
    const ClutchParams& c = p_.clutch;

    DiaphragmSpringParams dp;
    dp.coeffs = c.fcb_coeffs;
    dp.table = c.fcb_table;
    dp.cr0 = c.cr0;
    dp.cr1 = c.cr1;
    diaphragm_ = new DiaphragmSpring(piston_, plate_, dp);
    Force::Custom(plant.updForces(), diaphragm_);
    // The lever side is not covered by the spring's potential: its power is
    // work done on the mechanical system from outside the account's storages.
    {
        const DiaphragmSpring* d = diaphragm_;
        plant.addPower(
            EnergyChannel::Exchange, [d](const State& s) { return d->getLeverPower(s); }, "clutch_lever_work");
        // Coupling check (core/CouplingAccount.h): the work at the plate
        // against the lever law — the plate is lifted by cr(xc1) times the
        // load the spring puts on the piston, |fcb| (MODEL.md §3).
        const MobilizedBody plate = plate_;
        plant.addCouplingPort({"clutch_lever", "plate", "lever_from_piston",
                               [d, plate](const State& s) { return d->getPlateForce(s) * plate.getOneU(s, 0); },
                               [d, plate, this](const State& s) {
                                   const double x = getPistonPosition(s);
                                   return std::abs(d->leverRatio(x) * d->getPistonForce(s)) * plate.getOneU(s, 0);
                               }});
    }

    plateSprings_ = new ClutchPlateSprings(plate_, {c.kc, c.fc0});
    Force::Custom(plant.updForces(), plateSprings_);

    pistonFriction_ = new ActuatorFriction(piston_, {c.bc1_visc, c.bc1_coulomb, c.bc1_vsmooth});
    Force::Custom(plant.updForces(), pistonFriction_);
    plateFriction_ = new ActuatorFriction(plate_, {c.bc2_visc, 0.0, c.bc1_vsmooth});
    Force::Custom(plant.updForces(), plateFriction_);
    for (const ActuatorFriction* f : {pistonFriction_, plateFriction_}) {
        plant.addPower(
            EnergyChannel::Damping, [f](const State& s) { return f->getViscousPower(s); },
            "clutch_actuator_damping_loss");
        plant.addPower(
            EnergyChannel::Friction, [f](const State& s) { return f->getCoulombPower(s); },
            "clutch_actuator_friction_loss");
    }

    pressure_ = new PistonPressure(piston_, std::move(pcp), {c.Acp});
    Force::Custom(plant.updForces(), pressure_);
    {
        const PistonPressure* f = pressure_;
        plant.addPower(
            EnergyChannel::Input, [f](const State& s) { return f->getPower(s); }, "clutch_pressure_work");
    }

    const UnilateralContactSpec spec = contactSpec(p_, plant.getSystem());
    plateContact_ = std::make_unique<UnilateralContact>("plate", plant, std::vector<MobilizedBody>{plate_},
                                                        std::vector<double>{1.0}, 0.0, spec);
    homeStop_ = std::make_unique<UnilateralContact>("piston_home", plant, std::vector<MobilizedBody>{piston_},
                                                    std::vector<double>{1.0}, 0.0, spec);
    endStop_ = std::make_unique<UnilateralContact>("piston_end", plant, std::vector<MobilizedBody>{piston_},
                                                   std::vector<double>{-1.0}, c.xc1_max, spec);
}

double ClutchActuator::getPistonPosition(const State& s) const { return piston_.getOneQ(s, 0); }
double ClutchActuator::getPistonSpeed(const State& s) const { return piston_.getOneU(s, 0); }
double ClutchActuator::getPlateLift(const State& s) const { return plate_.getOneQ(s, 0); }
double ClutchActuator::getPlateSpeed(const State& s) const { return plate_.getOneU(s, 0); }
double ClutchActuator::getPressure(const State& s) const { return pressure_->getPressure(s); }

double ClutchActuator::getNormalForce(const State& s) const {
    if (!plateContact_->isClosed(s)) return 0;  // lifted: 0 ≤ xc2 ⊥ nc ≥ 0
    const ClutchParams& c = p_.clutch;
    const double x1 = getPistonPosition(s), x2 = getPlateLift(s), v2 = getPlateSpeed(s);
    // paper eq. 3 with ẍc2 = 0 (MODEL.md §3 quasi-static clamp load)
    return c.fc0 + c.kc * x2 - diaphragm_->leverRatio(x1) * diaphragm_->springForce(x1) +
           plateFriction_->resistance(v2);
}

double ClutchActuator::getCapacity(const State& s) const {
    return p_.clutchCapacity(getNormalForce(s));  // MODEL.md §2: TcM(nc), 0 for nc <= 0
}

double ClutchActuator::staticPistonPosition(double p) const {
    const double F = p_.clutch.Acp * p, xmax = p_.clutch.xc1_max;
    if (F <= diaphragm_->springForce(0.0)) return 0.0;
    if (F >= diaphragm_->springForce(xmax)) return xmax;
    double lo = 0, hi = xmax;  // fcb strictly increasing (Parameters::validate)
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
        const double mid = 0.5 * (lo + hi);
        (diaphragm_->springForce(mid) < F ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

void ClutchActuator::settle(State& s) const {
    const ClutchParams& c = p_.clutch;
    const double p = getPressure(s), x1 = staticPistonPosition(p);
    const double fcb = diaphragm_->springForce(x1), lift = diaphragm_->leverRatio(x1) * fcb;
    piston_.setOneQ(s, 0, x1);
    piston_.setOneU(s, 0, 0.0);
    const bool clamped = c.fc0 - lift > 0;
    plate_.setOneQ(s, 0, clamped ? 0.0 : (lift - c.fc0) / c.kc);
    plate_.setOneU(s, 0, 0.0);
    plateContact_->setClosed(s, clamped);
    homeStop_->setClosed(s, x1 == 0.0 && fcb - c.Acp * p > 0);
    endStop_->setClosed(s, x1 == c.xc1_max && c.Acp * p - fcb > 0);
    plant_.getSystem().realize(s, Stage::Position);
}

}  // namespace amt
