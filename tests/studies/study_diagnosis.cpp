// Blind harness of the diagnosis (ctest -L study; hours on 2 cores): for every
// catalogue effect at two magnitudes, a "vehicle" (nominal parameters drawn
// within ±5 %, one seed per case) records five manoeuvres with sensor noise;
// three train, two are held out (Design); the diagnoser sees every effect and is never
// told the label. Null cases (no effect) and excluded-cause cases complete it.
// Writes the table to AMT_BINARY_DIR/study_diagnosis.md and prints it.
#include "core/ParallelFor.h"
#include "diagnosis/Diagnosis.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "model/Effects.h"
#include "studies/SensorModel.h"
#include "studies/Synth.h"

#include "support/PaperScenario.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>

using namespace amt;
using namespace amt::testing;

namespace {
/** A manoeuvre of examples/scenarios, or with a folder ("benches/valve_reversals") of examples/. */
Scenario library(const std::string& name) {
    const std::string dir = name.find('/') == std::string::npos ? "/examples/scenarios/" : "/examples/";
    return Scenario::loadFile(std::string(AMT_SOURCE_DIR) + dir + name + ".yaml");
}

struct Case {
    std::string label;                 // effect name, "none" or "excluded:<name>"
    std::vector<std::string> effects;  // truth specs
    double truthValue = NAN;           // primary parameter
    std::vector<std::string> exclude;
    double magnitude = NAN;  // times the typical effect (valueAtMagnitude)
};

/** The harness's manoeuvres: three train, two are held out. Default: design
D (docs/diagnosis.md), a 1→2 and a 2→3 upshift and a 2→1 downshift to train,
their low-throttle 2→3 and 2→1 held out. */
struct Design {
    std::vector<std::string> train{"upshift_1_2", "upshift_2_3", "downshift_2_1"};
    std::vector<std::string> hold{"upshift_2_3_low", "downshift_2_1_low"};
    /// What the records hold (synth --channels): vehicle, or all (with the bench's pressures).
    std::string channels = "vehicle";
    /// Bench records {manoeuvre, trains} of the vehicle's own hydraulic unit (examples/benches,
    /// --channels bench), in seed order; none in design D (AMT_HARNESS_BENCH=1: design E, the
    /// valve bench; 2: design F, and the actuator mechanics on a pressure-supplied rig; 3:
    /// design G, and the clutch on an inertia dyno).
    std::vector<std::pair<std::string, bool>> benches{};
    /// Every record {manoeuvre, trains}: the vehicle's first (their noise seeds as in
    /// design D, which has no bench), then the benches'.
    std::vector<std::pair<std::string, bool>> records() const {
        std::vector<std::pair<std::string, bool>> r;
        for (const auto* list : {&train, &hold})
            for (const std::string& n : *list) r.emplace_back(n, list == &train);
        r.insert(r.end(), benches.begin(), benches.end());
        return r;
    }
    /// The first design (three 1→2 upshifts to train): the calibrated study's documented figures.
    static Design upshifts12() {
        return {{"upshift_1_2", "upshift_1_2_low", "upshift_1_2_high"}, {"upshift_2_3", "downshift_2_1"}, "vehicle"};
    }
};

/** Comma-separated list (empty string: none). */
std::vector<std::string> splitList(const std::string& t) {
    std::vector<std::string> v;
    for (std::size_t a = 0; a < t.size();) {
        const std::size_t b = std::min(t.find(',', a), t.size());
        if (b > a) v.push_back(t.substr(a, b - a));
        a = b + 1;
    }
    return v;
}

DiagnosisResult runDiagnosis(const Case& c, std::uint64_t seed, DiagnosisOptions o, bool perturb = true,
                             const Design& d = {}) {
    const std::vector<std::pair<std::string, bool>> records = d.records();
    std::vector<DiagnosisFile> files(records.size(), DiagnosisFile{"", MeasuredData("", {}, {}), Scenario{}});
    parallelFor(int(records.size()), 0, [&](int k) {
        const std::string& name = records[std::size_t(k)].first;
        const Scenario sc = library(name);
        SynthOptions so;
        so.effects = c.effects;
        if (perturb) so.perturbSeed = seed;
        so.perturbSpread = o.toleranceSpread;  // the vehicle is what the diagnoser is told it is
        so.channels = sc.rig ? "bench" : d.channels;
        so.noiseSeed = 100 * seed + std::uint64_t(k) + 1;
        SynthResult r = synthesize(paramsOf(sc), sc, so);
        files[std::size_t(k)] = DiagnosisFile{name + ".csv", std::move(r.data), sc};
    });
    std::vector<DiagnosisFile> train, hold;
    for (std::size_t k = 0; k < files.size(); ++k) (records[k].second ? train : hold).push_back(std::move(files[k]));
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
    std::string md = fmt::format(
        "calibrate {}\n\n| truth | seed | verdict | true-effect fit | size error | shrink vs null "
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
        const DiagnosisResult r = runDiagnosis(k.c, k.seed, o, true, Design::upshifts12());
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
            "| {} | {} | {} | {:.4g} | {:+.1f} % | {:.0f} % | {:.0f} % | {:.3g} / {:.3g} / {:.3g} | {} | {} | {:.0f} "
            "|\n",
            k.c.label, k.seed, v["effect"].get<std::string>(), val, 100 * (val - k.c.truthValue) / k.c.truthValue,
            100 * shr, 100 * shrNom, gNom, gNull, gAfter, bic, hp, secs);
        md += row;
        std::fprintf(stderr, "%s", row.c_str());
        writeFileAtomically(
            fmt::format("{}/study_diagnosis_case{}_{}.json", AMT_BINARY_DIR, i, calibrate ? "cal" : "nocal"),
            r.report.dump(1));
    }
    std::printf("%s", md.c_str());
}

/** The calibrated fit on a resonance-shifting effect: harness case 3 (a
1e4 N·m/rad tyre on vehicle 4, design D), the tyre the only candidate. From
rigid, the typical tyre (2e4) runs worse than none, so the chord points to a
negative compliance; from the null's point and from the nominal one the fit
stayed rigid (`unexplained`). The third start, the tyre fitted alone from the
uncalibrated fit's start and then jointly, finds it (measured 9439, −6 %). */
TEST(DiagnosisStudy, CalibratedFitFindsTheSofterTyre) {
    std::vector<std::string> others;
    for (const EffectInfo& e : effectCatalogue())
        if (e.name != "tyre") others.push_back(e.name);
    DiagnosisOptions o;
    o.calibrate = true;
    o.refine = 1;
    const DiagnosisResult r = runDiagnosis({"tyre", {"tyre:stiffness=10000"}, 1e4, others, 2.0}, 4, o);
    const auto& v = r.report["verdict"];
    ASSERT_EQ(v["effect"], "tyre") << v.dump(1);
    const double k = v["params"]["stiffness"]["value"];
    EXPECT_NEAR(k, 1e4, 1e3);
    EXPECT_GT(v["holdout_shrink"].get<double>(), 0.5);  // against the nuisance-only null
}

namespace {
/** The harness's cases: every catalogue effect at its typical size and twice
it (valueAtMagnitude: half the stiffness of the tyre), four null vehicles,
two excluded causes, then each effect at four times its typical size where
the range allows more than twice (cases 26 on, appended so the earlier
cases keep their vehicles). */
std::vector<Case> harnessCases() {
    std::vector<Case> cases;
    auto at = [](const EffectInfo& e, double m) {
        const EffectParam& p = e.params.front();
        const double v = valueAtMagnitude(p, m);
        return Case{e.name, {fmt::format("{}:{}={:.6g}", e.name, p.name, v)}, v, {}, m};
    };
    for (const EffectInfo& e : effectCatalogue())
        for (double m : {1.0, 2.0}) cases.push_back(at(e, m));
    for (int k = 0; k < 4; ++k) cases.push_back({"none", {}, NAN, {}});
    cases.push_back({"excluded:clutch_mu_slip", {"clutch_mu_slip:slope=0.003"}, 0.003, {"clutch_mu_slip"}});
    cases.push_back({"excluded:oil_air", {"oil_air:fraction=0.02"}, 0.02, {"oil_air"}});
    for (const EffectInfo& e : effectCatalogue())
        if (valueAtMagnitude(e.params.front(), 4.0) != valueAtMagnitude(e.params.front(), 2.0))
            cases.push_back(at(e, 4.0));
    return cases;
}

/** AMT_HARNESS_CASES=26,20,5: the indices to run, in that order (unset: all
n in order), so the cases that matter most finish first in a long run. */
std::vector<std::size_t> caseOrder(std::size_t n) {
    std::vector<std::size_t> order;
    if (const char* sel = std::getenv("AMT_HARNESS_CASES")) {
        for (const std::string& t : splitList(sel))
            if (const std::size_t i = std::stoul(t); i < n) order.push_back(i);
    } else {
        for (std::size_t i = 0; i < n; ++i) order.push_back(i);
    }
    return order;
}

/** The report's suffix of a design's benches: _bench (E), _bench_mech (F), _bench_dyno (G). */
std::string benchSuffix(const Design& d) {
    switch (d.benches.size()) {
        case 0: return "";
        case 2: return "_bench";
        case 4: return "_bench_mech";
        default: return "_bench_dyno";
    }
}

/** AMT_HARNESS_TRAIN / AMT_HARNESS_HOLD=name,name: library manoeuvres instead of the default design;
AMT_HARNESS_CHANNELS=all: the records hold the bench channels (pressures) too; AMT_HARNESS_BENCH=0…3
the bench records (designs D…G), `defaultBench` when unset. */
Design designFromEnv(const char* defaultBench = "0") {
    Design d;
    if (const char* t = std::getenv("AMT_HARNESS_TRAIN")) d.train = splitList(t);
    if (const char* h = std::getenv("AMT_HARNESS_HOLD")) d.hold = splitList(h);
    if (const char* c = std::getenv("AMT_HARNESS_CHANNELS")) d.channels = c;
    const std::string b = std::getenv("AMT_HARNESS_BENCH") ? std::getenv("AMT_HARNESS_BENCH") : defaultBench;
    if (b != "0" && b != "1" && b != "2" && b != "3")
        throw std::invalid_argument("AMT_HARNESS_BENCH=" + b + ": expected 0 (design D), 1 (E), 2 (F) or 3 (G)");
    if (b == "1" || b == "2" || b == "3")
        d.benches = {{"benches/valve_reversals", true}, {"benches/valve_reversals_b", false}};
    if (b == "2" || b == "3") {  // appended: the valve bench's records keep design E's noise seeds
        d.benches.emplace_back("benches/actuator_mechanics", true);
        d.benches.emplace_back("benches/actuator_mechanics_b", false);
    }
    if (b == "3") {  // and the earlier ones design F's
        d.benches.emplace_back("benches/clutch_dyno", true);
        d.benches.emplace_back("benches/clutch_dyno_b", false);
    }
    return d;
}

/** The report's event flags, short: "upshift_1_2_high synchro_end missing; …" ("-": none). */
std::string flagsOf(const nlohmann::json& report) {
    std::string s;
    for (const auto& f : report["where"]["event_flags"]) {
        std::string file = f["file"];
        if (file.size() > 4 && file.compare(file.size() - 4, 4, ".csv") == 0) file.resize(file.size() - 4);
        const std::string kind =
            f["kind"] == "beyond_tolerance"
                ? fmt::format("{:+.0f} ms", 1e3 * (f["measured_s"].get<double>() - f["nominal_s"].get<double>()))
                : f["kind"].get<std::string>();
        s += fmt::format("{}{} {} {}", s.empty() ? "" : "; ", file, f["event"].get<std::string>(), kind);
    }
    return s.empty() ? "-" : s;
}

/** AMT_HARNESS_PERTURB=0: exact nominal vehicles (default: each case's ±5 % draw). */
bool perturbFromEnv() {
    const char* e = std::getenv("AMT_HARNESS_PERTURB");
    return !e || std::string(e) != "0";
}

/** An integer from the environment, or `fallback` if unset. */
int intFromEnv(const char* name, int fallback) {
    const char* e = std::getenv(name);
    return e ? std::stoi(e) : fallback;
}
/** AMT_HARNESS_TOLERANCE_SAMPLES=n: tolerance draws per file (default: the diagnoser's). */
int toleranceSamplesFromEnv(int fallback) { return intFromEnv("AMT_HARNESS_TOLERANCE_SAMPLES", fallback); }
/** AMT_HARNESS_TOLERANCE_WINDOW=w: the local tolerance band's half-width in samples (default: the diagnoser's). */
int toleranceWindowFromEnv(int fallback) { return intFromEnv("AMT_HARNESS_TOLERANCE_WINDOW", fallback); }

/** AMT_HARNESS_SPREAD=s: every vehicle drawn within ±s (relative) of nominal,
and the diagnoser told so (DiagnosisOptions::toleranceSpread; default the
documented ±5 %): how well the parameters must be known for a size to be named. */
double spreadFromEnv(double fallback) {
    const char* e = std::getenv("AMT_HARNESS_SPREAD");
    return e ? std::stod(e) : fallback;
}
/** The output files' suffix for a non-default spread ("" at ±5 %). */
std::string spreadSuffix(double spread) {
    return spread == kPerturbSpread ? std::string() : fmt::format("_spread{:g}", spread);
}

/** AMT_HARNESS_SCREEN_SIZES=1,2,4: the diagnoser's screening sizes
(DiagnosisOptions::screenSizes; default the diagnoser's). */
std::vector<double> screenSizesFromEnv() {
    std::vector<double> sizes = DiagnosisOptions{}.screenSizes;
    if (const char* e = std::getenv("AMT_HARNESS_SCREEN_SIZES")) {
        sizes.clear();
        for (const std::string& t : splitList(e)) sizes.push_back(std::stod(t));
    }
    return sizes;
}
/** The output files' suffix for non-default screening sizes ("" for the default). */
std::string screenSuffix(const std::vector<double>& sizes) {
    return sizes == DiagnosisOptions{}.screenSizes ? std::string() : fmt::format("_screen{}", fmt::join(sizes, "-"));
}

/** Case i's vehicle (perturbation seed; its noise seeds follow from it):
i + 1 + AMT_HARNESS_SEED_BASE (default 0). Another base gives a fresh set of
vehicles, on which a design chosen with the default set is checked blind. */
std::uint64_t seedBase() {
    const char* b = std::getenv("AMT_HARNESS_SEED_BASE");
    return b ? std::stoull(b) : 0ull;
}
std::uint64_t vehicleSeed(std::size_t i) { return std::uint64_t(i + 1) + seedBase(); }

/** AMT_HARNESS_CALIBRATE=1: the diagnoser with the nuisance calibration (DiagnosisOptions::calibrate). */
bool calibrateFromEnv() {
    const char* e = std::getenv("AMT_HARNESS_CALIBRATE");
    return e && std::string(e) == "1";
}

/** AMT_HARNESS_RANK_BY=tolerance (unset: the diagnoser's default) or holdout: what orders the
fitted candidates (DiagnosisOptions::rankBy). */
DiagnosisOptions::RankBy rankByFromEnv() {
    const char* e = std::getenv("AMT_HARNESS_RANK_BY");
    const std::string r = e ? e : "tolerance";
    if (r != "tolerance" && r != "holdout")
        throw std::invalid_argument("AMT_HARNESS_RANK_BY=" + r + ": expected tolerance or holdout");
    return r == "holdout" ? DiagnosisOptions::RankBy::HoldoutShrink : DiagnosisOptions::RankBy::ToleranceCorrected;
}

std::string describe(const Design& d) {
    auto join = [&](bool trains) {
        std::string s;
        for (const auto& [n, t] : d.records())
            if (t == trains) s += (s.empty() ? "" : ", ") + n;
        return s;
    };
    return fmt::format("training {}; held out {}; channels {}; vehicle seeds case + 1{}; vehicles within ±{:g} %",
                       join(true), join(false), d.channels,
                       seedBase() ? fmt::format(" + {}", seedBase()) : std::string(),
                       100 * spreadFromEnv(kPerturbSpread));
}
}  // namespace

/** The blind harness. Every case is a ±5 % vehicle (its own perturbation
seed) with the truth effect, recording the five manoeuvres with noise; the
diagnoser sees every effect (the excluded cases: all but the cause) and is
not told the label. The harness alone knows the truth, and uses it twice:
(1) observability — the true effect at its true size is also handed to the
diagnoser as a given hypothesis (DiagnosisOptions::evaluate, not fitted):
if even the truth does not pass the verdict's tests (passesVerdictTests:
held-out nominal gap > noneGap, BIC, and the excess shrink of the training
and of the held-out gap ≥ minShrink, also without each set's strongest
cell), no diagnoser can name it on this
evidence and the case is counted apart; (2) scoring.
Env: AMT_HARNESS_CASES=0,5,21 runs a subset (indices as in the table);
AMT_HARNESS_PERTURB=0 records every case on the exact nominal vehicle (the
diagnoser still assumes the ±5 % tolerance): it tells the method's own
limits from those the tolerance sets; AMT_HARNESS_TRAIN / AMT_HARNESS_HOLD
replace the manoeuvres, AMT_HARNESS_SEED_BASE the vehicles (vehicleSeed),
AMT_HARNESS_TOLERANCE_SAMPLES the tolerance draws per file, AMT_HARNESS_TOLERANCE_WINDOW the
local tolerance band (DiagnosisOptions::toleranceWindow), AMT_HARNESS_CALIBRATE=1 turns the nuisance calibration on,
AMT_HARNESS_SPREAD the vehicles' and the diagnoser's tolerance (spreadFromEnv),
AMT_HARNESS_SCREEN_SIZES the screening sizes (screenSizesFromEnv), AMT_HARNESS_BENCH the bench
records (designFromEnv; default 3, design G: the valve bench's two records, the actuator mechanics'
two and the clutch dyno's two; 0 is design D, the shifts alone, 1 design E, 2 design F);
AMT_HARNESS_RANK_BY=holdout ranks by the plain held-out shrink instead of the tolerance-corrected
one (DiagnosisOptions::rankBy; suffix _rankhold).
Writes AMT_BINARY_DIR/study_diagnosis.md (…_exact.md without perturbation, …_cal.md calibrated, …_bench.md design E,
…_bench_mech.md F, …_bench_dyno.md G)
after every case. */
TEST(DiagnosisStudy, BlindHarnessOverTheCatalogue) {
    const std::vector<Case> cases = harnessCases();
    const Design design = designFromEnv("3");
    const bool perturb = perturbFromEnv();
    const bool calibrate = calibrateFromEnv();
    const double spread = spreadFromEnv(kPerturbSpread);
    const std::vector<double> screenSizes = screenSizesFromEnv();
    const DiagnosisOptions::RankBy rankBy = rankByFromEnv();
    const std::string suffix = std::string(perturb ? "" : "_exact") + (calibrate ? "_cal" : "") +
                               (design.channels == "vehicle" ? "" : "_" + design.channels) + benchSuffix(design) +
                               spreadSuffix(spread) + screenSuffix(screenSizes) +
                               (rankBy == DiagnosisOptions::RankBy::HoldoutShrink ? "_rankhold" : "");
    const auto cache = std::make_shared<ReplayCache>();
    const std::string header =
        "| # | truth | value | observable (truth's excess shrink training / held-out) | visible from (× typical; the "
        "truth's) "
        "| verdict | confidence | true effect's rank | fitted | size error "
        "| held-out gap nominal / fitted / truth | shrink | excess shrink | event flags | wall s |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::string rows;
    // Top-1: the truth heads the ranking (fitted candidates by their tolerance-corrected held-out shrink).
    int effectCases = 0, top1 = 0, observable = 0, top1Obs = 0, named = 0, namedObs = 0, nulls = 0, falseAlarms = 0,
        excl = 0, exclOk = 0;
    double excessObs = 0, sizeErrTop = 0;  // sums over top-1 observable cases / top-1 cases
    int nTopFitted = 0, wrong = 0, wrongHigh = 0, wrongTruthAlso = 0;
    int visible = 0, top1Vis = 0, obsVis = 0;  // effect cases the diagnoser says its training files can see
    struct Tier {
        int cases = 0, top1 = 0, observable = 0, named = 0;
    };
    std::map<double, Tier> byMagnitude;  // effect cases by times the typical effect
    std::string summary;
    for (std::size_t i : caseOrder(cases.size())) {
        const Case& c = cases[i];
        const bool isEffect = c.label != "none" && c.label.rfind("excluded:", 0) != 0;
        const std::string truthName = c.label.rfind("excluded:", 0) == 0 ? c.label.substr(9) : c.label;
        DiagnosisOptions o;
        o.cache = cache;
        o.toleranceSamples = toleranceSamplesFromEnv(o.toleranceSamples);
        o.toleranceWindow = toleranceWindowFromEnv(o.toleranceWindow);
        o.toleranceSpread = spread;
        o.screenSizes = screenSizes;
        o.rankBy = rankBy;
        o.evaluate = c.effects;
        o.calibrate = calibrate;
        if (calibrate)
            o.progress = [i](const std::string& m) { std::fprintf(stderr, "[case %zu] %s\n", i, m.c_str()); };
        const auto t0 = std::chrono::steady_clock::now();
        const DiagnosisResult r = runDiagnosis(c, vehicleSeed(i), o, perturb, design);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        writeFileAtomically(fmt::format("{}/study_harness_case{}{}.json", AMT_BINARY_DIR, i, suffix), r.report.dump(1));
        const auto& v = r.report["verdict"];
        const std::string verdict = v["effect"];
        // The candidates the verdict says it cannot tell apart from the named one.
        std::string alsoNamed;
        bool truthAmongAlso = false;
        for (const auto& a : v.value("ambiguous_with", nlohmann::json::array())) {
            alsoNamed += (alsoNamed.empty() ? " (or " : ", ") + a["effect"].get<std::string>();
            truthAmongAlso = truthAmongAlso || a["effect"] == truthName;
        }
        if (!alsoNamed.empty()) alsoNamed += ")";
        const double gapBefore = r.report["how_far"]["holdout_gap_before"];
        // Observability: the truth given as a hypothesis.
        double gapTruth = NAN, truthExcess = NAN, truthTrainExcess = NAN;
        bool obs = false;
        if (!c.effects.empty() && !r.report["evaluated"].empty() &&
            r.report["evaluated"][0].contains("excess_shrink")) {
            const auto& ev = r.report["evaluated"][0];
            gapTruth = ev["holdout_gap_after"];
            truthExcess = ev["excess_shrink"];
            truthTrainExcess = ev["training_excess_shrink"];
            obs = ev["passes_verdict_tests"];
        }
        // The true effect's place in the ranking and its fitted size.
        int rank = 0;
        double fitted = NAN, shrink = NAN, excess = NAN, gapAfter = NAN;
        double visibleFrom =
            NAN;  // the truth's smallest visible size, as the diagnoser reports it (NaN: none in range)
        for (std::size_t k = 0; k < r.report["ranking"].size(); ++k) {
            const auto& j = r.report["ranking"][k];
            if (j["effect"] != truthName) continue;
            rank = int(k) + 1;
            if (j.contains("detectability") && j["detectability"]["magnitude"].is_number())
                visibleFrom = j["detectability"]["magnitude"];
            if (j.value("fitted", false)) {
                fitted = j["params"].begin().value()["value"].get<double>();
                shrink = j["shrink"];
                excess = j["excess_shrink"];
                gapAfter = j["holdout_gap_after"];
            }
        }
        if (c.label == "none") {
            rank = 0;
            for (const auto& j : r.report["ranking"])
                if (j.value("fitted", false)) {
                    gapAfter = j["holdout_gap_after"];
                    shrink = j["shrink"];
                    excess = j["excess_shrink"];
                    break;
                }
        }
        const double sizeErr = (fitted - c.truthValue) / c.truthValue;
        if (isEffect) {
            ++effectCases;
            if (verdict != c.label && verdict != "none" && verdict != "unexplained") {
                ++wrong;
                wrongHigh += v.value("confidence", "") == "high";
                wrongTruthAlso += truthAmongAlso;
            }
            observable += obs;
            named += verdict == c.label;
            if (visibleFrom <= c.magnitude) {
                ++visible;
                top1Vis += rank == 1;
                obsVis += obs;
            }
            Tier& t = byMagnitude[c.magnitude];
            ++t.cases;
            t.top1 += rank == 1;
            t.observable += obs;
            t.named += verdict == c.label;
            namedObs += obs && verdict == c.label;
            if (rank == 1) {
                ++top1;
                top1Obs += obs;
                if (obs) excessObs += excess;
                if (std::isfinite(sizeErr)) {
                    ++nTopFitted;
                    sizeErrTop += std::abs(sizeErr);
                }
            }
        } else if (c.label == "none") {
            ++nulls;
            falseAlarms += verdict != "none" && verdict != "unexplained";
        } else {
            ++excl;
            exclOk += verdict == "unexplained" || verdict == "none" || v.value("confidence", "") == "low";
        }
        auto g = [](double x) { return std::isfinite(x) ? fmt::format("{:.4g}", x) : std::string("-"); };
        auto gp = [](double x) { return std::isfinite(x) ? fmt::format("{:.0f} %", 100 * x) : std::string("-"); };
        auto g3 = [](double x) { return std::isfinite(x) ? fmt::format("{:.3g}", x) : std::string("-"); };
        const std::string row = fmt::format(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} / {} | {} | {} | {} | {:.0f} |\n", i, c.label,
            g(c.truthValue),
            c.effects.empty() ? std::string("-")
                              : fmt::format("{} ({:.0f} % / {:.0f} %)", obs ? "yes" : "no", 100 * truthTrainExcess,
                                            100 * truthExcess),
            !isEffect ? std::string("-")
                      : fmt::format("{} ({:g})",
                                    std::isfinite(visibleFrom) ? fmt::format("{:.2g}", visibleFrom) : "beyond range",
                                    c.magnitude),
            verdict + alsoNamed, v.value("confidence", std::string("-")),
            rank ? std::to_string(rank) : std::string("-"), g(fitted),
            std::isfinite(sizeErr) ? fmt::format("{:+.0f} %", 100 * sizeErr) : std::string("-"), g3(gapBefore),
            g3(gapAfter), g3(gapTruth), gp(shrink), gp(excess), flagsOf(r.report), secs);
        rows += row;
        std::fprintf(stderr, "%s", row.c_str());  // progress: the study runs for over an hour
        auto pc = [](int a, int b) { return b ? fmt::format("{:.0f} %", 100.0 * a / b) : std::string("-"); };
        summary = "\n" + describe(design) + ".\n" +
                  fmt::format(
                      "\nEffect cases {}: top-1 (truth heads the ranking) {} ({}), mean |size error| there {:.0f} %; "
                      "verdict names "
                      "the truth {} ({}). Observable (the truth given as a hypothesis passes the verdict's tests) {}: "
                      "top-1 {} ({}), "
                      "mean held-out excess shrink of the fitted truth {:.0f} %, verdict names it {} ({}). Null "
                      "vehicles {}: false "
                      "alarms {} ({}). Excluded cause {}: unexplained, none or low confidence {}. Replays cached "
                      "across cases: {} "
                      "({} hits). Wrong effect named: {} (high confidence {}; the truth among the candidates the "
                      "verdict says it cannot tell apart {}). Visible (the truth's size at least the smallest "
                      "one the diagnoser reports its training files can see) {}: top-1 {} ({}), observable {}.\n",
                      effectCases, top1, pc(top1, effectCases), nTopFitted ? 100 * sizeErrTop / nTopFitted : 0.0, named,
                      pc(named, effectCases), observable, top1Obs, pc(top1Obs, observable),
                      top1Obs ? 100 * excessObs / top1Obs : 0.0, namedObs, pc(namedObs, observable), nulls, falseAlarms,
                      pc(falseAlarms, nulls), excl, exclOk, cache->size(), cache->getHits(), wrong, wrongHigh,
                      wrongTruthAlso, visible, top1Vis, pc(top1Vis, visible), obsVis);
        if (!byMagnitude.empty()) summary += "\nBy size:";
        for (const auto& [m, t] : byMagnitude)
            summary += fmt::format(" {:g} × typical: {} cases, top-1 {} ({}), observable {}, named {}.", m, t.cases,
                                   t.top1, pc(t.top1, t.cases), t.observable, t.named);
        summary += "\n";
        writeFileAtomically(std::string(AMT_BINARY_DIR) + "/study_diagnosis" + suffix + ".md", header + rows + summary);
    }
    std::printf("%s%s%s", header.c_str(), rows.c_str(), summary.c_str());
    if (observable) EXPECT_GE(double(top1Obs) / observable, 0.9);
    if (top1Obs) EXPECT_GE(excessObs / top1Obs, 0.7);
    if (nulls) EXPECT_LE(double(falseAlarms) / nulls, 0.05);
    EXPECT_EQ(exclOk, excl);
}

/** Design of experiments for the harness: which manoeuvre sets make the
effects observable on these vehicles. The effect cases of the harness (same
vehicles and noise seeds), each diagnosed with every candidate excluded and
the truth given as a hypothesis (no fits, ~10 replays a case once the
tolerance draws are cached): the count whose truth passes the verdict's tests
bounds what any diagnoser can name from that design. Env as the harness
(AMT_HARNESS_TRAIN, AMT_HARNESS_HOLD, AMT_HARNESS_CHANNELS, AMT_HARNESS_CASES, AMT_HARNESS_PERTURB).
Run with --gtest_also_run_disabled_tests --gtest_filter='*Observability*'. */
TEST(DiagnosisStudy, DISABLED_ObservabilityOfTheManoeuvreDesign) {
    const std::vector<Case> cases = harnessCases();
    const Design design = designFromEnv();
    const bool perturb = perturbFromEnv();
    const auto cache = std::make_shared<ReplayCache>();
    std::string md =
        describe(design) +
        "\n\n| # | truth | value | held-out gap nominal / truth | training gap nominal / truth "
        "| excess shrink training / held-out | observable | event flags |\n|---|---|---|---|---|---|---|---|\n";
    int n = 0, obs = 0;
    for (std::size_t i : caseOrder(cases.size())) {
        const Case& c = cases[i];
        if (c.effects.empty() || !c.exclude.empty()) continue;
        DiagnosisOptions o;
        o.cache = cache;
        o.evaluate = c.effects;
        Case blind = c;  // runDiagnosis takes the exclusions from the case
        for (const EffectInfo& e : effectCatalogue()) blind.exclude.push_back(e.name);
        DiagnosisResult r;
        try {
            r = runDiagnosis(blind, vehicleSeed(i), o, perturb, design);
        } catch (const std::exception& e) {  // e.g. this vehicle cannot run one of the manoeuvres
            const std::string row = fmt::format("| {} | {} | {:.4g} | failed: {} | | | | |\n", i, c.label, c.truthValue,
                                                std::string(e.what()).substr(0, 200));
            md += row;
            std::fprintf(stderr, "%s", row.c_str());
            continue;
        }
        const auto& ev = r.report["evaluated"][0];
        if (!ev.contains("excess_shrink")) {
            md += fmt::format("| {} | {} | {:.4g} | error: {} | | | | |\n", i, c.label, c.truthValue,
                              ev.value("error", "?"));
            continue;
        }
        const bool ok = ev["passes_verdict_tests"];
        ++n;
        obs += ok;
        const std::string row =
            fmt::format("| {} | {} | {:.4g} | {:.3g} / {:.3g} | {:.3g} / {:.3g} | {:.0f} % / {:.0f} % | {} | {} |\n", i,
                        c.label, c.truthValue, ev["holdout_gap_before"].get<double>(),
                        ev["holdout_gap_after"].get<double>(), ev["training_gap_before"].get<double>(),
                        ev["training_gap"].get<double>(), 100 * ev["training_excess_shrink"].get<double>(),
                        100 * ev["excess_shrink"].get<double>(), ok ? "yes" : "no", flagsOf(r.report));
        md += row;
        std::fprintf(stderr, "%s", row.c_str());
    }
    md += fmt::format("\nObservable {} of {}.\n", obs, n);
    std::printf("%s", md.c_str());
}

/** What a right model's gaps are: fresh null vehicles (±5 % draws, no
effect, noise) recorded on the harness's manoeuvres and replayed through the
nominal model with the tolerance band, every candidate excluded (no fits,
~25 replays a vehicle). The training and held-out gaps of these vehicles are
the distribution `noneGap` must clear: a null whose gap exceeds it would be
called `unexplained`, and an effect whose gap stays below it cannot be named.
Env: AMT_NULL_VEHICLES=n (default 20) or AMT_NULL_SEEDS=s,s,…, AMT_HARNESS_SEED_BASE (default here
200: vehicle seeds 201…, none of the harness's), AMT_HARNESS_TRAIN/HOLD/CHANNELS,
AMT_HARNESS_TOLERANCE_SAMPLES, AMT_HARNESS_TOLERANCE_WINDOW, AMT_HARNESS_SPREAD.
Run with --gtest_also_run_disabled_tests --gtest_filter='*NullGap*'. */
TEST(DiagnosisStudy, DISABLED_NullGapDistribution) {
    const Design design = designFromEnv();
    const int n = intFromEnv("AMT_NULL_VEHICLES", 20);
    const std::uint64_t base = std::getenv("AMT_HARNESS_SEED_BASE") ? seedBase() : 200;
    std::vector<std::uint64_t> seeds;
    if (const char* l = std::getenv("AMT_NULL_SEEDS"))
        for (const std::string& t : splitList(l)) seeds.push_back(std::stoull(t));
    else
        for (int k = 0; k < n; ++k) seeds.push_back(base + std::uint64_t(k) + 1);
    Case null{"none", {}, NAN, {}};
    for (const EffectInfo& e : effectCatalogue()) null.exclude.push_back(e.name);
    const auto cache = std::make_shared<ReplayCache>();
    const int draws = toleranceSamplesFromEnv(DiagnosisOptions{}.toleranceSamples);
    const int window = toleranceWindowFromEnv(DiagnosisOptions{}.toleranceWindow);
    const double spread = spreadFromEnv(kPerturbSpread);
    const std::string tag = (draws == DiagnosisOptions{}.toleranceSamples ? "" : fmt::format("_tol{}", draws)) +
                            (window == DiagnosisOptions{}.toleranceWindow ? "" : fmt::format("_win{}", window)) +
                            spreadSuffix(spread);
    std::string list;
    for (std::uint64_t v : seeds) list += (list.empty() ? "" : ", ") + std::to_string(v);
    std::string md =
        describe(design) + fmt::format(
                               " (null vehicles: seeds {}; {} tolerance draws a file, tolerance window {})\n\n| seed "
                               "| training gap | held-out gap | verdict | event flags |\n"
                               "|---|---|---|---|---|\n",
                               list, draws, window);
    std::vector<double> train, hold;
    for (const std::uint64_t seed : seeds) {
        DiagnosisOptions o;
        o.cache = cache;
        o.toleranceSamples = draws;
        o.toleranceWindow = window;
        o.toleranceSpread = spread;
        const DiagnosisResult r = runDiagnosis(null, seed, o, true, design);
        writeFileAtomically(fmt::format("{}/study_null_{}_tol{}_win{}{}.json", AMT_BINARY_DIR, seed, draws, window,
                                        spreadSuffix(spread)),
                            r.report.dump(1));
        const auto& v = r.report["verdict"];
        train.push_back(v["training_gap"]);
        hold.push_back(v["holdout_gap"]);
        const std::string row = fmt::format("| {} | {:.3g} | {:.3g} | {} | {} |\n", seed, train.back(), hold.back(),
                                            v["effect"].get<std::string>(), flagsOf(r.report));
        md += row;
        std::fprintf(stderr, "%s", row.c_str());
    }
    auto stats = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        double m = 0;
        for (double x : v) m += x / double(v.size());
        return fmt::format("mean {:.3g}, median {:.3g}, max {:.3g}", m, v[v.size() / 2], v.back());
    };
    md += fmt::format("\nTraining gap: {}. Held-out gap: {}.\n", stats(train), stats(hold));
    std::printf("%s", md.c_str());
    writeFileAtomically(fmt::format("{}/study_null_gaps{}.md", AMT_BINARY_DIR, tag), md);
    for (std::size_t k = 0; k < hold.size(); ++k) {
        EXPECT_TRUE(std::isfinite(train[k]) && std::isfinite(hold[k]));
    }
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
            setParameter(q, fmt::format("{}={:.17g}", names[k], 1.05 * q.get(names[k])));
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
        } catch (const std::exception&) {}
    });
    std::vector<std::size_t> idx(names.size());
    for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    auto tot = [&](std::size_t k) { return std::hypot(score[k][0], score[k][1]); };
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return tot(a) > tot(b); });
    for (std::size_t k : idx) std::printf("%-28s %10.3g %10.3g\n", names[k].c_str(), score[k][0], score[k][1]);
}
