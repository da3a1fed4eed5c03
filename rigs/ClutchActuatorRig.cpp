#include "rigs/ClutchActuatorRig.h"

#include "core/SimTKUsing.h"

namespace amt {

void appendClutchActuatorSignals(std::vector<Signal>& sig, const ClutchActuator* a) {
    sig.push_back({"p_cp", "Pa", [a](const State& st) { return a->getPressure(st); }});
    sig.push_back({"x_c1", "m", [a](const State& st) { return a->getPistonPosition(st); }});
    sig.push_back({"x_c2", "m", [a](const State& st) { return a->getPlateLift(st); }});
    sig.push_back({"n_c", "N", [a](const State& st) { return a->getNormalForce(st); }});
    sig.push_back({"T_cM", "N*m", [a](const State& st) { return a->getCapacity(st); }});
}

ClutchActuatorRig::ClutchActuatorRig(const Parameters& p, Table1D pcp) {
    actuator_ = std::make_unique<ClutchActuator>(*plant_, p, [pcp](double t) { return pcp(t); });
    appendClutchActuatorSignals(signals_, actuator_.get());
}

State ClutchActuatorRig::makeInitialState() {
    State s = plant_->finalize();
    s.setTime(0);
    actuator_->settle(s);
    plant_->updAux().applyZWeights(s);
    plant_->getSystem().realize(s, Stage::Acceleration);
    return s;
}

}  // namespace amt
