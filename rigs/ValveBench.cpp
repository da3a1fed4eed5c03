#include "rigs/ValveBench.h"

#include "core/SimTKUsing.h"

#include <stdexcept>
#include <string>

namespace amt {

ValveBench::ValveBench(const Parameters& p, PressureControlValve::Current current, const ValveBenchOptions& o)
    : params_(p), opt_(o), oil_(p.oil, o.oil) {
    if (opt_.circuit != 1 && opt_.circuit != 2) throw std::invalid_argument("ValveBench: circuit must be 1 or 2");
    if (!(opt_.leakConductance >= 0)) throw std::invalid_argument("ValveBench: leak conductance must be >= 0");
    const std::string k = std::to_string(opt_.circuit);
    V_ = opt_.circuit == 1 ? p.actuator.V10 : p.actuator.V20;
    valve_ =
        std::make_unique<PressureControlValve>("valve" + k, *plant_, p.valve, oil_, std::move(current), opt_.valve);
    line_ = std::make_unique<Pipeline>("line" + k, *plant_, p.pipeline, oil_, opt_.pipeline);
    Vector init(1, p.valve.p0), scale(1, 1e6);
    z_ = plant_->updAux().addZBlock("chamber" + k, init, scale,
                                    [this](const State& s, VectorView zdot) { derivative(s, zdot); });
    const PressureControlValve* v = valve_.get();
    const Pipeline* l = line_.get();
    valve_->setUserPressure([l](const State& s) { return l->getPu(s); });
    line_->setUpstreamFlow([v](const State& s) { return v->getDeliveredFlow(s); });
    line_->setDownstreamPressure([this](const State& s) { return getChamberPressure(s); });
    Plant& P = *plant_;
    P.addFluidEnergy([this](const State& s) { return getChamberEnergy(s); }, "bench_chamber_fluid");
    P.addPower(
        EnergyChannel::Hydraulic,
        [this](const State& s) { return getLeakFlow(s) * (getChamberPressure(s) - params_.valve.p0); },
        "bench_leak_loss");
    P.addPower(
        EnergyChannel::Input, [this](const State& s) { return -params_.valve.p0 * getLeakFlow(s); }, "tank_work");
    appendCircuitSignals(signals_, opt_.circuit, v, l);
    signals_.push_back({"p_" + k, "Pa", [this](const State& s) { return getChamberPressure(s); }});
}

State ValveBench::makeInitialState() {
    State s = plant_->finalize();
    plant_->updAux().applyZWeights(s);
    valve_->initializeMode(s);
    return s;
}

double ValveBench::getChamberPressure(const State& s) const {
    const VectorView z = z_.get(s);
    return z[0];
}

void ValveBench::setChamberPressure(State& s, double pk) const { z_.upd(s)[0] = pk; }

double ValveBench::getLeakFlow(const State& s) const {
    return opt_.leakConductance * (getChamberPressure(s) - params_.valve.p0);
}

double ValveBench::getChamberCapacitance(double p) const {
    return V_ * oil_.calcCompliance(p) + line_->getHalfCapacitance(p);
}

double ValveBench::getStoredVolume(const State& s) const {
    const double pk = getChamberPressure(s);
    return line_->getStoredVolume(s) + V_ * oil_.calcStoredVolume(pk) + line_->calcHalfStoredVolume(pk);
}

double ValveBench::getChamberEnergy(const State& s) const {
    const double pk = getChamberPressure(s);
    return V_ * oil_.calcStoredEnergy(pk) + line_->calcHalfStoredEnergy(pk);
}

void appendCircuitSignals(std::vector<Signal>& sig, int k, const PressureControlValve* v, const Pipeline* l) {
    const std::string n = std::to_string(k);
    sig.push_back({"i_" + n, "A", [v](const State& s) { return v->getCurrent(s); }});
    sig.push_back({"x_v" + n, "m", [v](const State& s) { return v->getXv(s); }});
    sig.push_back({"p_c" + n, "Pa", [v](const State& s) { return v->getPc(s); }});
    sig.push_back({"p_u" + n, "Pa", [l](const State& s) { return l->getPu(s); }});
    sig.push_back({"q_" + n, "m^3/s", [l](const State& s) { return l->getQ(s); }});
}

void ValveBench::derivative(const State& s, VectorView zdot) const {
    // MODEL.md §4.3 with the actuator at a stop: ṗk = β/V′·(q − leak)
    const double pk = getChamberPressure(s);
    zdot[0] = (line_->getQ(s) - getLeakFlow(s)) / getChamberCapacitance(pk);
}

}  // namespace amt
