/** @file
The params structs of the hydraulics and forces elements filled from the whole
parameter set: an element sees only its own struct, the model knows which
sections feed it. (OilParams, ValveParams and PipelineParams are sections of
Parameters themselves.) */
#pragma once

#include "model/Parameters.h"

namespace amt {

/** The actuator chambers' geometry and orifice (section actuator), the oil's
    bulk modulus and the half line capacitance C/2 = lp·Ap/(2 β_p) on both
    lines (MODEL.md §4.2, §4.3). */
ActuatorChambersParams actuatorChambersParams(const Parameters& p);

/// The piston and tappet pressure areas of the actuator (MODEL.md §4.3).
ChamberPressureForcesParams chamberPressureForcesParams(const ActuatorParams& a);

}  // namespace amt
