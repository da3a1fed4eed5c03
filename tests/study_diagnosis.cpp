// Blind harness of the diagnosis (ctest -L study; hours on 2 cores): for every
// catalogue effect at two magnitudes, a "vehicle" (nominal parameters drawn
// within ±5 %, one seed per case) records five manoeuvres with sensor noise;
// three train, two are held out; the diagnoser sees every effect and is never
// told the label. Null cases (no effect) and excluded-cause cases complete it.
// Writes the table to AMT_BINARY_DIR/study_diagnosis.md and prints it.
#include "diagnosis/Diagnosis.h"
#include "model/Effects.h"
#include "model/OutputFiles.h"
#include "model/ParallelFor.h"
#include "model/SensorModel.h"
#include "model/Synth.h"

#include "PaperScenario.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>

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

DiagnosisResult runDiagnosis(const Case& c, std::uint64_t seed, DiagnosisOptions o);

Outcome runCase(const Case& c, std::uint64_t seed) {
    DiagnosisOptions o;
    o.exclude = c.exclude;
    const auto t0 = std::chrono::steady_clock::now();
    const DiagnosisResult r = runDiagnosis(c, seed, o);
    Outcome out;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& v = r.report["verdict"];
    out.verdict = v["effect"];
    out.shrink = v["holdout_shrink"].get<double>();
    if (!v["params"].empty()) out.value = v["params"].begin().value()["value"].get<double>();
    return out;
}

DiagnosisResult runDiagnosis(const Case& c, std::uint64_t seed, DiagnosisOptions o) {
    const char* trainS[] = {"upshift_1_2", "upshift_1_2_low", "upshift_1_2_high"};
    const char* holdS[] = {"upshift_2_3", "downshift_2_1"};
    std::vector<DiagnosisFile> train, hold;
    std::uint64_t noise = 100 * seed;
    auto make = [&](const char* name) {
        const Scenario sc = library(name);
        SynthOptions so;
        so.effects = c.effects;
        so.perturbSeed = seed;
        so.noiseSeed = ++noise;
        SynthResult r = synthesize(paramsOf(sc), sc, so);
        return DiagnosisFile{std::string(name) + ".csv", std::move(r.data), sc};
    };
    for (const char* s : trainS) train.push_back(make(s));
    for (const char* s : holdS) hold.push_back(make(s));
    o.exclude = c.exclude;
    return diagnose(paramsOf(library("upshift_1_2")), train, hold, o);
}
}  // namespace

/** The five measured cases of the nuisance calibration (docs/diagnosis.md):
three effects and two null vehicles, each on its own ±5 % vehicle. Env:
AMT_DIAG_CALIBRATE=0 runs the uncalibrated method, AMT_DIAG_CASES=0,3 a subset. */
TEST(DiagnosisStudy, CalibratedBlindCases) {
    struct C {
        Case c;
        std::uint64_t seed;
    };
    const std::vector<C> cases{
        {{"clutch_mu_slip", {"clutch_mu_slip:slope=0.003"}, 0.003, {}}, 11},
        {{"valve_deadtime", {"valve_deadtime:delay=0.016"}, 0.016, {}}, 12},
        {{"oil_air", {"oil_air:fraction=0.02"}, 0.02, {}}, 13},
        {{"none", {}, NAN, {}}, 5},
        {{"none", {}, NAN, {}}, 6},
    };
    const char* calEnv = std::getenv("AMT_DIAG_CALIBRATE");
    const bool calibrate = !calEnv || std::string(calEnv) != "0";
    const char* sel = std::getenv("AMT_DIAG_CASES");
    std::string md = fmt::format("calibrate {}\n\n| truth | seed | verdict | true-effect fit | size error | shrink vs null "
                                 "| shrink vs nominal | held-out gap nominal / null / after | BIC | hold pass | wall s |\n"
                                 "|---|---|---|---|---|---|---|---|---|---|---|\n",
                                 calibrate);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        if (sel && std::string(sel).find(std::to_string(i)) == std::string::npos) continue;
        const C& k = cases[i];
        DiagnosisOptions o;
        o.calibrate = calibrate;
        o.threads = 2;
        const auto t0 = std::chrono::steady_clock::now();
        const DiagnosisResult r = runDiagnosis(k.c, k.seed, o);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const auto& v = r.report["verdict"];
        // The true effect's own row of the ranking (fitted or not).
        double val = NAN, shr = NAN, shrNom = NAN, gNom = NAN, gNull = NAN, gAfter = NAN;
        std::string bic = "-", hp = "-";
        for (const auto& j : r.report["ranking"]) {
            const bool mine = k.c.label == "none" ? j.value("fitted", false) : j["effect"] == k.c.label;
            if (!mine || !j.value("fitted", false)) continue;
            val = j["params"].begin().value()["value"].get<double>();
            shr = j["shrink"];
            gNull = j["holdout_gap_before"];
            gAfter = j["holdout_gap_after"];
            bic = j["bic_pass"].get<bool>() ? "pass" : "fail";
            if (j.contains("calibrated")) {
                shrNom = j["calibrated"]["shrink_vs_nominal"];
                gNom = j["calibrated"]["holdout_gap_nominal"];
                hp = j["calibrated"]["holdout_pass"].get<bool>() ? "pass" : "fail";
            }
            if (k.c.label == "none") bic = std::string(j["effect"]) + " " + bic;
            break;
        }
        const std::string row = fmt::format(
            "| {} | {} | {} | {:.4g} | {:+.1f} % | {:.0f} % | {:.0f} % | {:.3g} / {:.3g} / {:.3g} | {} | {} | {:.0f} |\n",
            k.c.label, k.seed, v["effect"].get<std::string>(), val, 100 * (val - k.c.truthValue) / k.c.truthValue,
            100 * shr, 100 * shrNom, gNom, gNull, gAfter, bic, hp, secs);
        md += row;
        std::fprintf(stderr, "%s", row.c_str());
        writeFileAtomically(fmt::format("{}/study_diagnosis_case{}_{}.json", AMT_BINARY_DIR, i, calibrate ? "cal" : "nocal"),
                            r.report.dump(1));
    }
    std::printf("%s", md.c_str());
}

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

// One-off sensitivity scan behind the diagnosis' nuisance list (docs/diagnosis.md):
// for every parameter that `synth --perturb` draws, the noise-free records of
// upshift_1_2 and upshift_2_3 with that parameter +5 %, against nominal, as
// the RMS of the change in units of each channel's σ_sensor. Run with
// --gtest_also_run_disabled_tests --gtest_filter='*Scan*'.
TEST(DiagnosisStudy, DISABLED_NuisanceSensitivityScan) {
    std::vector<std::pair<std::string, Scenario>> files;
    for (const char* n : {"upshift_1_2", "upshift_2_3"}) files.emplace_back(n, library(n));
    Parameters probe = paramsOf(files.front().second);
    const nlohmann::json keys = perturbParameters(probe, 1);
    std::vector<std::string> names;
    for (const auto& [k, v] : keys.items()) names.push_back(k);
    std::vector<MeasuredData> nominal;
    for (auto& [n, sc] : files) {
        SynthOptions o;
        nominal.push_back(synthesize(paramsOf(sc), sc, o).data);
    }
    std::vector<std::vector<double>> score(names.size(), std::vector<double>(files.size(), NAN));
    parallelFor(int(names.size() * files.size()), 2, [&](int job) {
        const std::size_t k = std::size_t(job) / files.size(), f = std::size_t(job) % files.size();
        const Scenario& sc = files[f].second;
        Parameters q = paramsOf(sc);
        try {
            q.set(fmt::format("{}={:.17g}", names[k], 1.05 * q.get(names[k])));
            q.validate();
            SynthOptions o;
            const MeasuredData d = synthesize(q, sc, o).data;
            double s = 0;
            long n = 0;
            for (const MeasuredChannel& c : d.channels()) {
                if (c.discrete || MeasuredData::isInputChannel(c.name)) continue;
                const double sig = channelNoise(c).sigma;
                if (!(sig > 0)) continue;
                const auto& a = c.values;
                const auto& b = nominal[f].channel(c.name).values;
                for (std::size_t i = 0; i < a.size(); ++i) {
                    s += (a[i] - b[i]) * (a[i] - b[i]) / (sig * sig);
                    ++n;
                }
            }
            score[k][f] = std::sqrt(s / double(n));
        } catch (const std::exception&) {
        }
    });
    std::vector<std::size_t> idx(names.size());
    for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    auto tot = [&](std::size_t k) { return std::hypot(score[k][0], score[k][1]); };
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return tot(a) > tot(b); });
    for (std::size_t k : idx) std::printf("%-28s %10.3g %10.3g\n", names[k].c_str(), score[k][0], score[k][1]);
}
