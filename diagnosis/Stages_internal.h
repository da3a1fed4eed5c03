/** @file
The stages of diagnose() (Diagnosis.cpp) and the plain data they pass on, in
the order it runs them: prepare (Prepare.cpp: set-up, nominal replays,
phases, events), tolerance band (ToleranceBand.cpp), where (Where.cpp: gap
map, events, subsystem), screen (Screen.cpp), calibrate (Calibrate.cpp, with
DiagnosisOptions::calibrate) or fit (Fit.cpp), given hypotheses
(Evaluate.cpp), verdict (Verdict.cpp) and report (Report.cpp). Replays
(ReplayCache.cpp), residuals (Residuals.cpp) and event detection
(Events.cpp) serve them all. Internal to the diagnosis layer. */
#pragma once

#include "diagnosis/Diagnosis.h"
#include "diagnosis/Diagnosis_internal.h"
#include "io/TraceCsv.h"
#include "studies/LeastSquares.h"
#include "studies/Replay.h"
#include "studies/ShiftPhases.h"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace amt::diagnosis_internal {

using Json = nlohmann::json;

/** One progress line (DiagnosisOptions::progress; none: nothing). */
void say(const DiagnosisOptions& o, const std::string& s);

// ---- files and replays -----------------------------------------------------

/** A replay of one file: the recorded outputs and the nominal phases. */
struct Replayed {
    MeasuredData record;
    TraceTable trace;
};

/** One file prepared for the fits: its outputs, σ_sensor, phases. */
struct Prepared {
    const DiagnosisFile* file = nullptr;
    Parameters params;  // nominal + the base scenario's overrides
    ReplaySetup replay;
    std::vector<std::string> outputs;  // measured output channels
    std::vector<double> sigmaSensor;   // per output [SI]
    ShiftPhases phases;                // of the nominal replay
    std::vector<int> phaseOf;          // per sample
    MeasuredData nominal{"", {}, {}};  // nominal record
    TraceTable nominalTrace;
    std::vector<std::vector<double>> sigmaTol;                    // [output][phase]
    std::vector<double> sigmaTolRow;                              // per stacked row (output × sample) [SI]
    const char* role = "train";                                   // "train" | "holdout"
    std::map<std::string, double> measuredEvents, nominalEvents;  // [s], of the file and of the nominal record
    std::map<std::string, double> measuredEventSigma;             // [s] each measured event's noise σ (EventTime)
    std::map<std::string, std::vector<double>> drawEventOffsets;  // per event: each draw's offset [s], NaN: lost
    std::vector<EventCheck> eventChecks;                          // measured against nominal (checkEvents)
    std::vector<double> meas(const std::string& c) const { return file->data.channel(c).values; }
};

bool isBench(const Prepared& f);
/** The subsystem a measured channel belongs to (clutch, drivetrain, gearbox). */
std::string channelOwner(const std::string& channel);
/** The record's mean sample interval [s] (0 for fewer than two samples). */
double sampleInterval(const Prepared& f);

/** The files of a diagnosis once prepared and given their tolerance band. */
struct FileSet {
    std::vector<Prepared> all;          ///< training files, then held-out ones
    std::vector<Prepared> train, hold;  ///< copies of the two parts of `all`
    /// [file of `all`][draw]: sim_draw − sim_nominal [SI], stacked like the rows; empty if the draw failed.
    std::vector<std::vector<Eigen::VectorXd>> tolDev;
};

/** A cell (file × signal × phase) of a set of files and its null distribution:
on a unit within tolerance, with sensor noise, its Σz² is a weighted χ² that
Satterthwaite's approximation takes as κ·χ²_ν (ν, κ from the tolerance draws'
covariance in the cell and the sensor noise: cellNullOf). */
struct NullCell {
    std::string file, signal, phase, subsystem;
    std::vector<Eigen::Index> rows;  ///< into the set's stacked residuals
    Satterthwaite null{1, 1};        ///< its κχ²_ν (and the dof of κν's estimate)
};
/** The evidence one set of files (training or held-out) gives against a model:
the global gap, the shift events' offsets and the strongest cells. */
struct SetEvidence {
    double gap = 0;                  ///< global RMS of z [σ_tot]
    Eigen::VectorXd eventZ;          ///< each event's offset in its σ (eventResiduals), files stacked
    double eventGap = 0;             ///< RMS of eventZ (1 for a right model)
    double eventP = 1;               ///< P(χ²_m ≥ |eventZ|²), m events
    std::vector<double> cellQ;       ///< Σz² per NullCell
    std::vector<double> cellP;       ///< per NullCell: P(κχ²_ν ≥ Q), Bonferroni-adjusted (× cells)
    double localP = 1;               ///< the smallest adjusted cell p
    std::vector<int> strongCells;    ///< cells of adjusted p < alpha, strongest first
    bool globalSignificant = false;  ///< gap > noneGap
    bool eventsSignificant = false;  ///< eventP < alpha
    bool localSignificant = false;   ///< localP < alpha
    bool significant() const { return globalSignificant || eventsSignificant || localSignificant; }
};
/** The evidence of the nominal model, and the null cells it is judged by (Evidence.cpp). */
struct NominalEvidence {
    std::vector<NullCell> trainCells, holdCells;
    SetEvidence train, hold;  ///< hold: the training's when no file is held out
    double alpha = 1e-3;      ///< DiagnosisOptions::evidenceAlpha
};

/** The nominal model's residuals [σ_tot]. */
struct Nominal {
    std::vector<Eigen::VectorXd> trainZ, holdZ;      ///< per training and held-out file
    Eigen::VectorXd z0;                              ///< training, stacked
    double holdGap0 = 0;                             ///< held-out gap (none held out: the training's)
    std::vector<Eigen::VectorXd> trainEvZ, holdEvZ;  ///< per file: its events' offsets in σ (eventResiduals)
    NominalEvidence evidence;                        ///< set by addEvidence
};

/** Replays file `f` at parameters `q`, recorded like the rig records. */
Replayed replayRecord(const Parameters& q, const Prepared& f);
/** replayRecord through the cache (null: no cache). */
Replayed replayCached(const Parameters& q, const Prepared& f, ReplayCache* cache);

// ---- residuals (Residuals.cpp) ---------------------------------------------------

/** RMS of z per output × phase (−1 for an empty cell). */
std::vector<std::vector<double>> cellGaps(const Prepared& f, const Eigen::VectorXd& z);
double rms(const Eigen::VectorXd& z);
/** RMS over all the rows of `zs`. */
double pooledRms(const std::vector<Eigen::VectorXd>& zs);
/** measured − sim for every output × sample, stacked like residuals() [SI]. */
Eigen::VectorXd physResiduals(const Prepared& f, const MeasuredData& sim);
/** σ per stacked row: sqrt(σ_sensor² + (ρ_c·σ_tol)²), ρ per output (empty: 1). */
Eigen::VectorXd sigmaRows(const Prepared& f, const std::vector<double>& rho = {});
/** z for every output × sample of one file (σ_tot normalised), stacked. */
Eigen::VectorXd residuals(const Prepared& f, const MeasuredData& sim);
Eigen::VectorXd concat(const std::vector<Eigen::VectorXd>& v);

// ---- events (Events.cpp) ---------------------------------------------------------

/** An event's time located between samples, and its uncertainty from the record's noise. */
struct EventTime {
    double t = NAN;    ///< [s]
    double sigma = 0;  ///< [s] noise σ of the channel over its slope at the crossing (0: noise-free)
};
/** Event times of a record (gear out, synchro start/end, clutch lock), each
where its defining signal crosses its level (linear between samples);
`sigma(c)`: channel c's noise σ [SI] (the measured record's sensor σ). */
std::map<std::string, EventTime> eventTimesOfRecord(const MeasuredData& d, const ActuatorParams& a,
                                                    const std::function<double(const std::string&)>& sigma);
/** The times alone [s] of a noise-free record's events (eventTimesOfRecord). */
std::map<std::string, double> eventsOfRecord(const MeasuredData& d, const ActuatorParams& a);
/** Residuals after mapping measured time onto simulated time through the matched events. */
Eigen::VectorXd alignedResiduals(const Prepared& f, const MeasuredData& sim, const std::map<std::string, double>& meas,
                                 const std::map<std::string, double>& simEv);

// ---- evidence beyond the global gap (Evidence.cpp) ---------------------------------

/** The offset of each event the record and the nominal replay both show, in
its σ: (t_measured − t_sim)/σ_e, σ_e² = σ_noise² (the record's location
uncertainty) + σ_tol² (the RMS of the tolerance draws' offsets of that event)
+ (dt/5)² (the interpolation between samples). An event the replay `sim`
lacks counts as at the record's end. Fixed order: the nominal's events. */
Eigen::VectorXd eventResiduals(const Prepared& f, const MeasuredData& sim);
/** σ_e [s] of event `name` of file f (eventResiduals) and the degrees of
freedom of its estimate (Welch–Satterthwaite: the draws' part from their count). */
struct EventSigma {
    double sigma = 0, dof = INFINITY;
};
EventSigma eventSigma(const Prepared& f, const std::string& name);
/** The null cells of `files` (their stacked rows in order) from their tolerance
draws `tolDev` (of FileSet::all, from `first`) and sensor noise. */
std::vector<NullCell> nullCellsOf(const std::vector<Prepared>& files, const FileSet& set, std::size_t first);
/** The evidence of residuals `z` (stacked) and event offsets `eventZ` (per file) against the null cells. */
SetEvidence setEvidence(const std::vector<NullCell>& cells, const Eigen::VectorXd& z,
                        const std::vector<Eigen::VectorXd>& eventZ, double alpha, double noneGap);
/** Fills nom.evidence (nominalOf's events too). */
void addEvidence(Nominal& nom, const FileSet& files, const DiagnosisOptions& o);
/** A hypothesis's evidence on the training and the held-out set (its
stacked residuals and per-file event offsets; held-out empty: the training's). */
std::pair<SetEvidence, SetEvidence> hypothesisEvidence(const Nominal& nom, const FileSet& files,
                                                       const Eigen::VectorXd& trainZ,
                                                       const std::vector<Eigen::VectorXd>& trainEvZ,
                                                       const Eigen::VectorXd& holdZ,
                                                       const std::vector<Eigen::VectorXd>& holdEvZ,
                                                       const DiagnosisOptions& o);
/** Fills `e`'s evidence beside the global gaps for a hypothesis (Evidence.cpp). */
void addAltEvidence(NamingEvidence& e, const Nominal& nom, const std::pair<SetEvidence, SetEvidence>& after);
/** How much of the strong cells' excess over their null mean κν a hypothesis
removes [-]: 1 − √(Σ max(Q_after − κν, 0) / Σ (Q_before − κν)) over
`before.strongCells` (0 when there are none). */
double localExcessShrink(const std::vector<NullCell>& cells, const SetEvidence& before, const SetEvidence& after);

// ---- candidates ------------------------------------------------------------------

/** A hypothesis's left-out-cell test (leaveOneCellOut) on its training and
its held-out rows; unchecked (the verdict skips it) when a replay failed. */
struct LeftOut {
    LeftOutCell train, hold;
    bool checked = false;
};

struct Candidate {
    const EffectInfo* effect = nullptr;
    std::vector<const EffectParam*> params;  // primary only
    double screenCost = 0;                   // predicted ½Σz² at the linearised optimum
    double alpha = 1;                        // screened optimum as a scale of (typical − off): the fit's start
    std::string error;
    // fit
    bool fitted = false;
    FitResult fit;
    double trainCostNominal = 0, trainCost = 0;
    long trainN = 0;
    bool bicPass = false;
    double holdBefore = 0, holdAfter = 0, shrink = 0;
    double excessShrink = 0;                         // of the gap beyond the noise-and-tolerance floor
    double trainGapBefore = 0, trainGapAfter = 0;    // RMS training gaps (calibrated: the null's, the fit's)
    std::vector<Eigen::VectorXd> holdZ;              // per held-out file, corrected
    Eigen::VectorXd trainZ;                          // training, stacked, corrected
    std::vector<Eigen::VectorXd> trainEvZ, holdEvZ;  // per file: the fit's events' offsets in σ (eventResiduals)
    LeftOut leftOut;                                 // of the fit (set once the fits are done)
    ToleranceNullGain tolNull;                       // held-out gain of its change on the tolerance draws
    double tolShrink = 0;                            // held-out shrink with tolNull's mean + k·sd gain taken off
    // fit.stdError's parts: the fit's own (noise) and the spread of the fitted size over the tolerance draws
    std::vector<double> stdErrorNoise, stdErrorTolerance;
    struct Screen {                  // one screening size
        std::vector<double> values;  // the primary parameters' values run
        Eigen::VectorXd dz;          // z(values) − z(nominal), training
        std::string error;
    };
    std::vector<Screen> screens;  // one per DiagnosisOptions::screenSizes; [0]: z(typical) − z(nominal) = ∂z/∂α
    std::vector<double> screenValues;                  // the size whose prediction was kept
    std::vector<std::pair<double, double>> signature;  // (magnitude, training RMS of dz [σ_tot]) per screen run
    double detectable = NAN;                           // detectableMagnitude (NaN: not within the range)
    double detectableNegative = NAN;                   // twoSided: the same below off, as |magnitude|
    // nuisance calibration (o.calibrate)
    double screenCal = std::numeric_limits<double>::infinity();  // linearised joint cost, σ_cal units
    bool calFitted = false, holdPass = false;
    double alphaCal = 0, alphaStd = 0;  // scale of (typical − off)
    Eigen::VectorXd uCal;               // nuisance relative changes
    double chi2Cal = 0, priorCal = 0;   // Σz² and Σ(u/s)² at the fit (training)
    double holdNominalCal = 0, shrinkVsNominal = 0;
};

/** A parameter whose catalogue range lies on both sides of off (μ(slip)'s slope): screened at both signs. */
bool twoSided(const EffectParam& ep);
/** The magnitudes a candidate is screened at: DiagnosisOptions::screenSizes, then their negatives if twoSided. */
std::vector<double> screenMagnitudes(const Candidate& c, const DiagnosisOptions& o);
/** The candidate of effect `e`, its primary parameters to fit. */
Candidate candidateOf(const EffectInfo& e);
/** The effect's primary parameters (the ones a fit moves). */
std::vector<const EffectParam*> primaryParams(const EffectInfo& e);
/** [m_min, m_max]: the parameter's bounds as magnitudes (valueAtMagnitude's
scale; for an inverse parameter the compliance, 0 = rigid). */
std::pair<double, double> magnitudeRange(const EffectParam& ep);
/** Where a fit of `ep` starts from the screened optimum `alpha` (a scale of
typical − off): clamped to a size past the largest screened one (`largest`)
and strictly inside the bounds (the sine transform is flat at them). */
double fitStartValue(const EffectParam& ep, double alpha, double largest);
/** Beyond the band the nominal tolerance already covers (e.g. sync_mu vs kgS ±5 %). */
bool beyondToleranceBand(const std::vector<const EffectParam*>& ps, const std::vector<double>& values);
/** BIC of k added parameters with the residuals' own scale (they hold model
tolerance, not white noise only): Δχ²/s² > k·ln n, s² = max(1, χ²_nominal/n). */
bool bicPasses(double chi2Nominal, double chi2, std::size_t k, double n);
/** bicPasses for a hypothesis with training Σz² `chi2` and event offsets
`eventZ` (per training file) against the nominal's: each event one more row. */
bool bicPassesWithEvents(const Nominal& nom, double chi2, const std::vector<Eigen::VectorXd>& eventZ, std::size_t k);
/** `base` with the candidate's primary parameters at `x`, validated. */
Parameters withValues(const Parameters& base, const Candidate& c, const std::vector<double>& x);
/** Stacked residuals of the files for candidate values x (nominal: c == nullptr). */
Eigen::VectorXd stacked(const std::vector<Prepared>& files, const Candidate* c, const std::vector<double>& x,
                        int threads, std::vector<Eigen::VectorXd>* each = nullptr,
                        std::vector<MeasuredData>* records = nullptr, ReplayCache* cache = nullptr);

// ---- the stages --------------------------------------------------------------

/** Prepare: checks the options (before any replay). @throws InputError. */
void checkInputs(const Parameters& p, const std::vector<DiagnosisFile>& train, const DiagnosisOptions& o);
/** Prepare: every file's replay set-up, outputs, σ_sensor, nominal replay,
phases and events, training files first. @throws InputError. */
std::vector<Prepared> prepareFiles(const Parameters& p, const std::vector<DiagnosisFile>& train,
                                   const std::vector<DiagnosisFile>& holdout, const DiagnosisOptions& o);
/** Splits the prepared files into their training and held-out parts. */
FileSet splitRoles(std::vector<Prepared> all, std::vector<std::vector<Eigen::VectorXd>> tolDev, std::size_t numTrain);
/** The nominal residuals of the training and the held-out files. */
Nominal nominalOf(const FileSet& files);

/** Tolerance band σ_tol per file × output × phase, the draws' event
offsets and each file's event checks; returns the draws' deviations
(FileSet::tolDev, kept for the calibration and the tolerance null). */
std::vector<std::vector<Eigen::VectorXd>> toleranceBand(std::vector<Prepared>& prep, const DiagnosisOptions& o);

/** One signal × phase of the gap map, pooled over the training files. */
struct GapCell {
    std::string channel, phase;
    std::string bench;                           // the bench model of a bench record's cell, else empty
    double sum = 0, alignedSum = 0, tolSum = 0;  // Σz², Σz² aligned, Σσ_tol² [SI²]
    long n = 0;
};
/** Where the gap lies. */
struct Where {
    std::vector<GapCell> sorted;  ///< the gap map, largest gap first
    std::string subsystem;        ///< of the largest gap
    Json json;                    ///< the report's `where`
};
Where locateGap(const FileSet& files, const Nominal& nom);

/** Screen: the candidates and the order of their screened costs. */
struct Screening {
    std::vector<Candidate> cands;
    std::vector<std::size_t> order;  ///< indices into cands, best screened first (calibrated: by screenCal)
    /// The signature RMS at which an effect alone lifts a within-tolerance gap to noneGap.
    double detectThr = 0;
};
Screening screenCandidates(const FileSet& files, const Nominal& nom, const DiagnosisOptions& o);
/** Screens `list` at every DiagnosisOptions::screenSizes on the training files. */
void screen(std::vector<Candidate>& list, const std::vector<Prepared>& train, const Eigen::VectorXd& z0,
            double detectThr, const DiagnosisOptions& o);

/** A calibrated fit: its point θ ([α,] u) and what the verdict needs of it. */
struct CalFit {
    Eigen::VectorXd theta, z;  // [α,] u; training residual [σ_cal]
    Eigen::MatrixXd A;         // the Broyden-updated Jacobian
    double chi2 = 0, prior = 0;
    double cost = 0;  // the MAP cost Σρ_Huber(z) + θᵀPθ at theta
    Eigen::MatrixXd cov;
    int evals = 0;
    std::vector<Eigen::VectorXd> holdZ;
    std::string error;
};
/** The nuisance calibration (DiagnosisOptions::calibrate): its linearised model and its null. */
struct Calibration {
    bool on = false;                      // DiagnosisOptions::calibrate
    std::vector<std::string> nKeys;       // nuisance keys
    double sPrior = 0;                    // prior sd of a key's relative change
    std::vector<Eigen::VectorXd> sigCal;  // per file of FileSet::all: σ_cal rows
    Eigen::MatrixXd Gtr;                  // training d(sim)/du / σ_cal, stacked
    Eigen::VectorXd ratio;                // σ_tot/σ_cal per training row
    Eigen::VectorXd z0c;                  // training nominal residual [σ_cal]
    std::vector<Eigen::VectorXd> holdZ0c;
    double holdGap0c = 0;
    CalFit nullFit;  // the nuisance-only null
    Json json;       // the report's `calibration`
};
/** Calibrate: the calibrated screen (it may reorder scr.order) and the calibrated fits of the best. */
Calibration calibrate(const Parameters& p, const FileSet& files, Screening& scr, const DiagnosisOptions& o);
/** Replays files [first, first + count) of FileSet::all at θ (files on `thr` threads); σ_cal residuals. */
std::vector<Eigen::VectorXd> replayCal(const Calibration& cal, const FileSet& files, std::size_t first,
                                       std::size_t count, const Candidate* c, const Eigen::VectorXd& th,
                                       std::vector<MeasuredData>* recs = nullptr, int thr = 1);

/** Fit: the best `refine` screened candidates by least squares, judged on the held-out files. */
void fitCandidates(Screening& scr, const FileSet& files, const Nominal& nom, const DiagnosisOptions& o);
/** The tolerance null of each fit's held-out gain (toleranceNullGain) and its corrected shrink. */
void setToleranceNulls(std::vector<Candidate>& cands, const FileSet& files, const Nominal& nom,
                       const DiagnosisOptions& o);

/** Each stacked row's cell (file × signal × phase) for the left-out-cell test. */
struct CellName {
    std::string file, signal, phase;
};
struct CellIndex {
    std::vector<CellName> names;
    std::vector<int> trainOf, holdOf;  ///< per training and held-out row (−1: no phase)
    bool noHoldout = false;            ///< no file held out: the training rows stand in
};
CellIndex cellIndexOf(const FileSet& files);
/** The left-out-cell test of a hypothesis against `before` (nominal; calibrated: the null). */
LeftOut leftOutOf(const CellIndex& cells, const Eigen::VectorXd& trainBefore, const Eigen::VectorXd& trainAfter,
                  const std::vector<Eigen::VectorXd>& holdBefore, const std::vector<Eigen::VectorXd>& holdAfter);
void addLeftOut(NamingEvidence& e, const LeftOut& l);
Json leftOutJson(const CellIndex& cells, const LeftOut& l);
std::string cellText(const CellIndex& cells, const LeftOutCell& c);
/** Every fitted candidate's left-out-cell test. */
void setLeftOuts(std::vector<Candidate>& cands, const CellIndex& cells, const Nominal& nom, const Calibration& cal);

/** Given hypotheses (DiagnosisOptions::evaluate): the report's `evaluated`. */
Json evaluateGiven(const Parameters& p, const FileSet& files, const Nominal& nom, const CellIndex& cells,
                   const DiagnosisOptions& o);

/** The shrink that orders the fitted candidates (DiagnosisOptions::rankBy). */
bool rankByTolerance(const DiagnosisOptions& o);
double rankShrink(const Candidate& c, const DiagnosisOptions& o);
/** Fitted candidates by rankShrink, then the screened rest in screening order. */
std::vector<std::size_t> rankCandidates(const Screening& scr, const DiagnosisOptions& o);
/** A fitted candidate's parameters: {name: {value, std_error, unit, key}}. */
Json fittedParams(const Candidate& c);

/** The verdict: the effect named (or none / unexplained) and why. */
struct Verdict {
    std::string name;
    const Candidate* best = nullptr;  ///< the best fitted candidate, named or not
    LeftOut bestLeftOut;
    Json json;
};
Verdict decideVerdict(const Screening& scr, const std::vector<std::size_t>& ranked, const FileSet& files,
                      const Nominal& nom, const CellIndex& cells, const Calibration& cal, const DiagnosisOptions& o);

/** Report: report.json, report.md and the worst cells' traces, from every stage's result. */
struct ReportInputs {
    std::size_t numTrain, numHoldout;
    const FileSet& files;
    const Nominal& nom;
    const Where& where;
    const Screening& scr;
    const std::vector<std::size_t>& ranked;
    const CellIndex& cells;
    const Calibration& cal;
    const Json& evaluated;
    const Verdict& verdict;
};
DiagnosisResult writeReport(const ReportInputs& in, const DiagnosisOptions& o);

}  // namespace amt::diagnosis_internal
