// Given hypotheses (DiagnosisOptions::evaluate): effect specs replayed as given on every
// file, not fitted, and judged by the verdict's own tests (report key `evaluated`).
#include "diagnosis/Stages_internal.h"

#include "core/ParallelFor.h"
#include "io/ParameterFile.h"

#include <fmt/format.h>

namespace amt::diagnosis_internal {

namespace {

/** Every file's residuals [σ_tot] with each given hypothesis h (ez[h·nF + k]) and its events' offsets (ee);
eerr[h]: a replay that failed. */
void replayGiven(const std::vector<Prepared>& prep, std::vector<Eigen::VectorXd>& ez, std::vector<Eigen::VectorXd>& ee,
                 std::vector<std::string>& eerr, const DiagnosisOptions& o) {
    const std::size_t nF = prep.size();
    parallelFor(int(ez.size()), o.threads, [&](int job) {
        const std::size_t h = std::size_t(job) / nF, k = std::size_t(job) % nF;
        try {
            Parameters q = prep[k].params;
            applyEffectSpec(q, o.evaluate[h], "--evaluate");
            q.validate();
            const MeasuredData rec = replayRecord(q, prep[k]).record;
            ez[std::size_t(job)] = residuals(prep[k], rec);
            ee[std::size_t(job)] = eventResiduals(prep[k], rec);
        } catch (const std::exception& e) {
            eerr[h] = prep[k].file->path + ": " + e.what();
        }
    });
}

/** A given hypothesis's entry `j` from its training residuals tz and held-out ones hz. */
void judgeGiven(Json& j, const Parameters& p, const std::string& spec, const std::vector<Eigen::VectorXd>& tz,
                const std::vector<Eigen::VectorXd>& hz, const std::vector<Eigen::VectorXd>& te,
                const std::vector<Eigen::VectorXd>& he, const FileSet& files, const Nominal& nom,
                const CellIndex& cells, const DiagnosisOptions& o) {
    const Eigen::VectorXd& z0 = nom.z0;
    const std::vector<Eigen::VectorXd>& holdZ0 = nom.holdZ;
    const double holdGap0 = nom.holdGap0;
    const double after = files.hold.empty() ? pooledRms(tz) : pooledRms(hz);
    j["training_gap_before"] = rms(z0);
    j["training_gap"] = pooledRms(tz);
    j["holdout_gap_before"] = holdGap0;
    j["holdout_gap_after"] = after;
    j["shrink"] = holdGap0 > 0 ? 1 - after / holdGap0 : 0.0;
    j["excess_shrink"] = excessShrinkOf(holdGap0, after);
    // The verdict's own tests, as if this hypothesis had been fitted:
    // the harness calls a case observable when its truth passes them.
    Parameters q = p;
    const EffectInfo& info = applyEffectSpec(q, spec, "--evaluate");
    NamingEvidence e;
    e.trainingGapBefore = rms(z0);
    e.trainingGapAfter = pooledRms(tz);
    e.holdoutGapBefore = holdGap0;
    e.holdoutGapAfter = after;
    double chi2 = 0;
    for (const auto& v : tz) chi2 += v.squaredNorm();
    const std::vector<const EffectParam*> ps = primaryParams(info);
    e.bicPass = bicPassesWithEvents(nom, chi2, te, ps.size());
    if (!o.calibrate) addAltEvidence(e, nom, hypothesisEvidence(nom, files, concat(tz), te, concat(hz), he, o));
    std::vector<double> values;
    for (const EffectParam* ep : ps) values.push_back(q.get(ep->key));
    e.beyondTolerance = beyondToleranceBand(ps, values);
    const LeftOut lo = leftOutOf(cells, z0, concat(tz), holdZ0, hz);
    addLeftOut(e, lo);
    j["training_excess_shrink"] = excessShrinkOf(e.trainingGapBefore, e.trainingGapAfter);
    j["left_out_cell"] = leftOutJson(cells, lo);
    j["bic_pass"] = e.bicPass;
    j["passes_verdict_tests"] = passesVerdictTests(e, o);
}

}  // namespace

Json evaluateGiven(const Parameters& p, const FileSet& files, const Nominal& nom, const CellIndex& cells,
                   const DiagnosisOptions& o) {
    const std::vector<Prepared>& trainP = files.train;
    Json evaluated = Json::array();
    if (o.evaluate.empty()) return evaluated;
    say(o, fmt::format("evaluating {} given hypotheses", o.evaluate.size()));
    const std::size_t nF = files.all.size();
    std::vector<Eigen::VectorXd> ez(o.evaluate.size() * nF), ee(ez.size());
    std::vector<std::string> eerr(o.evaluate.size());
    replayGiven(files.all, ez, ee, eerr, o);
    for (std::size_t h = 0; h < o.evaluate.size(); ++h) {
        Json j = {{"spec", o.evaluate[h]}};
        if (!eerr[h].empty()) {
            j["error"] = eerr[h];
        } else {
            const std::vector<Eigen::VectorXd> tz(ez.begin() + long(h * nF), ez.begin() + long(h * nF + trainP.size()));
            const std::vector<Eigen::VectorXd> hz(ez.begin() + long(h * nF + trainP.size()),
                                                  ez.begin() + long((h + 1) * nF));
            const std::vector<Eigen::VectorXd> te(ee.begin() + long(h * nF), ee.begin() + long(h * nF + trainP.size()));
            const std::vector<Eigen::VectorXd> he(ee.begin() + long(h * nF + trainP.size()),
                                                  ee.begin() + long((h + 1) * nF));
            judgeGiven(j, p, o.evaluate[h], tz, hz, te, he, files, nom, cells, o);
        }
        evaluated.push_back(j);
    }
    return evaluated;
}

}  // namespace amt::diagnosis_internal
