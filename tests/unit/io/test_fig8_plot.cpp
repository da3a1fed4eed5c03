// The Fig. 8 figure: nine panels in the paper's order from a trace with the
// actuator signals, speeds converted to rpm with r2, the measured overlay,
// and a clear error for a trace that lacks the actuators' signals.
#include "core/InputError.h"
#include "io/Fig8Plot.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

/** A two-row trace with every Fig. 8 signal (values: the column index). */
std::string traceText(const std::vector<std::string>& drop = {}) {
    std::string header = "time", row0 = "0", row1 = "0.1";
    int k = 0;
    for (const std::string& s : amt::fig8Signals()) {
        ++k;
        if (std::find(drop.begin(), drop.end(), s) != drop.end()) continue;
        header += "," + s;
        const bool discrete = s == "gear_state" || s == "clutch_state";
        row0 += "," + (discrete ? std::string(s == "gear_state" ? "Engaged1" : "locked") : std::to_string(k));
        row1 += "," + (discrete ? std::string(s == "gear_state" ? "Neutral" : "open") : std::to_string(k));
    }
    return header + "\n" + row0 + "\n" + row1 + "\n";
}

int count(const std::string& s, const std::string& what) {
    int n = 0;
    for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
    return n;
}

}  // namespace

TEST(Fig8Plot, NinePanelsInThePapersOrder) {
    const amt::TraceTable t = amt::TraceTable::readString(traceText(), "trace.csv");
    EXPECT_TRUE(amt::fig8MissingSignals(t).empty());
    const std::string g = amt::fig8Commands(t, 2.0, "title");
    EXPECT_EQ(count(g, "\nplot "), 9);
    EXPECT_NE(g.find("layout 3,3 columnsfirst"), std::string::npos);
    std::size_t last = 0;
    for (const char* panel : {"(a) Engine torque", "(b) Clutch actuator pressure", "(c) Gearbox currents",
                              "(d) Gearbox actuator pressures", "(e) Piston position", "(f) Tappet positions",
                              "(g) Clutch position", "(h) Simulated speeds", "(i) Gear and clutch states"}) {
        const std::size_t at = g.find(panel);
        ASSERT_NE(at, std::string::npos) << panel;
        EXPECT_GT(at, last) << panel << " out of order";
        last = at;
    }
    // r2·ωw in rpm: the factor is r2·60/(2π).
    const std::string factor = fmt::format("{:.17g}", 2.0 * 60.0 / (2.0 * M_PI));
    EXPECT_EQ(count(g, "*" + factor + ")"), 2) << "r2·omega_g2 and r2·omega_w";
    EXPECT_EQ(count(g, "real'"), 0);
}

TEST(Fig8Plot, MeasuredTraceGivesRealCurvesAndThePapersSpeedPanels) {
    const amt::TraceTable sim = amt::TraceTable::readString(traceText(), "trace.csv");
    const amt::TraceTable meas =
        amt::TraceTable::readString("time,omega_e,omega_g1,omega_w,x_p,x_c2\n0,1,2,3,4,5\n0.1,1,2,3,4,5\n", "data.csv");
    const std::string g = amt::fig8Commands(sim, 2.0, "title", &meas);
    EXPECT_NE(g.find("(h) Real speeds"), std::string::npos);
    EXPECT_NE(g.find("(i) Simulated speeds"), std::string::npos);
    EXPECT_NE(g.find("'x_p real'"), std::string::npos);
    EXPECT_NE(g.find("'x_c2 real'"), std::string::npos);
    EXPECT_EQ(g.find("'p_1 real'"), std::string::npos) << "the vehicle did not measure p_1";
}

TEST(Fig8Plot, TraceWithoutActuatorsIsAClearError) {
    const amt::TraceTable t = amt::TraceTable::readString(traceText({"p_1", "x_p"}), "run/trace.csv");
    EXPECT_EQ(amt::fig8MissingSignals(t), (std::vector<std::string>{"p_1", "x_p"}));
    try {
        amt::fig8Commands(t, 2.0, "title");
        FAIL() << "no error";
    } catch (const amt::InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("run/trace.csv"), std::string::npos) << m;
        EXPECT_NE(m.find("p_1, x_p"), std::string::npos) << m;
    }
}
