#include "hydraulics/Pipeline.h"

#include "core/SimTKUsing.h"

#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
enum { PU = 0, Q = 1 };
constexpr double kEightOverPi2 = 8.0 / (M_PI * M_PI);
}  // namespace

Pipeline::Pipeline(std::string name, Plant& plant, const PipelineParams& p, const OilModel& oil,
                   const PipelineOptions& opt)
    : name_(std::move(name)), plant_(plant), p_(p), oil_(oil), opt_(opt) {
    plant_.requireOpen("Pipeline");
    if (!(p_.lp > 0 && p_.Ap > 0 && p_.rp > 0 && p_.beta_p > 0 && p_.alpha_pf > 0))
        throw std::invalid_argument("pipeline " + name_ + ": lp, Ap, rp, beta_p, alpha_pf must be > 0");
    if (!(p_.beta_p <= oil_.getBulkModulus()))
        throw std::invalid_argument(
            "pipeline " + name_ +
            ": hose modulus beta_p must not exceed the oil's beta (1/beta_p = 1/beta + 1/beta_wall)");
    const double rho = oil_.getDensity(), nu = oil_.getViscosity();
    c_ = std::sqrt(p_.beta_p / rho);                      // (10)
    C_ = p_.lp * p_.Ap / p_.beta_p;                       // (10)
    L_ = rho * p_.lp / p_.Ap;                             // (10)
    R_ = 8 * rho * nu * p_.lp / (p_.Ap * p_.rp * p_.rp);  // (10)
    Z0_ = rho * c_ / p_.Ap;                               // (10)
    Dn_ = nu * p_.lp / (c_ * p_.rp * p_.rp);              // (10)
    Lm_ = kEightOverPi2 * L_;                             // (9), MODEL.md §4.2
    Rm_ = p_.alpha_pf * kEightOverPi2 * R_;               // (9), MODEL.md §4.2
    dR_ = opt_.staticCorrection ? R_ - Rm_ : 0.0;
    halfVolume_ = 0.5 * p_.lp * p_.Ap;

    Vector init(2, 0.0), scale(2);
    scale[PU] = 1e6;
    scale[Q] = 1e-5;
    z_ =
        plant_.updAux().addZBlock(name_, init, scale, [this](const State& s, VectorView zdot) { derivative(s, zdot); });
    plant_.addFluidEnergy([this](const State& s) { return getCapacitiveEnergy(s); }, "line_capacitive");
    plant_.addStoredEnergy(
        EnergyStore::Kinetic, [this](const State& s) { return getInductiveEnergy(s); }, "line_inductive");
    plant_.addPower(
        EnergyChannel::Hydraulic, [this](const State& s) { return getDissipatedPower(s); }, "line_loss");
}

void Pipeline::setUpstreamFlow(Flow qu) {
    plant_.requireOpen("Pipeline::setUpstreamFlow");
    qu_ = std::move(qu);
}

void Pipeline::setDownstreamPressure(Pressure pk) {
    plant_.requireOpen("Pipeline::setDownstreamPressure");
    pk_ = std::move(pk);
}

double Pipeline::getModalPressure(const State& s) const {
    const VectorView z = z_.get(s);
    return z[PU];
}
double Pipeline::getQ(const State& s) const {
    const VectorView z = z_.get(s);
    return z[Q];
}
double Pipeline::getPu(const State& s) const { return getModalPressure(s); }

double Pipeline::getUpstreamFlow(const State& s) const {
    if (!qu_) throw std::logic_error("pipeline " + name_ + ": upstream flow port not connected");
    return qu_(s);
}

double Pipeline::getDownstreamPressure(const State& s) const {
    if (!pk_) throw std::logic_error("pipeline " + name_ + ": downstream pressure port not connected");
    return pk_(s);
}

void Pipeline::setState(State& s, double pu, double q) const {
    VectorView z = z_.upd(s);
    z[PU] = pu;
    z[Q] = q;
}

double Pipeline::getModeFrequency() const { return std::sqrt(2.0 / (C_ * Lm_)); }

double Pipeline::getHalfCapacitance(double p) const {
    // 1/βp = 1/β + 1/β_wall: the wall part stays, the oil part follows κ_oil(p).
    return halfVolume_ * (1.0 / p_.beta_p - 1.0 / oil_.getBulkModulus() + oil_.calcCompliance(p));
}

double Pipeline::calcHalfStoredVolume(double p) const {
    return halfVolume_ * (p / p_.beta_p - p / oil_.getBulkModulus() + oil_.calcStoredVolume(p));
}

double Pipeline::calcHalfStoredEnergy(double p) const {
    const double wall = 0.5 * p * p * (1.0 / p_.beta_p - 1.0 / oil_.getBulkModulus());
    return halfVolume_ * (wall + oil_.calcStoredEnergy(p));
}

double Pipeline::getDissipatedPower(const State& s) const {
    // input pu·qu − pk·q minus d/dt(½Lm q² + stored) = (Rm + ΔR) q²
    const double q = getQ(s);
    return (Rm_ + dR_) * q * q;
}

double Pipeline::getInletPower(const State& s) const { return getPu(s) * getUpstreamFlow(s); }

double Pipeline::getOutletPower(const State& s) const { return getDownstreamPressure(s) * getQ(s); }

double Pipeline::getInductiveEnergy(const State& s) const {
    const double q = getQ(s);
    return 0.5 * Lm_ * q * q;
}

void Pipeline::derivative(const State& s, VectorView zdot) const {
    const VectorView z = z_.get(s);
    const double pu = z[PU], q = z[Q];
    zdot[PU] = (getUpstreamFlow(s) - q) / getHalfCapacitance(pu);       // (9): (C/2) ṗu = qu − q
    zdot[Q] = (pu - getDownstreamPressure(s) - (Rm_ + dR_) * q) / Lm_;  // (9): Lm q̇ = pu − pk − Rm q − ΔR q
}

}  // namespace amt
