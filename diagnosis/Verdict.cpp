// Verdict: the fitted candidates ranked, and the effect named only if it passes the
// verdict's tests (passesVerdictTests), else `none` or `unexplained`; the left-out-cell test.
#include "diagnosis/Stages_internal.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace diagnosis_internal {

bool beyondToleranceBand(const std::vector<const EffectParam*>& ps, const std::vector<double>& values) {
    for (std::size_t k = 0; k < ps.size(); ++k)
        if (std::abs(values[k] - ps[k]->off) > ps[k]->toleranceBand) return true;
    return false;
}

namespace {

/** Each stacked row's cell of `files` (−1: no phase), the cells' names appended to `names`. */
std::vector<int> cellsOf(std::vector<CellName>& names, const std::vector<Prepared>& files) {
    std::vector<int> of;
    for (const Prepared& f : files) {
        const std::size_t n = f.file->data.numSamples(), np = f.phases.phases().size();
        const int first = int(names.size());
        for (std::size_t k = 0; k < f.outputs.size(); ++k)
            for (std::size_t ph = 0; ph < np; ++ph)
                names.push_back({f.file->path, f.outputs[k], f.phases.phases()[ph].name});
        for (std::size_t k = 0; k < f.outputs.size(); ++k)
            for (std::size_t i = 0; i < n; ++i)
                of.push_back(f.phaseOf[i] < 0 ? -1 : first + int(k * np) + f.phaseOf[i]);
    }
    return of;
}

}  // namespace

CellIndex cellIndexOf(const FileSet& files) {
    CellIndex cells;
    cells.trainOf = cellsOf(cells.names, files.train);
    cells.holdOf = cellsOf(cells.names, files.hold);
    cells.noHoldout = files.hold.empty();
    return cells;
}

// The left-out-cell test of a hypothesis (leaveOneCellOut): its training
// rows and its held-out rows (none held out: the training's) against
// `before` (nominal; calibrated fits: the nuisance-only null). Rows that do
// not match (a failed replay) leave the test unchecked (NaN).
LeftOut leftOutOf(const CellIndex& cells, const Eigen::VectorXd& trainBefore, const Eigen::VectorXd& trainAfter,
                  const std::vector<Eigen::VectorXd>& holdBefore, const std::vector<Eigen::VectorXd>& holdAfter) {
    LeftOut l;
    const Eigen::VectorXd hb = concat(holdBefore), ha = concat(holdAfter);
    if (trainBefore.size() != trainAfter.size() || std::size_t(trainAfter.size()) != cells.trainOf.size() ||
        hb.size() != ha.size() || std::size_t(ha.size()) != cells.holdOf.size())
        return l;
    l.train = leaveOneCellOut(trainBefore, trainAfter, cells.trainOf);
    l.hold = cells.noHoldout ? l.train : leaveOneCellOut(hb, ha, cells.holdOf);
    l.checked = true;
    return l;
}

void addLeftOut(NamingEvidence& e, const LeftOut& l) {
    if (!l.checked) return;
    e.trainingRestBefore = l.train.gapBefore;
    e.trainingRestAfter = l.train.gapAfter;
    e.holdoutRestBefore = l.hold.gapBefore;
    e.holdoutRestAfter = l.hold.gapAfter;
}

Json leftOutJson(const CellIndex& cells, const LeftOut& l) {
    if (!l.checked) return Json(nullptr);
    auto one = [&](const LeftOutCell& c) {
        Json j = {{"share", c.reduction},
                  {"gap_before", c.gapBefore},
                  {"gap_after", c.gapAfter},
                  {"excess_shrink", excessShrinkOf(c.gapBefore, c.gapAfter)}};
        if (c.cell >= 0) {
            const CellName& n = cells.names[std::size_t(c.cell)];
            j["file"] = n.file;
            j["signal"] = n.signal;
            j["phase"] = n.phase;
        }
        return j;
    };
    return Json{{"training", one(l.train)}, {"holdout", one(l.hold)}};
}

std::string cellText(const CellIndex& cells, const LeftOutCell& c) {
    if (c.cell < 0) return std::string("-");
    const CellName& n = cells.names[std::size_t(c.cell)];
    return fmt::format("{} {} in {}", n.file, n.signal, n.phase);
}

void setLeftOuts(std::vector<Candidate>& cands, const CellIndex& cells, const Nominal& nom, const Calibration& cal) {
    const CalFit& nullFit = cal.nullFit;
    for (Candidate& c : cands)
        if (c.fitted)
            c.leftOut = cal.on ? leftOutOf(cells, nullFit.z, c.trainZ, nullFit.holdZ, c.holdZ)
                               : leftOutOf(cells, nom.z0, c.trainZ, nom.holdZ, c.holdZ);
}

bool rankByTolerance(const DiagnosisOptions& o) {
    return !o.calibrate && o.rankBy == DiagnosisOptions::RankBy::ToleranceCorrected;
}

double rankShrink(const Candidate& c, const DiagnosisOptions& o) { return rankByTolerance(o) ? c.tolShrink : c.shrink; }

// Ranking: fitted candidates by held-out shrink (rankShrink), then the screened rest.
std::vector<std::size_t> rankCandidates(const Screening& scr, const DiagnosisOptions& o) {
    const std::vector<Candidate>& cands = scr.cands;
    const std::vector<std::size_t>& order = scr.order;
    std::vector<std::size_t> ranked(order.begin(), order.end());
    std::stable_sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
        if (cands[a].fitted != cands[b].fitted) return cands[a].fitted;
        return cands[a].fitted ? rankShrink(cands[a], o) > rankShrink(cands[b], o) : false;
    });
    return ranked;
}

Json fittedParams(const Candidate& c) {
    Json p = Json::object();
    for (std::size_t k = 0; k < c.params.size(); ++k)
        p[c.params[k]->name] = {{"value", c.fit.value[k]},
                                {"std_error", c.fit.stdError[k]},
                                {"unit", c.params[k]->unit},
                                {"key", c.params[k]->key}};
    if (c.stdErrorTolerance.size() == c.params.size())
        for (std::size_t k = 0; k < c.params.size(); ++k) {
            p[c.params[k]->name]["std_error_noise"] = c.stdErrorNoise[k];
            p[c.params[k]->name]["std_error_tolerance"] = c.stdErrorTolerance[k];
        }
    return p;
}

namespace {

// An effect is named only when it passes passesVerdictTests (Diagnosis_internal.h):
// a held-out gap that noise and tolerance do not explain, training evidence
// (BIC, and half the training gap beyond the floor removed), a held-out
// excess shrink of at least `minShrink` and a size beyond the tolerance
// band. (Naming an effect on training evidence alone was tried: on a null
// case with ±5 % draws the synchroniser scale then "explains" 48 % of the
// training cost — the perturbed synchro time — and is a false alarm.)
// Calibrated: the gaps are the nuisance-only null's, and the candidate
// must also improve the held-out gap over that null beyond noise (holdPass).
NamingEvidence evidenceOf(const Candidate& c, const Nominal& nom, const FileSet& files, const Calibration& cal,
                          const DiagnosisOptions& o) {
    NamingEvidence e;
    if (!cal.on && c.fitted)  // calibrated fits are judged on the global gaps against the null
        addAltEvidence(e, nom, hypothesisEvidence(nom, files, c.trainZ, c.trainEvZ, concat(c.holdZ), c.holdEvZ, o));
    e.trainingGapBefore = c.trainGapBefore;
    e.trainingGapAfter = c.trainGapAfter;
    e.holdoutGapBefore = c.holdBefore;
    e.holdoutGapAfter = c.holdAfter;
    e.bicPass = c.bicPass;
    e.holdoutPass = !cal.on || c.holdPass;
    e.beyondTolerance = beyondToleranceBand(c.params, c.fit.value);
    e.judgedAgainstNull = cal.on;
    addLeftOut(e, c.leftOut);
    return e;
}

// Excluded effects that could stand in for the named one: excluding the
// cause must not make its stand-in the confident answer (on the blind
// harness, entrained air excluded on a ±2 % vehicle had a valve dead
// time named with high confidence). Each excluded effect is screened
// on the training files (only now: a diagnosis that names nothing or
// excludes nothing pays no replay for it) and is a stand-in when its
// screen predicts at least (1 − confidenceMargin) of the named
// effect's own screened training gain.
Json standInsFor(const Candidate* best, const std::string& verdictName, const FileSet& files, const Nominal& nom,
                 double detectThr, const DiagnosisOptions& o) {
    const Eigen::VectorXd& z0 = nom.z0;
    Json standIns = Json::array();
    const double cost0 = 0.5 * z0.squaredNorm();
    const double bestGain = cost0 > 0 ? 1 - best->screenCost / cost0 : 0.0;
    if (!o.exclude.empty() && bestGain > 0) {  // no screened gain: nothing can stand in
        std::vector<Candidate> shadows;
        for (const std::string& name : o.exclude) shadows.push_back(candidateOf(findEffect(name, "--exclude")));
        say(o, fmt::format("screening the {} excluded effect(s) as stand-ins for {}", shadows.size(), verdictName));
        screen(shadows, files.train, nom.z0, detectThr, o);
        for (const Candidate& sh : shadows) {
            if (!sh.error.empty()) continue;
            const double g = 1 - sh.screenCost / cost0;
            if (g >= (1 - o.confidenceMargin) * bestGain)
                standIns.push_back({{"effect", sh.effect->name}, {"screen_gain", g}, {"named_screen_gain", bestGain}});
        }
    }
    return standIns;
}

/** The verdict naming `best`, which passes the verdict's tests. */
Json namedVerdict(const Verdict& v, const Screening& scr, const std::vector<std::size_t>& ranked, const FileSet& files,
                  const Nominal& nom, const CellIndex& cells, const Calibration& cal, const DiagnosisOptions& o) {
    const Candidate* best = v.best;
    const std::string& verdictName = v.name;
    const LeftOut& bestLeftOut = v.bestLeftOut;
    const std::vector<Candidate>& cands = scr.cands;
    Json verdict;
    const Json params = fittedParams(*best);
    // The fitted candidates in ranking order: `best` is the first.
    std::vector<const Candidate*> fittedC;
    std::vector<VerdictStanding> standing;
    for (std::size_t idx : ranked)
        if (cands[idx].fitted) {
            fittedC.push_back(&cands[idx]);
            standing.push_back(
                {rankShrink(cands[idx], o), passesVerdictTests(evidenceOf(cands[idx], nom, files, cal, o), o)});
        }
    // Confidence: the margin over the runner-up's shrink.
    const double second = fittedC.size() > 1 ? std::max(0.0, rankShrink(*fittedC[1], o)) : 0.0;
    // Candidates these files cannot tell from the named one (calibrated,
    // entrained air and valve dead time on one vehicle: held-out shrink
    // 0.363 vs 0.366): named so the engineer tests them apart.
    Json ambiguous = Json::array();
    for (std::size_t k : notToldApart(standing, 0, o.confidenceMargin)) {
        const Candidate& c = *fittedC[k];
        ambiguous.push_back({{"effect", c.effect->name},
                             {"params", fittedParams(c)},
                             {"holdout_shrink", c.shrink},
                             {"holdout_excess_shrink", c.excessShrink}});
    }
    const Json standIns = standInsFor(best, verdictName, files, nom, scr.detectThr, o);
    const double gain = 1 - best->trainCost / best->trainCostNominal;
    const std::vector<std::string> atEdge = paramsAtRangeEdge(best->params, best->fit.value);
    verdict = {
        {"effect", verdictName},
        {"params", params},
        {"holdout_shrink", best->shrink},
        {"holdout_excess_shrink", best->excessShrink},
        {"training_gain", gain},
        {"training_excess_shrink", excessShrinkOf(best->trainGapBefore, best->trainGapAfter)},
        {"confidence",
         rankShrink(*best, o) - second >= o.confidenceMargin && atEdge.empty() && standIns.empty() ? "high" : "low"},
        {"runner_up_shrink", second},
        {"ambiguous_with", ambiguous},
        {"excluded_stand_ins", standIns},
        {"at_range_edge", atEdge},
        {"left_out_cell", leftOutJson(cells, bestLeftOut)}};
    if (cal.on) {
        verdict["holdout_shrink_vs_nominal"] = best->shrinkVsNominal;
        verdict["holdout_gap_nuisance_only"] = best->holdBefore;
        verdict["holdout_gap_after"] = best->holdAfter;
        verdict["scale"] = best->alphaCal;
        verdict["scale_std_error"] = best->alphaStd;
    }
    return verdict;
}

/** The verdict when no candidate passes: `none` or `unexplained`, and why. */
Json unnamedVerdict(Verdict& v, bool failsOnOneCell, const FileSet& files, const Nominal& nom, const CellIndex& cells,
                    const Calibration& cal, const DiagnosisOptions& o) {
    const Candidate* best = v.best;
    std::string& verdictName = v.name;
    const LeftOut& bestLeftOut = v.bestLeftOut;
    const CalFit& nullFit = cal.nullFit;
    const Eigen::VectorXd& z0 = nom.z0;
    const double holdGap0 = nom.holdGap0;
    const std::vector<Prepared>& holdP = files.hold;
    Json verdict;
    const double trainGap = cal.on ? rms(nullFit.z) : rms(z0);
    const double holdGapV = cal.on ? (holdP.empty() ? trainGap : pooledRms(nullFit.holdZ)) : holdGap0;
    const NominalEvidence& ne = nom.evidence;
    // Events or cells beyond noise and tolerance are a gap too, however small the global RMS.
    std::string alt;
    if (!cal.on)
        for (const auto& [set, name] : {std::pair{&ne.train, "training"}, std::pair{&ne.hold, "held-out"}}) {
            if (set->eventsSignificant)
                alt += fmt::format("; the {} events' offsets (RMS {:.3g} σ, p = {:.2g})", name, set->eventGap,
                                   set->eventP);
            if (set->localSignificant)
                alt += fmt::format("; the {} strongest cell (p = {:.2g} over the cells)", name, set->localP);
        }
    verdictName = std::max(holdGapV, trainGap) <= o.noneGap && alt.empty() ? "none" : "unexplained";
    if (!alt.empty()) alt = " beyond noise and tolerance" + alt;
    std::string oneCell;
    if (failsOnOneCell) {
        const bool holdFails = excessShrinkOf(bestLeftOut.hold.gapBefore, bestLeftOut.hold.gapAfter) < o.minShrink;
        const LeftOutCell& c = holdFails ? bestLeftOut.hold : bestLeftOut.train;
        oneCell = fmt::format(
            "; {} passes every test but rests on one cell: without {} ({:.0f} % of its {} "
            "reduction) the {} gap {:.3g} → {:.3g} shrinks by {:.0f} % of its excess",
            best->effect->name, cellText(cells, c), 100 * c.reduction, holdFails ? "held-out" : "training",
            holdFails ? "held-out" : "training", c.gapBefore, c.gapAfter,
            100 * excessShrinkOf(c.gapBefore, c.gapAfter));
    }
    verdict = {{"effect", verdictName},
               {"params", Json::object()},
               {"holdout_shrink", best ? best->shrink : 0.0},
               {"holdout_excess_shrink", best ? best->excessShrink : 0.0},
               {"holdout_gap", holdGapV},
               {"training_gap", trainGap},
               {"best_candidate", best ? Json(best->effect->name) : Json(nullptr)},
               {"rests_on_one_cell", failsOnOneCell},
               {"left_out_cell", leftOutJson(cells, bestLeftOut)},
               {"reason",
                verdictName == "none"
                    ? fmt::format("training gap {:.3g} and held-out gap {:.3g} are within {:.3g} (sensor noise "
                                  "and parameter tolerance) and no candidate passes",
                                  trainGap, holdGapV, o.noneGap)
                    : fmt::format("no allowed effect removes the gap{}{} (best: {}, training gain {:.0f} %, "
                                  "training excess shrink {:.0f} %, held-out shrink {:.0f} %)",
                                  cal.on ? " left by the nuisance-only null" : "", alt, best ? best->effect->name : "-",
                                  best ? 100 * (1 - best->trainCost / best->trainCostNominal) : 0.0,
                                  best ? 100 * excessShrinkOf(best->trainGapBefore, best->trainGapAfter) : 0.0,
                                  100 * (best ? best->shrink : 0.0)) +
                          oneCell}};
    return verdict;
}

/** A training-evidenced candidate the held-out files cannot test (issue 38):
nothing beyond noise and tolerance in them with or without it, and its
signature there below what they could see (detectThr). The one of least
training cost is named with low confidence. */
const Candidate* untestedByHoldout(const Screening& scr, const FileSet& files, const Nominal& nom,
                                   const Calibration& cal, const DiagnosisOptions& o) {
    const NominalEvidence& ne = nom.evidence;
    if (cal.on || files.hold.empty() || ne.hold.significant() || !ne.train.significant()) return nullptr;
    const Eigen::VectorXd hz0 = concat(nom.holdZ);
    const Candidate* pick = nullptr;
    for (const Candidate& c : scr.cands) {
        if (!c.fitted) continue;
        const NamingEvidence e = evidenceOf(c, nom, files, cal, o);
        const bool trainGlobal = e.trainingGlobalSignificant && explainsItsTrainingGap(e, o);
        if (!(e.bicPass && e.beyondTolerance && (trainGlobal || e.trainingAltShrink >= o.minShrink))) continue;
        if (e.holdoutAfterSignificant) continue;  // the held-out files see something with it: not untested
        const Eigen::VectorXd hz = concat(c.holdZ);
        if (hz.size() != hz0.size() || rms(hz - hz0) >= scr.detectThr) continue;
        if (!pick || c.trainCost < pick->trainCost) pick = &c;
    }
    return pick;
}

/** What the held-out files saw of `c` (its signature on each) and which manoeuvre would test it. */
Json untestedJson(const Candidate& c, const FileSet& files, const Nominal& nom) {
    Json held = Json::array();
    for (std::size_t j = 0; j < files.hold.size(); ++j)
        held.push_back({{"file", files.hold[j].file->path},
                        {"scenario", files.hold[j].file->base.name},
                        {"signature", rms(c.holdZ[j] - nom.holdZ[j])}});
    std::string would = "-";
    double most = -1;
    Eigen::Index off = 0;
    for (std::size_t j = 0; j < files.train.size(); ++j) {
        const Eigen::Index n = nom.trainZ[j].size();
        const double sig = c.trainZ.size() >= off + n ? rms(c.trainZ.segment(off, n) - nom.trainZ[j]) : 0.0;
        if (sig > most) {
            most = sig;
            would = files.train[j].file->base.name;
        }
        off += n;
    }
    return {{"files", held},
            {"would_test", would},
            {"training_signature", most},
            {"reason", fmt::format("the held-out records show nothing beyond noise and tolerance with or without {} "
                                   "and its signature on them is below what they can see; held-out records of the {} "
                                   "manoeuvre (its signature on training {:.3g} σ_tot) would test it",
                                   c.effect->name, would, most)}};
}

}  // namespace

Verdict decideVerdict(const Screening& scr, const std::vector<std::size_t>& ranked, const FileSet& files,
                      const Nominal& nom, const CellIndex& cells, const Calibration& cal, const DiagnosisOptions& o) {
    const std::vector<Candidate>& cands = scr.cands;
    Verdict v;
    const Candidate*& best = v.best;
    for (std::size_t idx : ranked)
        if (cands[idx].fitted) {
            best = &cands[idx];
            break;
        }
    const NamingEvidence bestEvidence = best ? evidenceOf(*best, nom, files, cal, o) : NamingEvidence{};
    const bool bestPasses = best && passesVerdictTests(bestEvidence, o);
    v.bestLeftOut = best ? best->leftOut : LeftOut{};
    // Whether the best candidate fails on its left-out cell alone: it passes
    // every test until one set's strongest cell is left out.
    bool failsOnOneCell = false;
    if (best && !bestPasses) {
        NamingEvidence whole = bestEvidence;
        whole.trainingRestBefore = whole.trainingRestAfter = whole.holdoutRestBefore = whole.holdoutRestAfter = NAN;
        failsOnOneCell = passesVerdictTests(whole, o);
    }
    const Candidate* untested = bestPasses ? nullptr : untestedByHoldout(scr, files, nom, cal, o);
    if (bestPasses) {
        v.name = best->effect->name;
        v.json = namedVerdict(v, scr, ranked, files, nom, cells, cal, o);
    } else if (untested) {
        v.best = untested;
        v.bestLeftOut = untested->leftOut;
        v.name = untested->effect->name;
        v.json = namedVerdict(v, scr, ranked, files, nom, cells, cal, o);
        v.json["confidence"] = "low";
        v.json["holdout_could_not_test"] = untestedJson(*untested, files, nom);
    } else {
        v.json = unnamedVerdict(v, failsOnOneCell, files, nom, cells, cal, o);
    }
    return v;
}

}  // namespace diagnosis_internal

std::vector<std::string> paramsAtRangeEdge(const std::vector<const EffectParam*>& ps,
                                           const std::vector<double>& values) {
    std::vector<std::string> out;
    for (std::size_t k = 0; k < ps.size(); ++k) {
        const EffectParam& e = *ps[k];
        const int side = boundSide(values[k], e.min, e.max);
        if ((side < 0 && e.min != e.off) || (side > 0 && e.max != e.off)) out.push_back(e.name);
    }
    return out;
}

// A gap g (RMS of z, floor 1 for a right model) holds √(g² − 1) beyond the
// floor, and a correction can remove only that part (a perfect one leaves
// g ≈ 1, a raw shrink of only 1 − 1/g).
double excessShrinkOf(double before, double after) {
    const double eb = std::sqrt(std::max(before * before - 1, 0.0));
    const double ea = std::sqrt(std::max(after * after - 1, 0.0));
    return eb > 0 ? 1 - ea / eb : 0.0;
}

LeftOutCell leaveOneCellOut(const Eigen::VectorXd& before, const Eigen::VectorXd& after,
                            const std::vector<int>& cellOf) {
    if (before.size() != after.size() || std::size_t(before.size()) != cellOf.size())
        throw std::invalid_argument("leaveOneCellOut: before, after and cellOf differ in length");
    std::map<int, double> gain;
    double total = 0;
    for (Eigen::Index r = 0; r < before.size(); ++r) {
        const double g = before[r] * before[r] - after[r] * after[r];
        total += g;
        if (cellOf[std::size_t(r)] >= 0) gain[cellOf[std::size_t(r)]] += g;
    }
    LeftOutCell out;
    double most = 0;
    for (const auto& [cell, g] : gain)
        if (g > most) {
            most = g;
            out.cell = cell;
        }
    out.reduction = total > 0 ? most / total : 0.0;
    double b2 = 0, a2 = 0;
    long n = 0;
    for (Eigen::Index r = 0; r < before.size(); ++r)
        if (out.cell < 0 || cellOf[std::size_t(r)] != out.cell) {
            b2 += before[r] * before[r];
            a2 += after[r] * after[r];
            ++n;
        }
    out.gapBefore = n ? std::sqrt(b2 / double(n)) : 0.0;
    out.gapAfter = n ? std::sqrt(a2 / double(n)) : 0.0;
    return out;
}

namespace {
/** A set's excess shrink without its strongest cell passes (NaN: the rest was not checked, a caller without cells). */
bool restPasses(double before, double after, const DiagnosisOptions& o) {
    return std::isnan(before) || excessShrinkOf(before, after) >= o.minShrink;
}
}  // namespace

bool explainsItsTrainingGap(const NamingEvidence& e, const DiagnosisOptions& o) {
    return excessShrinkOf(e.trainingGapBefore, e.trainingGapAfter) >= o.minShrink &&
           restPasses(e.trainingRestBefore, e.trainingRestAfter, o);
}

bool passesVerdictTests(const NamingEvidence& e, const DiagnosisOptions& o) {
    const bool holdSignificant = e.judgedAgainstNull || e.holdoutGapBefore > o.noneGap;
    const bool common = e.bicPass && e.holdoutPass && e.beyondTolerance;
    // The training test asks the fit to explain its own files, not that they be beyond noneGap.
    const bool trainGlobal = explainsItsTrainingGap(e, o);
    if (holdSignificant)
        return common && trainGlobal && excessShrinkOf(e.holdoutGapBefore, e.holdoutGapAfter) >= o.minShrink &&
               restPasses(e.holdoutRestBefore, e.holdoutRestAfter, o);
    if (!e.holdoutAltSignificant) return false;
    // The held-out evidence lies in the events or the strongest cells, not in the global gap.
    const bool trainAlt = e.trainingAltShrink >= o.minShrink && e.trainingGapAfter <= e.trainingGapBefore + kNoHarmGap;
    return common && (trainGlobal || trainAlt) && e.holdoutAltShrink >= o.minShrink &&
           e.holdoutGapAfter <= e.holdoutGapBefore + kNoHarmGap;
}

std::vector<std::size_t> notToldApart(const std::vector<VerdictStanding>& c, std::size_t best, double margin) {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < c.size(); ++k)
        if (k != best && c[k].passes && c[best].holdoutShrink - c[k].holdoutShrink < margin) out.push_back(k);
    return out;
}

}  // namespace amt
