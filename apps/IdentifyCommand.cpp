#include "IdentifyCommand.h"

#include "CliChecks.h"
#include "DataCommands.h"
#include "core/InputError.h"
#include "io/GnuplotPng.h"
#include "io/OutputFiles.h"
#include "io/Scenario.h"
#include "io/TraceCsv.h"
#include "io/TracePlot.h"
#include "model/Parameters.h"
#include "rigs/RigRegistry.h"
#include "studies/Identification.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <sstream>

namespace amt {

IdentifyOptions identifyOptions(const Parameters& start, const std::string& subsystem,
                                const std::vector<std::string>& fit, double tolerance,
                                const std::vector<std::string>& nuisance, const std::string& loss, int maxEvals,
                                int threads) {
    IdentifyOptions o;
    o.subsystem = parseSubsystem(subsystem);
    o.keys = fit;
    // Every key is checked before any data file is read or simulated.
    for (const std::string& k : o.keys) {
        const ParamInfo* pi = Parameters::info(k);
        (void)Parameters::fitRange(k, pi && pi->type == ParamInfo::Type::Scalar ? start.get(k) : 1.0);
    }
    for (const std::string& k : nuisance)
        if (!Parameters::info(k) || Parameters::info(k)->type != ParamInfo::Type::Scalar)
            throw InputError("--nuisance", 0, k, "not a scalar parameter key (amtsim params lists them)");
    o.tolerance = tolerance;
    o.nuisance = nuisance;
    if (loss != "huber" && loss != "linear" && loss != "cauchy")
        throw InputError("--loss", 0, loss, "one of huber, linear, cauchy");
    o.fit.loss = loss == "linear"   ? FitOptions::Loss::Linear
                 : loss == "cauchy" ? FitOptions::Loss::Cauchy
                                    : FitOptions::Loss::Huber;
    o.fit.maxEvaluations = maxEvals;
    o.fit.threads = threads;
    return o;
}

IdentifyCommand::IdentifyCommand(CLI::App& app) {
    cmd_ = app.add_subcommand("identify", "Fit model parameters to measured data (least squares, docs/identify.md)");
    cmd_->add_option("--data", data_, "Measured data CSV(s) (+ .meta.yaml sidecars)")->required()->expected(1, -1);
    cmd_->add_option("--fit", fit_, "Parameter keys to fit, comma-separated (e.g. actuator.bvp,pipeline.beta_p)")
        ->required()
        ->delimiter(',');
    cmd_->add_option("--subsystem", subsystem_,
                     "Drive one subsystem alone from the measured boundary: gearbox, clutch or drivetrain "
                     "(default: the whole model)");
    std::string rigs;  // the benches' `model:` names, rigs/RigRegistry.h
    for (const amt::RigInfo& r : amt::rigRegistry()) rigs += (rigs.empty() ? "" : "|") + std::string(r.name);
    cmd_->add_option(
        "--scenario", scenarioFile_,
        "Scenario for the initial state and parameters (a bench: model: " + rigs + "); default: embedded upshift_1_2");
    cmd_->add_option("--params", paramsFile_, "Starting parameter file (YAML or JSON, any subset)");
    cmd_->add_option("--set", sets_, "Override one starting parameter: section.symbol=value (repeatable)");
    cmd_->add_option("--threads", threads_, "Parallel Jacobian columns (default: the number of cores)")
        ->check(nonNegativeNumber());
    cmd_->add_option("--max-evals", maxEvals_, "Budget of model evaluations (default 60)")->check(positiveNumber());
    cmd_->add_option("--loss", loss_, "huber (default, c = 3 sigma), linear or cauchy")
        ->check(CLI::IsMember({"huber", "linear", "cauchy"}));
    cmd_->add_option("--tolerance", tolerance_,
                     "Relative half-width of the tolerance of every parameter not fitted, in the standard errors "
                     "(default 0.05; 0: sensor noise only)")
        ->check(CLI::Range(0.0, 0.5));
    cmd_->add_option("--nuisance", nuisance_,
                     "Parameters whose tolerance enters the standard errors, comma-separated (default: every "
                     "perturbable parameter not fitted)")
        ->delimiter(',');
    cmd_->add_option("--out", outDir_, "Output directory (params.yaml, identify.json, identify.md, PNGs)")->required();
    cmd_->add_flag("--no-plot", noPlot_, "Do not write the PNG overlays");
    cmd_->add_flag("--quiet", quiet_, "No progress on stderr and no summary line");
}

int IdentifyCommand::run() const {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(outDir_, ec) && !fs::is_directory(outDir_, ec))
        throw InputError("--out", 0, outDir_, "is a file; give the directory to write");
    const Scenario sc = loadScenario(scenarioFile_);
    const Parameters start = parameters(paramsFile_, sc, sets_);
    IdentifyOptions o = identifyOptions(start, subsystem_, fit_, tolerance_, nuisance_, loss_, maxEvals_, threads_);
    std::vector<MeasuredData> data;
    for (const std::string& f : data_) data.push_back(MeasuredData::readFile(f));
    if (!quiet_) o.log = [](const std::string& s) { std::cerr << "amtsim identify: " << s << "\n"; };
    const IdentifyResult r = identifyParameters(start, sc, data, o);

    // Render everything, then write (each file atomically).
    const std::string yaml = r.paramsYaml(), json = r.toJson().dump(2) + "\n", md = r.toMarkdown();
    ensureDirectory(outDir_);
    writeFileAtomically(outDir_ + "/params.yaml", yaml);
    writeFileAtomically(outDir_ + "/identify.json", json);
    writeFileAtomically(outDir_ + "/identify.md", md);
    writeFileAtomically(outDir_ + "/timing.json",
                        nlohmann::json{{"wall_time_s", r.wallSeconds}, {"threads", threads_}}.dump(2) + "\n");
    int pngs = 0;
    if (!noPlot_ && !gnuplotAvailable())
        std::cerr
            << "amtsim: warning: overlay PNGs not written: gnuplot is not installed (apt-get install gnuplot-nox)\n";
    else if (!noPlot_)
        for (const ChannelFit& c : r.channels) {
            const MeasuredData& d = data[c.file];
            const std::string stem = fs::path(d.origin()).stem().string();
            const std::string title = fmt::format("{}: {} (RMS {:.3g} -> {:.3g} {})", stem, c.channel, c.rmsBefore,
                                                  c.rmsAfter, signalUnit(c.channel));
            renderPngWithGnuplot(outDir_ + "/" + stem + "_" + c.channel + ".png",
                                 overlayPlotCommands(d.time(), d.channel(c.channel).values,
                                                     {r.before[c.file].trace.getColumn(c.channel),
                                                      r.after[c.file].trace.getColumn(c.channel)},
                                                     {"before", "after"}, c.channel, title),
                                 1000, 450);
            ++pngs;
        }
    if (!quiet_) {
        std::cout << fmt::format("identify ({}): {} evaluations, RMS {:.4g} -> {:.4g} sigma\n",
                                 subsystemName(r.subsystem), r.fit.evaluations, r.fit.rmsInitial, r.fit.rms);
        const Uncertainty& u = r.uncertainty;
        for (std::size_t j = 0; j < r.fit.names.size(); ++j) {
            std::string dom;
            for (const NuisanceShare& d : u.dominant[j])
                dom += fmt::format("{}{} {:.3g}", dom.empty() ? "" : ", ", d.key, d.stdError);
            const std::string se =
                fmt::format("+- {:.3g} {} (noise {:.3g}, tolerance {:.3g}{})", u.stdError[j], r.units[j],
                            u.stdErrorNoise[j], u.stdErrorTolerance[j], dom.empty() ? "" : ": " + dom);
            std::cout << (r.identified(j) ? fmt::format("  {} = {:.6g} {} (start {:.6g})\n", r.fit.names[j],
                                                        r.fit.value[j], se, r.fit.initial[j])
                          : r.fit.identifiable[j]
                              ? fmt::format("  {}: NOT determined by these data ({:.6g} {}; kept at {:.6g})\n",
                                            r.fit.names[j], r.fit.value[j], se, r.fit.initial[j])
                              : fmt::format("  {}: NOT identifiable from these data (kept at {:.6g})\n", r.fit.names[j],
                                            r.fit.initial[j]));
        }
        for (const std::string& w : r.fit.warnings) std::cout << "  warning: " << w << "\n";
        std::cout << fmt::format("wrote {}/params.yaml, identify.json, identify.md, timing.json{}\n", outDir_,
                                 pngs ? fmt::format(", {} PNG(s)", pngs) : "");
    }
    return 0;
}

}  // namespace amt
