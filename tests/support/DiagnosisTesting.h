/** @file
What the diagnosis tests share: a library scenario, a synthetic record of it
(effects, a ±5 % unit, noise, parameter settings) and options restricted to a
few candidates so that a case costs a few dozen replays. */
#pragma once

#include "diagnosis/Diagnosis.h"
#include "io/ParameterFile.h"
#include "model/Effects.h"
#include "studies/Synth.h"
#include "support/PaperScenario.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace amt::testing {

inline Scenario library(const std::string& name) {
    return Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml");
}

inline DiagnosisFile synthFile(const std::string& scenario, const std::vector<std::string>& effects,
                               std::optional<std::uint64_t> perturb, std::uint64_t noise,
                               const std::vector<std::string>& sets = {}) {
    Scenario sc = library(scenario);
    sc.duration = 0.45;  // past the clutch lock of both upshifts: the phases that matter, 25 % cheaper
    SynthOptions o;
    o.effects = effects;
    o.perturbSeed = perturb;
    o.noiseSeed = noise;
    o.origin = scenario + ".csv";
    Parameters p = paramsOf(sc);
    for (const std::string& a : sets) setParameter(p, a);
    p.validate();
    SynthResult r = synthesize(p, sc, o);
    return DiagnosisFile{scenario + ".csv", std::move(r.data), sc};
}

inline DiagnosisOptions only(const std::vector<std::string>& allowed) {
    DiagnosisOptions o;
    for (const EffectInfo& e : effectCatalogue())
        if (std::find(allowed.begin(), allowed.end(), e.name) == allowed.end()) o.exclude.push_back(e.name);
    o.threads = 2;
    o.refine = 1;
    o.maxEvaluations = 6;
    return o;
}

}  // namespace amt::testing
