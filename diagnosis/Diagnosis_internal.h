/** @file
The diagnosis's own helpers (diagnosis/Diagnosis.h runs it): the gap and
shrink arithmetic, the tolerance band, the screening's line prediction, the
tolerance null, the verdict's tests and the event checks. Internal to the
diagnosis layer: included by its sources and by the tests, not by apps/. */
#pragma once

#include "diagnosis/Diagnosis.h"
#include "model/Effects.h"

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace amt {

/** Shrink of the gap beyond the noise-and-tolerance floor of 1 [-]:
1 − √(after² − 1)/√(before² − 1) (gaps in σ_tot units; 0 if before ≤ 1). */
double excessShrinkOf(double before, double after);

/** σ_tol per stacked row (output k, sample i at k·n + i) [SI]: the cell's
RMS `cellSigma[k][phase]`, or with `window` > 0 the larger of it and the RMS
of the draws' deviations `drawDev` (each stacked like the rows; a wrong-sized
one, a failed draw, is skipped) over the samples within `window` of i in the
same phase (DiagnosisOptions::toleranceWindow). Samples outside every phase
(phaseOf −1) get 0. */
std::vector<double> localToleranceBand(const std::vector<std::vector<double>>& cellSigma,
                                       const std::vector<int>& phaseOf, const std::vector<Eigen::VectorXd>& drawDev,
                                       int window);

/** The screening's prediction along the residuals z(t) = a + t·d [σ_tot]:
the t of least ½|z|² and that cost, never above the end run's own ½|a + d|².
The typical size predicts along the line from nominal (a = z(nominal)) through
its run, t free (the classic linearised screen); a larger size only
`between` the previous size's run (a) and its own (a + d), t in [0, 1]: the
line from nominal through a far run crosses states no run has seen, and for
an effect far from linear in its size (a play, a delay that re-times a
shift) it can promise a cost no size reaches. */
struct LinePrediction {
    double t = 0;     ///< [-] along d
    double cost = 0;  ///< predicted ½|z|²
};
LinePrediction predictAlong(const Eigen::VectorXd& a, const Eigen::VectorXd& d, bool between);

/** What a fitted candidate's change wins on units that have no effect but
their parameter tolerance: the tolerance null of its held-out gain.

A unit's tolerance is as persistent as an effect: a candidate whose change
resembles what a draw of the nominal parameters does (a few-newton seal
friction slowing a piston whose damping or area is off by 3 %) is fitted on
training and keeps its gain on held-out records of the same unit, so
held-out validation alone does not tell it from a cause. Each tolerance
draw s (its deviation from nominal, σ_tot units, D_s) stands for such a
unit: the fitted change, scaled to fit the draw's training rows best
(β_s = −δ_tr·D_tr,s / |δ_tr|², linearised), wins
g_s = |D_h,s|² − |D_h,s + β_s δ_h|² on its held-out rows. δ_tr, δ_h: the
fit's change of the training and held-out residuals (corrected − nominal);
`holdChange` and `holdDraws` empty: judged on the training rows, where g_s =
(δ_tr·D_tr,s)²/|δ_tr|². Draws of the wrong size (a failed replay) are
skipped. */
struct ToleranceNullGain {
    double mean = 0;  ///< mean g_s [Σz², σ_tot units]
    double sd = 0;    ///< their sample standard deviation
    int draws = 0;    ///< draws used
};
ToleranceNullGain toleranceNullGain(const Eigen::VectorXd& trainChange, const Eigen::VectorXd& holdChange,
                                    const std::vector<Eigen::VectorXd>& trainDraws,
                                    const std::vector<Eigen::VectorXd>& holdDraws);

/** A fitted size's spread over the unit's tolerance (issue 36): a unit drawn
within tolerance moves the fit's residuals by the draw's deviation d_s, and
the fitted values by G·d_s (linearised: G = leastSquaresSensitivity(J, ·),
J the fit's Jacobian). Per fitted value, the RMS of that shift over the
draws [its unit]; draws of the wrong size (a failed replay) are skipped;
empty when none is left. */
std::vector<double> toleranceStdError(const Eigen::MatrixXd& jacobian, const std::vector<Eigen::VectorXd>& draws);

/** The smallest size of an effect these files can see: the magnitude m
(times the typical effect, valueAtMagnitude) at which its signature — the
RMS change it makes to the training residuals [σ_tot] — reaches `threshold`.
s(m) is taken piecewise linear through (0, 0) and the `screened` (m, s)
pairs (ascending m), and beyond the last one along the last segment up to
`mMax` (the catalogue range's end). NaN when s does not reach the threshold
by mMax. The diagnosis uses threshold √(noneGap² − 1): an effect that size,
alone on a vehicle within its tolerance, lifts the gap to noneGap. */
double detectableMagnitude(const std::vector<std::pair<double, double>>& screened, double threshold, double mMax);

/** What the verdict weighs for one hypothesis, fitted or given (gaps: RMS in
σ_tot units; calibrated: σ_cal, against the nuisance-only null). */
struct NamingEvidence {
    double trainingGapBefore = 0, trainingGapAfter = 0;
    double holdoutGapBefore = 0, holdoutGapAfter = 0;
    bool bicPass = false;            ///< training: Δχ²/s² > k·ln n
    bool holdoutPass = true;         ///< calibrated: held-out likelihood test against the null
    bool beyondTolerance = false;    ///< the size lies beyond the catalogue's toleranceBand
    bool judgedAgainstNull = false;  ///< calibrated: the noneGap test on the nominal gap does not apply
    /// The same gaps without each set's strongest cell (leaveOneCellOut); NaN: not checked.
    double trainingRestBefore = NAN, trainingRestAfter = NAN;
    double holdoutRestBefore = NAN, holdoutRestAfter = NAN;
    /// The evidence beside the global gaps (docs/diagnosis.md "Evidence"): whether
    /// the training gap is beyond noneGap (default: assumed, the global tests
    /// alone), whether the held-out events or strongest cells are beyond noise
    /// and tolerance, and the best excess shrink a hypothesis makes of a set's
    /// significant events or cells (NaN: neither is significant in that set).
    bool trainingGlobalSignificant = true;
    bool holdoutAltSignificant = false;
    double trainingAltShrink = NAN, holdoutAltShrink = NAN;
    /// The held-out set, with the hypothesis, still beyond noise and tolerance (any of the three tests).
    bool holdoutAfterSignificant = false;
};

/** The gap without the cell that carries most of a hypothesis's reduction.
A cell is one file's signal × phase; `cellOf[r]` names row r's (−1: no
phase, never left out). */
struct LeftOutCell {
    int cell = -1;         ///< the cell of largest Σ(before² − after²) (−1: no cell reduces)
    double reduction = 0;  ///< its share of the whole Σ(before² − after²) [-]
    double gapBefore = 0;  ///< RMS of the other rows, before [σ_tot]
    double gapAfter = 0;   ///< and after
};
LeftOutCell leaveOneCellOut(const Eigen::VectorXd& before, const Eigen::VectorXd& after,
                            const std::vector<int>& cellOf);

/** The verdict's tests for naming an effect: a held-out nominal gap above
`noneGap`, BIC on training, the excess shrink of the training gap *and* of
the held-out gap at least `minShrink` each, also with each set's strongest
cell left out (where checked), and a size beyond the tolerance band. The
training test keeps an effect that barely moves the files it was fitted on
from taking the credit for a held-out gap of another origin (a vehicle whose
timing is off: a 8 ms sensor delay removing 2 % of the training gap and 73 %
of the held-out one). The left-out cell keeps an effect from being named for
one cell it happens to fit (a seal-friction vehicle's clutch travel after
the lock of one downshift, 19 σ_tot, which a 5.9 ms sensor delay shifts into
place): an effect's signature is more than one file's signal × phase.
Where the held-out global gap is within noneGap but its events or strongest
cells are not (holdoutAltSignificant), those carry the held-out test instead:
their excess shrinks by `minShrink`, the global gaps do not grow by more than
kNoHarmGap, and the training test is passed on the global gap (half its
excess removed, as above) or on the training's own significant events or cells. */
bool passesVerdictTests(const NamingEvidence& e, const DiagnosisOptions& o);

/** The verdict's training test on the global gap: the fit removes `minShrink`
of the training excess, also with the strongest training cell left out (where checked). */
bool explainsItsTrainingGap(const NamingEvidence& e, const DiagnosisOptions& o);

/** How far a hypothesis may raise a set's global gap [σ_tot] where that gap
is within noneGap and the evidence lies in its events or strongest cells. */
constexpr double kNoHarmGap = 0.05;

/** A fitted candidate as the verdict weighs it against the one it names. */
struct VerdictStanding {
    double holdoutShrink = 0;  ///< of the held-out gap [-]
    bool passes = false;       ///< passesVerdictTests
};

/** The candidates (indices into `c`) these files cannot tell apart from the
named one `c[best]`: every other that passes the verdict's tests too and
whose held-out shrink is less than `margin` below best's (the margin under
which the verdict's confidence is low). Under the nuisance calibration a
1 % entrained-air vehicle gives valve dead time 0.366 and the air 0.363: the
verdict names the dead time and says it cannot rule out the air. */
std::vector<std::size_t> notToldApart(const std::vector<VerdictStanding>& c, std::size_t best, double margin);

/** Names of the primary parameters `ps` whose fitted `values` lie at an edge
of the catalogue's range (within 1e-3 of its width, the bound test of
studies/LeastSquares), an edge that is not the off value: the data ask for more
than the effect plausibly gives — another effect may stand in for the cause
(4 % entrained air fitted as a 30 ms valve dead time) — and a standard error
from the local curvature means little at an active bound. A verdict on such
a fit has low confidence. */
std::vector<std::string> paramsAtRangeEdge(const std::vector<const EffectParam*>& ps,
                                           const std::vector<double>& values);

/** Satterthwaite's κχ²_ν for Q = |z|² of z = Σ_s-spread + noise: the rows'
covariance C = D·Dᵀ/S (the S columns of D: tolerance draws' deviations, in
σ_tot units, about nominal) + diag(eta) (sensor noise variance, σ_tot units);
κ = tr C²/tr C, ν = (tr C)²/tr C² give Q's mean tr C and variance 2 tr C².
One mode of the draws (rank-1 D, no noise): ν = 1; white noise alone: ν = rows. */
struct Satterthwaite {
    double nu = 0, kappa = 0;  ///< [-]; 0: no spread at all
    /// Degrees of freedom of the estimate of tr C (Welch–Satterthwaite: the
    /// draws' part estimated from S draws, the noise part exact); ∞ without draws.
    double meanDof = INFINITY;
};
Satterthwaite satterthwaite(const Eigen::MatrixXd& D, const Eigen::VectorXd& eta);

/** P(Q ≥ q) on the null κχ²_ν of `s`, the scale itself estimated with
s.meanDof degrees of freedom: Q/(κν) against F(ν, meanDof) (χ²_ν/ν for ∞):
a null estimated from a few draws has heavier tails than χ². */
double nullSurvival(double q, const Satterthwaite& s);

/** The standard-normal equivalent of a t-statistic with `dof` degrees of
freedom (same two-sided tail; `dof` ∞: z itself): an event's offset over a σ
estimated from a few tolerance draws. */
double normalEquivalent(double t, double dof);

/** One shift event of a measured record against the nominal replay. */
struct EventCheck {
    std::string event;                     ///< gear_out, synchro_start, synchro_end, clutch_lock
    double measured = NAN, nominal = NAN;  ///< [s]; NaN: not seen in that record
    double tolerance = 0;                  ///< [s] RMS offset of the tolerance draws (0: none ran)
    int drawsMissing = 0;                  ///< tolerance draws in which the event did not occur
    std::string kind;                      ///< "missing", "extra", "beyond_tolerance" or "" (within)
};

/** Compares a record's event times with the nominal replay's: an event the
nominal has and the record lacks is `missing` (a failed or unfinished shift,
unless a tolerance draw also lost it), one the record has alone `extra`, and
an offset beyond 3 × the tolerance draws' RMS offset + 2 samples `dt` [s]
`beyond_tolerance` (a re-timed shift the ±5 % tolerance does not explain).
`drawOffsets[e]`: each successful draw's offset of event e (NaN where the
draw lost it). Such a record's gap is dominated by the timing, not by an
amplitude error an effect of the catalogue would make. */
std::vector<EventCheck> checkEvents(const std::map<std::string, double>& measured,
                                    const std::map<std::string, double>& nominal,
                                    const std::map<std::string, std::vector<double>>& drawOffsets, double dt);

/** Checks DiagnosisOptions::screenSizes: 1 to kMaxScreenSizes finite sizes,
strictly ascending, the first 1. @throws InputError naming `field`. */
constexpr std::size_t kMaxScreenSizes = 6;
void checkScreenSizes(const std::vector<double>& sizes, const std::string& field);

/** The documented nuisance list (the keys that dominate the vehicle
channels' response to the ±5 % tolerance, study_diagnosis' sensitivity scan). */
const std::vector<std::string>& defaultNuisanceKeys();

}  // namespace amt
