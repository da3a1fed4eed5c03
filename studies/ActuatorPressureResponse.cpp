#include "studies/ActuatorPressureResponse.h"

#include "core/SimTKUsing.h"
#include "model/GearboxHydraulics.h"

#include <algorithm>
#include <limits>

namespace amt {

PressureResponseResult runActuatorPressureResponse(const Parameters& p, const PressureResponseOptions& o) {
    const PressureResponseOptions opt = o;
    Plant plant(1.0);
    GearboxHydraulics h(
        plant, p, [opt](double t) { return opt.current(t); }, [](double) { return 0.0; },
        GearboxHydraulicsSpec::from(p));
    plant.addBreakpoints({o.tOn, o.tOn + o.rampTime, o.tOff, o.tOff + o.rampTime});
    // A small fork preload keeps piston_tappet2 and tappet2_external closed
    // under a definite force from t = 0 (see the header).
    const double preload = kActuatorStopPreload;
    h.actuator().setForkForce([preload](const State&) { return preload; });
    State s = plant.finalize();
    h.initialize(s, p.actuator.x2_max, -kActuatorStopTappetGap, p.actuator.x2_max, p.valve.p0);
    SolverOptions so;
    so.accuracy = o.accuracy;
    so.outputDt = o.sampleDt;
    so.maxStep = 1e-3;
    Simulation sim(plant.getSystem(), so);
    const GearActuator& act = h.actuator();
    sim.setModeDescriber([&act](const State& st) { return act.describeContacts(st); });
    PressureResponseResult r;
    r.withActuator = true;
    const PressureControlValve& v = h.valve(1);
    const Pipeline& line = h.pipeline(1);
    r.minPressure = std::numeric_limits<double>::infinity();
    r.stats = sim.run(s, o.tEnd, [&](const State& st) {
        ResponseSample x{st.getTime(),
                         v.getCurrent(st),
                         v.getXv(st),
                         v.getPc(st),
                         line.getPu(st),
                         line.getQ(st),
                         act.getPressure(st, ActuatorChambers::P1)};
        x.pki = act.getPressure(st, ActuatorChambers::P1i);
        x.xp = act.getPistonPosition(st);
        r.trace.push_back(x);
        r.minPressure = std::min({r.minPressure, x.pu, x.pc, x.pk, x.pki, line.getModalPressure(st)});
    });
    r.stopEvents = v.getNumStopEvents();
    r.events = plant.getEventLog().getEvents();
    r.steadyFig6 = v.calcSteadyPressure(o.iHigh, true);
    evaluatePressureResponse(r, o);
    return r;
}

}  // namespace amt
