// Blind harness of the diagnosis (ctest -L study; hours on 2 cores): for every
// catalogue effect at two magnitudes, a "vehicle" (nominal parameters drawn
// within ±5 %, one seed per case) records five manoeuvres with sensor noise;
// three train, two are held out; the diagnoser sees every effect and is never
// told the label. Null cases (no effect) and excluded-cause cases complete it.
// Writes the table to AMT_BINARY_DIR/study_diagnosis.md and prints it.
#include "diagnosis/Diagnosis.h"
#include "model/Effects.h"
#include "model/OutputFiles.h"
#include "model/Synth.h"

#include "PaperScenario.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>

using namespace amt;
using namespace amt::testing;

namespace {
Scenario library(const std::string& name) {
    return Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml");
}

struct Case {
    std::string label;               // effect name, "none" or "excluded:<name>"
    std::vector<std::string> effects;  // truth specs
    double truthValue = NAN;         // primary parameter
    std::vector<std::string> exclude;
};

struct Outcome {
    std::string verdict;
    double value = NAN, shrink = 0;
    double seconds = 0;
};

Outcome runCase(const Case& c, std::uint64_t seed) {
    const char* trainS[] = {"upshift_1_2", "upshift_1_2_low", "upshift_1_2_high"};
    const char* holdS[] = {"upshift_2_3", "downshift_2_1"};
    std::vector<DiagnosisFile> train, hold;
    std::uint64_t noise = 100 * seed;
    auto make = [&](const char* name) {
        const Scenario sc = library(name);
        SynthOptions o;
        o.effects = c.effects;
        o.perturbSeed = seed;
        o.noiseSeed = ++noise;
        SynthResult r = synthesize(paramsOf(sc), sc, o);
        return DiagnosisFile{std::string(name) + ".csv", std::move(r.data), sc};
    };
    for (const char* s : trainS) train.push_back(make(s));
    for (const char* s : holdS) hold.push_back(make(s));
    DiagnosisOptions o;
    o.exclude = c.exclude;
    const auto t0 = std::chrono::steady_clock::now();
    const DiagnosisResult r = diagnose(paramsOf(library("upshift_1_2")), train, hold, o);
    Outcome out;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& v = r.report["verdict"];
    out.verdict = v["effect"];
    out.shrink = v["holdout_shrink"].get<double>();
    if (!v["params"].empty()) out.value = v["params"].begin().value()["value"].get<double>();
    return out;
}
}  // namespace

TEST(DiagnosisStudy, BlindHarnessOverTheCatalogue) {
    std::vector<Case> cases;
    for (const EffectInfo& e : effectCatalogue()) {
        const EffectParam& p = e.params.front();
        for (double m : {1.0, 2.0}) {
            const double v = std::clamp(p.off + m * (p.typical - p.off), p.min, p.max);
            cases.push_back({e.name, {fmt::format("{}:{}={:.6g}", e.name, p.name, v)}, v, {}});
        }
    }
    for (int k = 0; k < 4; ++k) cases.push_back({"none", {}, NAN, {}});
    cases.push_back({"excluded:clutch_mu_slip", {"clutch_mu_slip:slope=0.003"}, 0.003, {"clutch_mu_slip"}});
    cases.push_back({"excluded:oil_air", {"oil_air:fraction=0.02"}, 0.02, {"oil_air"}});

    std::string md = "| truth | value | verdict | fitted | size error | held-out shrink | wall s |\n|---|---|---|---|---|---|---|\n";
    int effectCases = 0, top1 = 0, nulls = 0, nullNone = 0, excl = 0, exclOk = 0;
    double shrinkSum = 0;
    std::uint64_t seed = 1;
    for (const Case& c : cases) {
        const Outcome o = runCase(c, seed++);
        const bool isEffect = c.label != "none" && c.label.rfind("excluded:", 0) != 0;
        double sizeErr = NAN;
        if (isEffect) {
            ++effectCases;
            if (o.verdict == c.label) {
                ++top1;
                shrinkSum += o.shrink;
                sizeErr = (o.value - c.truthValue) / c.truthValue;
            }
        } else if (c.label == "none") {
            ++nulls;
            nullNone += o.verdict == "none";
        } else {
            ++excl;
            exclOk += o.verdict == "unexplained" || o.verdict == "none";
        }
        const std::string row = fmt::format("| {} | {:.4g} | {} | {:.4g} | {:+.1f} % | {:.0f} % | {:.0f} |\n", c.label,
                                            c.truthValue, o.verdict, o.value, 100 * sizeErr, 100 * o.shrink, o.seconds);
        md += row;
        std::fprintf(stderr, "%s", row.c_str());  // progress: the study runs for hours
    }
    md += fmt::format("\ntop-1 {}/{} ({:.0f} %), mean held-out shrink when right {:.0f} %, null -> none {}/{}, "
                      "excluded cause not named {}/{}\n",
                      top1, effectCases, 100.0 * top1 / effectCases, top1 ? 100 * shrinkSum / top1 : 0.0, nullNone,
                      nulls, exclOk, excl);
    std::printf("%s", md.c_str());
    writeFileAtomically(std::string(AMT_BINARY_DIR) + "/study_diagnosis.md", md);
    EXPECT_GE(double(top1) / effectCases, 0.9);
    EXPECT_EQ(nullNone, nulls);
}
