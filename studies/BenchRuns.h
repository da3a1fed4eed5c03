/** @file
BenchRuns: the two valve-bench experiments of the paper (on ValveBench):
the steady-state current–pressure characteristic (Fig. 6) by a slow current
sweep, and the pressure response to a current profile with the actuator held
at a stop (Fig. 7); with the figures of merit the examples print and the
tests check. */
#pragma once

#include "core/Simulation.h"
#include "rigs/ValveBench.h"

#include <string>
#include <vector>

namespace amt {

/** Slow staircase current sweep 0 → iMax → 0: the current steps by `step`
every `hold` seconds and pu is sampled at the end of each hold, i.e. settled.
(A continuous ramp lags: with the paper's large sensing chamber Vc0 and the
flow-force stiffness the pressure loop's time constant is ≈ 14 ms, so a
0.5 A/s ramp reads 24 kPa low on the rising and high on the falling branch.) */
struct CharacteristicOptions {
    double iMax = 2.0;    ///< [A]
    double step = 5e-3;   ///< current increment [A]
    double hold = 0.05;   ///< hold time of each level [s] (≈ 3.6 loop time constants)
    double fitLow = 0.8;  ///< linear fit range of the branches [A]
    double fitHigh = 1.8;
    double accuracy = 1e-6;
    ValveBenchOptions bench;
};

/** The measured characteristic and its figures (all from the simulation). */
struct CharacteristicResult {
    std::vector<double> i, pu;   ///< rising then falling settled samples [A], [Pa]
    std::size_t nRising = 0;     ///< samples of the rising branch (the rest are falling)
    double deadZoneCurrent = 0;  ///< rising-branch fit intercept at pu = 0 [A]
    double onsetCurrent = 0;     ///< first rising current with pu > 5 kPa [A]
    double maxBelowOnset = 0;    ///< max |pu| on the rising branch below onsetCurrent − 0.01 A [Pa]
    double slopeRising = 0;      ///< dpu/di of the rising fit [Pa/A]
    double slopeFalling = 0;     ///< dpu/di of the falling fit [Pa/A]
    double pAt1 = 0, pAt15 = 0;  ///< rising pu at 1.0 A and 1.5 A [Pa] (interpolated)
    double hysteresis = 0;       ///< mean falling − rising pu over the fit range [Pa]
    int stopEvents = 0;          ///< spool stop events during the sweep
    RunStats stats;
    /** Interpolated pu on one branch at current i [Pa]. */
    double branchPressure(bool rising, double i) const;
};

CharacteristicResult runValveCharacteristic(const Parameters& p, const CharacteristicOptions& o = {});

/** Current profile shaped like the paper's Fig. 7: 0 until tOn, a ramp of
rampTime to iHigh, hold until tOff, a ramp of rampTime down to 0, run to tEnd. */
struct PressureResponseOptions {
    double iHigh = 1.5;       ///< [A]
    double tOn = 0.05;        ///< [s]
    double tOff = 0.35;       ///< [s]
    double rampTime = 0.005;  ///< [s]
    double tEnd = 0.6;        ///< [s]
    double sampleDt = 1e-4;   ///< trace sampling [s]
    double accuracy = 1e-6;
    ValveBenchOptions bench;
    /** i(t) of this profile [A]. */
    double current(double t) const;
};

/** One trace sample (MODEL.md §9 names: time,i_1,x_v1,p_c1,p_u1,q_1,p_1 and,
with the real actuator, p_1i,x_p). */
struct ResponseSample {
    double t, i, xv, pc, pu, q, pk;
    double pki = 0;  ///< inner chamber pressure p_ki [Pa] (real actuator only)
    double xp = 0;   ///< piston position x_p [m] (real actuator only)
};

struct PressureResponseResult {
    std::vector<ResponseSample> trace;
    double steadyFig6 = 0;    ///< Fig. 6 rising steady pressure at iHigh [Pa]
    double settled = 0;       ///< mean chamber pressure over the last 20 % of the hold [Pa]
    double riseTime = 0;      ///< 10–90 % of `settled`, chamber pressure p_k, from the first 10 % crossing [s]
    double riseTimeUser = 0;  ///< same for the user-port pressure p_u [s]
    double overshoot = 0;     ///< (max p_k during the hold − settled)/settled [-]
    double ripple = 0;        ///< peak-to-peak p_k over the last 20 % of the hold [Pa]
    double fallTime = 0;      ///< 90–10 % of p_k after the step down [s]
    double minPressure = 0;   ///< lowest of p_u, p_c, p_k over the run [Pa]
    int stopEvents = 0;
    std::vector<LoggedEvent> events;
    RunStats stats;
    /** True for the real actuator (studies/ActuatorPressureResponse.h): the
    samples carry p_ki and x_p. */
    bool withActuator = false;
    /** CSV `time,i_1,x_v1,p_c1,p_u1,q_1,p_1` (names for circuit k), plus
    `,p_1i,x_p` when withActuator. */
    std::string toCsv(int circuit = 1) const;
};

/** The blocked-chamber bench variant of Fig. 7 (ValveBench). */
PressureResponseResult runPressureResponse(const Parameters& p, const PressureResponseOptions& o = {});

/** Fills the figures of merit of `r` (settled, ripple, overshoot, rise and
fall times, from r.trace) for the profile `o`; needs r.steadyFig6 set
beforehand only for reporting. Shared by the bench and the real actuator. */
void evaluatePressureResponse(PressureResponseResult& r, const PressureResponseOptions& o);

}  // namespace amt
