// TraceCsv (io/TraceCsv.h): the trace/measured-data reader — columns,
// discrete state names as indices in order of first appearance, and every
// rule violation as one InputError naming file, line and column; plus the
// plot layout built on it (io/TracePlot.h).
#include "core/InputError.h"
#include "io/TraceCsv.h"
#include "io/TracePlot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

using namespace amt;

namespace {

const char* kTrace =
    "time,p_1,x_p,gear_state,clutch_state\n"
    "0,0,-0.0122,Engaged1,locked\n"
    "0.001,1.5e6,-0.012,Disengagement1,slipping\n"
    "\n"
    "# a comment line\n"
    "0.002, 2.9e6 ,0.0,Neutral,slipping\r\n"
    "0.003,3e6,0.0122,Engaged1,locked\n";

/** The InputError of reading `text`, or a failure if it reads fine. */
InputError errorOf(const std::string& text, const TraceCsvOptions& o = {}) {
    try {
        TraceTable::readString(text, "t.csv", o);
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return InputError("", 0, "", "");
}

}  // namespace

TEST(TraceCsv, ReadsNumericAndDiscreteColumns) {
    const TraceTable t = TraceTable::readString(kTrace, "t.csv");
    EXPECT_EQ(t.origin(), "t.csv");
    ASSERT_EQ(t.numRows(), 4u);
    EXPECT_EQ(t.time(), (std::vector<double>{0, 0.001, 0.002, 0.003}));
    EXPECT_EQ(t.names(), (std::vector<std::string>{"p_1", "x_p", "gear_state", "clutch_state"}));
    EXPECT_EQ(t.column("p_1").values, (std::vector<double>{0, 1.5e6, 2.9e6, 3e6}));
    EXPECT_FALSE(t.column("p_1").discrete);
    const TraceColumn& g = t.column("gear_state");
    EXPECT_TRUE(g.discrete);
    EXPECT_EQ(g.levels, (std::vector<std::string>{"Engaged1", "Disengagement1", "Neutral"}));
    EXPECT_EQ(g.values, (std::vector<double>{0, 1, 2, 0}));
    EXPECT_EQ(t.column("clutch_state").levels, (std::vector<std::string>{"locked", "slipping"}));
    EXPECT_EQ(t.find("x_p"), 1);
    EXPECT_EQ(t.find("nope"), -1);
    EXPECT_EQ(t.availableList(), "p_1, x_p, gear_state, clutch_state");
}

TEST(TraceCsv, ReadsTheSimulatorsOwnTraceHeaderAndFiles) {
    const std::filesystem::path d = std::filesystem::path(AMT_BINARY_DIR) / "test_trace_csv";
    std::filesystem::create_directories(d);
    std::ofstream(d / "a.csv") << kTrace;
    const TraceTable t = TraceTable::readFile((d / "a.csv").string());
    EXPECT_EQ(t.numRows(), 4u);
    try {
        TraceTable::readFile((d / "missing.csv").string());
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), (d / "missing.csv").string());
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
    }
}

TEST(TraceCsv, EveryRuleViolationNamesFileLineAndColumn) {
    struct Case {
        std::string text;
        int line;
        std::string key, mustMention;
    };
    const std::vector<Case> cases = {
        {"", 1, "", "header"},
        {"t,p_1\n0,1\n", 1, "t", "first column"},
        {"time;p_1\n0;1\n", 1, "header", "columns must be separated by ',' (found ';')"},  // a European export
        {"time\tp_1\n0\t1\n", 1, "header", "columns must be separated by ',' (found a tab)"},
        {"time\n0\n", 1, "header", "no signal"},
        {"time,p_1,p_1\n0,1,2\n", 1, "p_1", "duplicate"},
        {"time,p_1,\n0,1,2\n", 1, "header", "empty name"},
        {"time,p_1\n", 1, "", "no data rows"},
        {"time,p_1\n0,1\n0.1,2,3\n", 3, "", "expected 2"},
        {"time,p_1\n0,1\n0.1\n", 3, "", "found 1"},
        {"time,p_1\n0,1\n0.1,abc\n", 3, "p_1", "'abc' is not a finite number"},
        {"time,p_1\n0,1\n0.1,1.5x\n", 3, "p_1", "not a finite number"},
        {"time,p_1\n0,1\n0.1,nan\n", 3, "p_1", "not a finite number"},
        {"time,p_1\n0,1\n0.1,inf\n", 3, "p_1", "not a finite number"},
        {"time,p_1\n0,1\n0.1,\n", 3, "p_1", "not a finite number"},
        {"time,p_1\n0,1\n0.1,1e999\n", 3, "p_1", "not a finite number"},
        {"time,p_1\nx,1\n", 2, "time", "not a finite number"},
        {"time,p_1\n0,1\n0.2,1\n0.1,1\n", 4, "time", "strictly increasing"},
        {"time,p_1\n0,1\n0,1\n", 3, "time", "strictly increasing"},
        {"time,gear_state\n0,Engaged1\n0.1,\n", 3, "gear_state", "state name"},
        {"time,gear_state\n0,Engaged 1\n", 2, "gear_state", "state name"},
        {"time,p_1,gear_state\n0,Engaged1,1\n", 2, "p_1", "gear_state"},  // columns swapped
    };
    for (const Case& c : cases) {
        const InputError e = errorOf(c.text);
        const std::string what = e.what();
        EXPECT_EQ(e.file(), "t.csv") << c.text;
        EXPECT_EQ(e.line(), c.line) << c.text << " -> " << what;
        EXPECT_EQ(e.key(), c.key) << c.text << " -> " << what;
        EXPECT_NE(what.find(c.mustMention), std::string::npos) << c.text << " -> " << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        EXPECT_EQ(what.rfind("t.csv:" + std::to_string(c.line) + ": ", 0), 0u) << what;
    }
}

TEST(TraceCsv, AClosedLoopTracesControllerPhaseIsAStateName) {
    // The trace of a run with a controller in the loop (ctrl_mode as its phase's name), as
    // `amtsim simulate` reads it back for fig8.png.
    const TraceTable t =
        TraceTable::readString("time,x_p,ctrl_mode\n0,0,drive\n1,0,unload\n2,0,drive\n", "closed_loop.csv");
    EXPECT_TRUE(t.column("ctrl_mode").discrete);
    EXPECT_EQ(t.column("ctrl_mode").values, (std::vector<double>{0, 1, 0}));
    EXPECT_EQ(t.column("ctrl_mode").levels, (std::vector<std::string>{"drive", "unload"}));
}

TEST(TraceCsv, DiscreteColumnsAreConfigurable) {
    TraceCsvOptions o;
    o.discreteColumns = {"mode"};
    const TraceTable t = TraceTable::readString("time,mode,gear_state\n0,a,1\n1,b,2\n2,a,3\n", "m.csv", o);
    EXPECT_EQ(t.column("mode").values, (std::vector<double>{0, 1, 0}));
    EXPECT_FALSE(t.column("gear_state").discrete);
    EXPECT_EQ(t.column("gear_state").values, (std::vector<double>{1, 2, 3}));
}

TEST(TraceCsv, UnknownSignalListsTheAvailableOnes) {
    const TraceTable t = TraceTable::readString(kTrace, "t.csv");
    try {
        t.column("p_9");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "t.csv: p_9: unknown signal; available: p_1, x_p, gear_state, clutch_state");
    }
    EXPECT_THROW(t.column("time"), InputError);
}

TEST(TraceCsv, SignalUnitsFollowModelSection9) {
    EXPECT_EQ(signalUnit("omega_e"), "rad/s");
    EXPECT_EQ(signalUnit("T_cM"), "N·m");
    EXPECT_EQ(signalUnit("p_1i"), "Pa");
    EXPECT_EQ(signalUnit("x_v1"), "m");
    EXPECT_EQ(signalUnit("v_p"), "m/s");
    EXPECT_EQ(signalUnit("q_1"), "m³/s");
    EXPECT_EQ(signalUnit("i_2"), "A");
    EXPECT_EQ(signalUnit("n_c"), "N");
    EXPECT_EQ(signalUnit("f_g"), "N");
    EXPECT_EQ(signalUnit("gear_state"), "");
    EXPECT_EQ(signalUnit("foo"), "");
    EXPECT_EQ(signalQuantity("p_u1"), "pressure");
    EXPECT_EQ(signalQuantity("clutch_state"), "state");
}

TEST(TracePlot, StackedHasOnePanelPerSignalOverlayOnePerUnit) {
    const TraceTable t = TraceTable::readString(
        "time,p_1,p_2,x_p,gear_state,clutch_state,foo,bar\n0,0,0,0,Neutral,open,1,2\n1,2e6,1e6,0.01,Engaged2,locked,3,"
        "4\n",
        "t.csv");
    const std::vector<std::string> all{"p_1", "p_2", "x_p", "gear_state", "clutch_state", "foo", "bar"};
    TracePlotOptions o;
    EXPECT_EQ(tracePlotPanels(t, all, o), 7);
    o.layout = TracePlotOptions::Layout::Overlay;
    // p_1+p_2 | x_p | gear_state | clutch_state | foo | bar (unknown units are never merged)
    EXPECT_EQ(tracePlotPanels(t, all, o), 6);
    EXPECT_EQ(tracePlotPanels(t, {"p_1", "p_1"}, o), 1) << "duplicates are dropped";
    const std::string g = tracePlotCommands(t, {"p_1", "x_p", "gear_state"});
    EXPECT_NE(g.find("'pressure [MPa]'"), std::string::npos) << g;
    EXPECT_NE(g.find("'position [mm]'"), std::string::npos) << g;
    EXPECT_NE(g.find("set ytics ('Neutral' 0, 'Engaged2' 1)"), std::string::npos) << g;
    EXPECT_NE(g.find("with steps"), std::string::npos);
    EXPECT_NE(g.find("set xlabel 'time [s]'"), std::string::npos);
    EXPECT_THROW(tracePlotCommands(t, {}), InputError);
    EXPECT_THROW(tracePlotCommands(t, {"p_1", "nope"}), InputError);
    EXPECT_THROW(tracePlotCommands(t, {"time"}), InputError);
}

TEST(TracePlot, SeveralTracesShareThePanelsOneCurveEach) {
    const TraceTable a = TraceTable::readString("time,p_1,gear_state\n0,0,Neutral\n1,2e6,Engaged2\n", "sim.csv");
    const TraceTable b =
        TraceTable::readString("time,x_p,p_1,gear_state\n0.5,0,1e6,Engaged1\n2,0,3e6,Neutral\n", "rec.csv");
    const std::vector<std::string> sigs{"p_1", "gear_state"};
    EXPECT_EQ(tracePlotCommands(std::vector<TraceTable>{a}, sigs), tracePlotCommands(a, sigs))
        << "one table: as before";
    TracePlotOptions o;
    o.labels = {"simulated", "measured"};
    const std::string g = tracePlotCommands({a, b}, sigs, o);
    EXPECT_EQ(tracePlotPanels({a, b}, sigs, o), 2);
    EXPECT_NE(g.find("$trace1 << EOD"), std::string::npos) << g;
    EXPECT_NE(g.find("$trace2 << EOD\n0.5 1000000 2\n2 3000000 0\nEOD"), std::string::npos)
        << "rec's states mapped onto the union Neutral, Engaged2, Engaged1: " << g;
    EXPECT_NE(g.find("set ytics ('Neutral' 0, 'Engaged2' 1, 'Engaged1' 2)"), std::string::npos) << g;
    EXPECT_NE(g.find("set xrange [0:2]"), std::string::npos) << g;
    EXPECT_NE(g.find("title 'simulated vs measured'"), std::string::npos) << g;
    EXPECT_NE(g.find("lc 2 dt 2 title 'p_1 (measured)'"), std::string::npos) << g;
    EXPECT_NE(g.find("'pressure [MPa]'"), std::string::npos) << "the prefix fits both tables: " << g;
    // b lacks nothing of a's signals, but a lacks x_p: the error names the table
    try {
        tracePlotCommands({b, a}, {"x_p"});
        ADD_FAILURE() << "no throw";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("sim.csv: x_p: unknown signal"), std::string::npos) << e.what();
    }
    o.labels = {"one"};
    EXPECT_THROW(tracePlotCommands({a, b}, sigs, o), InputError) << "one label per table";
    o.labels = {"one", ""};
    EXPECT_THROW(tracePlotCommands({a, b}, sigs, o), InputError) << "no empty label";
}

namespace {
/** The factor gnuplot multiplies data column `col` by in the first curve drawn from it: the
expression `using 1:($col*factor)` of the commands `g`; NaN if there is none. */
double plottedFactor(const std::string& g, int col) {
    const std::string pre = "using 1:($" + std::to_string(col) + "*";
    const std::size_t at = g.find(pre);
    return at == std::string::npos ? std::nan("") : std::stod(g.substr(at + pre.size()));
}
}  // namespace

TEST(TracePlot, DisplayUnitsScaleThePlottedData) {
    // 3000 rpm, 2 bar, 12 mm in SI; the data block carries SI, the curve scales it.
    const TraceTable t =
        TraceTable::readString("time,omega_e,omega_g1,p_1,x_p\n0,314.159265358979,0,2e5,0.012\n1,0,0,0,0\n", "t.csv");
    const std::vector<std::string> sigs{"omega_e", "omega_g1", "p_1", "x_p"};
    TracePlotOptions o;
    o.units = parseDisplayUnits({"omega=rpm", "p=bar", "x=mm"});
    const std::string g = tracePlotCommands(t, sigs, o);
    EXPECT_NE(g.find("$trace << EOD\n0 314.1592654 0 200000 0.012\n"), std::string::npos) << g;
    EXPECT_NEAR(314.159265358979 * plottedFactor(g, 2), 3000.0, 1e-9) << g;
    EXPECT_NEAR(2e5 * plottedFactor(g, 4), 2.0, 1e-12) << g;
    EXPECT_NEAR(0.012 * plottedFactor(g, 5), 12.0, 1e-12) << g;
    for (const char* label : {"'angular speed [rpm]'", "'pressure [bar]'", "'position [mm]'"})
        EXPECT_NE(g.find(label), std::string::npos) << label << " in " << g;
    // Without --units: SI, with the automatic prefix.
    const std::string si = tracePlotCommands(t, sigs);
    EXPECT_DOUBLE_EQ(plottedFactor(si, 2), 1.0);
    EXPECT_NE(si.find("'angular speed [rad/s]'"), std::string::npos) << si;
    EXPECT_NE(si.find("'pressure [kPa]'"), std::string::npos) << si;
    // A whole name picks one signal: in overlay, rpm and rad/s no longer share a panel.
    o.units = parseDisplayUnits({"omega_e=rpm"});
    o.layout = TracePlotOptions::Layout::Overlay;
    EXPECT_EQ(tracePlotPanels(t, {"omega_e", "omega_g1"}, o), 2);
    o.units = parseDisplayUnits({"omega=rpm"});
    EXPECT_EQ(tracePlotPanels(t, {"omega_e", "omega_g1"}, o), 1);
    // The left margin holds the longest state name whole (14 characters and 4 of tick room).
    const TraceTable states = TraceTable::readString("time,gear_state\n0,Engaged1\n1,Disengagement1\n", "s.csv");
    EXPECT_NE(tracePlotCommands(states, {"gear_state"}).find("set lmargin 18\n"), std::string::npos);
}

TEST(TracePlot, UnknownDisplayUnitOrPrefixIsOneClearLine) {
    const std::vector<std::pair<std::string, std::string>> bad = {
        {"p=psi", "--units: p=psi: unknown unit 'psi' for p (pressure in Pa); accepted: Pa, kPa, MPa, bar"},
        {"omega=bar", "unknown unit 'bar' for omega (angular speed in rad/s); accepted: rad/s, rpm"},
        {"z=mm", "--units: z=mm: unknown quantity prefix 'z'"},
        {"time=ms", "unknown quantity prefix 'time'"},
        {"omega", "--units: omega: expected prefix=unit"},
        {"=rpm", "expected prefix=unit"},
    };
    for (const auto& [item, wanted] : bad) {
        try {
            parseDisplayUnits({"x=mm", item});
            ADD_FAILURE() << item << " accepted";
        } catch (const InputError& e) {
            const std::string w = e.what();
            EXPECT_NE(w.find(wanted), std::string::npos) << item << " -> " << w;
            EXPECT_EQ(w.find('\n'), std::string::npos) << w;
        }
    }
    EXPECT_EQ(displayUnitFor(parseDisplayUnits({"omega=rpm", "omega_w=rad/s", "n_c=kN"}), "omega_w"), "rad/s");
    EXPECT_EQ(displayUnitFor(parseDisplayUnits({"omega=rpm", "n_c=kN"}), "omega_w"), "rpm");
    EXPECT_EQ(displayUnitFor(parseDisplayUnits({"omega=rpm", "n_c=kN"}), "n_c"), "kN");
    EXPECT_EQ(displayUnitFor(parseDisplayUnits({"omega=rpm"}), "p_1"), "");
}
