#include "rigs/GearActuatorRig.h"

#include "core/SimTKUsing.h"
#include "rigs/ValveBench.h"

namespace amt {

std::array<double, 3> gearStopPosition(const ActuatorParams& a, int gear) {
    if (gear == 0) return {{0.0, 0.0, 0.0}};
    if (gear % 2) return {{a.x1_min, a.x1_min, 0.0}};
    return {{a.x2_max, 0.0, a.x2_max}};
}

void appendActuatorSignals(std::vector<Signal>& sig, const GearActuator* act) {
    for (ActuatorChambers::Chamber c :
         {ActuatorChambers::P1, ActuatorChambers::P2, ActuatorChambers::P1i, ActuatorChambers::P2i})
        sig.push_back({ActuatorChambers::name(c), "Pa", [act, c](const State& st) { return act->getPressure(st, c); }});
    sig.push_back({"x_p", "m", [act](const State& st) { return act->getPistonPosition(st); }});
    sig.push_back({"x_1", "m", [act](const State& st) { return act->getTappet1Position(st); }});
    sig.push_back({"x_2", "m", [act](const State& st) { return act->getTappet2Position(st); }});
    sig.push_back({"v_p", "m/s", [act](const State& st) { return act->getPistonSpeed(st); }});
}

GearActuatorRig::GearActuatorRig(const Parameters& p, Table1D i1, Table1D i2, int gear)
    : actuatorParams_(p.actuator), gear_(gear) {
    hydraulics_ = std::make_unique<GearboxHydraulics>(
        *plant_, p, [i1](double t) { return i1(t); }, [i2](double t) { return i2(t); }, GearboxHydraulicsSpec::from(p));
    for (int k : {1, 2}) appendCircuitSignals(signals_, k, &hydraulics_->valve(k), &hydraulics_->pipeline(k));
    appendActuatorSignals(signals_, &hydraulics_->actuator());
}

State GearActuatorRig::makeInitialState() {
    State s = plant_->finalize();
    s.setTime(0);
    const std::array<double, 3> x = gearStopPosition(actuatorParams_, gear_);
    hydraulics_->initializeAtCurrents(s, x[0], x[1], x[2]);
    return s;
}

std::string GearActuatorRig::describeMode(const State& s) const { return hydraulics_->actuator().describeContacts(s); }

}  // namespace amt
