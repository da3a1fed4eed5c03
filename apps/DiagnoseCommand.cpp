#include "DiagnoseCommand.h"

#include "CliChecks.h"
#include "DataCommands.h"
#include "core/InputError.h"
#include "core/Text.h"
#include "diagnosis/Diagnosis.h"
#include "diagnosis/DiagnosisPlots.h"
#include "io/GnuplotPng.h"
#include "io/OutputFiles.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>

namespace amt {

DiagnoseCommand::DiagnoseCommand(CLI::App& app) {
    cmd_ = app.add_subcommand("diagnose",
                              "Where the model and measured data disagree, which unmodelled effect causes it, "
                              "and how far fitting it shrinks the held-out gap (docs/diagnosis.md)");
    cmd_->add_option("--train", train_, "Training data CSV(s), each FILE.csv or FILE.csv@SCENARIO.yaml")
        ->required()
        ->expected(1, -1);
    cmd_->add_option("--holdout", holdout_, "Held-out data CSV(s) (same form), never used to fit")->expected(1, -1);
    cmd_->add_option("--exclude", exclude_,
                     "Catalogue effect not to consider (repeatable; `amtsim effects` lists them)")
        ->expected(1, -1);
    cmd_->add_option("--evaluate", evaluate_,
                     "Effect spec NAME:param=value evaluated as given, not fitted (repeatable; report key evaluated)")
        ->expected(1, -1);
    cmd_->add_option("--scenario", scenarioFile_,
                     "Manoeuvre of files without @SCENARIO (default: embedded upshift_1_2)");
    cmd_->add_option("--params", paramsFile_, "Nominal parameter file (YAML or JSON, any subset)");
    cmd_->add_option("--set", sets_, "Override one nominal parameter: section.symbol=value (repeatable)");
    cmd_->add_option("--threads", threads_, "Parallel runs (default: the number of cores)")->check(nonNegativeNumber());
    cmd_->add_option("--tolerance-samples", tolSamples_,
                     "Perturbed replays per file for the parameter-tolerance band (default 12; 0 = sensor noise only)")
        ->check(nonNegativeNumber());
    cmd_->add_option("--tolerance-window", tolWindow_,
                     "Samples each side of a local tolerance band: the larger of the cell's and the nearby samples' "
                     "spread (default 2; 0: the cell's alone)")
        ->check(nonNegativeNumber());
    cmd_->add_option("--tolerance-spread", tolSpread_,
                     "Relative half-width of the nominal parameters' tolerance the band assumes (default 0.05: the "
                     "documented +-5 %; smaller for a vehicle identified on a bench)");
    cmd_->add_option("--tolerance-from", toleranceFrom_,
                     "Covariance JSON of a calibration campaign (amtsim calibrate's covariance.json): its keys are "
                     "drawn from it, the others keep --tolerance-spread");
    cmd_->add_option("--screen-sizes", screenSizes_,
                     "Sizes, times the typical effect, each candidate is screened at: ascending, the first 1 "
                     "(default 1,4; each more costs a replay per candidate and training file)")
        ->delimiter(',')
        ->expected(1, -1);
    cmd_->add_option("--refine", refine_, "Screened candidates fitted by least squares (default 3)")
        ->check(positiveNumber());
    cmd_->add_option("--max-evals", maxEvals_, "Model evaluations per fit (default 10)")->check(positiveNumber());
    cmd_->add_option("--rank-by", rankBy_,
                     "What orders the fitted candidates: tolerance (their held-out shrink less what their change wins "
                     "on the tolerance draws, report key ranking[].tolerance_null; default) or holdout (the plain "
                     "held-out shrink)")
        ->check(CLI::IsMember({"holdout", "tolerance"}));
    cmd_->add_option("--tolerance-null-sds", tolNullSds_,
                     "What a tolerance draw is taken to win (--rank-by tolerance): the draws' mean gain plus "
                     "this many standard deviations (default 1)")
        ->check(nonNegativeNumber());
    cmd_->add_option("--evidence-alpha", evidenceAlpha_,
                     "False-alarm level of the tests beside the global gap: the shift events' offsets and the "
                     "strongest cell (default 1e-3)")
        ->check(CLI::Range(1e-300, 0.5));
    cmd_->add_flag("--calibrate,!--no-calibrate", calibrate_,
                   "Fit the nuisance parameters jointly with each candidate (prior: their ±5 % tolerance) and judge "
                   "candidates against the nuisance-only null (docs/diagnosis.md)");
    cmd_->add_option("--nuisance", nuisance_,
                     "Nuisance parameter key for --calibrate (repeatable; default: the documented list)")
        ->expected(1, -1);
    cmd_->add_option("--nuisance-prior", nuisancePrior_,
                     "Prior sd of each nuisance key's relative change (default: the tolerance spread/sqrt(3), the sd "
                     "of its uniform draw)")
        ->check(positiveNumber());
    cmd_->add_option("--calibration-iterations", calIters_,
                     "Replayed Levenberg–Marquardt trials of the --calibrate null fit (default 6; a candidate's fit "
                     "one fewer, per phase)")
        ->check(positiveNumber());
    cmd_->add_flag("!--no-calibration-refresh", calRefresh_,
                   "Keep the screening's nuisance sensitivities instead of re-measuring them at the null's point");
    cmd_->add_option("--out", outDir_, "Output directory (report.json, report.md, PNGs)")->required();
    cmd_->add_flag("--no-plot", noPlot_, "Do not write the PNGs");
    cmd_->add_flag("--quiet", quiet_, "No progress on stderr and no summary line");
}

DiagnosisFile loadDiagnosisFile(const std::string& spec, const Scenario& fallback) {
    const std::size_t at = spec.rfind('@');
    const std::string path = at == std::string::npos ? spec : spec.substr(0, at);
    Scenario base = at == std::string::npos ? fallback : loadScenario(spec.substr(at + 1));
    return DiagnosisFile{path, MeasuredData::readFile(path), std::move(base)};
}

int DiagnoseCommand::run() const {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(outDir_, ec) && !fs::is_directory(outDir_, ec))
        throw InputError("--out", 0, outDir_, "is a file; give the directory to write");
    if (!noPlot_ && !gnuplotAvailable())
        throw InputError("--out", 0, "gnuplot",
                         "gnuplot is not installed (apt-get install gnuplot-nox) or use --no-plot");
    const Scenario sc = loadScenario(scenarioFile_);
    const Parameters p = parameters(paramsFile_, Scenario{}, sets_);
    std::vector<DiagnosisFile> train, hold;
    for (const std::string& s : train_) train.push_back(loadDiagnosisFile(s, sc));
    for (const std::string& s : holdout_) hold.push_back(loadDiagnosisFile(s, sc));
    DiagnosisOptions o;
    o.exclude = exclude_;
    o.evaluate = evaluate_;
    o.threads = threads_;
    o.toleranceSamples = tolSamples_;
    o.toleranceWindow = tolWindow_;
    o.toleranceSpread = tolSpread_;
    if (!toleranceFrom_.empty()) {
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(detail::readTextFile(toleranceFrom_));
        } catch (const nlohmann::json::exception& e) {
            throw InputError(toleranceFrom_, 0, "", std::string("not JSON: ") + e.what());
        }
        o.toleranceCovariance = ParameterCovariance::fromJson(j, toleranceFrom_);
    }
    o.screenSizes = screenSizes_;
    o.refine = refine_;
    o.maxEvaluations = maxEvals_;
    o.calibrate = calibrate_;
    o.toleranceNullSds = tolNullSds_;
    o.evidenceAlpha = evidenceAlpha_;
    o.rankBy =
        rankBy_ == "tolerance" ? DiagnosisOptions::RankBy::ToleranceCorrected : DiagnosisOptions::RankBy::HoldoutShrink;
    o.nuisance = nuisance_;
    if (nuisancePrior_ > 0) o.nuisancePrior = nuisancePrior_;
    o.calibrationIterations = calIters_;
    o.calibrationRefresh = calRefresh_;
    const auto t0 = std::chrono::steady_clock::now();
    if (!quiet_)
        o.progress = [t0](const std::string& s) {
            const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::cerr << fmt::format("[{:6.1f} s] {}\n", el, s);
        };
    const DiagnosisResult r = diagnose(p, train, hold, o);
    ensureDirectory(outDir_);
    writeFileAtomically(outDir_ + "/report.json", r.report.dump(2) + "\n");
    writeFileAtomically(outDir_ + "/report.md", r.markdown);
    if (!noPlot_) writeDiagnosisPlots(r, outDir_);
    if (!quiet_) {
        const auto& v = r.report["verdict"];
        const auto& top = r.report["where"]["top"];
        std::cout << fmt::format(
            "verdict: {} (held-out shrink {:.0f} %); largest gap {} in {} ({}); wrote {}/report.json\n",
            v["effect"].get<std::string>(), 100 * v["holdout_shrink"].get<double>(), top["signal"].get<std::string>(),
            top["phase"].get<std::string>(), top["subsystem"].get<std::string>(), outDir_);
    }
    return 0;
}

}  // namespace amt
