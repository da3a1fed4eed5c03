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
#include <vector>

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
    EXPECT_EQ(count(g, "set lmargin at screen"), 9) << "each panel placed on the 3 x 3 grid";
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

namespace {
/** The numbers after each occurrence of `what` in `g`, in order. */
std::vector<double> numbersAfter(const std::string& g, const std::string& what) {
    std::vector<double> v;
    for (std::size_t p = g.find(what); p != std::string::npos; p = g.find(what, p + 1))
        v.push_back(std::stod(g.substr(p + what.size())));
    return v;
}
}  // namespace

TEST(Fig8Plot, KeysSitAboveTheDataAndStateNamesHaveRoom) {
    const amt::TraceTable t = amt::TraceTable::readString(traceText(), "trace.csv");
    const std::string g = amt::fig8Commands(t, 2.0, "title");
    // Every panel with autoscaled data reserves headroom above it for its key (panel (a): the
    // engine torque peaks at the top right, where the key is).
    const std::vector<double> room = numbersAfter(g, "set offsets 0, 0, graph ");
    ASSERT_EQ(room.size(), 8u) << g;
    for (double r : room) EXPECT_GE(r, 0.15) << "a key row takes about 13 % of a panel";
    EXPECT_LT(g.find("set offsets"), g.find("(a) Engine torque"));
    // Panel (i): the state axes, of fixed range, end above the top state by as much.
    const std::vector<double> yTop = numbersAfter(g, "set yrange [-0.5:");  // 2 gear states
    ASSERT_EQ(yTop.size(), 1u);
    EXPECT_GE(yTop[0], 2 - 0.5 + 0.15 * 2);
    // Panel (i) sits right of (f) with room for its longest tick label: "Disengagement1" is
    // 14 characters of about 9 px each at the figure's 1500 px width.
    const std::vector<double> left = numbersAfter(g, "set lmargin at screen ");
    const std::vector<double> right = numbersAfter(g, "set rmargin at screen ");
    ASSERT_EQ(left.size(), 9u);
    EXPECT_GE((left[8] - right[5]) * 1500, 14 * 9 + 10) << "(f) right " << right[5] << ", (i) left " << left[8];
    EXPECT_LE(right[8], 0.95) << "room for the clutch states on the right";
}
