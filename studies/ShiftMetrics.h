/** @file
ShiftMetrics: the figures of merit of one gear shift, computed from what a run
produces (studies/ScenarioRun.h: trace, events, summary) — the columns of
`amtsim sweep`'s cases.csv.

Instants used by the definitions (all from events.csv unless stated):
- t_req, the shift request: the first instant at which an imposed input other
  than the road load (T_e, T_cM, n_c, p_cp, i_1, i_2, rank) leaves its value
  at t = 0, or the first gear-schedule entry, whichever is earlier
  (shiftRequestTime() reads it exactly from the scenario's tables);
- t_out, gear out: the first `gearbox` event to `Neutral`;
- t_in, gear in: the first `gearbox` event after t_out to `Engaged<k>`;
- t_syn, synchronisation start: the last `gearbox` event to `Synchro<k>`
  between t_out and t_in (only with the Fig. 5 automaton);
- t_end, end of the shift: t_in if the clutch is locked then (its last event
  before t_in went to `locked`, or it never changed), else the first `clutch`
  event to `locked` after t_in.

A metric whose instants do not all occur within the run is NaN (an empty
field in cases.csv). */
#pragma once

#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/ScenarioRun.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace amt {

/** Options of computeShiftMetrics. */
struct ShiftMetricsOptions {
    /// Shift request instant t_req [s]; NaN: detect it from the trace's input
    /// columns (the last sample before the first one that differs from row 0).
    double requestTime = std::numeric_limits<double>::quiet_NaN();
    /// Torque counts as interrupted below this fraction of T_gw(t_req) [-].
    double interruptionFraction = 0.1;
    /** The shift's window [s]: only gearbox and contact events and trace
    samples in [windowStart, windowEnd) count (clutch events before it still
    give the clutch's state at its start). Default: the whole run. A window
    narrower than the run takes the clutch energy from the trace (trapezoid of
    |T_c (ω_c1 − ω_c2)| at the trace's samples) instead of the summary's
    integral, and so resolves it only at the trace's output_dt. */
    double windowStart = -std::numeric_limits<double>::infinity();
    double windowEnd = std::numeric_limits<double>::infinity();
};

/** The metrics of one run; units in the member comments. */
struct ShiftMetrics {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    /// t_end − t_req [s]: request to the new gear driving through a locked clutch.
    double shiftTime = nan;
    /** Time [s] within [t_req, t_end] (to the end of the run, or of its window, if t_end is NaN)
    during which the output-shaft torque T_gw is below interruptionFraction ×
    T_gw(t_req); T_gw linear between samples, crossings interpolated. NaN if
    T_gw(t_req) <= 0 (no driving torque to interrupt). */
    double torqueInterruptionTime = nan;
    /** max_k |a_{k+1} − a_k| / (t_{k+1} − t_k) over the whole trace, with the
    vehicle's angular acceleration referred to the secondary shaft
    a = ω̇w = (T_gw − T_w)/Jw (paper eq. 1) [rad/s³]. An impulsive dog-clutch
    engagement (drivetrain-level scenarios) is a Dirac in a, not counted. */
    double peakJerk = nan;
    /** RMS of the same jerk over [t_req, t_end] (to the end of the run or window if t_end
    is NaN) [rad/s³]: the shift's comfort on the whole, where peakJerk is its
    worst instant. NaN without t_req. */
    double rmsJerk = nan;
    /** Lurch at the lock that ends the shift (t_end from a clutch event): the
    jump |ω̇c2(t_end⁺) − ω̇c2(t_end⁻)| of the clutch output shaft's acceleration
    [rad/s²], each side a one-sample difference of the trace next to the
    lock's sample interval. A lock at zero slip acceleration (the no-lurch
    engagement) has none. NaN if the shift ends without a clutch lock. */
    double lurch = nan;
    /// t_in − t_syn [s]: synchroniser slipping until the new gear's speeds match.
    double synchroTime = nan;
    /// Energy dissipated by the slipping clutch, ∫|Tc·(ωc1 − ωc2)| dt [J] (summary energy.clutch_slip_loss_J).
    double clutchEnergy = nan;
    /** Number of contact impacts: the `contact:*` events that carry an approach
    speed (bounces and closures at speed; a contact closing at rest is none). */
    int impacts = 0;
    /// Largest approach speed −ġ⁻ over those impacts [m/s]; NaN if none.
    double peakImpactSpeed = nan;
    /** Largest impact impulse [N·s] (rigid contacts; a compliant stop's force
    is finite and has none): J = 2ΔE/(v(1 − e)) from the kinetic energy ΔE
    the impact removes (forces/UnilateralContact). NaN if none. */
    double peakImpactImpulse = nan;
    /// Largest approach speed per contact (stop) [m/s], by contact name (the event's subsystem without `contact:`).
    std::vector<std::pair<std::string, double>> peakImpactSpeedByContact;
    std::string engaged;  ///< the state entered at t_in (`Engaged<k>`); empty without t_in
    int targetGear = -1;  ///< the request's target gear, 0..6 (computeEachShiftMetrics); -1: not known
    /// The target engaged through a locked clutch (for neutral: gear out); false if the target is not known.
    bool completed() const;
    /// Instants used above [s] (NaN if absent).
    double requestTime = nan, gearOutTime = nan, gearInTime = nan, synchroStartTime = nan, endTime = nan;
};

/** Name, unit and meaning of one metric column. */
struct ShiftMetricInfo {
    std::string name;  ///< cases.csv column
    std::string unit;  ///< SI unit
    std::string doc;   ///< one line
    double (*get)(const ShiftMetrics&);
};

/** The metric columns of cases.csv, in order. */
const std::vector<ShiftMetricInfo>& shiftMetricColumns();

/** t_req from the scenario: with a controller whose `shifts:` change the gear
(gearRequests), its first such request — the tables are then the driver's
demand, whose changes are not a shift (a drive cycle lifts the throttle before
the request); otherwise the earliest breakpoint x[i] with y[i+1] != y[i] among
T_e, T_cM, n_c, p_cp, i_1, i_2, rank, the first gear-schedule time and the
first controller request (a launch's request keeps its gear: the driver's
demand starts it); NaN if nothing changes. */
double shiftRequestTime(const Scenario& sc);

/** A request that changes the target gear: a controller's shift request to a
gear other than the one engaged or requested before it (the scenario's initial
gear to begin with), or a gear-schedule entry that changes the gear. */
struct GearRequest {
    double t = 0;  ///< [s]
    int gear = 0;  ///< target gear, 0..6
};

/** The gear-changing requests of a scenario, in time order (see GearRequest). */
std::vector<GearRequest> gearRequests(const Scenario& sc);

/** Metrics of a finished run. `p` supplies Jw (the parameters the run used).
@throws std::invalid_argument if the trace lacks time, T_gw or T_w */
ShiftMetrics computeShiftMetrics(const ScenarioRunResult& r, const Parameters& p, const ShiftMetricsOptions& o = {});

/** One ShiftMetrics per gear-changing request (gearRequests(sc)), each in its
window [t_req(k), t_req(k+1)) (the last to the end of the run): the shifts of a
drive cycle. Empty if the scenario has fewer than two such requests (its one
shift is computeShiftMetrics's). */
std::vector<ShiftMetrics> computeEachShiftMetrics(const ScenarioRunResult& r, const Parameters& p, const Scenario& sc);

/** summary.json's "shifts" list (computeEachShiftMetrics): per shift
shiftMetricsJson's block with its `target_gear` and whether it `completed`
(ShiftMetrics::completed, within its window). */
nlohmann::json eachShiftMetricsJson(const std::vector<ShiftMetrics>& shifts);

/** The metrics as summary.json's "shift_metrics" block: every column of
shiftMetricColumns() (NaN as null), the instants and
"peak_impact_speed_by_contact". */
nlohmann::json shiftMetricsJson(const ShiftMetrics& m);

}  // namespace amt
