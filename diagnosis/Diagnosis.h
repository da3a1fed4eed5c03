/** @file
Diagnosis: the sim-to-real gap of measured shifts (`amtsim diagnose`) —
where it lies (signal × phase, event timing, subsystem), which unmodelled
effect of the catalogue (model/Effects.h) causes it, and how far the
held-out gap shrinks once that effect is fitted.

Method (docs/diagnosis.md has the full account):
1. Every file is replayed through the nominal model from its measured inputs
   (studies/Replay.h, the file's manoeuvre as base scenario) and recorded like
   the rig records (studies/SensorModel.h, noise-free) at its sample times.
2. Normalised residual of output channel c at sample i:
   z = (y_meas − y_sim) / σ_tot, σ_tot² = σ_sensor² + σ_tol(c, i)², with
   σ_sensor from the file's sidecar and σ_tol the spread the nominal
   parameters' tolerance (`toleranceSpread`, the documented ±5 % by default) gives (studies/Synth.h
   perturbParameters; `toleranceSamples` perturbed replays of the file, RMS
   deviation from nominal per channel × phase, widened to the RMS over the
   samples within `toleranceWindow` where that is larger). A gap is then measured in
   units of what noise and parameter tolerance explain: ≈ 1 for a right model.
3. Where: gap(c, phase) = RMS of z over the phase's samples (phases of the
   nominal replay, studies/ShiftPhases.h); event times (gear out, synchro
   start/end, clutch lock) detected by the same rules on measured and
   simulated channels, their offsets reported apart; the amplitude gap after
   aligning those events (piecewise-linear time map); the subsystem: the
   channel's owner, tested by replaying the clutch actuator (from p_cp) and
   the gear actuator (from the currents) alone (studies/SubsystemReplay.h).
4. Which: every catalogue effect not excluded is screened on the training
   files (runs at its typical size and at four times its typical effect, the
   least cost predicted from nominal through the first and between the two
   runs: predictAlong), the best
   `refine` are fitted by studies/LeastSquares
   (Huber, bounded by the catalogue ranges; primary parameters only) and
   evaluated on the held-out files. An effect is named only if it passes
   passesVerdictTests: the held-out nominal gap exceeds `noneGap` (noise and
   tolerance do not explain it), the training fit passes BIC (Δχ² > k·ln n),
   the training gap and the held-out gap beyond the noise-and-tolerance
   floor each shrink by at least `minShrink`, also without the one cell
   (file, signal, phase) that gains most (leaveOneCellOut), and the fitted
   size lies beyond the catalogue's toleranceBand; else the verdict is `none` when neither the training nor
   the held-out gap exceeds `noneGap`, `unexplained` otherwise. */
#pragma once

#include "model/Effects.h"
#include "io/MeasuredData.h"
#include "model/Parameters.h"
#include "io/Scenario.h"
#include "studies/Synth.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace amt {

/** One measured file and the manoeuvre it records. */
struct DiagnosisFile {
    std::string path;  ///< for messages and the report
    MeasuredData data;
    Scenario base;     ///< initial state and any inputs the file lacks (studies/Replay.h)
};

/** Replays shared between diagnoses in one process. A replay at a point that
does not depend on the measured outputs — the nominal model, the tolerance
draws, the screening runs at each effect's typical size, the nuisance
sensitivities — is a function of the parameters, the manoeuvre, the file's
inputs and its sample times only. Records of the same commanded manoeuvres
(the blind harness; a fleet of vehicles on one test schedule) then share
them. Fits are never cached (their points depend on the measurements).
Thread-safe, one replay per key (a request for a key in flight waits for
it and counts as a hit); entries are the replay's record and trace (~0.5 MB each). */
class ReplayCache {
public:
    ReplayCache();
    ~ReplayCache();
    ReplayCache(const ReplayCache&) = delete;
    ReplayCache& operator=(const ReplayCache&) = delete;
    std::size_t size() const;  ///< stored replays
    long getHits() const;      ///< replays served from the cache
    long getMisses() const;    ///< replays run and stored
    struct Impl;
    Impl& upd() { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

struct DiagnosisOptions {
    std::vector<std::string> exclude;  ///< effects not to consider
    int threads = 0;                   ///< 0: all cores
    /// Perturbed replays per file for σ_tol (0: sensor noise only). Four left
    /// 5 of 20 fresh null vehicles `unexplained` (gaps to 4.4: a draw in the
    /// tail of a cell the four missed); twelve give all 20 `none` (gaps ≤ 1.25,
    /// study_diagnosis NullGapDistribution).
    int toleranceSamples = 12;
    /// Samples each side [-] of a local tolerance band: σ_tol at a sample is
    /// the larger of its cell's RMS and the draws' RMS over the samples within
    /// this many of it in the same phase (0: the cell's RMS alone). A cell's
    /// RMS dilutes a deviation the draws make at a few samples only (a plate
    /// lift-off near a phase boundary) over the whole phase. With 0, 3 of 80
    /// fresh null vehicles came out `unexplained` from one such cell; with 2
    /// (±10 ms at 5 ms) all 80 are `none` (study_diagnosis NullGapDistribution).
    int toleranceWindow = 2;
    /// Relative half-width [-] of the nominal parameters' tolerance the draws
    /// assume (studies/Synth.h perturbParameters): the documented ±5 % by
    /// default; smaller for a vehicle whose parameters were identified on a
    /// bench. It scales σ_tol and (when nuisancePrior is 0) the calibration's prior.
    double toleranceSpread = kPerturbSpread;
    std::uint64_t toleranceSeed = 1000;
    /// Sizes [× the typical effect] each candidate is screened at
    /// (valueAtMagnitude; a size the range clamps to the previous one's value
    /// is not run again): ascending, the first 1 (the typical run is the
    /// calibration's effect column). Each added size costs one replay per
    /// candidate and training file. checkScreenSizes states the rules.
    std::vector<double> screenSizes = {1.0, 4.0};
    int refine = 3;                    ///< screened candidates fitted by least squares
    int maxEvaluations = 10;           ///< per fit (studies/LeastSquares)
    /// Relative cost and step tolerance of a fit: 1e-3 of the step is far below
    /// a fitted size's standard error, and each evaluation is a replay of every training file.
    double fitTolerance = 1e-3;
    /// Held-out reduction an effect must reach [-], of the gap beyond the
    /// noise-and-tolerance floor: 1 − √(g_after² − 1)/√(g_before² − 1).
    double minShrink = 0.5;
    double noneGap = 2.0;              ///< held-out overall gap [σ_tot] below which the verdict is "none"
    /// A named effect has high confidence when the runner-up's held-out shrink
    /// is this much lower [-]; passing candidates closer than this are reported
    /// as not told apart (verdict.ambiguous_with, notToldApart).
    double confidenceMargin = 0.2;
    /// What orders the fitted candidates (the ranking, the verdict's choice,
    /// its confidence margin): their held-out shrink, or the shrink left once
    /// the gain their change wins on the tolerance draws is taken off
    /// (toleranceNullGain; the report gives `tolerance_null` either way). The
    /// corrected shrink is the default: a change fitted to what the unit's own
    /// tolerance does keeps its gain on held-out records of the same unit, and
    /// on the blind harness (design G) it outranked two weak truths.
    enum class RankBy { HoldoutShrink, ToleranceCorrected };
    RankBy rankBy = RankBy::ToleranceCorrected;
    /// What a tolerance draw is taken to win [-]: the draws' mean gain plus this
    /// many of their standard deviations (1: about the 84th percentile). With
    /// the mean alone (0) a 0.35e-3 μ(slip) fitted to a null unit's clutch
    /// tolerance on the dyno records still outranks a 0.04 rad backlash
    /// (harness case 0, design G); with 1 the backlash heads the ranking again.
    double toleranceNullSds = 1.0;
    /** Nuisance calibration (docs/diagnosis.md "Nuisance calibration"): the
    nuisance parameters are fitted jointly with each candidate (linearised,
    Gaussian prior of the ±5 % tolerance) and every candidate is judged
    against the nuisance-only null instead of the nominal model. */
    bool calibrate = false;
    std::vector<std::string> nuisance;  ///< nuisance keys; empty: defaultNuisanceKeys()
    /// Prior sd of each nuisance key's relative change [-]; 0: toleranceSpread/√3 (the sd of the uniform draw).
    double nuisancePrior = 0;
    int calibrationIterations = 6;      ///< replayed Levenberg–Marquardt trials per fit (Broyden-updated Jacobian)
    /// Re-measure the nuisance sensitivities at the null's point and fit the null on from there.
    bool calibrationRefresh = true;
    /** Hypotheses evaluated as given, not fitted: effect specs
    (`NAME:param=value`, model/Effects.h) added to the nominal model and
    replayed on every file; report key `evaluated[]`. */
    std::vector<std::string> evaluate;
    /// Optional replay cache shared with other diagnoses (null: none).
    std::shared_ptr<ReplayCache> cache;
    /// One line per step (stderr in the CLI).
    std::function<void(const std::string&)> progress;
};

/** The report (report.json) plus what the plots need. */
struct DiagnosisResult {
    nlohmann::json report;
    std::string markdown;  ///< report.md
    /** Worst cells' traces: for each, time, measured, nominal and corrected. */
    struct Trace {
        std::string file, channel, phase;
        std::vector<double> t, measured, nominal, corrected;
    };
    std::vector<Trace> traces;
};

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
};

/** The gap without the cell that carries most of a hypothesis's reduction.
A cell is one file's signal × phase; `cellOf[r]` names row r's (−1: no
phase, never left out). */
struct LeftOutCell {
    int cell = -1;             ///< the cell of largest Σ(before² − after²) (−1: no cell reduces)
    double reduction = 0;      ///< its share of the whole Σ(before² − after²) [-]
    double gapBefore = 0;      ///< RMS of the other rows, before [σ_tot]
    double gapAfter = 0;       ///< and after
};
LeftOutCell leaveOneCellOut(const Eigen::VectorXd& before, const Eigen::VectorXd& after, const std::vector<int>& cellOf);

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
place): an effect's signature is more than one file's signal × phase. */
bool passesVerdictTests(const NamingEvidence& e, const DiagnosisOptions& o);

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
std::vector<std::string> paramsAtRangeEdge(const std::vector<const EffectParam*>& ps, const std::vector<double>& values);

/** One shift event of a measured record against the nominal replay. */
struct EventCheck {
    std::string event;                       ///< gear_out, synchro_start, synchro_end, clutch_lock
    double measured = NAN, nominal = NAN;    ///< [s]; NaN: not seen in that record
    double tolerance = 0;                    ///< [s] RMS offset of the tolerance draws (0: none ran)
    int drawsMissing = 0;                    ///< tolerance draws in which the event did not occur
    std::string kind;                        ///< "missing", "extra", "beyond_tolerance" or "" (within)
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

/** Runs the diagnosis. `p`: the nominal parameters (validated; each file's
base scenario adds its own overrides). @throws InputError for bad files or
options (an unknown --exclude name, no training file), SimulationError if a
nominal replay fails. */
DiagnosisResult diagnose(const Parameters& p, const std::vector<DiagnosisFile>& train,
                         const std::vector<DiagnosisFile>& holdout, const DiagnosisOptions& o);

}  // namespace amt
