/** @file
ClutchActuatorRig: the clutch actuator alone on a bench (`model:
clutch_actuator`, rigs/RigRegistry.h; MODEL.md §3, model/ClutchActuator)
driven by the pressure pcp(t). */
#pragma once

#include "core/Table.h"
#include "model/ClutchActuator.h"
#include "model/Parameters.h"
#include "rigs/Rig.h"

#include <memory>
#include <vector>

namespace amt {

/** Signals: p_cp x_c1 x_c2 n_c T_cM. Initial state: settled statically at
pcp(0). A failure names no mode ("?"). */
class ClutchActuatorRig : public Rig {
public:
    /** @param pcp the actuator pressure versus time [Pa] */
    ClutchActuatorRig(const Parameters& p, Table1D pcp);

    const ClutchActuator& getActuator() const { return *actuator_; }
    SimTK::State makeInitialState() override;

private:
    std::unique_ptr<ClutchActuator> actuator_;
};

/** The clutch actuator's signals p_cp x_c1 x_c2 n_c T_cM (MODEL.md §9 names), appended to `sig`. */
void appendClutchActuatorSignals(std::vector<Signal>& sig, const ClutchActuator* a);

}  // namespace amt
