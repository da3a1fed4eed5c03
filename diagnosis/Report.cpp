// Report: report.json (files, where, ranking, verdict, evaluated, how far, settings),
// report.md and the worst training cells' traces, from every stage's result.
#include "diagnosis/Stages_internal.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace amt::diagnosis_internal {

namespace {

std::string fmtParams(const Candidate& c, const std::vector<double>& x) {
    std::string s;
    for (std::size_t k = 0; k < c.params.size(); ++k)
        s += fmt::format("{}{}={:.4g}", k ? "," : "", c.params[k]->name, x[k]);
    return s;
}

/** A candidate's entry of the ranking. */
Json candidateJson(const Candidate& c, const Screening& scr, const CellIndex& cells, const Calibration& cal) {
    const double detectThr = scr.detectThr;
    const std::vector<std::string>& nKeys = cal.nKeys;
    Json j = {{"effect", c.effect->name},
              {"subsystem", c.effect->subsystem},
              {"screen_cost", std::isfinite(c.screenCost) ? Json(c.screenCost) : Json(nullptr)},
              {"fitted", c.fitted}};
    if (!c.screenValues.empty()) j["screen_value"] = c.screenValues.front();  // the screened size kept
    if (!c.signature.empty()) {
        Json sig = Json::array();
        for (const auto& [m, s] : c.signature) sig.push_back({{"magnitude", m}, {"rms", s}});
        Json det = {{"signature", sig},
                    {"threshold", detectThr},
                    {"magnitude", std::isfinite(c.detectable) ? Json(c.detectable) : Json(nullptr)}};
        auto valuesAt = [&](double m) {
            Json v = Json::object();
            for (const EffectParam* ep : c.params) v[ep->name] = valueAtMagnitude(*ep, m);
            return v;
        };
        if (std::isfinite(c.detectable)) det["values"] = valuesAt(c.detectable);
        if (twoSided(*c.params.front())) {  // screened below off too: the smallest size seen on that side
            det["magnitude_negative"] =
                std::isfinite(c.detectableNegative) ? Json(-c.detectableNegative) : Json(nullptr);
            if (std::isfinite(c.detectableNegative)) det["values_negative"] = valuesAt(-c.detectableNegative);
        }
        j["detectability"] = det;
    }
    if (!c.error.empty()) j["error"] = c.error;
    if (c.fitted) {
        j["params"] = fittedParams(c);
        j["holdout_gap_before"] = c.holdBefore;
        j["holdout_gap_after"] = c.holdAfter;
        j["shrink"] = c.shrink;
        j["excess_shrink"] = c.excessShrink;
        j["bic_pass"] = c.bicPass;
        j["training_gain"] = c.trainCostNominal > 0 ? 1 - c.trainCost / c.trainCostNominal : 0.0;
        j["training_gap_before"] = c.trainGapBefore;
        j["training_gap_after"] = c.trainGapAfter;
        j["training_excess_shrink"] = excessShrinkOf(c.trainGapBefore, c.trainGapAfter);
        j["left_out_cell"] = leftOutJson(cells, c.leftOut);
        if (c.tolNull.draws > 0)
            j["tolerance_null"] = {{"gain_mean", c.tolNull.mean},
                                   {"gain_sd", c.tolNull.sd},
                                   {"draws", c.tolNull.draws},
                                   {"shrink", c.tolShrink}};
        j["evaluations"] = c.fit.evaluations;
        j["warnings"] = c.fit.warnings;
    }
    if (std::isfinite(c.screenCal)) j["screen_cost_calibrated"] = c.screenCal;
    if (c.calFitted) {
        Json u = Json::object();
        for (std::size_t k = 0; k < nKeys.size(); ++k) u[nKeys[k]] = c.uCal[Eigen::Index(k)];
        j["calibrated"] = {{"scale", c.alphaCal},
                           {"scale_std_error", c.alphaStd},
                           {"nuisance", u},
                           {"training_chi2", c.chi2Cal},
                           {"training_prior", c.priorCal},
                           {"holdout_gap_nominal", c.holdNominalCal},
                           {"holdout_gap_nuisance_only", c.holdBefore},
                           {"shrink_vs_nominal", c.shrinkVsNominal},
                           {"holdout_pass", c.holdPass}};
    }
    return j;
}

Json rankingJson(const ReportInputs& in) {
    Json ranking = Json::array();
    for (std::size_t idx : in.ranked) ranking.push_back(candidateJson(in.scr.cands[idx], in.scr, in.cells, in.cal));
    return ranking;
}

/** How far: per signal × phase on the held-out files, before and after. */
Json howFarCells(const ReportInputs& in) {
    const Candidate* best = in.verdict.best;
    const std::string& verdictName = in.verdict.name;
    const std::vector<Prepared>& holdP = in.files.hold;
    const std::vector<Eigen::VectorXd>& holdZ0 = in.nom.holdZ;
    const Calibration& cal = in.cal;
    const std::vector<Eigen::VectorXd>& holdZ0c = cal.holdZ0c;
    const CalFit& nullFit = cal.nullFit;
    Json howFar = Json::array();
    if (best && verdictName == best->effect->name && !holdP.empty()) {
        for (std::size_t h = 0; h < holdP.size(); ++h) {
            const Prepared& f = holdP[h];
            // Calibrated: before = nominal model, both in σ_cal units, plus the nuisance-only null.
            const auto before = cellGaps(f, cal.on ? holdZ0c[h] : holdZ0[h]);
            const auto after = cellGaps(f, best->holdZ[h]);
            const auto nullG = cal.on && h < nullFit.holdZ.size() ? cellGaps(f, nullFit.holdZ[h]) : before;
            for (std::size_t k = 0; k < f.outputs.size(); ++k)
                for (std::size_t ph = 0; ph < f.phases.phases().size(); ++ph)
                    if (before[k][ph] >= 0) {
                        Json cell = {{"file", f.file->path},
                                     {"signal", f.outputs[k]},
                                     {"phase", f.phases.phases()[ph].name},
                                     {"gap_before", before[k][ph]},
                                     {"gap_after", after[k][ph]}};
                        if (cal.on) cell["gap_nuisance_only"] = nullG[k][ph];
                        howFar.push_back(cell);
                    }
        }
    }
    return howFar;
}

/** Traces of the worst training cells: measured, nominal, corrected. */
void addTraces(DiagnosisResult& out, const ReportInputs& in, const DiagnosisOptions& o) {
    const Candidate* best = in.verdict.best;
    const std::string& verdictName = in.verdict.name;
    const std::vector<Prepared>& trainP = in.files.train;
    const std::vector<GapCell>& sorted = in.where.sorted;
    const Calibration& cal = in.cal;
    const std::vector<std::string>& nKeys = cal.nKeys;
    const int threads = o.threads;
    const Candidate* corr = (best && verdictName == best->effect->name) ? best : nullptr;
    std::vector<MeasuredData> corrected;
    if (corr && cal.on) {
        Eigen::VectorXd th(Eigen::Index(1 + nKeys.size()));
        th[0] = corr->alphaCal;
        th.tail(Eigen::Index(nKeys.size())) = corr->uCal;
        replayCal(cal, in.files, 0, 1, corr, th, &corrected);
    } else if (corr) {
        stacked(trainP, corr, corr->fit.value, threads, nullptr, &corrected);
    }
    std::set<std::string> done;
    for (const GapCell& c : sorted) {
        if (done.size() >= 3) break;
        if (!done.insert(c.channel).second) continue;
        const Prepared& f = trainP.front();
        if (std::find(f.outputs.begin(), f.outputs.end(), c.channel) == f.outputs.end()) continue;
        DiagnosisResult::Trace t{f.file->path,
                                 c.channel,
                                 c.phase,
                                 f.file->data.time(),
                                 f.meas(c.channel),
                                 f.nominal.channel(c.channel).values,
                                 {}};
        if (corr) t.corrected = corrected.front().channel(c.channel).values;
        out.traces.push_back(std::move(t));
    }
}

Json reportJson(const ReportInputs& in, const Json& ranking, const Json& howFar, const DiagnosisOptions& o) {
    const Candidate* best = in.verdict.best;
    const std::string& verdictName = in.verdict.name;
    const double holdGap0 = in.nom.holdGap0;
    const Calibration& cal = in.cal;
    const Json& calJson = cal.json;
    const std::vector<std::string>& nKeys = cal.nKeys;
    const double holdGap0c = cal.holdGap0c;
    const double sPrior = cal.sPrior;
    Json files = Json::array();
    for (const Prepared& f : in.files.all)
        files.push_back({{"file", f.file->path},
                         {"role", f.role},
                         {"scenario", f.file->base.name},
                         {"samples", f.file->data.numSamples()},
                         {"outputs", f.outputs},
                         {"phases", f.phases.toJson()}});
    Json report = {{"files", files},
                   {"excluded", o.exclude},
                   {"where", in.where.json},
                   {"ranking", ranking},
                   {"verdict", in.verdict.json},
                   {"evaluated", in.evaluated},
                   {"how_far",
                    {{"holdout_gap_before", holdGap0},
                     {"holdout_gap_after", best && verdictName == best->effect->name ? best->holdAfter : holdGap0},
                     {"cells", howFar}}},
                   {"settings",
                    {{"tolerance_samples", o.toleranceSamples},
                     {"tolerance_window", o.toleranceWindow},
                     {"tolerance_spread", o.toleranceSpread},
                     {"tolerance_from_covariance", o.toleranceCovariance.keys},
                     {"screen_sizes", o.screenSizes},
                     {"refine", o.refine},
                     {"min_shrink", o.minShrink},
                     {"none_gap", o.noneGap},
                     {"max_evaluations", o.maxEvaluations},
                     {"calibrate", o.calibrate},
                     {"rank_by", rankByTolerance(o) ? "tolerance_corrected" : "holdout_shrink"},
                     {"tolerance_null_sds", o.toleranceNullSds},
                     {"evidence_alpha", o.evidenceAlpha}}}};
    if (cal.on) {
        report["calibration"] = calJson;
        report["how_far"]["calibrated"] = {
            {"holdout_gap_nominal", holdGap0c},
            {"holdout_gap_nuisance_only", calJson["holdout_gap_nuisance_only"]},
            {"holdout_gap_after", best && verdictName == best->effect->name
                                      ? best->holdAfter
                                      : calJson["holdout_gap_nuisance_only"].get<double>()}};
        report["settings"]["nuisance"] = nKeys;
        report["settings"]["nuisance_prior_sd"] = sPrior;
        report["settings"]["calibration_iterations"] = o.calibrationIterations;
        report["settings"]["calibration_refresh"] = o.calibrationRefresh;
    }
    return report;
}

/** report.md: the verdict. */
std::string mdVerdict(const ReportInputs& in, const DiagnosisOptions& o) {
    const Candidate* best = in.verdict.best;
    const Json& verdict = in.verdict.json;
    const LeftOut& bestLeftOut = in.verdict.bestLeftOut;
    const Calibration& cal = in.cal;
    const Json& calJson = cal.json;
    const std::vector<std::string>& nKeys = cal.nKeys;
    const double holdGap0c = cal.holdGap0c;
    const double sPrior = cal.sPrior;
    std::string md = fmt::format("## Verdict: **{}**\n\n", in.verdict.name);
    if (verdict.contains("reason"))
        md += verdict["reason"].get<std::string>() + ".\n\n";
    else {
        md += fmt::format("Held-out gap {:.3g} → {:.3g} (shrink {:.0f} %), confidence {}.\n\n", best->holdBefore,
                          best->holdAfter, 100 * best->shrink, verdict["confidence"].get<std::string>());
        for (std::size_t k = 0; k < best->params.size(); ++k)
            md += fmt::format("- {} = {:.4g} ± {:.2g} {}{}\n", best->params[k]->key, best->fit.value[k],
                              best->fit.stdError[k], best->params[k]->unit,
                              best->stdErrorTolerance.size() == best->params.size()
                                  ? fmt::format(" (noise {:.2g}, the unit's tolerance {:.2g})", best->stdErrorNoise[k],
                                                best->stdErrorTolerance[k])
                                  : "");
        if (bestLeftOut.checked)
            md += fmt::format(
                "- without its strongest cell ({}, {:.0f} % of the held-out reduction) the held-out gap "
                "{:.3g} → {:.3g}, the training gap {:.3g} → {:.3g} without {}: its signature is more than "
                "one cell\n",
                cellText(in.cells, bestLeftOut.hold), 100 * bestLeftOut.hold.reduction, bestLeftOut.hold.gapBefore,
                bestLeftOut.hold.gapAfter, bestLeftOut.train.gapBefore, bestLeftOut.train.gapAfter,
                cellText(in.cells, bestLeftOut.train));
        for (const Json& a : verdict["ambiguous_with"]) {
            std::string vals;
            for (const auto& [name, v] : a["params"].items())
                vals += fmt::format("{}{} = {:.4g} {}", vals.empty() ? "" : ", ", name, v["value"].get<double>(),
                                    v["unit"].get<std::string>());
            md += fmt::format(
                "- **not told apart from {}** ({}): it passes every test too and its held-out shrink "
                "{:.0f} % is within {:.0f} points of this one's; a manoeuvre or channel that separates "
                "the two decides (confidence low)\n",
                a["effect"].get<std::string>(), vals, 100 * a["holdout_shrink"].get<double>(),
                100 * o.confidenceMargin);
        }
        for (const Json& a : verdict["excluded_stand_ins"])
            md += fmt::format(
                "- **may stand in for the excluded {}**: on these training files its screen predicts "
                "{:.0f} % of the gap's cost away against {:.0f} % for this effect; excluding it does "
                "not make this effect the cause (confidence low)\n",
                a["effect"].get<std::string>(), 100 * a["screen_gain"].get<double>(),
                100 * a["named_screen_gain"].get<double>());
        if (verdict.contains("holdout_could_not_test"))
            md += "- **the held-out records could not test it** (confidence low): " +
                  verdict["holdout_could_not_test"]["reason"].get<std::string>() + "\n";
        for (const auto& name : verdict["at_range_edge"])
            md += fmt::format(
                "- {} lies at an edge of its plausible range: the data ask for more than this effect "
                "gives, so another effect may stand in for the cause (confidence low; the ± is not "
                "reliable at a bound).\n",
                name.get<std::string>());
        md += "\n";
    }
    if (cal.on)
        md += fmt::format(
            "Nuisance calibration ({} keys, prior sd {:.3g} relative): held-out gap nominal {:.3g}, "
            "nuisance-only {:.3g} (σ_cal units); a candidate's shrink is measured against the "
            "nuisance-only null.\n\n",
            nKeys.size(), sPrior, holdGap0c, calJson["holdout_gap_nuisance_only"].get<double>());
    return md;
}

/** report.md: where the gap lies. */
std::string mdWhere(const ReportInputs& in) {
    const Where& where = in.where;
    const std::vector<GapCell>& sorted = where.sorted;
    const GapCell& top = sorted.front();
    const std::string& subsystem = where.subsystem;
    const Json& eventFlags = where.json["event_flags"];
    std::string md;
    md += fmt::format("## Where\n\nLargest gap: **{}** in **{}** ({:.3g}), subsystem **{}**.\n\n", top.channel,
                      top.phase, std::sqrt(top.sum / double(top.n)), subsystem);
    md += "| signal | phase | gap | after event alignment |\n|---|---|---|---|\n";
    for (std::size_t k = 0; k < std::min<std::size_t>(12, sorted.size()); ++k)
        md += fmt::format("| {} | {} | {:.3g} | {:.3g} |\n", sorted[k].channel, sorted[k].phase,
                          std::sqrt(sorted[k].sum / double(sorted[k].n)),
                          std::sqrt(sorted[k].alignedSum / double(sorted[k].n)));
    md += "\nEvent timing (measured − nominal):\n\n";
    for (const Json& f : where.json["events"])
        for (const auto& [name, e] : f["events"].items())
            md += fmt::format("- {} {}: {:+.1f} ms (tolerance ±{:.1f} ms; {:+.2g} σ)\n", f["file"].get<std::string>(),
                              name, 1e3 * e["offset_s"].get<double>(), 1e3 * e["tolerance_s"].get<double>(),
                              e["offset_sigma"].get<double>());
    // The tests beside the global gap: the events' offsets and the strongest cells.
    const Json& ev = where.json["evidence"];
    md += fmt::format("\nEvidence beside the global gap (false-alarm level {:g}):\n\n", ev["alpha"].get<double>());
    for (const char* set : {"training", "holdout"}) {
        if (ev[set].is_null()) continue;
        const Json& e = ev[set];
        md += fmt::format("- {}: global gap {:.3g}{}; events RMS {:.3g} σ (p = {:.2g}){}; strongest cell p = {:.2g}{}",
                          set, e["global_gap"].get<double>(), e["global_significant"].get<bool>() ? " **beyond**" : "",
                          e["event_gap"].get<double>(), e["event_p"].get<double>(),
                          e["events_significant"].get<bool>() ? " **beyond**" : "", e["local_p"].get<double>(),
                          e["local_significant"].get<bool>() ? " **beyond**" : "");
        for (const Json& c : e["strongest_cells"])
            if (c["significant"].get<bool>())
                md += fmt::format("; {} {} in {} ({}, gap {:.3g})", c["file"].get<std::string>(),
                                  c["signal"].get<std::string>(), c["phase"].get<std::string>(),
                                  c["subsystem"].get<std::string>(), c["gap"].get<double>());
        md += "\n";
    }
    if (!eventFlags.empty()) {
        md += "\nShift events beyond the parameter tolerance (those files' gaps are dominated by timing):\n\n";
        for (const Json& e : eventFlags) md += "- " + e["message"].get<std::string>() + "\n";
    }
    return md;
}

/** report.md: the candidates and what the training files can see of each. */
std::string mdCandidates(const ReportInputs& in, const DiagnosisOptions& o) {
    const std::vector<Candidate>& cands = in.scr.cands;
    const double detectThr = in.scr.detectThr;
    std::string md;
    for (std::size_t idx : in.ranked) {
        const Candidate& c = cands[idx];
        if (c.fitted)
            md += fmt::format("| {} | yes | {} | {:.3g} → {:.3g} | {:.3g} | {:.3g} | {:.0f} % | {} |\n", c.effect->name,
                              fmtParams(c, c.fit.value), c.trainGapBefore, c.trainGapAfter, c.holdBefore, c.holdAfter,
                              100 * c.shrink, c.bicPass ? "pass" : "fail");
        else
            md +=
                fmt::format("| {} | screened | | | | | | {} |\n", c.effect->name, c.error.empty() ? "" : "run failed");
    }
    md += fmt::format(
        "\n## What the training files can see\n\nAn effect's signature is the RMS change it makes to the "
        "training residuals, in σ_tot; from {:.3g} on, the effect alone lifts the gap of a vehicle within its "
        "tolerance to {:.3g}, where the verdict stops saying `none`. Smaller effects of these kinds are not "
        "told apart from noise and tolerance by these files.\n\n"
        "| effect | signature at the screened sizes (× typical: σ_tot) | smallest size seen |\n|---|---|---|\n",
        detectThr, o.noneGap);
    for (std::size_t idx : in.ranked) {
        const Candidate& c = cands[idx];
        if (c.signature.empty()) continue;
        std::string sig;
        for (const auto& [m, s] : c.signature) sig += fmt::format("{}{:.3g}: {:.3g}", sig.empty() ? "" : ", ", m, s);
        auto seenAt = [&](double m) {
            if (!std::isfinite(m)) return std::string("not within the catalogue range");
            std::string v;
            for (const EffectParam* ep : c.params)
                v += fmt::format("{}{} = {:.3g} {}", v.empty() ? "" : ", ", ep->name, valueAtMagnitude(*ep, m),
                                 ep->unit);
            return fmt::format("{:.3g} × typical ({})", m, v);
        };
        std::string seen = seenAt(c.detectable);
        if (twoSided(*c.params.front()))
            seen = "above off: " + seen +
                   "; below off: " + seenAt(std::isfinite(c.detectableNegative) ? -c.detectableNegative : NAN);
        md += fmt::format("| {} | {} | {} |\n", c.effect->name, sig, seen);
    }
    return md;
}

/** report.md: the given hypotheses (DiagnosisOptions::evaluate). */
std::string mdGiven(const Json& evaluated) {
    if (evaluated.empty()) return "";
    std::string md;
    md +=
        "\n## Given hypotheses (evaluated as given, not fitted)\n\n| effect spec | training gap | held-out gap "
        "before → after | shrink | beyond the floor | passes the verdict's tests |\n|---|---|---|---|---|---|\n";
    for (const Json& e : evaluated)
        md += e.contains("error")
                  ? fmt::format("| {} | run failed: {} | | | | |\n", e["spec"].get<std::string>(),
                                e["error"].get<std::string>())
                  : fmt::format("| {} | {:.3g} → {:.3g} | {:.3g} → {:.3g} | {:.0f} % | {:.0f} % | {} |\n",
                                e["spec"].get<std::string>(), e["training_gap_before"].get<double>(),
                                e["training_gap"].get<double>(), e["holdout_gap_before"].get<double>(),
                                e["holdout_gap_after"].get<double>(), 100 * e["shrink"].get<double>(),
                                100 * e["excess_shrink"].get<double>(),
                                e["passes_verdict_tests"].get<bool>() ? "yes" : "no");
    return md;
}

}  // namespace

DiagnosisResult writeReport(const ReportInputs& in, const DiagnosisOptions& o) {
    DiagnosisResult out;
    const Json ranking = rankingJson(in);
    const Json howFar = howFarCells(in);
    addTraces(out, in, o);
    out.report = reportJson(in, ranking, howFar, o);
    // report.md
    std::string md = "# Sim-to-real gap diagnosis\n\n";
    md += fmt::format(
        "Training files: {}; held-out files: {}. Gaps are RMS of (measured − model) in units of "
        "sqrt(σ_sensor² + σ_tolerance²): about 1 for a model that is right within its parameter tolerance.\n\n",
        in.numTrain, in.numHoldout);
    md += mdVerdict(in, o);
    md += mdWhere(in);
    md +=
        "\n## Which: candidates\n\n| effect | fitted | params | training gap before → after | held-out before | after "
        "| shrink | BIC |\n|---|---|---|---|---|---|---|---|\n";
    md += mdCandidates(in, o);
    md += mdGiven(in.evaluated);
    out.report["markdown"] = nullptr;
    out.report.erase("markdown");
    out.markdown = md;
    return out;
}

}  // namespace amt::diagnosis_internal
