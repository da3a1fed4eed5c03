// diagnose(): the stages of the diagnosis in order (Stages_internal.h), each in its own source file.
#include "diagnosis/Diagnosis.h"
#include "diagnosis/Stages_internal.h"

namespace amt {

using namespace diagnosis_internal;

DiagnosisResult diagnose(const Parameters& p, const std::vector<DiagnosisFile>& train,
                         const std::vector<DiagnosisFile>& holdout, const DiagnosisOptions& o) {
    checkInputs(p, train, o);
    // 1. Prepare every file: replay set-up, outputs, σ, nominal replay, phases.
    std::vector<Prepared> prep = prepareFiles(p, train, holdout, o);
    // 2. Tolerance band σ_tol per file × output × phase (the draws' deviations kept for the calibration).
    std::vector<std::vector<Eigen::VectorXd>> tolDev = toleranceBand(prep, o);
    const FileSet files = splitRoles(std::move(prep), std::move(tolDev), train.size());
    const Nominal nom = nominalOf(files);
    const CellIndex cells = cellIndexOf(files);
    // 3. Where: the gap table of the training files (pooled per cell), events, subsystem.
    const Where where = locateGap(files, nom);
    // 4. Which: screen every allowed effect, fit the best (jointly with the nuisance
    // keys when calibrating), evaluate on held-out files.
    Screening scr = screenCandidates(files, nom, o);
    Calibration cal;
    if (o.calibrate)
        cal = calibrate(p, files, scr, o);
    else
        fitCandidates(scr, files, nom, o);
    setLeftOuts(scr.cands, cells, nom, cal);
    if (!o.calibrate) setToleranceNulls(scr.cands, files, nom, o);  // calibrated fits are judged against the null
    const Json evaluated = evaluateGiven(p, files, nom, cells, o);
    // 5. Verdict.
    const std::vector<std::size_t> ranked = rankCandidates(scr, o);
    const Verdict verdict = decideVerdict(scr, ranked, files, nom, cells, cal, o);
    // 6. How far, and the report.
    return writeReport({train.size(), holdout.size(), files, nom, where, scr, ranked, cells, cal, evaluated, verdict},
                       o);
}

}  // namespace amt
