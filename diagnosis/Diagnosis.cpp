// diagnose(): the stages of the diagnosis in order (Stages_internal.h), each in its own source file.
#include "diagnosis/Diagnosis.h"
#include "diagnosis/Stages_internal.h"

#include <chrono>

namespace amt {

using namespace diagnosis_internal;

namespace {
/** Books the wall time since the last lap under a stage's name. */
class StageClock {
public:
    void lap(const char* stage) {
        const auto now = std::chrono::steady_clock::now();
        laps_.emplace_back(stage, std::chrono::duration<double>(now - last_).count());
        last_ = now;
    }
    std::vector<std::pair<std::string, double>> take() { return std::move(laps_); }

private:
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, double>> laps_;
};
}  // namespace

DiagnosisResult diagnose(const Parameters& p, const std::vector<DiagnosisFile>& train,
                         const std::vector<DiagnosisFile>& holdout, const DiagnosisOptions& o) {
    StageClock clock;
    checkInputs(p, train, o);
    // 1. Prepare every file: replay set-up, outputs, σ, nominal replay, phases.
    std::vector<Prepared> prep = prepareFiles(p, train, holdout, o);
    clock.lap("prepare");
    // 2. Tolerance band σ_tol per file × output × phase (the draws' deviations kept for the calibration).
    std::vector<std::vector<Eigen::VectorXd>> tolDev = toleranceBand(prep, o);
    clock.lap("tolerance band");
    const FileSet files = splitRoles(std::move(prep), std::move(tolDev), train.size());
    Nominal nom = nominalOf(files);
    addEvidence(nom, files, o);  // the events' offsets and the strongest cells beside the global gap
    const CellIndex cells = cellIndexOf(files);
    // 3. Where: the gap table of the training files (pooled per cell), events, subsystem.
    const Where where = locateGap(files, nom);
    clock.lap("where");
    // 4. Which: screen every allowed effect, fit the best (jointly with the nuisance
    // keys when calibrating), evaluate on held-out files.
    Screening scr = screenCandidates(files, nom, o);
    clock.lap("screening");
    Calibration cal;
    if (o.calibrate)
        cal = calibrate(p, files, scr, o);
    else
        fitCandidates(scr, files, nom, o);
    setLeftOuts(scr.cands, cells, nom, cal);
    if (!o.calibrate) setToleranceNulls(scr.cands, files, nom, o);  // calibrated fits are judged against the null
    clock.lap(o.calibrate ? "calibration" : "fits");
    const Json evaluated = evaluateGiven(p, files, nom, cells, o);
    clock.lap("evaluation");
    // 5. Verdict.
    const std::vector<std::size_t> ranked = rankCandidates(scr, o);
    const Verdict verdict = decideVerdict(scr, ranked, files, nom, cells, cal, o);
    clock.lap("verdict");
    // 6. How far, and the report.
    DiagnosisResult r =
        writeReport({train.size(), holdout.size(), files, nom, where, scr, ranked, cells, cal, evaluated, verdict}, o);
    clock.lap("report");
    r.stageSeconds = clock.take();
    return r;
}

}  // namespace amt
