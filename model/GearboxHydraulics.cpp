#include "model/GearboxHydraulics.h"

#include "core/SimTKUsing.h"
#include "model/ElementParams.h"

#include <algorithm>
#include <cmath>

namespace amt {

GearboxHydraulics::GearboxHydraulics(Plant& plant, const Parameters& p, Current i1, Current i2,
                                     const GearboxHydraulicsSpec& spec)
    : plant_(plant), params_(p), oil_(p.oil, spec.oil) {
    currents_ = {{i1, i2}};
    std::array<Current, 2> currents{{std::move(i1), std::move(i2)}};
    for (int k = 0; k < 2; ++k) {
        const std::string n = std::to_string(k + 1);
        valves_[k] = std::make_unique<PressureControlValve>("valve" + n, plant, p.valve, oil_, currents[k], spec.valve);
        lines_[k] = std::make_unique<Pipeline>("line" + n, plant, p.pipeline, oil_, spec.pipeline);
    }
    // Chambers: the line's own half capacitance C/2 lumped in (V′k = Vk + β·C/2).
    ActuatorChambersParams cp = actuatorChambersParams(p);
    for (int k = 0; k < 2; ++k) cp.halfLineCapacitance[k] = lines_[k]->getHalfCapacitance();
    actuator_ = std::make_unique<GearActuator>(plant, p.actuator, cp, makeChamberOil(oil_), spec.actuator);
    const GearActuator* act = actuator_.get();
    for (int k = 0; k < 2; ++k) {
        const PressureControlValve* v = valves_[k].get();
        const Pipeline* l = lines_[k].get();
        const auto chamber = k == 0 ? ActuatorChambers::P1 : ActuatorChambers::P2;
        valves_[k]->setUserPressure([l](const State& s) { return l->getPu(s); });
        lines_[k]->setUpstreamFlow([v](const State& s) { return v->getDeliveredFlow(s); });
        lines_[k]->setDownstreamPressure([act, chamber](const State& s) { return act->getPressure(s, chamber); });
        // The line is in the plant: its account holds the pk·q port (not booked as input).
        actuator_->updChambers().setInflow(
            k + 1, [l](const State& s) { return l->getQ(s); }, false);
    }
}

void GearboxHydraulics::initialize(State& s, double xp, double x1, double x2, double p) const {
    plant_.updAux().applyZWeights(s);
    for (int k = 0; k < 2; ++k) {
        const PressureControlValve& v = *valves_[k];
        v.setState(s, params_.valve.fv0 / params_.valve.kv, 0.0, p);
        lines_[k]->setState(s, p, 0.0);
    }
    actuator_->initialize(s, xp, x1, x2, {{p, p, p, p}});
}

double GearboxHydraulics::steadyPressure(int k, const State& s) const {
    return valves_.at(k - 1)->calcSteadyPressure(currentAt(k, s), true);
}

void GearboxHydraulics::initializeAtCurrents(State& s, double xp, double x1, double x2) const {
    plant_.updAux().applyZWeights(s);
    const ValveParams& vp = params_.valve;
    std::array<double, 2> p{};
    for (int k = 0; k < 2; ++k) {
        const double i = currentAt(k + 1, s);
        p[k] = valves_[k]->calcSteadyPressure(i, true);
        // Spool force balance in the dead zone (paper eq. 6, Fb = 0, pc = pu):
        // kf|i| + fv0 − kv·xv − Ac·p = 0.
        const double xv = std::clamp((vp.kf * std::abs(i) + vp.fv0 - vp.Ac * p[k]) / vp.kv, vp.xv_min, vp.xv_max);
        valves_[k]->setState(s, xv, 0.0, p[k]);
        lines_[k]->setState(s, p[k], 0.0);
    }
    actuator_->initialize(s, xp, x1, x2, {{p[0], p[1], p[0], p[1]}});
}

}  // namespace amt
