/** @file
ValveBench: the paper's Fig. 7 test rig for one gearbox circuit k — pressure
control servovalve → pipeline → outer chamber k with the actuator held at a
stop, so the chamber is a fixed volume (MODEL.md §4.1–4.3). Used by the
examples valve_characteristic and pressure_response, by the tests and, one per
circuit with a current, as the rig `model: valve_bench` (rigs/RigRegistry.h);
part B replaces the fixed volume by the real chambers. */
#pragma once

#include "core/Plant.h"
#include "core/Signal.h"
#include "hydraulics/Oil.h"
#include "hydraulics/Pipeline.h"
#include "hydraulics/PressureControlValve.h"
#include "model/Parameters.h"
#include "rigs/Rig.h"

#include <memory>
#include <vector>

namespace amt {

/** Options of the bench. */
struct ValveBenchOptions {
    int circuit = 1;             ///< k ∈ {1, 2}: names (valve1, line1, chamber1) and Vk0 (actuator.V10 / V20)
    double leakConductance = 0;  ///< laminar leak chamber → tank [m³/(s·Pa)], ≥ 0 (0 = blocked chamber)
    OilModelOptions oil;
    PressureControlValveOptions valve;
    PipelineOptions pipeline;
};

/** Blocked outer chamber of volume Vk0 plus the line's other half
capacitance (MODEL.md §4.3, V′ = Vk0 + β·C/2 in the liquid range):

    (Vk0·κ(pk) + C/2(pk))·ṗk = q − g_leak·(pk − p0)

i.e. ṗk = β/V′·q for the liquid and no leak. The valve's user port reads the
line's inlet pressure; the line is fed with the valve's delivered flow qu − qoc.

Energy: the bench's boundary is the valve's supply/tank ports and solenoid
(PressureControlValve) and the leak's tank port (−p0·q_leak, "tank_work");
the chamber stores Vk0·E(pk) + ∫₀^pk p′·C/2(p′) dp′ ("bench_chamber_fluid",
exact for its law above) and the leak dissipates q_leak·(pk − p0)
("bench_leak_loss").

Signals (MODEL.md §9 names, k the circuit): i_k x_vk p_ck p_uk q_k of the
valve and line, p_k of the chamber. */
class ValveBench : public Rig {
public:
    ValveBench(const Parameters& p, PressureControlValve::Current current, const ValveBenchOptions& o = {});

    const OilModel& getOil() const { return oil_; }
    PressureControlValve& getValve() { return *valve_; }
    const PressureControlValve& getValve() const { return *valve_; }
    Pipeline& getPipeline() { return *line_; }
    const Pipeline& getPipeline() const { return *line_; }
    const ValveBenchOptions& getOptions() const { return opt_; }

    /** Finalizes the plant, applies the Z error weights, sets the valve's
    stop mode; the default state is at rest at p0 with no current. */
    SimTK::State makeInitialState() override;

    double getChamberPressure(const SimTK::State& s) const;  ///< pk [Pa]
    double getLeakFlow(const SimTK::State& s) const;         ///< g_leak·(pk − p0) [m³/s]
    double getChamberVolume() const { return V_; }           ///< Vk0 [m³]
    /** Vk0·κ(p) + C/2(p) [m³/Pa] (= V′/β in the liquid range). */
    double getChamberCapacitance(double p) const;
    /** Oil volume stored by compression in line + chamber relative to p = 0
    [m³]: both line halves and the chamber (the sensing chamber excluded). */
    double getStoredVolume(const SimTK::State& s) const;
    /** Compression energy of the chamber and the line's lumped half [J]. */
    double getChamberEnergy(const SimTK::State& s) const;
    void setChamberPressure(SimTK::State& s, double pk) const;

private:
    void derivative(const SimTK::State& s, SimTK::VectorView zdot) const;

    Parameters params_;
    ValveBenchOptions opt_;
    OilModel oil_;
    std::unique_ptr<PressureControlValve> valve_;
    std::unique_ptr<Pipeline> line_;
    double V_ = 0;
    ZBlock z_;  ///< [pk]
};

/** Signals of circuit k's valve and line (MODEL.md §9 names: i_k x_vk p_ck p_uk q_k), appended to `sig`. */
void appendCircuitSignals(std::vector<Signal>& sig, int k, const PressureControlValve* v, const Pipeline* l);

}  // namespace amt
