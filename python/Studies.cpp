// amtsim.params, synth, identify, diagnose, sweep: the commands' library calls (apps/) with
// the content of their JSON returned as Python objects.
#include "apps/DataCommands.h"
#include "apps/DiagnoseCommand.h"
#include "apps/IdentifyCommand.h"
#include "apps/SweepCommand.h"
#include "core/InputError.h"
#include "core/Text.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "io/TraceCsv.h"
#include "python/Bindings.h"
#include "python/Json.h"

#include <pybind11/stl.h>

#include <functional>
#include <map>
#include <optional>

namespace amt::py {

namespace pyb = pybind11;
using namespace pybind11::literals;

namespace {

/** `amtsim params --format json`. */
pyb::object params(const pyb::object& file, const pyb::object& set) {
    return toPython(parametersToJson(parameters(pathOrEmpty(file), Scenario{}, assignments(set))));
}

/** `amtsim synth`: the record (time, channels, units, sigma) and the truth (--truth-out). */
pyb::dict synth(const pyb::object& scenario, const pyb::object& file, const pyb::object& set,
                const pyb::object& effects, std::optional<long long> perturb, double perturbSpread,
                std::optional<long long> noise, const std::string& channels, double sampleTime) {
    SynthOptions o;
    o.effects = strings(effects);
    if (perturb) {
        if (*perturb < 0) throw InputError("perturb", 0, "", "a seed >= 0");
        o.perturbSeed = std::uint64_t(*perturb);
    }
    if (noise) {
        if (*noise < 0) throw InputError("noise", 0, "", "a seed >= 0");
        o.noiseSeed = std::uint64_t(*noise);
    }
    o.perturbSpread = perturbSpread;
    o.channels = channels;
    if (!(sampleTime >= 1e-6 && sampleTime <= 1.0)) throw InputError("sample_time", 0, "", "in [1e-6, 1] s");
    o.sampleTime = sampleTime;
    const std::string scenarioFile = pathOrEmpty(scenario), paramsFile = pathOrEmpty(file);
    const std::vector<std::string> sets = assignments(set);
    std::optional<SynthResult> r;
    {
        pyb::gil_scoped_release release;
        const Scenario sc = loadScenario(scenarioFile);
        r = synthesize(parameters(paramsFile, sc, sets), sc, o);
    }
    pyb::dict values, units, sigma;
    for (const MeasuredChannel& c : r->data.channels()) {
        if (c.discrete) {  // its state names, as the CSV writes them
            std::vector<std::string> names;
            for (const double v : c.values) names.push_back(c.levels.at(std::size_t(v)));
            values[pyb::str(c.name)] = toStringArray(names);
        } else {
            values[pyb::str(c.name)] = toArray(c.values);
        }
        units[pyb::str(c.name)] = signalUnit(c.name);
        sigma[pyb::str(c.name)] = c.sigma;
    }
    return pyb::dict("time"_a = toArray(r->data.time()), "channels"_a = values, "units"_a = units, "sigma"_a = sigma,
                     "truth"_a = toPython(r->truth));
}

/** `amtsim identify`: identify.json. */
pyb::object identify(const pyb::object& data, const std::vector<std::string>& fit, const std::string& subsystem,
                     const pyb::object& scenario, const pyb::object& file, const pyb::object& set, int threads,
                     int maxEvals, const std::string& loss, double tolerance,
                     const std::vector<std::string>& nuisance) {
    const std::vector<std::string> dataFiles = strings(data), sets = assignments(set);
    const std::string scenarioFile = pathOrEmpty(scenario), paramsFile = pathOrEmpty(file);
    nlohmann::json j;
    {
        pyb::gil_scoped_release release;
        const Scenario sc = loadScenario(scenarioFile);
        const Parameters start = parameters(paramsFile, sc, sets);
        const IdentifyOptions o = identifyOptions(start, subsystem, fit, tolerance, nuisance, loss, maxEvals, threads);
        std::vector<MeasuredData> records;
        for (const std::string& f : dataFiles) records.push_back(MeasuredData::readFile(f));
        j = identifyParameters(start, sc, records, o).toJson();
    }
    return toPython(j);
}

/** `amtsim diagnose`: report.json. Defaults are DiagnosisOptions', as the command's. */
pyb::object diagnose(const pyb::object& train, const pyb::object& holdout, const pyb::kwargs& kw) {
    DiagnosisOptions o;
    std::string scenarioFile, paramsFile;
    std::vector<std::string> sets;
    using Set = std::function<void(const pyb::object&)>;
    const std::map<std::string, Set> setters = {
        {"scenario", [&](const pyb::object& v) { scenarioFile = pathOrEmpty(v); }},
        {"params", [&](const pyb::object& v) { paramsFile = pathOrEmpty(v); }},
        {"set", [&](const pyb::object& v) { sets = assignments(v); }},
        {"exclude", [&](const pyb::object& v) { o.exclude = strings(v); }},
        {"evaluate", [&](const pyb::object& v) { o.evaluate = strings(v); }},
        {"threads", [&](const pyb::object& v) { o.threads = v.cast<int>(); }},
        {"tolerance_samples", [&](const pyb::object& v) { o.toleranceSamples = v.cast<int>(); }},
        {"tolerance_window", [&](const pyb::object& v) { o.toleranceWindow = v.cast<int>(); }},
        {"tolerance_spread", [&](const pyb::object& v) { o.toleranceSpread = v.cast<double>(); }},
        {"screen_sizes", [&](const pyb::object& v) { o.screenSizes = v.cast<std::vector<double>>(); }},
        {"refine", [&](const pyb::object& v) { o.refine = v.cast<int>(); }},
        {"max_evals", [&](const pyb::object& v) { o.maxEvaluations = v.cast<int>(); }},
        {"evidence_alpha", [&](const pyb::object& v) { o.evidenceAlpha = v.cast<double>(); }},
        {"calibrate", [&](const pyb::object& v) { o.calibrate = v.cast<bool>(); }},
        {"nuisance", [&](const pyb::object& v) { o.nuisance = strings(v); }},
        {"rank_by",
         [&](const pyb::object& v) {
             const std::string s = v.cast<std::string>();
             if (s != "tolerance" && s != "holdout") throw InputError("rank_by", 0, s, "tolerance or holdout");
             o.rankBy = s == "tolerance" ? DiagnosisOptions::RankBy::ToleranceCorrected
                                         : DiagnosisOptions::RankBy::HoldoutShrink;
         }},
    };
    for (const auto& kv : kw) {
        const std::string k = pyb::str(kv.first);
        const auto it = setters.find(k);
        if (it == setters.end()) throw pyb::type_error("diagnose() got an unexpected keyword argument '" + k + "'");
        it->second(pyb::reinterpret_borrow<pyb::object>(kv.second));
    }
    const std::vector<std::string> trainSpecs = strings(train), holdSpecs = strings(holdout);
    nlohmann::json report;
    {
        pyb::gil_scoped_release release;
        const Scenario sc = loadScenario(scenarioFile);
        const Parameters p = parameters(paramsFile, Scenario{}, sets);
        std::vector<DiagnosisFile> tr, ho;
        for (const std::string& s : trainSpecs) tr.push_back(loadDiagnosisFile(s, sc));
        for (const std::string& s : holdSpecs) ho.push_back(loadDiagnosisFile(s, sc));
        report = amt::diagnose(p, tr, ho, o).report;
    }
    return toPython(report);
}

/** `amtsim sweep`: runs into `out` (resumable, as the command) and returns its summary.json;
a sweep stopped by max_new returns how far it got. */
pyb::object sweep(const pyb::object& grid, const pyb::object& out, const pyb::object& scenario, const pyb::object& file,
                  const pyb::object& set, int threads, bool restart, bool plots, std::optional<long long> maxNew) {
    SweepOptions o;
    o.outDir = pathOrEmpty(out);
    if (o.outDir.empty()) throw InputError("out", 0, "", "required: the output directory to write");
    o.threads = threads;
    o.restart = restart;
    o.quiet = true;
    o.plots = plots;
    if (maxNew) o.maxNewCases = std::size_t(std::max(0LL, *maxNew));
    const std::string gridFile = pathOrEmpty(grid), scenarioFile = pathOrEmpty(scenario),
                      paramsFile = pathOrEmpty(file);
    const std::vector<std::string> sets = assignments(set);
    SweepOutcome r;
    {
        pyb::gil_scoped_release release;
        r = runSweep(loadSweepStudy(gridFile, scenarioFile, paramsFile, sets), o);
    }
    if (r.complete) return toPython(nlohmann::json::parse(detail::readTextFile(o.outDir + "/summary.json")));
    return toPython({{"complete", false}, {"cases", r.cases}, {"resumed", r.resumed}, {"ran", r.ran}});
}

}  // namespace

void registerStudies(pyb::module_& m) {
    m.def("params", &params, "params"_a = pyb::none(), "set"_a = pyb::none(),
          "The effective parameter set (`amtsim params --format json`): defaults, then the file, then set.");
    m.def("synth", &synth, "scenario"_a = pyb::none(), "params"_a = pyb::none(), "set"_a = pyb::none(),
          "effects"_a = pyb::none(), "perturb"_a = pyb::none(), "perturb_spread"_a = kPerturbSpread,
          "noise"_a = pyb::none(), "channels"_a = "vehicle", "sample_time"_a = 0.005,
          "Synthetic test-rig data (`amtsim synth`): time, channels, units, sigma and the truth.");
    m.def("identify", &identify, "data"_a, "fit"_a, "subsystem"_a = "", "scenario"_a = pyb::none(),
          "params"_a = pyb::none(), "set"_a = pyb::none(), "threads"_a = 0, "max_evals"_a = 60, "loss"_a = "huber",
          "tolerance"_a = IdentifyOptions{}.tolerance, "nuisance"_a = std::vector<std::string>{},
          "Parameters fitted to measured data (`amtsim identify`): the content of identify.json.");
    m.def("diagnose", &diagnose, "train"_a, "holdout"_a = pyb::none(),
          "The sim-to-real diagnosis (`amtsim diagnose`): the content of report.json. Keywords: scenario, params, "
          "set, exclude, evaluate, threads, tolerance_samples, tolerance_window, tolerance_spread, screen_sizes, "
          "refine, max_evals, calibrate, nuisance, rank_by.");
    m.def("sweep", &sweep, "grid"_a, "out"_a, "scenario"_a = pyb::none(), "params"_a = pyb::none(),
          "set"_a = pyb::none(), "threads"_a = 0, "restart"_a = false, "plots"_a = false, "max_new"_a = pyb::none(),
          "A parameter sweep (`amtsim sweep`) into the directory `out`: the content of its summary.json.");
}

}  // namespace amt::py
