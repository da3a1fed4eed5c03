// ShiftPhases: the segmentation rules on hand-made state sequences (each
// boundary where the file comment puts it) and on the paper's upshift.
#include "io/Scenario.h"
#include "io/TraceCsv.h"
#include "model/Parameters.h"
#include "studies/ScenarioRun.h"
#include "studies/ShiftPhases.h"

#include "support/PaperScenario.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using amt::ShiftPhases;

namespace {
std::vector<std::string> names(const ShiftPhases& s) {
    std::vector<std::string> n;
    for (const auto& p : s.phases()) n.push_back(p.name);
    return n;
}
}  // namespace

// An upshift sampled every 10 ms: every phase present, each starting at the
// first sample in its state, contiguous and covering the record.
TEST(ShiftPhases, FullUpshiftGivesEveryPhaseAtItsBoundary) {
    std::vector<double> t;
    std::vector<std::string> g, c;
    std::vector<double> xp;
    for (int i = 0; i <= 60; ++i) {
        const double ti = 0.01 * i;
        t.push_back(ti);
        c.push_back(i < 5 || i >= 40 ? "locked" : "slipping");  // opens at 0.05, locks at 0.40
        g.push_back(i < 9    ? "Engaged1"
                    : i < 11 ? "Disengagement1"
                    : i < 15 ? "Neutral"
                    : i < 20 ? "Synchro2"
                             : "Engaged2");
        xp.push_back(i < 20 ? -0.01 + 0.0007 * i : (i < 24 ? 0.004 + 0.002 * (i - 20) : 0.012));  // settles at 0.24
    }
    const ShiftPhases s = ShiftPhases::fromStates(t, g, c, xp);
    EXPECT_EQ(names(s), ShiftPhases::names());
    const std::vector<double> starts{0.0, 0.05, 0.09, 0.11, 0.15, 0.20, 0.24, 0.40};
    ASSERT_EQ(s.phases().size(), starts.size());
    for (std::size_t k = 0; k < starts.size(); ++k) {
        EXPECT_NEAR(s.phases()[k].t0, starts[k], 1e-12) << s.phases()[k].name;
        EXPECT_DOUBLE_EQ(s.phases()[k].t1, k + 1 < starts.size() ? s.phases()[k + 1].t0 : 0.6);
    }
    EXPECT_EQ(s.phaseAt(0.1), "disengagement");
    EXPECT_EQ(s.phaseAt(0.6), "engaged_after");  // the last sample belongs to the last phase
    EXPECT_EQ(s.phaseAt(0.7), "");
    EXPECT_EQ(s.indexOf({0.0, 0.149, 0.15}), (std::vector<int>{0, 3, 4}));
}

// No x_p: engagement cannot be told from clutch closing, so it is absent;
// a drivetrain-level shift without Disengagement/Synchro states has neither.
TEST(ShiftPhases, PhasesThatDoNotOccurAreAbsent) {
    std::vector<double> t;
    std::vector<std::string> g, c;
    for (int i = 0; i <= 50; ++i) {
        t.push_back(0.01 * i);
        c.push_back(i < 3 || i >= 45 ? "locked" : "slipping");
        g.push_back(i < 10 ? "Engaged1" : i < 20 ? "Neutral" : "Engaged2");
    }
    const ShiftPhases s = ShiftPhases::fromStates(t, g, c);
    EXPECT_EQ(names(s), (std::vector<std::string>{"engaged_before", "clutch_opening", "neutral", "clutch_closing",
                                                  "engaged_after"}));
    EXPECT_NEAR(s.find("clutch_closing")->t0, 0.20, 1e-12);
    EXPECT_EQ(s.find("synchro"), nullptr);
}

// A tip-in (no clutch or gear change) is one phase; a launch (clutch open at
// the start, no gear change) is clutch_closing then engaged_after.
TEST(ShiftPhases, TipInAndLaunch) {
    const std::vector<double> t{0, 0.1, 0.2, 0.3};
    const ShiftPhases tip = ShiftPhases::fromStates(t, {"Engaged2", "Engaged2", "Engaged2", "Engaged2"},
                                                    {"locked", "locked", "locked", "locked"});
    EXPECT_EQ(names(tip), std::vector<std::string>{"engaged_before"});
    const ShiftPhases launch = ShiftPhases::fromStates(t, {"Engaged1", "Engaged1", "Engaged1", "Engaged1"},
                                                       {"open", "slipping", "locked", "locked"});
    EXPECT_EQ(names(launch), (std::vector<std::string>{"clutch_closing", "engaged_after"}));
    EXPECT_DOUBLE_EQ(launch.find("engaged_after")->t0, 0.2);
}

// The paper's upshift: the phases follow the located events (first gear out
// near 0.10 s, synchro from 0.125-0.165 s, second gear in near 0.20 s, the
// clutch lock after 0.2 s) — the scenario's own acceptance windows.
TEST(ShiftPhases, PaperUpshiftMatchesItsEvents) {
    const amt::Scenario sc = amt::testing::paperUpshift();
    const amt::Parameters p = amt::testing::paramsOf(sc);
    const amt::ScenarioRunResult r = amt::runScenario(p, sc);
    const ShiftPhases s = ShiftPhases::fromTrace(amt::TraceTable::readString(r.trace.toCsv(), "trace"));
    // The clutch of this run stays locked until 0.11 s, after first gear is out
    // (0.095 s): its unlock lies in neutral, so there is no clutch_opening phase.
    std::vector<std::string> expected = ShiftPhases::names();
    expected.erase(expected.begin() + 1);
    EXPECT_EQ(names(s), expected);
    EXPECT_NEAR(s.find("neutral")->t0, 0.100, 0.016);
    EXPECT_GE(s.find("synchro")->t0, 0.125);
    EXPECT_LE(s.find("synchro")->t0, 0.166);
    EXPECT_NEAR(s.find("engagement")->t0, 0.200, 0.016);
    EXPECT_GT(s.find("engaged_after")->t0, 0.2);
    EXPECT_LT(s.find("disengagement")->t0, s.find("neutral")->t0);
    // Each boundary is a change of the state it names.
    const amt::TraceTable tr = amt::TraceTable::readString(r.trace.toCsv(), "trace");
    const auto& gear = tr.column("gear_state");
    for (std::size_t i = 1; i < tr.numRows(); ++i)
        if (tr.time()[i] == s.find("synchro")->t0) {
            EXPECT_EQ(gear.levels[std::size_t(gear.values[i])], "Synchro2");
            EXPECT_EQ(gear.levels[std::size_t(gear.values[i - 1])], "Neutral");
        }
}

// A bench has no automaton: its phases follow the commanded inputs. A current
// triangle on i_1 then on i_2, sampled every 5 ms: hold, each ramp its own
// phase, hold again; a glitch in one sample makes a run shorter than five
// samples, which joins the phase before it.
TEST(ShiftPhases, BenchPhasesFollowTheCommandedRamps) {
    std::vector<double> t, i1, i2;
    for (int k = 0; k <= 400; ++k) {
        const double tk = 0.005 * k;
        t.push_back(tk);
        auto tri = [](double x, double a, double peak, double b) {
            return x <= a || x >= b ? 0.0 : x < peak ? (x - a) / (peak - a) : (b - x) / (b - peak);
        };
        i1.push_back(1.5 * tri(tk, 0.1, 0.5, 0.8));
        i2.push_back(1.5 * tri(tk, 1.0, 1.4, 1.7));
    }
    i2[300] = 1e-3;  // one glitched sample inside i_2's falling ramp changes nothing
    const ShiftPhases s = ShiftPhases::fromCommands(t, {{"i_1", i1}, {"i_2", i2}});
    EXPECT_EQ(names(s), (std::vector<std::string>{"hold", "i_1_rising", "i_1_falling", "hold", "i_2_rising",
                                                  "i_2_falling", "hold"}));
    // Contiguous, covering the record, each ramp's boundary within the ±5 samples of the slope test.
    ASSERT_EQ(s.phases().size(), 7u);
    for (std::size_t k = 1; k < s.phases().size(); ++k) EXPECT_DOUBLE_EQ(s.phases()[k].t0, s.phases()[k - 1].t1);
    EXPECT_DOUBLE_EQ(s.phases().front().t0, 0.0);
    EXPECT_DOUBLE_EQ(s.phases().back().t1, 2.0);
    EXPECT_NEAR(s.find("i_1_rising")->t0, 0.1, 0.026);
    EXPECT_NEAR(s.find("i_1_falling")->t0, 0.5, 0.026);
    EXPECT_NEAR(s.find("i_2_falling")->t1, 1.7, 0.026);
    // A constant command is one hold; no command at all too.
    EXPECT_EQ(names(ShiftPhases::fromCommands(t, {{"i_1", std::vector<double>(t.size(), 0.8)}})),
              std::vector<std::string>{"hold"});
    EXPECT_EQ(names(ShiftPhases::fromCommands(t, {})), std::vector<std::string>{"hold"});
}
