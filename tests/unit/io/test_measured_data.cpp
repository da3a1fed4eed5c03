// The measured-data format: units converted to SI, σ with them, the sidecar
// optional, a write/read round trip, and one clear error per broken rule.
#include "core/InputError.h"
#include "io/MeasuredData.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

const char* kCsv =
    "time,omega_e,x_p,p_cp,T_e,gear_state\n"
    "0,3000,1.5,20,100,Engaged1\n"
    "0.005,3010,1.6,21,90,Neutral\n";

/** The error a read gives, or "" if it succeeds. */
std::string errorOf(const std::string& csv, const std::string& side = "") {
    try {
        amt::MeasuredData::readString(csv, "run.csv", side, "run.meta.yaml");
    } catch (const amt::InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(MeasuredData, SiWithoutSidecar) {
    const amt::MeasuredData d = amt::MeasuredData::readString(kCsv, "run.csv");
    ASSERT_EQ(d.numSamples(), 2u);
    EXPECT_DOUBLE_EQ(d.channel("omega_e").values[1], 3010);
    EXPECT_EQ(d.channel("omega_e").sigma, 0);
    EXPECT_TRUE(d.channel("gear_state").discrete);
    EXPECT_EQ(d.channel("gear_state").levels, (std::vector<std::string>{"Engaged1", "Neutral"}));
}

TEST(MeasuredData, SidecarUnitsAndSigmaConvertToSi) {
    const std::string side =
        "source: bench 3\nsample_time: 0.005\nchannels:\n"
        "  omega_e: {unit: rpm, sigma: 6}\n  x_p: {unit: mm, sigma: 0.02}\n  p_cp: {unit: bar}\n";
    const amt::MeasuredData d = amt::MeasuredData::readString(kCsv, "run.csv", side, "run.meta.yaml");
    EXPECT_NEAR(d.channel("omega_e").values[0], 3000 * 2 * M_PI / 60, 1e-12);
    EXPECT_NEAR(d.channel("omega_e").sigma, 6 * 2 * M_PI / 60, 1e-15);
    EXPECT_NEAR(d.channel("x_p").values[1], 1.6e-3, 1e-18);
    EXPECT_NEAR(d.channel("x_p").sigma, 2e-5, 1e-20);
    EXPECT_NEAR(d.channel("p_cp").values[1], 21e5, 1e-6);
    EXPECT_DOUBLE_EQ(d.channel("T_e").values[0], 100);
    EXPECT_EQ(d.source(), "bench 3");
    EXPECT_DOUBLE_EQ(*d.getSampleTime(), 0.005);
    const amt::MeasuredData ms =
        amt::MeasuredData::readString("time,omega_e\n0,1\n5,2\n", "run.csv", "time_unit: ms\n", "run.meta.yaml");
    EXPECT_DOUBLE_EQ(ms.time()[1], 0.005);
}

TEST(MeasuredData, RoundTripThroughFiles) {
    const std::filesystem::path dir = std::filesystem::path(AMT_BINARY_DIR) / "test_measured_data";
    std::filesystem::create_directories(dir);
    const std::string side = "channels:\n  omega_e: {unit: rpm, sigma: 6}\n";
    const amt::MeasuredData d = amt::MeasuredData::readString(kCsv, "run.csv", side, "run.meta.yaml");
    const std::string path = (dir / "copy.csv").string();
    d.writeFiles(path);
    EXPECT_TRUE(std::filesystem::exists(dir / "copy.meta.yaml"));
    const amt::MeasuredData back = amt::MeasuredData::readFile(path);
    EXPECT_NEAR(back.channel("omega_e").values[1], d.channel("omega_e").values[1], 1e-9 * 316);  // 10 digits
    EXPECT_NEAR(back.channel("omega_e").sigma, d.channel("omega_e").sigma, 1e-12);
    EXPECT_EQ(back.channel("gear_state").levels, d.channel("gear_state").levels);
    EXPECT_EQ(back.channel("x_p").fileUnit, "m");
}

TEST(MeasuredData, AHeldChannelSaysSoInItsSidecarAndReadsBack) {
    // A sampled controller's command is held between its samples (sidecar
    // `hold: true`); the others stay linear, and the flag survives the files.
    const std::string csv = "time,p_cp,omega_e\n0,0,400\n0.001,1e5,401\n";
    const amt::MeasuredData d =
        amt::MeasuredData::readString(csv, "run.csv", "channels:\n  p_cp: {unit: Pa, hold: true}\n", "run.meta.yaml");
    EXPECT_TRUE(d.channel("p_cp").held);
    EXPECT_FALSE(d.channel("omega_e").held);
    EXPECT_NE(d.toSidecar().find("hold: true"), std::string::npos) << d.toSidecar();
    const amt::MeasuredData back =
        amt::MeasuredData::readString(d.toCsv(), "copy.csv", d.toSidecar(), "copy.meta.yaml");
    EXPECT_TRUE(back.channel("p_cp").held);
    EXPECT_FALSE(back.channel("omega_e").held);
}

TEST(MeasuredData, EveryBrokenRuleIsOneClearLine) {
    struct Case {
        std::string csv, side, mustMention;
    };
    const std::vector<Case> cases = {
        {"time,omega_e\n0,1\n0.01,2\n0.005,3\n", "", "run.csv:4: time: time must be strictly increasing"},
        {"time,omega_e\n0,1\n0,2\n", "", "run.csv:3: time"},
        {"time,omega_e\n0,nan\n", "", "run.csv:2: omega_e"},
        {"time,omega_e,oil_temp\n0,1,2\n", "", "run.csv:1: oil_temp: unknown channel"},
        {"time,omega_e\n0,1\n", "channels:\n  omega_e: {unit: furlong/s}\n", "run.meta.yaml:2: channels.omega_e.unit"},
        {"time,omega_e\n0,1\n", "channels:\n  omega_e: {unit: mm}\n", "accepted: rad/s, rpm"},
        {"time,omega_e\n0,1\n", "channels:\n  x_p: {unit: mm}\n",
         "run.meta.yaml:2: channels.x_p: channel not in run.csv"},
        {"time,omega_e\n0,1\n", "channels:\n  omega_e: {sigma: -1}\n", "channels.omega_e.sigma: must be >= 0"},
        {"time,omega_e\n0,1\n", "channels:\n  omega_e: {sigma: .nan}\n", "must be finite"},
        {"time,omega_e\n0,1\n", "chanels: {}\n", "run.meta.yaml:1: chanels: unknown key"},
        {"time,omega_e\n0,1\n", "channels: [\n", "run.meta.yaml"},
        {"time,omega_e\n0,1\n", "sample_time: -1\n", "sample_time: must be > 0"},
        {"time,p_cp\n0,1\n", "channels:\n  p_cp: {hold: 1ms}\n",
         "run.meta.yaml:2: channels.p_cp.hold: must be true or false"},
    };
    for (const Case& c : cases) {
        const std::string e = errorOf(c.csv, c.side);
        EXPECT_NE(e.find(c.mustMention), std::string::npos) << "got: " << e << "\nwanted: " << c.mustMention;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
    try {
        amt::MeasuredData::readFile("/nonexistent/run.csv");
        FAIL();
    } catch (const amt::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent/run.csv"), std::string::npos);
    }
    const amt::MeasuredData d = amt::MeasuredData::readString(kCsv, "run.csv");
    try {
        d.channel("i_1");
        FAIL();
    } catch (const amt::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("i_1: missing channel"), std::string::npos) << e.what();
    }
}
