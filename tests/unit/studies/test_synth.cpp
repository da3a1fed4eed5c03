// Synth: deterministic per seed, nothing of the truth in the data files,
// sensor noise of the documented size, the sensor delay an exact shift of
// the measured channels and none of the commanded inputs, and the
// perturbation within its ±5 % spread; the noise engine is the standard's
// mt19937_64.
#include "core/InputError.h"
#include "io/MeasuredData.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/SensorModel.h"
#include "studies/Synth.h"

#define AMT_CLI_SUITE "test_synth"
#include "support/CliHarness.h"
#include "support/PaperScenario.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

using namespace amt::testing;

// The same seeds give byte-identical files; another noise seed other data;
// the data and sidecar name no effect and no truth parameter.
TEST(Synth, CliIsDeterministicPerSeedAndHidesTheTruth) {
    const fs::path d = scratch("seeds");
    const std::string common =
        "synth --quiet --effect sensor_delay:delay=0.01 --effect sync_mu:factor=0.8 --perturb 7 ";
    for (const char* name : {"a", "b"}) {
        const Result r = run(common + "--noise 3 --channels all --out " + (d / name / "data.csv").string() +
                                 " --truth-out " + (d / name / "truth.json").string(),
                             d);
        ASSERT_EQ(r.status, 0) << r.err;
    }
    const Result c = run(common + "--noise 4 --channels all --out " + (d / "c/data.csv").string(), d);
    ASSERT_EQ(c.status, 0) << c.err;
    EXPECT_EQ(slurp(d / "a/data.csv"), slurp(d / "b/data.csv"));
    EXPECT_EQ(slurp(d / "a/data.meta.yaml"), slurp(d / "b/data.meta.yaml"));
    EXPECT_EQ(slurp(d / "a/truth.json"), slurp(d / "b/truth.json"));
    EXPECT_NE(slurp(d / "a/data.csv"), slurp(d / "c/data.csv"));
    EXPECT_FALSE(fs::exists(d / "c/truth.json"));
    for (const std::string f : {"data.csv", "data.meta.yaml"}) {
        const std::string text = slurp(d / "a" / f);
        for (const char* secret : {"effect", "sensor_delay", "sync_mu", "delay", "perturb", "seed", "kgS", "truth"})
            EXPECT_EQ(text.find(secret), std::string::npos) << f << " mentions " << secret;
    }
    const auto truth = nlohmann::json::parse(slurp(d / "a/truth.json"));
    EXPECT_EQ(truth["effects"][0]["effect"], "sensor_delay");
    EXPECT_EQ(truth["effects"][1]["params"]["factor"].get<double>(), 0.8);
    EXPECT_EQ(truth["perturb_seed"].get<int>(), 7);
    EXPECT_EQ(truth["noise_seed"].get<int>(), 3);
    // The data are readable measured data with the vehicle + bench channels and 5 ms sampling.
    const amt::MeasuredData m = amt::MeasuredData::readFile((d / "a/data.csv").string());
    EXPECT_EQ(m.numSamples(), 121u);
    EXPECT_NEAR(m.time()[1], 0.005, 1e-15);
    EXPECT_TRUE(m.has("p_u1") && m.has("omega_w") && m.has("T_e"));
    EXPECT_NEAR(m.channel("x_p").sigma, amt::findSensor("x_p")->totalSigma(), 1e-12);
}

// Noise: (noisy − clean)/σ_total over every measured channel has unit
// variance (Gaussian noise plus the uniform quantisation error) and zero
// mean; the commanded inputs are noise-free. The sensor delay: the delayed
// record at t equals the undelayed one at t − delay (the truth is the same
// run), while the inputs are recorded undelayed.
TEST(Synth, NoiseHasItsSigmaAndTheDelayIsAnExactShift) {
    const amt::Scenario sc = paperUpshift(0.25);
    const amt::Parameters p = paramsOf(sc);
    amt::SynthOptions o;
    o.channels = "all";
    const amt::SynthResult clean = amt::synthesize(p, sc, o);
    o.noiseSeed = 11;
    const amt::SynthResult noisy = amt::synthesize(p, sc, o);
    double sum = 0, sum2 = 0;
    long n = 0;
    for (const amt::MeasuredChannel& c : clean.data.channels()) {
        const amt::SensorSpec* s = amt::findSensor(c.name);
        const std::vector<double>& y = noisy.data.channel(c.name).values;
        for (std::size_t i = 0; i < y.size(); ++i) {
            if (s->input) {
                EXPECT_EQ(y[i], c.values[i]) << c.name;
                continue;
            }
            const double z = (y[i] - c.values[i]) / s->totalSigma();
            sum += z;
            sum2 += z * z;
            ++n;
        }
    }
    ASSERT_GT(n, 400);
    EXPECT_NEAR(sum / n, 0.0, 4.0 / std::sqrt(double(n)));
    EXPECT_NEAR(sum2 / n, 1.0, 0.2);

    const double delay = 0.01;  // two samples
    o.noiseSeed.reset();
    o.effects = {"sensor_delay:delay=0.01"};
    const amt::SynthResult late = amt::synthesize(p, sc, o);
    for (const amt::MeasuredChannel& c : clean.data.channels()) {
        const amt::SensorSpec* s = amt::findSensor(c.name);
        const std::vector<double>& y = late.data.channel(c.name).values;
        for (std::size_t i = 2; i < y.size(); ++i) {
            const double expected = s->input ? c.values[i] : c.values[i - 2];
            EXPECT_NEAR(y[i], expected, 0.01 * s->totalSigma() + 1e-9 * std::abs(expected))
                << c.name << " at " << late.data.time()[i] << " (delay " << delay << " s)";
        }
        if (!s->input) {  // before t0: the initial value
            EXPECT_NEAR(y[0], c.values[0], 1e-9 * (1 + std::abs(c.values[0])));
        }
    }
}

// The noise engine is the standard's mt19937_64: with its default seed 5489
// the 10000th output is 9981545732273789042 (C++ [rand.predef]); uniform() is
// its top 53 bits, so a synth record is the same on every standard library.
TEST(Synth, NoiseSourceDrawsTheStandardMt19937_64Sequence) {
    amt::GaussianSource g(5489u);
    double u = 0;
    for (int k = 0; k < 10000; ++k) u = g.uniform();
    EXPECT_EQ(u, double(9981545732273789042ULL >> 11) / 9007199254740992.0);
    amt::GaussianSource a(11), b(11);
    for (int k = 0; k < 1000; ++k) ASSERT_EQ(a.normal(), b.normal());  // per seed
}

// Every perturbed value lies within ±5 % of its nominal; the ratios are exact;
// another seed draws other values.
TEST(Synth, PerturbationStaysWithinItsSpread) {
    const amt::Parameters p0 = amt::Parameters::defaults();
    amt::Parameters a = p0, b = p0;
    const nlohmann::json va = amt::perturbParameters(a, 1), vb = amt::perturbParameters(b, 2);
    ASSERT_GT(va.size(), 30u);
    int moved = 0;
    for (const auto& [key, v] : va.items()) {
        const double nominal = p0.get(key);
        EXPECT_LE(std::abs(v.get<double>() - nominal), amt::kPerturbSpread * std::abs(nominal) * (1 + 1e-12)) << key;
        EXPECT_EQ(a.get(key), v.get<double>());
        if (v.get<double>() != vb[key].get<double>()) ++moved;
    }
    EXPECT_GT(moved, int(va.size()) / 2);
    EXPECT_FALSE(va.contains("gearbox.r2"));
    EXPECT_EQ(a.gearbox.r2, p0.gearbox.r2);
    EXPECT_FALSE(va.contains("solver.accuracy"));
}

// A narrower spread draws the same uniforms: every relative change of the
// ±5 % draw scaled by 2/5, so a tighter-known vehicle is the same vehicle
// closer to nominal. A spread outside (0, 0.5] or NaN is an input error.
TEST(Synth, PerturbationSpreadScalesTheSameDraw) {
    const amt::Parameters p0 = amt::Parameters::defaults();
    amt::Parameters a = p0, b = p0;
    const nlohmann::json wide = amt::perturbParameters(a, 3), narrow = amt::perturbParameters(b, 3, 0.02);
    ASSERT_EQ(wide.size(), narrow.size());
    int checked = 0;
    for (const auto& [key, v] : wide.items()) {
        const double n = p0.get(key);
        if (n == 0) continue;
        const double dw = v.get<double>() / n - 1, dn = narrow[key].get<double>() / n - 1;
        EXPECT_LE(std::abs(dn), 0.02 * (1 + 1e-12)) << key;
        EXPECT_NEAR(dn, 0.4 * dw, 1e-12) << key;
        ++checked;
    }
    EXPECT_GT(checked, 30);
    for (double bad : {0.0, -0.01, 0.6, std::nan("")}) {
        amt::Parameters q = p0;
        EXPECT_THROW(amt::perturbParameters(q, 3, bad), amt::InputError) << bad;
    }
}

// Bad synth input: one line, exit 2, nothing written.
TEST(Synth, BadEffectOrChannelIsExit2NothingWritten) {
    const fs::path d = scratch("bad");
    for (const std::string args : {"--effect nosuch:x=1", "--effect backlash:lash=-1", "--channels omega_e,bogus",
                                   "--perturb 1 --perturb-spread 0", "--perturb 1 --perturb-spread nan"}) {
        const Result r = run("synth --quiet " + args + " --out " + (d / "x/data.csv").string(), d);
        EXPECT_EQ(r.status, 2) << args << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(d / "x")) << args;
    }
}
