#include "io/Fig8Plot.h"

#include "core/InputError.h"
#include "io/GnuplotPng.h"

#include <fmt/format.h>

#include <algorithm>

namespace amt {

namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * 3.14159265358979323846);

/** One curve: a column scaled by `factor` (SI → plotted unit). */
struct Curve {
    std::string signal, title, color;
    double factor = 1;
};

/** A data block `$name` holding time and the given signals (those the table has). */
std::string dataBlock(const std::string& name, const TraceTable& t, const std::vector<std::string>& signals,
                      std::vector<std::string>& present) {
    present.clear();
    for (const std::string& s : signals)
        if (t.find(s) >= 0) present.push_back(s);
    std::string g = "$" + name + " << EOD\n";
    for (std::size_t r = 0; r < t.numRows(); ++r) {
        g += fmt::format("{:.10g}", t.time()[r]);
        for (const std::string& s : present) g += fmt::format(" {:.10g}", t.column(s).values[r]);
        g += "\n";
    }
    return g + "EOD\n";
}

int columnOf(const std::vector<std::string>& present, const std::string& s) {
    const auto it = std::find(present.begin(), present.end(), s);
    return it == present.end() ? -1 : int(it - present.begin()) + 2;
}

/** The gnuplot curves (", "-joined) of those `curves` that data block `block`
(columns `cols`) has; `color` and `suffix`, when given, replace each curve's
colour and extend its title. */
std::string curveList(const std::string& block, const std::vector<std::string>& cols, const std::vector<Curve>& curves,
                      const std::string& color = "", const std::string& suffix = "") {
    std::string plot;
    for (const Curve& c : curves) {
        const int col = columnOf(cols, c.signal);
        if (col < 0) continue;
        plot +=
            fmt::format("{}${} using 1:(${}*{:.17g}) with lines lw 1.5 lc rgb '{}' title {}", plot.empty() ? "" : ", ",
                        block, col, c.factor, color.empty() ? c.color : color, gnuplotQuote(c.title + suffix));
    }
    return plot;
}

/** Panel (col, row) of the 3 × 3 grid (columns first) at fixed screen margins. Column 3's
left gap is wider for the state names of panel (i) ("Disengagement1") and its right
gap holds the clutch states of y2; the bottom one the last row's time label. */
std::string placePanel(int col, int row) {
    static const double left[3] = {0.05, 0.37, 0.715};
    constexpr double width = 0.235, height = 0.215, gap = 0.1, top = 0.92;
    const double t = top - row * (height + gap);
    return fmt::format("set lmargin at screen {:.4g}\nset rmargin at screen {:.4g}\n", left[col], left[col] + width) +
           fmt::format("set tmargin at screen {:.4g}\nset bmargin at screen {:.4g}\n", t, t - height);
}

/** Fraction of a panel's height the key takes at its top: rows of two entries. */
double keyShare(std::size_t entries) { return 0.06 + 0.085 * double((entries + 1) / 2); }

/** The headroom above the data, as a fraction of the y range, that leaves keyShare free. */
double headroom(std::size_t entries) { return keyShare(entries) / (1 - keyShare(entries)); }

}  // namespace

const std::vector<std::string>& fig8Signals() {
    static const std::vector<std::string> s{"T_e",      "p_cp",    "i_1",        "i_2",         "p_1",     "p_2",
                                            "x_p",      "x_1",     "x_2",        "x_c2",        "omega_e", "omega_g1",
                                            "omega_g2", "omega_w", "gear_state", "clutch_state"};
    return s;
}

std::vector<std::string> fig8MissingSignals(const TraceTable& t) {
    std::vector<std::string> missing;
    for (const std::string& s : fig8Signals())
        if (t.find(s) < 0) missing.push_back(s);
    return missing;
}

std::string fig8Commands(const TraceTable& sim, double r2, const std::string& title, const TraceTable* measured) {
    const std::vector<std::string> missing = fig8MissingSignals(sim);
    if (!missing.empty()) {
        std::string list;
        for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
        throw InputError(sim.origin(), 0, list,
                         "the Fig. 8 plot needs these signals (a run with p_cp, i_1, i_2 inputs)");
    }
    std::string g = "set encoding utf8\nset termoption noenhanced\n";
    std::vector<std::string> simCols, measCols;
    g += dataBlock("sim", sim, fig8Signals(), simCols);
    if (measured) g += dataBlock("meas", *measured, fig8Signals(), measCols);

    const double t0 = sim.time().front(), t1 = std::max(sim.time().back(), t0 + 1e-9);
    // The 3 × 3 grid at explicit margins (placePanel), the figure title above row 1. Each key
    // lies in the headroom above its panel's data, so it covers no curve.
    g += fmt::format("set multiplot title {} font ',13'\n", gnuplotQuote(title));
    g += fmt::format("set xrange [{:.10g}:{:.10g}]\nset grid\nset key top right horizontal maxcols 2 opaque box\n", t0,
                     t1);
    g += "set xlabel 'time [s]'\n";
    int next = 0;  // the panel being drawn, columns first
    auto place = [&] {
        const std::string at = placePanel(next / 3, next % 3);
        ++next;
        return at;
    };

    // Measured curves first (black) so the simulated ones stay visible on top.
    auto panel = [&](const std::string& heading, const std::string& ylabel, const std::vector<Curve>& curves,
                     bool withMeasured) {
        std::string plot = measured && withMeasured ? curveList("meas", measCols, curves, "black", " real") : "";
        const std::string sim = curveList("sim", simCols, curves);
        plot += (plot.empty() || sim.empty() ? "" : ", ") + sim;
        const std::size_t entries = std::size_t(std::count(plot.begin(), plot.end(), '$'));
        return place() + fmt::format("set offsets 0, 0, graph {:.4g}, 0\n", headroom(entries)) +
               fmt::format("set title {}\nset ylabel {}\nplot {}\n", gnuplotQuote(heading), gnuplotQuote(ylabel), plot);
    };
    const std::string blue = "#1f4fd8", red = "#d62728", magenta = "#c020c0";
    g += panel("(a) Engine torque", "T_e [N·m]", {{"T_e", "T_e", blue, 1}}, true);
    g += panel("(b) Clutch actuator pressure", "p_cp [MPa]", {{"p_cp", "p_cp", blue, 1e-6}}, true);
    g += panel("(c) Gearbox currents", "current [A]", {{"i_1", "i_1", blue, 1}, {"i_2", "i_2", red, 1}}, true);
    g += panel("(d) Gearbox actuator pressures", "pressure [MPa]",
               {{"p_1", "p_1", blue, 1e-6}, {"p_2", "p_2", red, 1e-6}}, true);
    g += panel("(e) Piston position", "x_p [mm]", {{"x_p", "x_p", red, 1e3}}, true);
    g += panel("(f) Tappet positions", "position [mm]", {{"x_1", "x_1", blue, 1e3}, {"x_2", "x_2", red, 1e3}}, true);
    g += panel("(g) Clutch position", "x_c2 [mm]", {{"x_c2", "x_c2", red, 1e3}}, true);

    const double k = kRpmPerRadS;
    const std::vector<Curve> speeds{{"omega_e", "ωe", "black", k},
                                    {"omega_g1", "ωg1", blue, k},
                                    {"omega_g2", "r2·ωg2", magenta, k * r2},
                                    {"omega_w", "r2·ωw", red, k * r2}};
    if (measured) {
        // The paper's layout: (h) measured speeds, (i) simulated speeds.
        const std::string plot = curveList("meas", measCols, speeds);
        g += place() + fmt::format("set offsets 0, 0, graph {:.4g}, 0\n",
                                   headroom(std::size_t(std::count(plot.begin(), plot.end(), '$'))));
        g += "set title '(h) Real speeds'\nset ylabel 'speed [rpm]'\n";
        g += plot.empty() ? "set label 1 'no measured speeds' at graph 0.3,0.5\nplot NaN notitle\nunset label 1\n"
                          : "plot " + plot + "\n";
        g += panel("(i) Simulated speeds", "speed [rpm]", speeds, false);
        return g + "unset multiplot\n";
    }
    g += panel("(h) Simulated speeds", "speed [rpm]", speeds, false);
    // (i) the automaton and clutch states, each against its own axis of names.
    const TraceColumn& gear = sim.column("gear_state");
    const TraceColumn& clutch = sim.column("clutch_state");
    g += place() + "set title '(i) Gear and clutch states'\nset ylabel ''\nset y2label ''\n";
    // Fixed ranges: the headroom for the key is added to their tops.
    const double room = headroom(2);
    const double ng = double(gear.levels.size()), nc = double(clutch.levels.size());
    g += fmt::format("set ytics {} nomirror\nset yrange [-0.5:{:.6g}]\n", gnuplotLevelTics(gear.levels),
                     ng - 0.5 + room * ng);
    g += fmt::format("set y2tics {}\nset y2range [-0.7:{:.6g}]\n", gnuplotLevelTics(clutch.levels),
                     nc - 0.3 + room * nc);
    g += fmt::format(
        "plot $sim using 1:{} axes x1y1 with steps lw 2 lc rgb '{}' title 'gear_state', "
        "$sim using 1:{} axes x1y2 with steps lw 2 dt 2 lc rgb '{}' title 'clutch_state'\n",
        columnOf(simCols, "gear_state"), blue, columnOf(simCols, "clutch_state"), red);
    return g + "unset multiplot\n";
}

void plotFig8(const TraceTable& sim, double r2, const std::string& pngPath, const std::string& title,
              const TraceTable* measured) {
    renderPngWithGnuplot(pngPath, fig8Commands(sim, r2, title, measured), 1500, 1050);
}

}  // namespace amt
