#include "model/ShaftNetwork.h"
#include "model/SimTKUsing.h"

#include <Eigen/Dense>

#include <algorithm>
#include <limits>
#include <stdexcept>


namespace amt {

/** Stops the integrator at input discontinuities (no-op handler). */
class ShaftNetwork::Breakpoints : public ScheduledEventHandler {
public:
    explicit Breakpoints(const std::vector<double>& times) : times_(times) {}
    Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
        const double t = s.getTime();
        for (double tb : times_)
            if (tb > t || (includeCurrentTime && tb == t)) return tb;
        return Infinity;
    }
    void handleEvent(State&, Real, bool&) const override {}

private:
    const std::vector<double>& times_;
};

ShaftNetwork::ShaftNetwork() : matter_(system_), forces_(system_), aux_(system_) {
    // Energy bookkeeping integrals, see EnergyAccount.
    Vector init(4, 0.0), scale(4, 1.0);
    energyFirst_ = aux_.addZBlock("energy", init, scale,
                                  [this](const State& s, VectorView zdot) { energyDerivative(s, zdot); });
    system_.setUseUniformBackground(true);
}

void ShaftNetwork::requireOpen(const char* what) const {
    if (finalized_)
        throw std::logic_error(std::string("ShaftNetwork: ") + what + " after finalize()");
}

int ShaftNetwork::addInertia(const std::string& name, double J) {
    requireOpen("addInertia");
    if (!(J > 0)) throw std::invalid_argument("ShaftNetwork: inertia '" + name + "' must be > 0");
    if (findInertia(name) >= 0)
        throw std::invalid_argument("ShaftNetwork: duplicate inertia '" + name + "'");
    // Mass and transverse inertia are irrelevant to a Pin about z through the
    // mass centre; they are set to J so the mass matrix stays well scaled.
    const Body::Rigid body(MassProperties(J, Vec3(0), Inertia(J, J, J)));
    bodies_.push_back(MobilizedBody::Pin(matter_.updGround(), Transform(), body, Transform()));
    names_.push_back(name);
    return int(bodies_.size()) - 1;
}

const ShaftSpringDamper& ShaftNetwork::addShaft(const std::string& name, int a, int b,
                                                const ShaftSpringDamperParams& p) {
    requireOpen("addShaft");
    if (!(p.k > 0) || !(p.c >= 0))
        throw std::invalid_argument("ShaftNetwork: shaft '" + name + "' needs k > 0, c >= 0");
    auto* impl = new ShaftSpringDamper(bodies_.at(a), bodies_.at(b), p);
    Force::Custom(forces_, impl);
    shafts_.push_back(impl);
    shaftA_.push_back(a);
    shaftB_.push_back(b);
    return *impl;
}

const ViscousLoss& ShaftNetwork::addViscousLoss(const std::string& name, int body, double b) {
    requireOpen("addViscousLoss");
    if (!(b >= 0)) throw std::invalid_argument("ShaftNetwork: loss '" + name + "' needs b >= 0");
    auto* impl = new ViscousLoss(bodies_.at(body), b);
    Force::Custom(forces_, impl);
    losses_.push_back(impl);
    return *impl;
}

const ExternalTorque& ShaftNetwork::addTorque(const std::string& name, int body,
                                              ExternalTorque::Source torque, double sign) {
    requireOpen("addTorque");
    auto* impl = new ExternalTorque(bodies_.at(body), std::move(torque), sign);
    Force::Custom(forces_, impl);
    torques_.push_back(impl);
    return *impl;
}

const FrictionClutch& ShaftNetwork::addClutch(const std::string& name, int a, int b,
                                              ClutchFriction::Capacity capacity,
                                              const FrictionClutchSpec& spec) {
    requireOpen("addClutch");
    if (!(spec.peak >= 1) || !(spec.lockMargin >= 0 && spec.lockMargin < 1))
        throw std::invalid_argument("ShaftNetwork: clutch '" + name +
                                    "' needs peak >= 1 and 0 <= lockMargin < 1");
    clutches_.push_back(std::make_unique<FrictionClutch>(name, system_, forces_, aux_, bodies_.at(a),
                                                         bodies_.at(b), std::move(capacity), spec,
                                                         &log_));
    clutches_.back()->setImpulseLossSlot(getImpulseLossSlot());
    return *clutches_.back();
}

const GearPair& ShaftNetwork::addGearPair(const std::string& name, int a, int b,
                                          std::vector<double> ratios) {
    requireOpen("addGearPair");
    gears_.push_back(
        std::make_unique<GearPair>(name, system_, aux_, bodies_.at(a), bodies_.at(b), std::move(ratios)));
    gears_.back()->setImpulseLossSlot(getImpulseLossSlot());
    return *gears_.back();
}

void ShaftNetwork::addBreakpoints(const std::vector<double>& times) {
    requireOpen("addBreakpoints");
    for (double t : times)
        if (std::isfinite(t)) breakpoints_.push_back(t);
    std::sort(breakpoints_.begin(), breakpoints_.end());
    breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()), breakpoints_.end());
}

int ShaftNetwork::findInertia(const std::string& name) const {
    for (std::size_t i = 0; i < names_.size(); ++i)
        if (names_[i] == name) return int(i);
    return -1;
}

State ShaftNetwork::finalize() {
    requireOpen("finalize");
    if (!breakpoints_.empty()) system_.addEventHandler(new Breakpoints(breakpoints_));
    finalized_ = true;
    State s = system_.realizeTopology();
    system_.realizeModel(s);
    return s;
}

void ShaftNetwork::setSpeed(State& s, int body, double omega) const {
    bodies_.at(body).setOneU(s, 0, omega);
}

double ShaftNetwork::getSpeed(const State& s, int body) const {
    return bodies_.at(body).getOneU(s, 0);
}

double ShaftNetwork::getAcceleration(const State& s, int body) const {
    return bodies_.at(body).getOneUDot(s, 0);
}

void ShaftNetwork::settleShafts(State& s) const {
    const int ns = int(shafts_.size()), nb = int(bodies_.size());
    if (ns == 0) return;
    auto residual = [&](const State& st) {
        system_.realize(st, Stage::Acceleration);
        Eigen::VectorXd r(ns);
        for (int i = 0; i < ns; ++i)
            r[i] = getAcceleration(st, shaftA_[i]) - getAcceleration(st, shaftB_[i]);
        return r;
    };
    // Twists enter linearly, so two Newton passes reach rounding level.
    for (int pass = 0; pass < 2; ++pass) {
        const Eigen::VectorXd r0 = residual(s);
        Eigen::MatrixXd J(ns, nb);
        for (int j = 0; j < nb; ++j) {
            State t = s;
            const double h = 1e-4;
            bodies_[j].setOneQ(t, 0, bodies_[j].getOneQ(s, 0) + h);
            J.col(j) = (residual(t) - r0) / h;
        }
        // Minimum-norm step: one angle per connected component is free.
        const Eigen::VectorXd dq = J.completeOrthogonalDecomposition().solve(-r0);
        for (int j = 0; j < nb; ++j) bodies_[j].setOneQ(s, 0, bodies_[j].getOneQ(s, 0) + dq[j]);
    }
    system_.realize(s, Stage::Acceleration);
}

void ShaftNetwork::initializeClutches(State& s) const {
    for (const auto& c : clutches_) c->initializeMode(s);
}

void ShaftNetwork::energyDerivative(const State& s, VectorView zdot) const {
    double win = 0, damp = 0, clutch = 0;
    for (const auto* t : torques_) win += t->getPower(s);
    for (const auto* sh : shafts_) damp += sh->getDissipatedPower(s);
    for (const auto* l : losses_) damp += l->getDissipatedPower(s);
    for (const auto& c : clutches_) clutch += c->getSlipPower(s);
    zdot[0] = win;
    zdot[1] = damp;
    zdot[2] = clutch;
    zdot[3] = 0;
}

EnergyAccount ShaftNetwork::getEnergy(const State& s) const {
    system_.realize(s, Stage::Velocity);
    EnergyAccount e;
    e.kinetic = system_.calcKineticEnergy(s);
    for (const auto* sh : shafts_) e.elastic += sh->calcPotentialEnergy(s);
    const VectorView z = aux_.getZBlock(s, energyFirst_, 4);
    e.inputWork = z[0];
    e.dampingLoss = z[1];
    e.clutchLoss = z[2];
    e.impulseLoss = z[3];
    return e;
}

} // namespace amt
