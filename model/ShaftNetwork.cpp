#include "model/ShaftNetwork.h"
#include "core/SimTKUsing.h"

#include <Eigen/Dense>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace amt {

ShaftNetwork::ShaftNetwork() : ownPlant_(std::make_unique<Plant>()), plant_(*ownPlant_) {}

ShaftNetwork::ShaftNetwork(Plant& plant) : plant_(plant) {}

int ShaftNetwork::addInertia(const std::string& name, double J) {
    plant_.requireOpen("addInertia");
    if (!(J > 0)) throw std::invalid_argument("ShaftNetwork: inertia '" + name + "' must be > 0");
    if (findInertia(name) >= 0) throw std::invalid_argument("ShaftNetwork: duplicate inertia '" + name + "'");
    // Mass and transverse inertia are irrelevant to a Pin about z through the
    // mass centre; they are set to J so the mass matrix stays well scaled.
    const Body::Rigid body(MassProperties(J, Vec3(0), Inertia(J, J, J)));
    bodies_.push_back(MobilizedBody::Pin(plant_.updMatter().updGround(), Transform(), body, Transform()));
    names_.push_back(name);
    return int(bodies_.size()) - 1;
}

const ShaftSpringDamper& ShaftNetwork::addShaft(const std::string& name, int a, int b,
                                                const ShaftSpringDamperParams& p) {
    plant_.requireOpen("addShaft");
    if (!(p.k > 0) || !(p.c >= 0) || !(p.lash >= 0))
        throw std::invalid_argument("ShaftNetwork: shaft '" + name + "' needs k > 0, c >= 0, lash >= 0");
    auto* impl = new ShaftSpringDamper(bodies_.at(a), bodies_.at(b), p);
    Force::Custom(plant_.updForces(), impl);
    plant_.addPower(
        EnergyChannel::Damping, [impl](const State& s) { return impl->getDissipatedPower(s); }, "shaft_damping_loss");
    shafts_.push_back(impl);
    shaftA_.push_back(a);
    shaftB_.push_back(b);
    return *impl;
}

const ViscousLoss& ShaftNetwork::addViscousLoss(const std::string& name, int body, double b) {
    plant_.requireOpen("addViscousLoss");
    if (!(b >= 0)) throw std::invalid_argument("ShaftNetwork: loss '" + name + "' needs b >= 0");
    auto* impl = new ViscousLoss(bodies_.at(body), b);
    Force::Custom(plant_.updForces(), impl);
    plant_.addPower(
        EnergyChannel::Damping, [impl](const State& s) { return impl->getDissipatedPower(s); }, "bearing_damping_loss");
    return *impl;
}

const ExternalTorque& ShaftNetwork::addTorque(const std::string& name, int body, ExternalTorque::Source torque,
                                              double sign) {
    plant_.requireOpen("addTorque");
    auto* impl = new ExternalTorque(bodies_.at(body), std::move(torque), sign);
    Force::Custom(plant_.updForces(), impl);
    plant_.addPower(
        EnergyChannel::Input, [impl](const State& s) { return impl->getPower(s); }, name + "_work");
    return *impl;
}

const FrictionClutch& ShaftNetwork::addClutch(const std::string& name, int a, int b, ClutchFriction::Capacity capacity,
                                              const FrictionClutchSpec& spec) {
    plant_.requireOpen("addClutch");
    if (!(spec.peak >= 1) || !(spec.lockMargin >= 0 && spec.lockMargin < 1))
        throw std::invalid_argument("ShaftNetwork: clutch '" + name + "' needs peak >= 1 and 0 <= lockMargin < 1");
    clutches_.push_back(std::make_unique<FrictionClutch>(name, plant_.updSystem(), plant_.updForces(), plant_.updAux(),
                                                         bodies_.at(a), bodies_.at(b), std::move(capacity), spec,
                                                         &plant_.updEventLog()));
    FrictionClutch* c = clutches_.back().get();
    c->setImpulseLossSlot(plant_.getImpulseLossSlot());
    plant_.addPower(EnergyChannel::ClutchSlip, [c](const State& s) { return c->getSlipPower(s); });
    return *clutches_.back();
}

const GearPair& ShaftNetwork::addGearPair(const std::string& name, int a, int b, std::vector<double> ratios) {
    plant_.requireOpen("addGearPair");
    gears_.push_back(std::make_unique<GearPair>(name, plant_.updSystem(), plant_.updAux(), bodies_.at(a), bodies_.at(b),
                                                std::move(ratios)));
    gears_.back()->setImpulseLossSlot(plant_.getImpulseLossSlot());
    return *gears_.back();
}

int ShaftNetwork::findInertia(const std::string& name) const {
    for (std::size_t i = 0; i < names_.size(); ++i)
        if (names_[i] == name) return int(i);
    return -1;
}

void ShaftNetwork::setSpeed(State& s, int body, double omega) const { bodies_.at(body).setOneU(s, 0, omega); }

double ShaftNetwork::getSpeed(const State& s, int body) const { return bodies_.at(body).getOneU(s, 0); }

double ShaftNetwork::getAcceleration(const State& s, int body) const { return bodies_.at(body).getOneUDot(s, 0); }

void ShaftNetwork::settleShafts(State& s) const {
    const int ns = int(shafts_.size()), nb = int(bodies_.size());
    if (ns == 0) return;
    auto residual = [&](const State& st) {
        plant_.getSystem().realize(st, Stage::Acceleration);
        Eigen::VectorXd r(ns);
        for (int i = 0; i < ns; ++i) r[i] = getAcceleration(st, shaftA_[i]) - getAcceleration(st, shaftB_[i]);
        return r;
    };
    // Twists enter linearly, so two Newton passes reach rounding level. With
    // free play the Jacobian is taken on the linearised shafts (a chord: the
    // dead zone has no slope), which converges in a few more passes.
    const bool play =
        std::any_of(shafts_.begin(), shafts_.end(), [](const ShaftSpringDamper* f) { return f->getParams().lash > 0; });
    auto linearise = [&](bool on) {
        for (const ShaftSpringDamper* f : shafts_) f->setLinearised(on);
    };
    for (int pass = 0; pass < (play ? 30 : 2); ++pass) {
        const Eigen::VectorXd r0 = residual(s);
        if (play && pass >= 2 && r0.lpNorm<Eigen::Infinity>() < 1e-9) break;  // rad/s²; rounding is ~1e-12
        Eigen::VectorXd rLin = r0;
        if (play) {  // the forces change law: the cached ones of s are stale
            linearise(true);
            s.invalidateAllCacheAtOrAbove(Stage::Dynamics);
            rLin = residual(s);
        }
        Eigen::MatrixXd J(ns, nb);
        for (int j = 0; j < nb; ++j) {
            State t = s;
            const double h = 1e-4;
            bodies_[j].setOneQ(t, 0, bodies_[j].getOneQ(s, 0) + h);
            J.col(j) = (residual(t) - rLin) / h;
        }
        if (play) {
            linearise(false);
            s.invalidateAllCacheAtOrAbove(Stage::Dynamics);
        }
        // Minimum-norm step: one angle per connected component is free.
        const Eigen::VectorXd dq = J.completeOrthogonalDecomposition().solve(-r0);
        for (int j = 0; j < nb; ++j) bodies_[j].setOneQ(s, 0, bodies_[j].getOneQ(s, 0) + dq[j]);
    }
    plant_.getSystem().realize(s, Stage::Acceleration);
}

void ShaftNetwork::initializeClutches(State& s) const {
    for (const auto& c : clutches_) c->initializeMode(s);
}

}  // namespace amt
