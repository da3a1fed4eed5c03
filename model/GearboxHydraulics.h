/** @file
GearboxHydraulics: the whole gearbox actuation circuit (MODEL.md §4) —
for k = 1, 2: pressure-control servovalve k (current i_k(t)) → pipeline k →
outer chamber k of the GearActuator. */
#pragma once

#include "hydraulics/Oil.h"
#include "hydraulics/Pipeline.h"
#include "hydraulics/PressureControlValve.h"
#include "model/GearActuator.h"

#include <array>
#include <memory>

namespace amt {

/** Options of the circuit. */
struct GearboxHydraulicsSpec {
    GearActuatorSpec actuator;  ///< contact laws, initial chamber pressures
    PressureControlValveOptions valve;
    PipelineOptions pipeline;
    OilModelOptions oil;
    /** From the parameter file's actuator section (its stop law) and the
    gearbox effects of the `effects` section. */
    static GearboxHydraulicsSpec from(const Parameters& p) {
        GearboxHydraulicsSpec s;
        s.actuator = GearActuatorSpec::from(p.actuator);
        s.actuator.sealFriction = p.effects.seal_friction_force;  // `seal_friction` effect
        s.oil.airFraction = p.effects.oil_air_fraction;           // `oil_air` effect
        return s;
    }
};

/** Wiring (causality of paper eq. 9):
    valve k:    user-port pressure ← line k's inlet pressure pu,k
    line k:     upstream flow ← valve k's delivered flow (qu − qoc),
                downstream pressure ← chamber pressure p_k
    chamber k:  inflow ← line k's flow q_k; V′_k = V_k + β·C/2 with C/2 the
                line's getHalfCapacitance()
All in one Plant; the oil is one OilModel (its closed-form log-density is the
chambers' ChamberOil).

Energy: the circuit's boundary is the valves' supply and tank ports and
solenoids; the valve → line and line → chamber port powers are internal
(booked by neither side), so the plant's account sees supply work in, and
the stores and losses of spools, lines, chambers and the bodies the oil
drives (PressureControlValve, Pipeline, ActuatorChambers). */
class GearboxHydraulics : private NonCopyable {
public:
    using Current = PressureControlValve::Current;

    GearboxHydraulics(Plant& plant, const Parameters& p, Current i1, Current i2, const GearboxHydraulicsSpec& spec);

    PressureControlValve& valve(int k) { return *valves_.at(k - 1); }
    const PressureControlValve& valve(int k) const { return *valves_.at(k - 1); }
    const Pipeline& pipeline(int k) const { return *lines_.at(k - 1); }
    GearActuator& actuator() { return *actuator_; }
    const GearActuator& actuator() const { return *actuator_; }
    const OilModel& oil() const { return oil_; }

    /** After Plant::finalize: valves at rest (no current), lines and chambers
    at uniform pressure `p` [Pa] (default 0), bodies at (xp, x1, x2), contact
    and valve-stop modes chosen. Applies the Z weights. */
    void initialize(SimTK::State& s, double xp, double x1, double x2, double p = 0) const;
    /** As initialize, but each circuit k at the steady state of its current
    i_k at the state's time (paper Fig. 6, rising branch): p_k =
    calcSteadyPressure(i_k) in the sensing chamber, the line and chambers k
    and ki; spool at rest where kf·|i| + fv0 − kv·xv = Ac·p_k (the filling
    edge when p_k > 0), within its stroke. */
    void initializeAtCurrents(SimTK::State& s, double xp, double x1, double x2) const;
    /** Steady pressure p_k [Pa] of circuit k = 1, 2 at the current of state s. */
    double steadyPressure(int k, const SimTK::State& s) const;

private:
    double currentAt(int k, const SimTK::State& s) const { return currents_.at(k - 1)(s); }

    Plant& plant_;
    const Parameters params_;
    std::array<Current, 2> currents_;
    OilModel oil_;
    std::array<std::unique_ptr<PressureControlValve>, 2> valves_;
    std::array<std::unique_ptr<Pipeline>, 2> lines_;
    std::unique_ptr<GearActuator> actuator_;
};

}  // namespace amt
