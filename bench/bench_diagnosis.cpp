// Benchmark of a vehicle diagnosis (3 training + 2 held-out shift records of a
// ±5 % unit with a typical valve dead time, every catalogue effect a
// candidate, 2 threads): the wall time of `diagnose` and its share per stage
// (prepare, tolerance band, where, screening, fits, evaluation, verdict,
// report), for each integrator asked for, side by side in one process, with
// the verdict and the top-ranked effect of each (they should agree). Prints a
// table; never asserts a time.
//
//   bench_diagnosis [--integrators cvode cpodes] [--effect SPEC] [--perturb SEED] [--threads N]
#include "diagnosis/Diagnosis.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/Synth.h"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <string>
#include <vector>

using namespace amt;

namespace {

Scenario library(const std::string& name) {
    return Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml");
}

DiagnosisFile record(const std::string& scenario, const std::string& effect, std::uint64_t perturb, std::uint64_t noise,
                     const std::string& integrator) {
    Scenario sc = library(scenario);
    Parameters p = Parameters::defaults();
    sc.applyParameterOverrides(p);
    p.solver.integrator = integrator;
    p.validate();
    SynthOptions o;
    o.effects = {effect};
    o.perturbSeed = perturb;
    o.noiseSeed = noise;
    o.origin = scenario + ".csv";
    SynthResult r = synthesize(p, sc, o);
    return DiagnosisFile{scenario + ".csv", std::move(r.data), sc};
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_diagnosis: wall time of a 3 + 2 vehicle diagnosis, per stage"};
    std::vector<std::string> integrators{"cvode", "cpodes"};
    std::string effect = "valve_deadtime:delay=0.008";
    std::uint64_t perturb = 7;
    int threads = 2;
    app.add_option("--integrators", integrators, "Integrators to compare")->check(CLI::IsMember({"cvode", "cpodes"}));
    app.add_option("--effect", effect, "The records' effect (synth --effect syntax)");
    app.add_option("--perturb", perturb, "Seed of the unit's ±5 % draw");
    app.add_option("--threads", threads, "Diagnosis threads")->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);

    const std::vector<std::string> train{"upshift_1_2", "upshift_1_2_low", "upshift_1_2_high"};
    const std::vector<std::string> held{"upshift_2_3", "downshift_2_1"};
    std::cout << fmt::format("diagnosis of {} + {} records ({}, unit seed {}), {} threads\n", train.size(), held.size(),
                             effect, perturb, threads);
    for (const std::string& integ : integrators) {
        // The records are made by the reference integrator (the same data for every row).
        std::vector<DiagnosisFile> tr, ho;
        std::uint64_t noise = 1;
        for (const auto& s : train) tr.push_back(record(s, effect, perturb, noise++, "cpodes"));
        for (const auto& s : held) ho.push_back(record(s, effect, perturb, noise++, "cpodes"));
        Parameters p = Parameters::defaults();
        p.solver.integrator = integ;
        p.validate();
        DiagnosisOptions o;
        o.threads = threads;
        const auto t0 = std::chrono::steady_clock::now();
        const DiagnosisResult r = diagnose(p, tr, ho, o);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::string stages;
        for (const auto& [name, s] : r.stageSeconds)
            stages += fmt::format("{}{} {:.1f} s ({:.0f} %)", stages.empty() ? "" : ", ", name, s, 100 * s / wall);
        const auto& v = r.report["verdict"];
        const std::string named = v.value("effect", std::string("?"));
        const std::string best = v.contains("best_candidate") && v["best_candidate"].is_string()
                                     ? v["best_candidate"].get<std::string>()
                                     : named;
        std::cout << fmt::format("{:<7} wall {:7.1f} s; verdict {}, best candidate {}\n        {}\n", integ, wall,
                                 named, best, stages);
    }
    return 0;
}
