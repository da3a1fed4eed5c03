#include "hydraulics/PressureControlValve.h"

#include "core/SimTKUsing.h"
#include "core/SimulationError.h"
#include "core/WitnessEvent.h"
#include "hydraulics/Orifice.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
enum { XV = 0, VV = 1, PC = 2 };
}

double PressureControlValve::arrivalWitness(const State& s, int side) const {
    if (getStop(s) != 0) return 1.0;
    const double xv = getXv(s);
    return side > 0 ? p_.xv_max - xv : xv - p_.xv_min;
}

void PressureControlValve::onArrival(State& s, int side) const {
    if (getStop(s) != 0) return;
    zeno_.check(s.getTime());
    VectorView z = z_.upd(s);
    // Inelastic impact on the stop: the spool's kinetic energy is lost,
    // and so is the (tiny) spring and sensing-oil energy of putting xv
    // exactly on the limit the event was located near.
    const double before = 0.5 * p_.mv * z[VV] * z[VV] + potentialEnergy(z[XV], z[PC]);
    z[XV] = side > 0 ? p_.xv_max : p_.xv_min;
    z[VV] = 0;
    plant_.bookImpulseLoss(s, impactTerm_, before - potentialEnergy(z[XV], z[PC]));
    ++impacts_;
    ++stopEvents_;
    plant_.getSystem().realize(s, Stage::Acceleration);
    const double f = getNetForce(s);
    if (side * f > 0) {
        mode_.set(s, side);
        log(s.getTime(), side, "open", "closed");
    } else {
        log(s.getTime(), side, "open", "open");  // touched and left at once
    }
}

double PressureControlValve::releaseWitness(const State& s) const {
    const int side = getStop(s);
    if (side == 0) return 1.0;
    return side * getNetForce(s);
}

void PressureControlValve::onRelease(State& s) const {
    const int side = getStop(s);
    if (side == 0) return;
    zeno_.check(s.getTime());
    mode_.set(s, 0);
    ++stopEvents_;
    log(s.getTime(), side, "closed", "open");
}

PressureControlValve::PressureControlValve(std::string name, Plant& plant, const ValveParams& p, const OilModel& oil,
                                           Current current, const PressureControlValveOptions& opt)
    : name_(std::move(name)),
      plant_(plant),
      p_(p),
      oil_(oil),
      current_(std::move(current)),
      opt_(opt),
      zeno_("valve " + name_, opt.zenoLimit, opt.zenoWindow) {
    plant_.requireOpen("PressureControlValve");
    auto bad = [&](const std::string& what) { throw std::invalid_argument("valve " + name_ + ": " + what); };
    if (!current_) bad("no current function");
    if (!(p_.mv > 0 && p_.kv > 0 && p_.Ac > 0 && p_.Ac0 > 0 && p_.Vc0 > 0 && p_.w > 0))
        bad("mv, kv, Ac, Ac0, Vc0, w must be > 0");
    if (!(p_.xvd < p_.xvf)) bad("the dumping edge xvd must lie below the filling edge xvf");
    if (!(p_.xv_min < p_.xv_max)) bad("xv_min must be < xv_max");
    if (!(p_.Vc0 - p_.Ac0 * std::max(std::abs(p_.xv_min), std::abs(p_.xv_max)) > 0))
        bad("sensing chamber volume Vc0 - Ac0*xv must stay positive over the stroke");
    if (!(p_.ps > p_.p0)) bad("supply pressure ps must exceed tank pressure p0");
    if (!(opt_.dpLaminarPorts > 0 && opt_.reCriticalSensing > 0)) bad("laminar transition must be > 0");
    const double rho = oil_.getDensity();
    kPort_ = p_.no * p_.cd * std::sqrt(2.0 / rho);
    kSense_ = p_.noc * p_.cdoc * p_.Aoc * std::sqrt(2.0 / rho);
    dptSense_ = laminarTransitionDrop(p_.Aoc, p_.cdoc, rho, oil_.getViscosity(), opt_.reCriticalSensing);

    const double x0 = std::clamp(p_.fv0 / p_.kv, p_.xv_min, p_.xv_max);  // rest, no current
    Vector init(3), scale(3);
    init[XV] = x0;
    init[VV] = 0;
    init[PC] = p_.p0;
    scale[XV] = 1e-3;
    scale[VV] = 0.1;
    scale[PC] = 1e6;
    z_ =
        plant_.updAux().addZBlock(name_, init, scale, [this](const State& s, VectorView zdot) { derivative(s, zdot); });
    mode_ = plant_.updAux().addMode(name_ + ".stop", 0);
    const WitnessSpec stop{Stage::Acceleration, Crossing::Falling, opt_.localizationWindow};
    for (int side : {+1, -1})
        addWitnessEvent(
            plant_.updSystem(), stop, [this, side](const State& s) { return arrivalWitness(s, side); },
            [this, side](State& s) { onArrival(s, side); });
    addWitnessEvent(
        plant_.updSystem(), stop, [this](const State& s) { return releaseWitness(s); },
        [this](State& s) { onRelease(s); });

    // Energy account (class comment): boundary, stores, losses, exchange.
    Plant& P = plant_;
    P.addPower(
        EnergyChannel::Input, [this](const State& s) { return getSupplyPower(s) + getTankPower(s); }, "supply_work");
    P.addPower(
        EnergyChannel::Input, [this](const State& s) { return getSolenoidPower(s); }, "solenoid_work");
    P.addStoredEnergy(
        EnergyStore::Kinetic, [this](const State& s) { return getSpoolKineticEnergy(s); }, "valve_spool_kinetic");
    P.addStoredEnergy(
        EnergyStore::Elastic, [this](const State& s) { return getSpringEnergy(s); }, "valve_spring");
    P.addFluidEnergy([this](const State& s) { return getSensingFluidEnergy(s); }, "valve_sensing_fluid");
    P.addPower(
        EnergyChannel::Damping, [this](const State& s) { return getDampingPower(s); }, "valve_damping_loss");
    P.addPower(
        EnergyChannel::Hydraulic, [this](const State& s) { return getMeteringLoss(s); }, "valve_throttling_loss");
    P.addPower(
        EnergyChannel::Hydraulic, [this](const State& s) { return getSensingLoss(s); }, "valve_sensing_loss");
    P.addPower(
        EnergyChannel::Hydraulic, [this](const State& s) { return getFlowForceLoss(s); }, "valve_flow_force_loss");
    P.addPower(
        EnergyChannel::Exchange, [this](const State& s) { return getAreaMismatchPower(s); },
        "valve_area_mismatch_work");
    P.addPower(
        EnergyChannel::Exchange, [this](const State& s) { return getCompressibilityPower(s); }, "compressibility_work");
    impactTerm_ = P.addImpulseTerm("valve_stop_impact_loss");
}

void PressureControlValve::setUserPressure(PortPressure pu) {
    plant_.requireOpen("PressureControlValve::setUserPressure");
    pu_ = std::move(pu);
}

double PressureControlValve::getXv(const State& s) const {
    const VectorView z = z_.get(s);
    return z[XV];
}
double PressureControlValve::getVv(const State& s) const {
    const VectorView z = z_.get(s);
    return z[VV];
}
double PressureControlValve::getPc(const State& s) const {
    const VectorView z = z_.get(s);
    return z[PC];
}
int PressureControlValve::getStop(const State& s) const { return mode_.get(s); }

double PressureControlValve::getUserPressure(const State& s) const {
    if (!pu_) throw std::logic_error("valve " + name_ + ": user pressure port not connected");
    return pu_(s);
}

double PressureControlValve::flow(double xv, double pu) const {
    const double dpt = opt_.dpLaminarPorts;
    if (xv <= p_.xvd) {  // dumping to tank through Ad = w (xvd − xv)            (8)
        const double Ad = p_.w * (p_.xvd - xv);
        return -orificeFlow(kPort_ * Ad, pu - p_.p0, dpt);
    }
    if (xv >= p_.xvf) {  // filling from supply through Af = w (xv − xvf)        (8)
        const double Af = p_.w * (xv - p_.xvf);
        return orificeFlow(kPort_ * Af, p_.ps - pu, dpt);
    }
    return 0;  // overlap dead zone xvd < xv < xvf                              (8)
}

double PressureControlValve::sensingFlow(double pu, double pc) const {
    return orificeFlow(kSense_, pu - pc, dptSense_);  // qoc                     (7)
}

double PressureControlValve::netForce(const State& s, double xv, double vv, double pc, double pu) const {
    const double Fe = p_.kf * std::abs(current_(s));  // (6)
    const double Ad = p_.w * std::max(0.0, p_.xvd - xv);
    const double Af = p_.w * std::max(0.0, xv - p_.xvf);
    const double Fb = 2 * p_.no * p_.cdb * (Ad * (pu - p_.p0) - Af * (p_.ps - pu));  // (6)
    return Fe - p_.kv * xv + p_.fv0 - p_.bv * vv + Fb - p_.Ac * pc;                  // (6)
}

void PressureControlValve::derivative(const State& s, VectorView zdot) const {
    const VectorView z = z_.get(s);
    const double xv = z[XV], vv = z[VV], pc = z[PC];
    const double pu = getUserPressure(s);
    if (getStop(s) == 0) {
        zdot[XV] = vv;                                   // (6)
        zdot[VV] = netForce(s, xv, vv, pc, pu) / p_.mv;  // (6)
    } else {                                             // on a stop: held, the reaction cancels the net force
        zdot[XV] = 0;
        zdot[VV] = 0;
    }
    const double Vc = p_.Vc0 - p_.Ac0 * xv;
    zdot[PC] = (sensingFlow(pu, pc) + p_.Ac0 * zdot[XV]) * oil_.calcBulkModulus(pc) / Vc;  // (7)
}

double PressureControlValve::getFlow(const State& s) const { return flow(getXv(s), getUserPressure(s)); }

double PressureControlValve::getSensingFlow(const State& s) const { return sensingFlow(getUserPressure(s), getPc(s)); }

double PressureControlValve::getDeliveredFlow(const State& s) const {
    const double pu = getUserPressure(s);
    return flow(getXv(s), pu) - sensingFlow(pu, getPc(s));
}

double PressureControlValve::getSupplyFlow(const State& s) const { return getXv(s) >= p_.xvf ? getFlow(s) : 0.0; }

double PressureControlValve::getTankFlow(const State& s) const { return getXv(s) <= p_.xvd ? -getFlow(s) : 0.0; }

double PressureControlValve::getBernoulliForce(const State& s) const {
    const double xv = getXv(s), pu = getUserPressure(s);
    const double Ad = p_.w * std::max(0.0, p_.xvd - xv);
    const double Af = p_.w * std::max(0.0, xv - p_.xvf);
    return 2 * p_.no * p_.cdb * (Ad * (pu - p_.p0) - Af * (p_.ps - pu));  // (6)
}

double PressureControlValve::getElectromagneticForce(const State& s) const {
    return p_.kf * std::abs(getCurrent(s));  // (6)
}

double PressureControlValve::getNetForce(const State& s) const {
    return netForce(s, getXv(s), getVv(s), getPc(s), getUserPressure(s));
}

double PressureControlValve::getStopForce(const State& s) const { return getStop(s) != 0 ? -getNetForce(s) : 0.0; }

double PressureControlValve::getThrottlingPower(const State& s) const { return getMeteringLoss(s) + getSensingLoss(s); }

double PressureControlValve::getXvRate(const State& s) const { return getStop(s) == 0 ? getVv(s) : 0.0; }

double PressureControlValve::getSupplyPower(const State& s) const { return p_.ps * getSupplyFlow(s); }

double PressureControlValve::getTankPower(const State& s) const { return -p_.p0 * getTankFlow(s); }

double PressureControlValve::getSolenoidPower(const State& s) const {
    return getElectromagneticForce(s) * getXvRate(s);
}

double PressureControlValve::getDampingPower(const State& s) const {
    const double v = getXvRate(s);
    return p_.bv * v * v;
}

double PressureControlValve::getMeteringLoss(const State& s) const {
    const double pu = getUserPressure(s);
    return getSupplyFlow(s) * (p_.ps - pu) + getTankFlow(s) * (pu - p_.p0);
}

double PressureControlValve::getSensingLoss(const State& s) const {
    const double pu = getUserPressure(s), pc = getPc(s);
    return sensingFlow(pu, pc) * (pu - pc);
}

double PressureControlValve::getFlowForceLoss(const State& s) const { return -getBernoulliForce(s) * getXvRate(s); }

double PressureControlValve::getAreaMismatchPower(const State& s) const {
    return (p_.Ac0 - p_.Ac) * getPc(s) * getXvRate(s);
}

double PressureControlValve::getCompressibilityPower(const State& s) const {
    return -p_.Ac0 * getXvRate(s) * oil_.calcStoredEnergy(getPc(s));  // V̇c·E(pc), V̇c = −Ac0·ẋv
}

double PressureControlValve::getSpoolKineticEnergy(const State& s) const {
    const double v = getVv(s);
    return 0.5 * p_.mv * v * v;
}

double PressureControlValve::potentialEnergy(double xv, double pc) const {
    return 0.5 * p_.kv * xv * xv - p_.fv0 * xv + (p_.Vc0 - p_.Ac0 * xv) * oil_.calcStoredEnergy(pc);
}

double PressureControlValve::getSpringEnergy(const State& s) const {
    const double xv = getXv(s);
    return 0.5 * p_.kv * xv * xv - p_.fv0 * xv;
}

double PressureControlValve::getSensingFluidEnergy(const State& s) const {
    return (p_.Vc0 - p_.Ac0 * getXv(s)) * oil_.calcStoredEnergy(getPc(s));
}

double PressureControlValve::calcSteadyPressure(double i, bool rising) const {
    const double edge = rising ? p_.xvf : p_.xvd;
    const double p = (p_.kf * std::abs(i) + p_.fv0 - p_.kv * edge) / p_.Ac;
    return std::clamp(p, p_.p0, p_.ps);
}

void PressureControlValve::setState(State& s, double xv, double vv, double pc) const {
    VectorView z = z_.upd(s);
    z[XV] = xv;
    z[VV] = vv;
    z[PC] = pc;
    initializeMode(s);
}

void PressureControlValve::initializeMode(State& s) const {
    mode_.set(s, 0);
    const double xv = getXv(s);
    int side = 0;
    if (xv >= p_.xv_max)
        side = +1;
    else if (xv <= p_.xv_min)
        side = -1;
    if (side == 0) return;
    VectorView z = z_.upd(s);
    z[XV] = side > 0 ? p_.xv_max : p_.xv_min;
    z[VV] = 0;
    plant_.getSystem().realize(s, Stage::Acceleration);
    if (side * getNetForce(s) > 0) mode_.set(s, side);
}

void PressureControlValve::log(double t, int stop, const char* from, const char* to) const {
    plant_.updEventLog().add(t, "contact:" + name_ + (stop > 0 ? ".xv_max" : ".xv_min"), from, to);
}

}  // namespace amt
