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
   passesVerdictTests (Diagnosis_internal.h): the held-out nominal gap exceeds `noneGap` (noise and
   tolerance do not explain it), the training fit passes BIC (Δχ² > k·ln n),
   the training gap and the held-out gap beyond the noise-and-tolerance
   floor each shrink by at least `minShrink`, also without the one cell
   (file, signal, phase) that gains most (leaveOneCellOut), and the fitted
   size lies beyond the catalogue's toleranceBand; else the verdict is `none` when neither the training nor
   the held-out gap exceeds `noneGap`, `unexplained` otherwise.
5. Evidence beside the global gap (diagnosis/Evidence.cpp): the shift events,
   located between samples, as offsets in their σ (noise and the tolerance
   draws' spread; a χ² test) and each cell against its Satterthwaite null
   (Bonferroni over the cells), each at `evidenceAlpha`: where the held-out
   global gap is within noneGap these carry the held-out test, a set with
   either beyond it is not `none`, and a candidate the held-out files cannot
   test at all is named with low confidence (verdict.holdout_could_not_test). */
#pragma once

#include "io/MeasuredData.h"
#include "io/Scenario.h"
#include "model/Effects.h"
#include "model/Parameters.h"
#include "studies/ParameterCovariance.h"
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
    Scenario base;  ///< initial state and any inputs the file lacks (studies/Replay.h)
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
    std::vector<std::string> exclude;  ///< effects not to consider (default: none)
    int threads = 0;                   ///< parallel replays; 0 (default): all cores
    /// Perturbed replays per file for σ_tol (0: sensor noise only); default 12.
    /// Too few miss a draw in the tail of a cell, and a right model comes out `unexplained`.
    int toleranceSamples = 12;
    /// Samples each side [-] of a local tolerance band: σ_tol at a sample is
    /// the larger of its cell's RMS and the draws' RMS over the samples within
    /// this many of it in the same phase (0: the cell's RMS alone); default 2
    /// (±10 ms at 5 ms). A cell's RMS dilutes a deviation the draws make at a
    /// few samples only (a plate lift-off near a phase boundary) over the whole phase.
    int toleranceWindow = 2;
    /// Relative half-width [-] of the nominal parameters' tolerance the draws
    /// assume (studies/Synth.h perturbParameters): the documented ±5 % by
    /// default; smaller for a vehicle whose parameters were identified on a
    /// bench. It scales σ_tol and (when nuisancePrior is 0) the calibration's prior.
    double toleranceSpread = kPerturbSpread;
    /// Covariance of the keys a calibration campaign identified (`--tolerance-from`,
    /// studies/Campaign.h): the tolerance draws take those keys from it around
    /// their nominal values (perturbWithCovariance), the rest keep ±toleranceSpread.
    /// Empty (default): every key ±toleranceSpread.
    ParameterCovariance toleranceCovariance;
    std::uint64_t toleranceSeed = 1000;  ///< seed of draw 0 (draw s: toleranceSeed + s); default 1000
    /// Sizes [× the typical effect] each candidate is screened at
    /// (valueAtMagnitude; a size the range clamps to the previous one's value
    /// is not run again): ascending, the first 1 (the typical run is the
    /// calibration's effect column); default {1, 4}. Each added size costs one
    /// replay per candidate and training file. checkScreenSizes states the rules.
    std::vector<double> screenSizes = {1.0, 4.0};
    int refine = 3;           ///< screened candidates fitted by least squares (default 3)
    int maxEvaluations = 10;  ///< per fit (studies/LeastSquares); default 10
    /// Relative cost and step tolerance of a fit: 1e-3 of the step is far below
    /// a fitted size's standard error, and each evaluation is a replay of every training file.
    double fitTolerance = 1e-3;
    /// Held-out reduction an effect must reach [-], of the gap beyond the
    /// noise-and-tolerance floor: 1 − √(g_after² − 1)/√(g_before² − 1); default 0.5.
    double minShrink = 0.5;
    double noneGap = 2.0;  ///< held-out overall gap [σ_tot] below which the verdict is "none" (default 2)
    /// Family-wise false-alarm level [-] of the two tests beside the global gap
    /// (docs/diagnosis.md "Evidence"): the shift events' offsets in their σ
    /// (χ² over the events) and the strongest cell against its null
    /// (Satterthwaite, Bonferroni over the cells); default 1e-3.
    double evidenceAlpha = 1e-3;
    /// A named effect has high confidence when the runner-up's held-out shrink
    /// is this much lower [-]; passing candidates closer than this are reported
    /// as not told apart (verdict.ambiguous_with, notToldApart); default 0.2.
    double confidenceMargin = 0.2;
    /// What orders the fitted candidates (the ranking, the verdict's choice,
    /// its confidence margin): their held-out shrink, or the shrink left once
    /// the gain their change wins on the tolerance draws is taken off
    /// (toleranceNullGain; the report gives `tolerance_null` either way). The
    /// corrected shrink is the default: a change fitted to what the unit's own
    /// tolerance does keeps its gain on held-out records of the same unit.
    enum class RankBy { HoldoutShrink, ToleranceCorrected };
    RankBy rankBy = RankBy::ToleranceCorrected;
    /// What a tolerance draw is taken to win [-]: the draws' mean gain plus this
    /// many of their standard deviations (1, the default: about the 84th percentile).
    double toleranceNullSds = 1.0;
    /** Nuisance calibration (docs/diagnosis.md "Nuisance calibration"): the
    nuisance parameters are fitted jointly with each candidate (linearised,
    Gaussian prior of the ±5 % tolerance) and every candidate is judged
    against the nuisance-only null instead of the nominal model. Default off. */
    bool calibrate = false;
    std::vector<std::string> nuisance;  ///< nuisance keys; empty (default): defaultNuisanceKeys()
    /// Prior sd of each nuisance key's relative change [-]; 0 (default):
    /// toleranceSpread/√3 (the sd of the uniform draw).
    double nuisancePrior = 0;
    /// Replayed Levenberg–Marquardt trials per calibrated fit (Broyden-updated Jacobian); default 6.
    int calibrationIterations = 6;
    /// Re-measure the nuisance sensitivities at the null's point and fit the null on from there (default on).
    bool calibrationRefresh = true;
    /** Hypotheses evaluated as given, not fitted: effect specs
    (`NAME:param=value`, model/Effects.h) added to the nominal model and
    replayed on every file; report key `evaluated[]`. Default: none. */
    std::vector<std::string> evaluate;
    /// Optional replay cache shared with other diagnoses (null, the default: none).
    std::shared_ptr<ReplayCache> cache;
    /// One line per step (stderr in the CLI); empty (default): silent.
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
    /** Wall time of each stage [s], in order (prepare, tolerance band, where,
    screening, fits or calibration, evaluation, verdict, report): for
    benchmarks; never in report.json, which stays byte-identical. */
    std::vector<std::pair<std::string, double>> stageSeconds;
};

/** Runs the diagnosis. `p`: the nominal parameters (validated; each file's
base scenario adds its own overrides). @throws InputError for bad files or
options (an unknown --exclude name, no training file), SimulationError if a
nominal replay fails. */
DiagnosisResult diagnose(const Parameters& p, const std::vector<DiagnosisFile>& train,
                         const std::vector<DiagnosisFile>& holdout, const DiagnosisOptions& o);

}  // namespace amt
