/** @file
Modelica's Modelica.Mechanics.Rotational.Examples.CoupledClutches benchmark
built on ShaftNetwork, and the reader/comparison of the cross-tool reference
spot values (tests/data/coupled_clutches, see its SOURCE.md).

Model (Modelica Standard Library, example and Components.Clutch):
    torque 10·sin(2π·5·t) → J1 –clutch1– J2 –clutch2– J3 –clutch3– J4
    J1..J4 = 1 kg·m², J1.w(0) = 10 rad/s, J2..J4.w(0) = 0, phi(0) = 0
    clutchN: fn = fn_max·f_normalized (fn_max = 20 N), mu = 0.5 (constant
    mu_pos = [0, 0.5]), cgeo = 1, peak = 1.1
    f_normalized: clutch1 sin(2π·0.2·t + π/2), clutch2 step 0→1 at 0.4 s,
    clutch3 step 0→1 at 0.9 s; stop time 1.5 s.
Mapping onto FrictionClutch (PartialFriction semantics):
    slipping torque  cgeo·fn·mu·sign(w_rel)          → TcM = cgeo·mu·fn_max·f_n
    free (fn <= 0)   torque 0                         → TcM clipped at 0 ("open")
    stuck → sliding  |sa| > tau0_max = peak·mu0·cgeo·fn → breakaway at peak·TcM
    sliding → stuck  w_rel = 0 and |sa| <= tau0_max    → lock at |T̂| <= peak·TcM
Modelica's w_small = 1e10 (default) means a sliding clutch always enters the
stuck mode at w_rel = 0 and leaves it only by the torque test, which is the
FrictionClutch logic. The steps of clutch2/3 are discrete inputs switched by a
scheduled event, so no integrator step ever sees the jump. */
#pragma once

#include "core/EventLog.h"
#include "core/Simulation.h"
#include "model/ShaftNetwork.h"

#include <array>
#include <string>
#include <vector>

namespace amt {

/** Parameters of the benchmark (defaults: the MSL example). */
struct CoupledClutchesParams {
    std::array<double, 4> J{{1, 1, 1, 1}};    ///< inertias [kg·m²]
    std::array<double, 4> w0{{10, 0, 0, 0}};  ///< initial speeds [rad/s]
    double torqueAmplitude = 10;              ///< sin1.amplitude [N·m]
    double torqueFrequency = 5;               ///< sin1.f [Hz]
    double fnMax = 20;                        ///< clutchN.fn_max [N]
    double mu = 0.5;                          ///< constant friction coefficient
    double cgeo = 1;                          ///< geometry constant
    double peak = 1.1;                        ///< breakaway factor
    double lockMargin = 1e-3;                 ///< FrictionClutchSpec::lockMargin
    double f1 = 0.2;                          ///< sin2.f [Hz] (clutch1 normal force)
    double phase1 = 1.570796326794897;        ///< sin2.phase [rad]
    double T2 = 0.4;                          ///< step1.startTime [s] (clutch2)
    double T3 = 0.9;                          ///< step2.startTime [s] (clutch3)
    double tEnd = 1.5;                        ///< stop time [s]
};

/** Trace and bookkeeping of one run. */
struct CoupledClutchesResult {
    std::vector<double> t, w1, w2, w3, w4;  ///< every SolverOptions::outputDt
    std::vector<std::array<int, 3>> modes;  ///< ClutchMode of clutch1..3 per sample
    std::vector<LoggedEvent> events;        ///< the network's event log
    std::array<int, 3> locks{{0, 0, 0}};    ///< lock events per clutch (from samples)
    std::array<int, 3> unlocks{{0, 0, 0}};  ///< breakaways per clutch (from samples)
    EnergyAccount energy0, energy1;         ///< at t0 and tEnd
    RunStats stats;
    /** inputWork − Δ(kinetic + elastic) − dissipated at tEnd [J]. */
    double energyResidual() const {
        return energy1.inputWork - (energy1.stored() - energy0.stored()) - energy1.dissipated();
    }
    /** Speed of inertia k (0..3) interpolated linearly at time tq. */
    double speedAt(int k, double tq) const;
    const std::vector<double>& speeds(int k) const;
};

/** Builds and runs the benchmark from t = 0 to p.tEnd. */
CoupledClutchesResult runCoupledClutches(const SolverOptions& options, const CoupledClutchesParams& p = {});

/** One row of spot_values.csv: tool, time [s], J1..J4 speeds [rad/s]. */
struct SpotRow {
    std::string tool;
    double time = 0;
    std::array<double, 4> w{{0, 0, 0, 0}};
};

/** Reads spot_values.csv (header tool,time,J1_w,J2_w,J3_w,J4_w in any
order). Throws std::runtime_error on a missing file, column or bad number. */
std::vector<SpotRow> readSpotValues(const std::string& path);

/** Largest deviation of a run from one tool's spot values. */
struct SpotDeviation {
    std::string tool;
    int rows = 0;
    std::array<double, 4> maxAbs{{0, 0, 0, 0}};  ///< max |simulated − reference| per speed
    std::array<double, 4> atTime{{0, 0, 0, 0}};  ///< spot time of that maximum
    double overall() const;
};

/** Compares the run with every tool in `rows` at each row's own time, in the
order the tools first appear. */
std::vector<SpotDeviation> compareSpotValues(const CoupledClutchesResult& r, const std::vector<SpotRow>& rows);

/** Writes the trace as CSV `time,J1_w,J2_w,J3_w,J4_w` to `path` atomically
(path.tmp, then rename). Throws std::runtime_error on failure. */
void writeCoupledClutchesCsv(const CoupledClutchesResult& r, const std::string& path);

}  // namespace amt
