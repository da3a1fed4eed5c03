// Shared by the identification-uncertainty tests: a bench record of a unit
// whose every parameter is drawn within ±5 % (`amtsim synth --perturb SEED
// --noise 5 --sample-time 0.001 --channels bench`, issue 36), fitted from the
// nominal values as a user would, and each fitted value's error against the
// truth in its reported standard errors.
#pragma once

#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/Identification.h"
#include "studies/Synth.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace amt::testing {

/** One fitted value against the truth. */
struct CoverageRow {
    std::string bench, key;
    std::uint64_t seed = 0;
    double truth = 0, value = 0, stdError = 0, stdErrorNoise = 0;
    bool determined = false;
    double errorInSe() const { return stdError > 0 ? (value - truth) / stdError : INFINITY; }
    bool covered() const { return std::abs(value - truth) <= 3 * stdError; }
};

inline void printCoverageHeader() {
    std::printf(
        "| bench | seed | key | error | SE (noise) | SE | error / SE | within 3 SE | identified |\n"
        "|---|---|---|---|---|---|---|---|---|\n");
}

/** Fits `keys` to the bench record of unit `seed` from nominal; one row per key. */
inline std::vector<CoverageRow> fitPerturbedUnit(const std::string& bench, const std::vector<std::string>& keys,
                                                 SubsystemKind sub, std::uint64_t seed,
                                                 const std::vector<std::string>& nuisance = {}) {
    const Scenario sc = Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/benches/" + bench + ".yaml");
    Parameters start = Parameters::defaults();  // the nominal unit with the bench's own settings
    sc.applyParameterOverrides(start);
    start.validate();
    SynthOptions so;
    so.perturbSeed = seed;
    so.noiseSeed = 5;
    so.sampleTime = 0.001;
    so.channels = "bench";
    so.origin = bench + ".csv";
    const SynthResult rec = synthesize(start, sc, so);
    IdentifyOptions o;
    o.keys = keys;
    o.subsystem = sub;
    o.fit.threads = 2;
    o.nuisance = nuisance;
    const IdentifyResult r = identifyParameters(start, sc, {rec.data}, o);
    std::vector<CoverageRow> rows;
    for (std::size_t j = 0; j < keys.size(); ++j) {
        CoverageRow row{bench,
                        keys[j],
                        seed,
                        rec.truthParameters.get(keys[j]),
                        r.fit.value[j],
                        r.uncertainty.stdError[j],
                        r.uncertainty.stdErrorNoise[j],
                        r.identified(j)};
        std::printf("| %s | %llu | `%s` | %+.2f %% | %.3g %% | %.3g %% | %+.2f | %s | %s |\n", bench.c_str(),
                    (unsigned long long)seed, keys[j].c_str(), 100 * (row.value / row.truth - 1),
                    100 * row.stdErrorNoise / std::abs(row.value), 100 * row.stdError / std::abs(row.value),
                    row.errorInSe(), row.covered() ? "yes" : "**no**", row.determined ? "yes" : "not determined");
        std::fflush(stdout);
        rows.push_back(row);
    }
    return rows;
}

/** Sections of the valve bench's plant (valve, line, oil, the blocked chamber's actuator keys). */
inline std::vector<std::string> valveBenchNuisance() {
    std::vector<std::string> k;
    for (const std::string& key : perturbableKeys())
        for (const char* s : {"valve.", "pipeline.", "oil.", "actuator."})
            if (key.rfind(s, 0) == 0) k.push_back(key);
    return k;
}

}  // namespace amt::testing
