#include "rigs/ActuatorMechanicsRig.h"

#include "core/SimTKUsing.h"
#include "model/ElementParams.h"
#include "model/GearboxHydraulics.h"
#include "rigs/GearActuatorRig.h"

#include <array>

namespace amt {

ActuatorMechanicsRig::ActuatorMechanicsRig(const Parameters& p, Table1D p1, Table1D p2, int gear)
    : actuatorParams_(p.actuator), supply1_(std::move(p1)), supply2_(std::move(p2)), gear_(gear) {
    const GearboxHydraulicsSpec spec = GearboxHydraulicsSpec::from(p);
    actuator_ = std::make_unique<GearActuator>(*plant_, p.actuator, actuatorChambersParams(p),
                                               makeChamberOil(OilModel(p.oil, spec.oil)), spec.actuator);
    const ActuatorChambers* ch = &actuator_->getChambers();
    for (int k : {1, 2}) {
        const auto c = k == 1 ? ActuatorChambers::P1 : ActuatorChambers::P2;
        const Table1D set = k == 1 ? supply1_ : supply2_;
        actuator_->setInflow(k, [ch, c, k, set](const State& st) {
            const double pk = ch->getPressure(st, c);
            const double compliance = ch->getEffectiveVolume(st, c) * ch->getOil().invBulkModulus(pk);  // V′/β [m³/Pa]
            return ch->getOrificeFlow(st, k) + ch->getVolumeRate(st, c) +
                   compliance * (set(st.getTime()) - pk) / kMechanicsSupplyLag;
        });
    }
    appendActuatorSignals(signals_, actuator_.get());
}

State ActuatorMechanicsRig::makeInitialState() {
    State s = plant_->finalize();
    s.setTime(0);
    plant_->updAux().applyZWeights(s);
    const std::array<double, 3> x = gearStopPosition(actuatorParams_, gear_);
    const double p1 = supply1_(0.0), p2 = supply2_(0.0);
    actuator_->initialize(s, x[0], x[1], x[2], {{p1, p2, p1, p2}});
    return s;
}

std::string ActuatorMechanicsRig::describeMode(const State& s) const { return actuator_->describeContacts(s); }

}  // namespace amt
