#include "io/TracePlot.h"

#include "core/InputError.h"
#include "io/GnuplotPng.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace amt {

namespace {

struct Panel {
    std::vector<int> sigs;  ///< indices into the plotted signals
    std::string unit;       ///< SI
    bool discrete = false;
    std::string display;  ///< the display unit of every signal of the panel; "" = SI with a prefix
};

/** The distinct signals to plot, each checked in every table: none, an empty
name, `time` or a signal one table lacks is an InputError naming that table. */
std::vector<std::string> resolve(const std::vector<TraceTable>& ts, const std::vector<std::string>& signals) {
    const TraceTable& first = ts.front();
    if (signals.empty())
        throw InputError(first.origin(), 0, "--signals",
                         "no signals to plot (give --signals a,b,c); available: " + first.availableList());
    std::vector<std::string> out;
    for (const std::string& s : signals) {
        for (const TraceTable& t : ts) {
            if (s.empty())
                throw InputError(t.origin(), 0, "--signals", "empty signal name; available: " + t.availableList());
            t.column(s);  // throws for unknown names and `time`
        }
        if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    }
    return out;
}

std::vector<Panel> panels(const TraceTable& t, const std::vector<std::string>& sigs, const TracePlotOptions& o) {
    std::vector<Panel> out;
    for (std::size_t i = 0; i < sigs.size(); ++i) {
        const TraceColumn& col = t.column(sigs[i]);
        const std::string unit = signalUnit(col.name);
        const std::string display = unit.empty() ? "" : displayUnitFor(o.units, col.name);
        if (o.layout == TracePlotOptions::Layout::Overlay && !col.discrete && !unit.empty()) {
            auto it = std::find_if(out.begin(), out.end(), [&](const Panel& p) {
                return !p.discrete && p.unit == unit && p.display == display;
            });
            if (it != out.end()) {
                it->sigs.push_back(int(i));
                continue;
            }
        }
        out.push_back(Panel{{int(i)}, unit, col.discrete, display});
    }
    return out;
}

/** Scale and y label of a numeric panel: an SI prefix from max |value| over every table. */
void scaleFor(const std::vector<TraceTable>& ts, const std::vector<std::string>& sigs, const Panel& p, double& factor,
              std::string& label) {
    double m = 0;
    for (const TraceTable& t : ts)
        for (int i : p.sigs)
            for (double v : t.column(sigs[std::size_t(i)]).values) m = std::max(m, std::abs(v));
    int e3 = m > 0 ? int(std::floor(std::log10(m) / 3.0 + 1e-9)) * 3 : 0;
    e3 = std::clamp(e3, -9, 9);
    std::string quantity = signalQuantity(sigs[std::size_t(p.sigs[0])]);
    for (int i : p.sigs)
        if (signalQuantity(sigs[std::size_t(i)]) != quantity) quantity = "";
    factor = std::pow(10.0, -e3);
    std::string unit;
    if (p.unit.empty()) {
        factor = 1;
        unit = "unit unknown";
    } else if (!p.display.empty()) {  // the user's unit (io/Units.h): value_shown = value_SI / toSI
        const double toSI = unitToSI(p.unit, p.display);
        if (!(toSI > 0)) throw InputError("--units", 0, p.display, "not a unit of " + p.unit);
        factor = 1.0 / toSI;
        unit = p.display;
    } else if (p.unit == "m³/s" || p.unit == "rad/s") {
        // A prefix would misstate these (mm³/s is 1e-9 m³/s; krad is odd).
        unit = e3 == 0 ? p.unit : fmt::format("1e{} {}", e3, p.unit);
    } else {
        static const std::map<int, const char*> prefix{{-9, "n"}, {-6, "µ"}, {-3, "m"}, {0, ""},
                                                       {3, "k"},  {6, "M"},  {9, "G"}};
        unit = prefix.at(e3) + p.unit;
    }
    if (p.unit.empty() && p.sigs.size() == 1) quantity = sigs[std::size_t(p.sigs[0])];
    label = (quantity.empty() ? std::string("value") : quantity) + " [" + unit + "]";
}

/** The curve labels: o.labels, or each table's origin; one per table, none empty. */
std::vector<std::string> labelsFor(const std::vector<TraceTable>& ts, const TracePlotOptions& o) {
    if (o.labels.empty()) {
        std::vector<std::string> out;
        for (const TraceTable& t : ts) out.push_back(t.origin());
        return out;
    }
    if (o.labels.size() != ts.size())
        throw InputError(
            "--labels", 0, "",
            fmt::format("{} label(s) for {} trace file(s); give one per file", o.labels.size(), ts.size()));
    for (const std::string& l : o.labels)
        if (l.empty()) throw InputError("--labels", 0, "", "empty label; give one name per trace file");
    return o.labels;
}

}  // namespace

int tracePlotPanels(const std::vector<TraceTable>& ts, const std::vector<std::string>& signals,
                    const TracePlotOptions& o) {
    if (ts.empty()) throw InputError("", 0, "", "no trace file to plot");
    return int(panels(ts.front(), resolve(ts, signals), o).size());
}

int tracePlotPanels(const TraceTable& t, const std::vector<std::string>& signals, const TracePlotOptions& o) {
    return tracePlotPanels(std::vector<TraceTable>{t}, signals, o);
}

std::string tracePlotCommands(const std::vector<TraceTable>& ts, const std::vector<std::string>& signals,
                              const TracePlotOptions& o) {
    if (ts.empty()) throw InputError("", 0, "", "no trace file to plot");
    const std::vector<std::string> sigs = resolve(ts, signals);
    const std::vector<std::string> labels = labelsFor(ts, o);
    const std::vector<Panel> ps = panels(ts.front(), sigs, o);
    const bool several = ts.size() > 1;
    // A discrete signal's states over every table, in order of first appearance (one table: its own levels).
    std::vector<std::vector<std::string>> levels(sigs.size());
    for (std::size_t i = 0; i < sigs.size(); ++i)
        for (const TraceTable& t : ts)
            for (const std::string& l : t.column(sigs[i]).levels)
                if (std::find(levels[i].begin(), levels[i].end(), l) == levels[i].end()) levels[i].push_back(l);
    std::string g = "set encoding utf8\nset termoption noenhanced\n";
    // Inline data blocks, one per table: time then the chosen signals (discrete ones as level indices).
    std::vector<std::string> blocks;
    for (std::size_t k = 0; k < ts.size(); ++k) {
        const TraceTable& t = ts[k];
        blocks.push_back(several ? fmt::format("$trace{}", k + 1) : std::string("$trace"));
        std::vector<const TraceColumn*> cols;
        std::vector<std::vector<double>> levelIndex(sigs.size());
        for (std::size_t i = 0; i < sigs.size(); ++i) {
            cols.push_back(&t.column(sigs[i]));
            for (const std::string& l : cols.back()->levels)
                levelIndex[i].push_back(double(std::find(levels[i].begin(), levels[i].end(), l) - levels[i].begin()));
        }
        g += blocks.back() + " << EOD\n";
        for (std::size_t r = 0; r < t.numRows(); ++r) {
            g += fmt::format("{:.10g}", t.time()[r]);
            for (std::size_t i = 0; i < sigs.size(); ++i) {
                const double v = cols[i]->values[r];
                g += fmt::format(" {:.10g}", cols[i]->discrete ? levelIndex[i][std::size_t(v)] : v);
            }
            g += "\n";
        }
        g += "EOD\n";
    }
    double t0 = ts.front().time().front(), t1 = ts.front().time().back();
    for (const TraceTable& t : ts) t0 = std::min(t0, t.time().front()), t1 = std::max(t1, t.time().back());
    if (!(t1 > t0)) t0 -= 0.5, t1 += 0.5;
    std::string title = o.title;
    for (std::size_t k = 0; o.title.empty() && k < labels.size(); ++k) title += (k ? " vs " : "") + labels[k];
    g += fmt::format("set multiplot layout {},1 title {}\n", ps.size(), gnuplotQuote(title));
    g += fmt::format("set xrange [{:.10g}:{:.10g}]\nset grid\nset key top right opaque box width 2\n", t0, t1);
    // The left margin holds the longest state name of a discrete panel ("Disengagement1") whole.
    std::size_t longest = 0;
    for (const Panel& p : ps)
        if (p.discrete)
            for (const std::string& l : levels[std::size_t(p.sigs[0])]) longest = std::max(longest, l.size());
    g += fmt::format("set lmargin {}\nset rmargin 3\nset tmargin 1\nset bmargin 1.5\n",
                     std::max<std::size_t>(14, longest + 4));
    // Several tables: table k is dash type k + 1; the colour tells the tables apart in a panel of one
    // signal, the signals in a panel of several.
    auto curve = [&](const Panel& p, std::size_t j, std::size_t k) {
        const std::string& s = sigs[std::size_t(p.sigs[j])];
        if (!several) return fmt::format("title {}", gnuplotQuote(s));
        return fmt::format("lc {} dt {} title {}", (p.sigs.size() > 1 ? j : k) + 1, k + 1,
                           gnuplotQuote(s + " (" + labels[k] + ")"));
    };
    for (std::size_t n = 0; n < ps.size(); ++n) {
        const Panel& p = ps[n];
        const bool last = n + 1 == ps.size();
        g += last ? "set xlabel 'time [s]'\nset format x '%g'\nset bmargin 3.5\n" : "set xlabel ''\nset format x ''\n";
        std::string plot = "plot ";
        if (p.discrete) {
            const std::vector<std::string>& lv = levels[std::size_t(p.sigs[0])];
            g += "set ytics " + gnuplotLevelTics(lv) + "\n";
            g += fmt::format("set yrange [-0.5:{}]\nset ylabel 'state'\n", double(lv.size()) - 0.5);
            for (std::size_t k = 0; k < ts.size(); ++k)
                plot += fmt::format("{}{} using 1:{} with steps lw 2 {}", k ? ", " : "", blocks[k], p.sigs[0] + 2,
                                    curve(p, 0, k));
        } else {
            double factor = 1;
            std::string label;
            scaleFor(ts, sigs, p, factor, label);
            g += "set ytics autofreq\nset autoscale y\nset format y '%g'\nset ylabel " + gnuplotQuote(label) + "\n";
            for (std::size_t j = 0; j < p.sigs.size(); ++j)
                for (std::size_t k = 0; k < ts.size(); ++k)
                    plot += fmt::format("{}{} using 1:(${}*{:.17g}) with lines lw 1.5 {}", j || k ? ", " : "",
                                        blocks[k], p.sigs[j] + 2, factor, curve(p, j, k));
        }
        g += plot + "\n";
    }
    g += "unset multiplot\n";
    return g;
}

std::string tracePlotCommands(const TraceTable& t, const std::vector<std::string>& signals, const TracePlotOptions& o) {
    return tracePlotCommands(std::vector<TraceTable>{t}, signals, o);
}

void plotTraces(const std::vector<TraceTable>& ts, const std::vector<std::string>& signals, const std::string& pngPath,
                const TracePlotOptions& o) {
    const std::string commands = tracePlotCommands(ts, signals, o);  // validates first
    const int n = tracePlotPanels(ts, signals, o);
    renderImageWithGnuplot(pngPath, commands, o.width, std::max(400, 80 + n * o.panelHeight));
}

void plotTrace(const TraceTable& t, const std::vector<std::string>& signals, const std::string& pngPath,
               const TracePlotOptions& o) {
    plotTraces(std::vector<TraceTable>{t}, signals, pngPath, o);
}

std::string overlayPlotCommands(const std::vector<double>& t, const std::vector<double>& measured,
                                const std::vector<std::vector<double>>& curves, const std::vector<std::string>& names,
                                const std::string& channel, const std::string& title) {
    static const char* colours[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
    std::ostringstream g;
    g << "set termoption noenhanced\n";  // an effect's name in the key ("seal_friction") is no subscript
    g << "$D << EOD\n";
    for (std::size_t k = 0; k < t.size(); ++k) {
        g << fmt::format("{:.10g} {:.10g}", t[k], measured[k]);
        for (const auto& c : curves) g << fmt::format(" {:.10g}", c[k]);
        g << "\n";
    }
    g << "EOD\n";
    g << "set title " << gnuplotQuote(title) << " noenhanced\n";
    g << "set xlabel 'time [s]'\nset ylabel " << gnuplotQuote(channel + " [" + signalUnit(channel) + "]")
      << " noenhanced\nset grid\nset key outside right top\n";
    g << "plot $D using 1:2 with points pt 7 ps 0.5 lc rgb '#000000' title 'measured'";
    for (std::size_t c = 0; c < curves.size(); ++c)
        g << fmt::format(", $D using 1:{} with lines lw 1.5 {} lc rgb '{}' title {}", c + 3, c == 0 ? "dt 2" : "",
                         colours[c % 4], gnuplotQuote(names[c]));
    g << "\n";
    return g.str();
}

}  // namespace amt
