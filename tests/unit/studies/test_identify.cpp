// Identification (studies/Identification, studies/SubsystemReplay, `amtsim
// identify`): synthetic records of a truth whose parameters were drawn by
// the synth perturbation (±5 %), fitted from the nominal values of the keys
// under test with every other parameter at its truth value — the
// sub-system-by-sub-system identification of the paper's Section III.
// Recovery within 2 % for the valve and line parameters from a pressure-step
// bench run, the piston friction from the piston position of a free stroke,
// the main-shaft stiffness from the speed oscillation after the engagement;
// a pair that enters only as a sum is flagged, and bad --fit keys are clear
// errors.
#include "core/InputError.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/Identification.h"
#include "studies/ScenarioRun.h"
#include "studies/SubsystemReplay.h"
#include "studies/Synth.h"

#define AMT_CLI_SUITE "test_identify"
#include "support/CliHarness.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>

using namespace amt::testing;

namespace {

const std::string kBenches = std::string(AMT_SOURCE_DIR) + "/examples/benches/";

/** The truth: every perturbable parameter drawn by `amtsim synth --perturb seed`. */
amt::Parameters truthParameters(std::uint64_t seed) {
    amt::Parameters p = amt::Parameters::defaults();
    amt::perturbParameters(p, seed);
    return p;
}

/** Noise-free record of `sc` under `truth`. */
amt::MeasuredData record(const amt::Parameters& truth, const amt::Scenario& sc, const std::string& channels,
                         double dt) {
    amt::SynthOptions o;
    o.channels = channels;
    o.sampleTime = dt;
    o.origin = sc.name + ".csv";
    return amt::synthesize(truth, sc, o).data;
}

/** The start of the fit: the truth with `keys` back at their nominal values. */
amt::Parameters startFrom(const amt::Parameters& truth, const std::vector<std::string>& keys) {
    amt::Parameters p = truth;
    const amt::Parameters nominal = amt::Parameters::defaults();
    for (const std::string& k : keys) amt::Parameters::info(k)->scalar(p) = nominal.get(k);
    p.validate();
    return p;
}

amt::IdentifyOptions options(std::vector<std::string> keys, amt::SubsystemKind sub) {
    amt::IdentifyOptions o;
    o.keys = std::move(keys);
    o.subsystem = sub;
    o.fit.threads = 2;
    o.fit.maxEvaluations = 40;
    o.tolerance = 0;  // every other parameter at its truth value: no tolerance to propagate
    return o;
}

/** |fitted/truth − 1| for every key, each < 2 %, and the start really was off. */
void expectRecovered(const amt::IdentifyResult& r, const amt::Parameters& truth) {
    for (std::size_t j = 0; j < r.fit.names.size(); ++j) {
        const double x = truth.get(r.fit.names[j]);
        EXPECT_TRUE(r.fit.identifiable[j]) << r.fit.names[j];
        EXPECT_GT(std::abs(r.fit.initial[j] / x - 1), 0.01) << r.fit.names[j] << ": the start is the truth";
        std::printf("%s: truth %.7g, start %.7g (%+.2f %%), fitted %.7g (%+.4f %%); %d evaluations\n",
                    r.fit.names[j].c_str(), x, r.fit.initial[j], 100 * (r.fit.initial[j] / x - 1), r.fit.value[j],
                    100 * (r.fit.value[j] / x - 1), r.fit.evaluations);
        EXPECT_LT(std::abs(r.fit.value[j] / x - 1), 0.02)
            << r.fit.names[j] << " = " << r.fit.value[j] << ", truth " << x << ", start " << r.fit.initial[j];
    }
    EXPECT_LT(r.fit.rms, 0.1 * r.fit.rmsInitial);
    for (const amt::ChannelFit& c : r.channels) EXPECT_LT(c.rmsAfter, c.rmsBefore) << c.channel;
}

}  // namespace

// Valve gain and hose bulk modulus from the blocked-chamber bench (currents
// 0 → 1.5 → 1.0 → 0 A, p_u1 and p_1 at 1 kHz): the steps set kf, the line
// mode and the transients β_p. (At 500 Hz the 88 Hz line mode is barely
// resolved and β_p stops 1.2 % off.)
TEST(Identify, ValveAndLineParametersFromAPressureStepBench) {
    const amt::Scenario sc = amt::Scenario::loadFile(kBenches + "valve_step.yaml");
    const amt::Parameters truth = truthParameters(11);
    const amt::MeasuredData d = record(truth, sc, "bench", 1e-3);
    ASSERT_TRUE(d.has("p_u1") && d.has("p_1") && d.has("i_1"));
    const std::vector<std::string> keys{"valve.kf", "pipeline.beta_p"};
    const amt::IdentifyResult r =
        amt::identifyParameters(startFrom(truth, keys), sc, {d}, options(keys, amt::SubsystemKind::Gearbox));
    EXPECT_EQ(r.setups[0].scenario.rig, amt::RigKind::ValveBench);
    EXPECT_EQ(r.channels.size(), 2u);  // p_u1, p_1: the current is the boundary
    expectRecovered(r, truth);
    EXPECT_TRUE(r.fit.warnings.empty()) << r.fit.warnings.front();
    // params.yaml holds exactly the fitted keys and loads back to the fitted values.
    amt::Parameters back = amt::Parameters::defaults();
    loadParameterString(back, r.paramsYaml(), "params.yaml");
    EXPECT_EQ(back.valve.kf, r.fit.value[0]);
    EXPECT_EQ(back.pipeline.beta_p, r.fit.value[1]);
    EXPECT_EQ(back.valve.kv, amt::Parameters::defaults().valve.kv);
}

// Piston friction from the piston position alone: the free actuator (fork
// unloaded) pushed from first gear's stop across by circuit 1.
TEST(Identify, PistonFrictionFromThePistonPosition) {
    amt::Scenario sc = amt::Scenario::loadFile(kBenches + "gear_actuator_stroke.yaml");
    sc.duration = 0.1;  // the first stroke only: keeps the test fast
    // Rigid stops (the default): a contact closed at rest under no load
    // releases once the pressures pull it apart (UnilateralContact's release
    // hysteresis); before that fix most ±5 % draws left the piston stuck.
    const amt::Parameters truth = truthParameters(8);
    const amt::MeasuredData d = record(truth, sc, "x_p,i_1,i_2", 2e-3);
    const std::vector<std::string> keys{"actuator.bvp"};
    const amt::IdentifyResult r =
        amt::identifyParameters(startFrom(truth, keys), sc, {d}, options(keys, amt::SubsystemKind::Gearbox));
    EXPECT_EQ(r.setups[0].scenario.rig, amt::RigKind::GearActuator);
    ASSERT_EQ(r.channels.size(), 1u);
    EXPECT_EQ(r.channels[0].channel, "x_p");
    EXPECT_EQ(r.channels[0].sigmaSource, "sensor model");  // noise-free data: σ from SensorModel
    expectRecovered(r, truth);
}

// Main-shaft stiffness from the speeds of the drivetrain-level upshift: the
// ringing after second gear's engagement and the clutch lock is the
// kcg-dominated shuffle. The drivetrain alone is driven by the measured T_e.
TEST(Identify, ShaftStiffnessFromTheOscillationAfterEngagement) {
    const amt::Scenario sc =
        amt::Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2_drivetrain.yaml");
    const amt::Parameters truth = truthParameters(1);  // kcg −4.3 %
    const amt::MeasuredData d = record(truth, sc, "omega_e,omega_g1,omega_w,T_e", 5e-3);
    const std::vector<std::string> keys{"drivetrain.kcg"};
    const amt::IdentifyResult r =
        amt::identifyParameters(startFrom(truth, keys), sc, {d}, options(keys, amt::SubsystemKind::Drivetrain));
    EXPECT_EQ(r.setups[0].imposed, std::vector<std::string>{"T_e"});
    // A drivetrain-level scenario is its own whole model: the same replay.
    EXPECT_EQ(amt::makeSubsystemReplay(amt::SubsystemKind::Whole, sc, d).imposed, r.setups[0].imposed);
    EXPECT_EQ(r.channels.size(), 3u);
    expectRecovered(r, truth);
}

// Clutch actuator alone from the measured p_cp: the clamp load with the
// piston home sets where and how far the plate lifts (x_c2).
TEST(Identify, ClampLoadFromThePlateLift) {
    const amt::Scenario sc = amt::Scenario::loadFile(kBenches + "clutch_stroke.yaml");
    const amt::Parameters truth = truthParameters(4);  // fc0 +4.7 %
    const amt::MeasuredData d = record(truth, sc, "x_c2,p_cp", 4e-3);
    const std::vector<std::string> keys{"clutch.fc0"};
    const amt::IdentifyResult r =
        amt::identifyParameters(startFrom(truth, keys), sc, {d}, options(keys, amt::SubsystemKind::Clutch));
    EXPECT_EQ(r.setups[0].scenario.rig, amt::RigKind::ClutchActuator);
    EXPECT_EQ(r.setups[0].imposed, std::vector<std::string>{"p_cp"});
    expectRecovered(r, truth);
}

// Clutch locked all along: the two clutch disks turn as one body, so Jc1
// and Jc2 enter only as their sum — flagged, and not written as values.
TEST(Identify, FlagsAPairThatEntersOnlyAsASum) {
    const amt::Scenario sc = amt::Scenario::loadString(
        "name: tipin_locked\nduration: 0.25\ninitial: {engine_speed_rpm: 2000, gear: 2, clutch: locked}\n"
        "inputs: {T_e: [[0, 50], [0.02, 50], [0.03, 250]], T_w: 20, T_cM: 576}\n",
        "tipin_locked.yaml");
    const amt::Parameters truth = truthParameters(2);
    const amt::MeasuredData d = record(truth, sc, "omega_e,omega_g1,omega_w,T_e", 5e-3);
    const std::vector<std::string> keys{"drivetrain.Jc1", "drivetrain.Jc2"};
    amt::IdentifyOptions o = options(keys, amt::SubsystemKind::Drivetrain);
    o.fit.maxEvaluations = 15;
    const amt::IdentifyResult r = amt::identifyParameters(startFrom(truth, keys), sc, {d}, o);
    EXPECT_FALSE(r.fit.identifiable[0]);
    EXPECT_FALSE(r.fit.identifiable[1]);
    ASSERT_FALSE(r.fit.warnings.empty());
    EXPECT_NE(r.fit.warnings.front().find("drivetrain.Jc1"), std::string::npos) << r.fit.warnings.front();
    // Not reported as values: params.yaml keeps them as comments, the fitted set at the start.
    const std::string y = r.paramsYaml();
    EXPECT_NE(y.find("# Jc1: not identifiable"), std::string::npos) << y;
    amt::Parameters back = amt::Parameters::defaults();
    loadParameterString(back, y, "params.yaml");
    EXPECT_EQ(back.drivetrain.Jc1, amt::Parameters::defaults().drivetrain.Jc1);
    EXPECT_EQ(r.fitted.drivetrain.Jc1, r.fit.initial[0]);
    EXPECT_NE(r.toMarkdown().find("**no**"), std::string::npos);
    EXPECT_FALSE(r.toJson()["parameters"][1]["identifiable"].get<bool>());
}

// Fit ranges from the registry's rules, and the keys that cannot be fitted.
TEST(Identify, FitRangesFollowTheKeysRules) {
    EXPECT_EQ(amt::Parameters::fitRange("actuator.bvp", 4500), std::make_pair(1500.0, 13500.0));
    const auto [lo, hi] = amt::Parameters::fitRange("actuator.xS1", -4.8e-3);
    EXPECT_DOUBLE_EQ(lo, -14.4e-3);
    EXPECT_DOUBLE_EQ(hi, -1.6e-3);
    EXPECT_EQ(amt::Parameters::fitRange("actuator.restitution", 0.2), std::make_pair(0.0, 1.0));
    auto message = [](const std::string& key) {
        try {
            (void)amt::Parameters::fitRange(key, 1.0);
        } catch (const amt::InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("actuator.bpv").find("did you mean 'actuator.bvp'"), std::string::npos)
        << message("actuator.bpv");
    EXPECT_NE(message("clutch.TcM_table").find("only scalar parameters"), std::string::npos);
    EXPECT_NE(message("gearbox.r2").find("gear ratio"), std::string::npos);
    EXPECT_NE(message("solver.accuracy").find("solver setting"), std::string::npos);
    EXPECT_NE(message("effects.engine_delay").find("diagnosis"), std::string::npos);
}

// A bench scenario form: `model:` is checked like every other key.
TEST(Identify, BenchScenarioModelKeyIsChecked) {
    try {
        (void)amt::Scenario::loadString("model: valve_bnch\nduration: 0.1\n", "b.yaml");
        FAIL() << "no error";
    } catch (const amt::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("did you mean 'valve_bench'"), std::string::npos) << e.what();
    }
    const amt::Scenario b = amt::Scenario::loadString("model: clutch_actuator\nduration: 0.1\n", "b.yaml");
    EXPECT_EQ(b.rig, amt::RigKind::ClutchActuator);
    // The clutch actuator alone needs its pressure.
    EXPECT_THROW((void)amt::runModelScenario(amt::Parameters::defaults(), b), amt::InputError);
    // Two valve benches with the same current and the nominal (symmetric) circuits read the same.
    const amt::Scenario two = amt::Scenario::loadString(
        "model: valve_bench\nduration: 0.05\ninputs: {i_1: [[0, 0], [0.01, 1.5]], i_2: [[0, 0], [0.01, 1.5]]}\n",
        "two.yaml");
    const amt::ScenarioRunResult run = amt::runModelScenario(amt::Parameters::defaults(), two, {0, 0.02, 0.04, 0.05});
    ASSERT_EQ(run.trace.getNumRows(), 4u);
    const std::vector<double>&p1 = run.trace.getColumn("p_1"), &p2 = run.trace.getColumn("p_2");
    EXPECT_GT(p1.back(), 1e6);
    for (std::size_t k = 0; k < p1.size(); ++k) EXPECT_NEAR(p2[k], p1[k], 1e-6 * std::abs(p1[k]) + 1e-3) << k;
}

// The drivetrain alone on a full-model scenario (automaton): the gear changes
// come from the record's gear_state, the valve currents are dropped, the
// measured clutch pressure replaces any capacity table; without gear_state
// it is a clear error.
TEST(Identify, DrivetrainAloneTakesTheGearsFromTheRecord) {
    const amt::Scenario sc =
        amt::Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2.yaml");
    const amt::MeasuredData d = amt::MeasuredData::readString(
        "time,T_e,p_cp,i_1,gear_state\n0,200,0,0,Engaged1\n0.1,90,4e6,1,Disengagement1\n0.15,90,4e6,1,Neutral\n"
        "0.2,90,4e6,1,Synchro2\n0.25,200,0,0,Engaged2\n",
        "shift.csv");
    const amt::SubsystemSetup s = amt::makeSubsystemReplay(amt::SubsystemKind::Drivetrain, sc, d);
    const std::vector<std::pair<double, int>> gears{{0.1, 0}, {0.25, 2}};
    EXPECT_EQ(s.scenario.gearSchedule, gears);
    EXPECT_FALSE(s.scenario.hasInput("i_1") || s.scenario.hasInput("i_2"));
    EXPECT_EQ(s.scenario.inputs.at("p_cp")(0.1), 4e6);
    EXPECT_EQ(s.imposed, (std::vector<std::string>{"T_e", "p_cp", "gear_state"}));
    const amt::MeasuredData noGears = amt::MeasuredData::readString("time,T_e\n0,200\n0.1,90\n", "nogears.csv");
    try {
        (void)amt::makeSubsystemReplay(amt::SubsystemKind::Drivetrain, sc, noGears);
        FAIL() << "no error";
    } catch (const amt::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("nogears.csv:1: gear_state: missing"), std::string::npos) << e.what();
    }
}

// End to end: synth a bench record, identify the valve gain, load the
// result with --params; a bad key is a one-line error, exit 2, nothing written.
TEST(Identify, CliFitsWritesLoadableParamsAndRejectsBadKeys) {
    const fs::path d = scratch("cli");
    const std::string bench = kBenches + "valve_step.yaml", data = (d / "bench.csv").string();
    Result r = run(
        "synth --quiet --scenario " + bench + " --channels bench --sample-time 0.002 --set valve.kf=9.4 --out " + data,
        d);
    ASSERT_EQ(r.status, 0) << r.err;

    r = run("identify --data " + data + " --scenario " + bench + " --fit actuator.bpv --out " + (d / "bad").string(),
            d);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--fit: actuator.bpv: unknown parameter (did you mean 'actuator.bvp'?)"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(d / "bad"));
    r = run(
        "identify --data " + data + " --scenario " + bench + " --fit clutch.fcb_coeffs --out " + (d / "bad").string(),
        d);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("only scalar parameters can be fitted"), std::string::npos) << r.err;
    r = run("identify --data " + data + " --scenario " + bench + " --fit valve.kf --subsystem gearbx --out " +
                (d / "bad").string(),
            d);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("did you mean 'gearbox'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "bad"));

    const fs::path out = d / "fit";
    r = run("identify --quiet --threads 2 --data " + data + " --scenario " + bench + " --fit valve.kf --out " +
                out.string(),  // the whole model: the bench scenario itself
            d);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(out / "identify.json"));
    EXPECT_NEAR(j["parameters"][0]["value"].get<double>(), 9.4, 9.4 * 0.02);
    EXPECT_TRUE(j["parameters"][0]["identifiable"].get<bool>());
    EXPECT_GT(j["evaluations"].get<int>(), 2);
    ASSERT_EQ(j["channels"].size(), 2u);
    for (const auto& c : j["channels"]) EXPECT_LT(c["rms_after"].get<double>(), 0.1 * c["rms_before"].get<double>());
    EXPECT_NE(slurp(out / "identify.md").find("valve.kf"), std::string::npos);
    r = run("params --format json --params " + (out / "params.yaml").string(), d);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["valve"]["kf"].get<double>(), j["parameters"][0]["value"].get<double>());
    if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
        EXPECT_TRUE(fs::exists(out / "bench_p_u1.png"));
        EXPECT_TRUE(fs::exists(out / "bench_p_1.png"));
    }
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}
