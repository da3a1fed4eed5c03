#include "DataCommands.h"

#include "CliChecks.h"
#include "DefaultScenario.h"
#include "core/InputError.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "model/Effects.h"
#include "model/Parameters.h"
#include "studies/EffectSignatures.h"
#include "studies/Synth.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

namespace amt {

Scenario loadScenario(const std::string& file) {
    return file.empty() ? Scenario::loadString(defaultScenarioText(), "<default upshift_1_2>")
                        : Scenario::loadFile(file);
}

Parameters parameters(const std::string& file, const Scenario& sc, const std::vector<std::string>& sets) {
    Parameters p = Parameters::defaults();
    if (!file.empty()) loadParameterFile(p, file);
    sc.applyParameterOverrides(p);
    for (const std::string& a : sets) setParameter(p, a);
    p.validate();
    return p;
}

DataCommands::DataCommands(CLI::App& app) {
    synth_ = app.add_subcommand("synth", "Synthetic test-rig data from a truth model with withheld effects");
    synth_->add_option("--scenario", scenarioFile_, "Scenario file (YAML); default: embedded upshift_1_2");
    synth_->add_option("--params", paramsFile_, "Parameter file (YAML or JSON, any subset)");
    synth_->add_option("--set", sets_, "Override one parameter: section.symbol=value (repeatable)");
    synth_->add_option("--effect", effectSpecs_, "Effect of the truth model, NAME[:param=value[,...]] (repeatable)");
    synth_->add_option("--perturb", perturbSeed_, "Seed: draw the nominal physical parameters within +-5 %")
        ->check(nonNegativeNumber());
    synth_->add_option("--perturb-spread", perturbSpread_,
                       "Relative half-width of the --perturb draw (default 0.05: the documented +-5 % tolerance)");
    synth_->add_option("--noise", noiseSeed_, "Seed: add sensor noise and quantisation")->check(nonNegativeNumber());
    synth_->add_option("--channels", channels_, "vehicle (default), bench, all, or a comma-separated list");
    synth_
        ->add_option("--sample-time", sampleTime_,
                     "Sampling interval of the record [s] (default 0.005, the paper's rig)")
        ->check(CLI::Range(1e-6, 1.0));
    synth_->add_option("--out", outFile_, "Data CSV to write (and its .meta.yaml sidecar)")->required();
    synth_->add_option("--truth-out", truthOut_, "JSON with the truth: scenario, effects, parameters, seeds");
    synth_->add_flag("--quiet", quiet_, "No summary line");

    effects_ = app.add_subcommand("effects", "List the catalogue of unmodelled effects (MODEL.md section 8)");
    effects_->add_flag("--signatures", signatures_,
                       "Simulate each effect at its typical magnitude and list the channels x phases it moves");
    effects_->add_option("--scenario", effScenario_, "Scenario for --signatures; default: embedded upshift_1_2");
    effects_->add_option("--threshold", threshold_, "Listing threshold of the normalised RMS difference [sigma]")
        ->check(positiveNumber());
    effects_->add_option("--threads", threads_, "Parallel runs (default: the number of cores)")
        ->check(nonNegativeNumber());
    effects_->add_flag("--json", json_, "JSON instead of text");
}

int DataCommands::run() const { return synth_->parsed() ? runSynth() : runEffects(); }

int DataCommands::runSynth() const {
    namespace fs = std::filesystem;
    const Scenario sc = loadScenario(scenarioFile_);
    const Parameters p = parameters(paramsFile_, sc, sets_);
    SynthOptions o;
    o.effects = effectSpecs_;
    if (perturbSeed_ >= 0) o.perturbSeed = std::uint64_t(perturbSeed_);
    o.perturbSpread = perturbSpread_;
    if (noiseSeed_ >= 0) o.noiseSeed = std::uint64_t(noiseSeed_);
    o.channels = channels_;
    o.sampleTime = sampleTime_;
    o.origin = outFile_;
    std::error_code ec;
    if (fs::is_directory(outFile_, ec))
        throw InputError("--out", 0, outFile_, "is a directory; give the CSV file to write");
    const SynthResult r = synthesize(p, sc, o);
    // Everything rendered before anything is written; the truth last so the data stand without it.
    const fs::path parent = fs::path(outFile_).parent_path();
    if (!parent.empty()) ensureDirectory(parent.string());
    r.data.writeFiles(outFile_);
    if (!truthOut_.empty()) writeFileAtomically(truthOut_, r.truth.dump(2) + "\n");
    if (!quiet_)
        std::cout << fmt::format("{}: {} samples x {} channels every {} s; wrote {}, {}{}\n", sc.name,
                                 r.data.numSamples(), r.data.channels().size(),
                                 r.data.getSampleTime().value_or(o.sampleTime), outFile_,
                                 MeasuredData::sidecarPath(outFile_), truthOut_.empty() ? "" : ", " + truthOut_);
    return 0;
}

int DataCommands::runEffects() const {
    if (!signatures_) {
        if (json_) {
            nlohmann::json j = nlohmann::json::array();
            for (const EffectInfo& e : effectCatalogue()) {
                nlohmann::json ps = nlohmann::json::array();
                for (const EffectParam& q : e.params)
                    ps.push_back({{"name", q.name},
                                  {"key", q.key},
                                  {"unit", q.unit},
                                  {"off", q.off},
                                  {"min", q.min},
                                  {"max", q.max},
                                  {"typical", q.typical},
                                  {"inverse", q.inverse}});
                j.push_back({{"effect", e.name},
                             {"subsystem", e.subsystem},
                             {"doc", e.doc},
                             {"params", ps},
                             {"primary", e.primary}});
            }
            std::cout << j.dump(2) << "\n";
            return 0;
        }
        for (const EffectInfo& e : effectCatalogue()) {
            std::cout << fmt::format("{} [{}]: {}\n", e.name, e.subsystem, e.doc);
            for (const EffectParam& q : e.params)
                std::cout << fmt::format("  {:<10} {:<32} {:<10} off {:<6g} range [{:g}, {:g}]  typical {:g}{}\n",
                                         q.name, q.key, q.unit, q.off, q.min, q.max, q.typical,
                                         q.inverse ? " (the effect grows as it falls)" : "");
        }
        std::cout << "spec: NAME:param=value[,param=value] (a bare NAME: every parameter at its typical value)\n";
        return 0;
    }
    const Scenario sc = loadScenario(effScenario_);
    const Parameters p = parameters("", sc, {});
    SignatureOptions o;
    o.threshold = threshold_;
    o.threads = threads_;
    const SignatureResult r = computeSignatures(p, sc, o);
    std::cout << (json_ ? r.toJson().dump(2) + "\n" : r.toText());
    return 0;
}

}  // namespace amt
