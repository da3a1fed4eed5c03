#include "rigs/ClutchDyno.h"

#include "core/SimTKUsing.h"
#include "model/Effects.h"
#include "rigs/ClutchActuatorRig.h"

namespace amt {

ClutchDyno::ClutchDyno(const Parameters& p, Table1D pcp, double omegaIn) : omegaIn_(omegaIn) {
    actuator_ = std::make_unique<ClutchActuator>(*plant_, p, [pcp](double t) { return pcp(t); });
    net_ = std::make_unique<ShaftNetwork>(*plant_);
    const int in = net_->addInertia("dyno_in", kDynoInputInertia),
              out = net_->addInertia("dyno_out", kDynoOutputInertia);
    in_ = in;
    out_ = out;
    const double slope = p.effects.clutch_mu_slip_slope;
    const ShaftNetwork* n = net_.get();
    const ClutchActuator* a = actuator_.get();
    clutch_ = &net_->addClutch("clutch", in, out, [a, n, in, out, slope](const State& st) {
        return a->getCapacity(st) *
               muSlipFactor(slope, n->getSpeed(st, in) - n->getSpeed(st, out));  // TcM(nc), MODEL.md §2–3
    });
    const FrictionClutch* c = clutch_;
    signals_ = {{"omega_e", "rad/s", [n, in](const State& st) { return n->getSpeed(st, in); }},
                {"omega_c2", "rad/s", [n, out](const State& st) { return n->getSpeed(st, out); }}};
    appendClutchActuatorSignals(signals_, a);
    signals_.push_back({"T_c", "N*m", [c](const State& st) { return c->getTorque(st); }});
}

State ClutchDyno::makeInitialState() {
    State s = plant_->finalize();
    s.setTime(0);
    net_->setSpeed(s, in_, omegaIn_);
    net_->setSpeed(s, out_, 0.0);
    actuator_->settle(s);
    plant_->updAux().applyZWeights(s);
    net_->initializeClutches(s);
    plant_->getSystem().realize(s, Stage::Acceleration);
    return s;
}

std::string ClutchDyno::describeMode(const State& s) const { return "clutch " + clutch_->getStateName(s); }

}  // namespace amt
