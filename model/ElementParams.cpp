#include "model/ElementParams.h"

namespace amt {

// Member by member from the element's own lists, so none is left out.
#define AMT_COPY_FIELD(type, sym, ...) out.sym = a.sym;

ActuatorChambersParams actuatorChambersParams(const Parameters& p) {
    const ActuatorParams& a = p.actuator;
    ActuatorChambersParams out;
    AMT_CHAMBER_GEOMETRY_PARAMS(AMT_COPY_FIELD)
    AMT_CHAMBER_ORIFICE_PARAMS(AMT_COPY_FIELD)
    out.beta = p.oil.beta;
    const double half = p.pipelineCapacitance() / 2.0;  // C/2, MODEL.md §4.2
    out.halfLineCapacitance = {{half, half}};
    out.At = a.At, out.Ap = a.Ap, out.Ati = a.Ati;  // the walls' pressure areas, for the coupling check
    return out;
}

ChamberPressureForcesParams chamberPressureForcesParams(const ActuatorParams& a) {
    ChamberPressureForcesParams out;
    AMT_CHAMBER_FORCE_AREA_PARAMS(AMT_COPY_FIELD)
    return out;
}

#undef AMT_COPY_FIELD

}  // namespace amt
