#include "studies/Synth.h"

#include "core/InputError.h"
#include "io/ParameterFile.h"
#include "model/Effects.h"
#include "studies/ScenarioRun.h"
#include "studies/SubsystemReplay.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace {
bool perturbable(const ParamInfo& i) {
    static const std::vector<std::string> sections{"drivetrain", "clutch",   "valve",  "pipeline",
                                                   "oil",        "actuator", "gearbox"};
    if (i.type != ParamInfo::Type::Scalar) return false;
    if (std::find(sections.begin(), sections.end(), i.section()) == sections.end()) return false;
    const std::string sym = i.symbol();
    if (i.section() == "gearbox" && sym.size() == 2 && sym[0] == 'r') return false;  // gear ratios
    using R = ParamInfo::Rule;
    return i.rule == R::Positive || i.rule == R::NonNegative || i.rule == R::Negative || i.rule == R::Finite ||
           i.rule == R::AboveVacuum;
}

}  // namespace

const std::vector<std::string>& perturbableKeys() {
    static const std::vector<std::string> keys = [] {
        std::vector<std::string> k;
        for (const ParamInfo& i : Parameters::registry())
            if (perturbable(i)) k.push_back(i.key);
        return k;
    }();
    return keys;
}

void checkPerturbSpread(double spread, const std::string& field) {
    if (!(spread > 0 && spread <= kMaxPerturbSpread))
        throw InputError(
            field, 0, fmt::format("{}", spread),
            fmt::format("must be in (0, {}] (relative half-width of the parameter tolerance)", kMaxPerturbSpread));
}

bool passesValidation(const Parameters& q) {
    try {
        q.validate();
        return true;
    } catch (const InputError&) {
        return false;
    }
}

nlohmann::json perturbParameters(Parameters& p, std::uint64_t seed, double spread) {
    checkPerturbSpread(spread, "--perturb-spread");
    GaussianSource rng(seed);
    for (int attempt = 0; attempt < 50; ++attempt) {
        Parameters q = p;
        nlohmann::json values = nlohmann::json::object();
        for (const ParamInfo& i : Parameters::registry()) {
            if (!perturbable(i)) continue;
            const double f = 1.0 + spread * (2.0 * rng.uniform() - 1.0);
            double& v = i.scalar(q);
            v *= f;
            values[i.key] = v;
        }
        if (!passesValidation(q)) continue;
        p = q;
        return values;
    }
    throw std::runtime_error(fmt::format("--perturb {}: no parameter draw passed validation in 50 tries", seed));
}

SynthResult synthesize(const Parameters& p0, const Scenario& sc, const SynthOptions& o) {
    Parameters p = p0;
    nlohmann::json effects = nlohmann::json::array();
    for (const std::string& spec : o.effects) {
        const EffectInfo& e = applyEffectSpec(p, spec);
        nlohmann::json params = nlohmann::json::object();
        for (const EffectParam& ep : e.params) params[ep.name] = p.get(ep.key);
        effects.push_back({{"effect", e.name}, {"spec", spec}, {"params", params}});
    }
    nlohmann::json perturbed = nlohmann::json::object();
    if (o.perturbSeed) perturbed = perturbParameters(p, *o.perturbSeed, o.perturbSpread);
    const std::vector<std::string> wanted = parseChannelSet(o.channels);
    const bool named = o.channels == "vehicle" || o.channels == "bench" || o.channels == "all";

    // A closed-loop record is logged at least at the controller's samples: its
    // commands change at each one, and a coarser log could not be replayed.
    const double dt = sc.controller ? std::min(o.sampleTime, sc.controller->period) : o.sampleTime;
    const std::vector<double> grid = sampleGrid(sc.duration, dt);
    const double delay = p.effects.sensor_delay;
    // A bench scenario (any model but driveline, studies/SubsystemReplay.h) runs on its own plant.
    const ScenarioRunResult run = runModelScenario(p, sc, truthSampleTimes(grid, delay));

    std::vector<std::string> channels;
    for (const std::string& c : wanted) {
        const SensorSpec* s = findSensor(c);
        // An input is recorded if the scenario gives its table or a controller commands it (cmd_<input>).
        const bool have =
            s->input ? sc.hasInput(c) || run.trace.findSignal("cmd_" + c) >= 0 : run.trace.findSignal(c) >= 0;
        if (have)
            channels.push_back(c);
        else if (!named)
            throw InputError("--channels", 0, c,
                             "scenario '" + sc.name + "' has no such " + (s->input ? "input" : "signal"));
    }
    SensorOptions so;
    so.sampleTime = dt;
    so.delay = delay;
    so.noise = o.noiseSeed.has_value();
    so.seed = o.noiseSeed.value_or(0);
    SynthResult r{
        recordChannels(channels, grid, sc, traceLookup(run.trace), so, o.origin, "test rig record, " + sc.name), {}, p};
    r.truth = {{"scenario", sc.name},
               {"scenario_origin", sc.origin},
               {"effects", effects},
               {"perturb_seed", o.perturbSeed ? nlohmann::json(*o.perturbSeed) : nlohmann::json(nullptr)},
               {"perturb_spread", o.perturbSeed ? o.perturbSpread : 0.0},
               {"noise_seed", o.noiseSeed ? nlohmann::json(*o.noiseSeed) : nlohmann::json(nullptr)},
               {"perturbed_parameters", perturbed},
               {"channels", channels},
               {"sample_time_s", dt},
               {"sensor_delay_s", delay},
               {"truth_events", run.events.getEvents().size()}};
    return r;
}

}  // namespace amt
