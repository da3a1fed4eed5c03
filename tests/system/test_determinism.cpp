// Determinism (docs/verification.md "Robustness"): the same run twice gives byte-identical
// outputs, and the thread count changes nothing but timing.json — for
// simulate, synth and diagnose (sweep: test_sweep_run compares 1 and 2
// threads byte for byte, journal included).
#include "diagnosis/Diagnosis.h"
#include "model/Effects.h"
#include "studies/Synth.h"

#define AMT_CLI_SUITE "test_determinism"
#include "support/CliHarness.h"
#include "support/PaperScenario.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace amt;
using namespace amt::testing;

namespace {
const std::string kLib = std::string(AMT_SOURCE_DIR) + "/examples/scenarios/";
}  // namespace

TEST(Determinism, SimulateTwiceGivesByteIdenticalFiles) {
    const fs::path d = scratch("simulate");
    for (const char* run_ : {"a", "b"}) {
        const Result r = run(std::string("simulate --quiet --no-plot --scenario ") + kLib +
                                 "upshift_1_2_drivetrain.yaml --out " + (d / run_).string(),
                             d);
        ASSERT_EQ(r.status, 0) << r.err;
    }
    for (const char* f : {"trace.csv", "events.csv", "summary.json"}) {
        const std::string a = slurp(d / "a" / f), b = slurp(d / "b" / f);
        EXPECT_FALSE(a.empty()) << f;
        EXPECT_EQ(a, b) << f << " differs between two identical runs";
    }
    // The wall time, the one figure that differs, is kept out of summary.json.
    const auto t = nlohmann::json::parse(slurp(d / "a/timing.json"));
    EXPECT_GT(t["wall_time_s"].get<double>(), 0.0);
    EXPECT_EQ(slurp(d / "a/summary.json").find("wall"), std::string::npos);
}

TEST(Determinism, SynthTwiceWithTheSameSeedsGivesByteIdenticalData) {
    const fs::path d = scratch("synth");
    for (const char* f : {"a.csv", "b.csv"}) {
        const Result r = run(std::string("synth --quiet --scenario ") + kLib +
                                 "upshift_1_2_drivetrain.yaml --perturb 3 --noise 4 --effect sensor_delay:delay=0.002 "
                                 "--out " +
                                 (d / f).string(),
                             d);
        ASSERT_EQ(r.status, 0) << r.err;
    }
    EXPECT_EQ(slurp(d / "a.csv"), slurp(d / "b.csv"));
    EXPECT_EQ(slurp(d / "a.meta.yaml"), slurp(d / "b.meta.yaml"));
}

TEST(Determinism, DiagnosisReportDoesNotDependOnTheThreadCount) {
    // A small diagnosis (the first 0.25 s of the upshift, one file each side,
    // one candidate, one perturbed replay for the tolerance): every number in
    // report.json and report.md must be the same with one thread as with two.
    Scenario sc = Scenario::loadFile(kLib + "upshift_1_2.yaml");
    sc.duration = 0.25;
    auto file = [&](std::uint64_t noise) {
        SynthOptions so;
        so.effects = {"engine_delay:delay=0.01"};
        so.noiseSeed = noise;
        so.origin = "f" + std::to_string(noise) + ".csv";
        return DiagnosisFile{so.origin, synthesize(paramsOf(sc), sc, so).data, sc};
    };
    const std::vector<DiagnosisFile> train{file(1)}, hold{file(2)};
    std::string reports[2], md[2];
    for (int threads : {1, 2}) {
        DiagnosisOptions o;
        for (const EffectInfo& e : effectCatalogue())
            if (e.name != "engine_delay") o.exclude.push_back(e.name);
        o.threads = threads;
        o.toleranceSamples = 1;
        o.refine = 1;
        o.maxEvaluations = 2;
        const DiagnosisResult r = diagnose(paramsOf(sc), train, hold, o);
        reports[threads - 1] = r.report.dump(2);
        md[threads - 1] = r.markdown;
    }
    EXPECT_EQ(reports[0], reports[1]);
    EXPECT_EQ(md[0], md[1]);
}
