#include "io/TracePlot.h"

#include "io/GnuplotPng.h"
#include "core/InputError.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace amt {

namespace {


struct Panel {
    std::vector<int> cols;  ///< indices into the table's columns
    std::string unit;
    bool discrete = false;
};

/** The columns of `signals`, checked (unknown / time / none → InputError). */
std::vector<int> resolve(const TraceTable& t, const std::vector<std::string>& signals) {
    if (signals.empty())
        throw InputError(t.origin(), 0, "--signals",
                         "no signals to plot (give --signals a,b,c); available: " + t.availableList());
    std::vector<int> cols;
    for (const std::string& s : signals) {
        if (s.empty())
            throw InputError(t.origin(), 0, "--signals", "empty signal name; available: " + t.availableList());
        t.column(s);  // throws for unknown names and `time`
        const int c = t.find(s);
        if (std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
    }
    return cols;
}

std::vector<Panel> panels(const TraceTable& t, const std::vector<int>& cols, TracePlotOptions::Layout layout) {
    std::vector<Panel> out;
    for (int c : cols) {
        const TraceColumn& col = t.columns()[std::size_t(c)];
        const std::string unit = signalUnit(col.name);
        if (layout == TracePlotOptions::Layout::Overlay && !col.discrete && !unit.empty()) {
            auto it = std::find_if(out.begin(), out.end(),
                                   [&](const Panel& p) { return !p.discrete && p.unit == unit; });
            if (it != out.end()) {
                it->cols.push_back(c);
                continue;
            }
        }
        out.push_back(Panel{{c}, unit, col.discrete});
    }
    return out;
}

/** Scale and y label of a numeric panel: an SI prefix from max |value|. */
void scaleFor(const TraceTable& t, const Panel& p, double& factor, std::string& label) {
    double m = 0;
    for (int c : p.cols)
        for (double v : t.columns()[std::size_t(c)].values) m = std::max(m, std::abs(v));
    int e3 = m > 0 ? int(std::floor(std::log10(m) / 3.0 + 1e-9)) * 3 : 0;
    e3 = std::clamp(e3, -9, 9);
    std::string quantity = signalQuantity(t.columns()[std::size_t(p.cols[0])].name);
    for (int c : p.cols)
        if (signalQuantity(t.columns()[std::size_t(c)].name) != quantity) quantity = "";
    factor = std::pow(10.0, -e3);
    std::string unit;
    if (p.unit.empty()) {
        factor = 1;
        unit = "unit unknown";
    } else if (p.unit == "m³/s" || p.unit == "rad/s") {
        // A prefix would misstate these (mm³/s is 1e-9 m³/s; krad is odd).
        unit = e3 == 0 ? p.unit : fmt::format("1e{} {}", e3, p.unit);
    } else {
        static const std::map<int, const char*> prefix{{-9, "n"}, {-6, "µ"}, {-3, "m"}, {0, ""},
                                                       {3, "k"},  {6, "M"},  {9, "G"}};
        unit = prefix.at(e3) + p.unit;
    }
    if (p.unit.empty() && p.cols.size() == 1) quantity = t.columns()[std::size_t(p.cols[0])].name;
    label = (quantity.empty() ? std::string("value") : quantity) + " [" + unit + "]";
}

}  // namespace

int tracePlotPanels(const TraceTable& t, const std::vector<std::string>& signals, const TracePlotOptions& o) {
    return int(panels(t, resolve(t, signals), o.layout).size());
}

std::string tracePlotCommands(const TraceTable& t, const std::vector<std::string>& signals,
                              const TracePlotOptions& o) {
    const std::vector<int> cols = resolve(t, signals);
    const std::vector<Panel> ps = panels(t, cols, o.layout);
    std::string g = "set encoding utf8\nset termoption noenhanced\n";
    // Inline data block: time then the chosen columns (discrete ones as level indices).
    g += "$trace << EOD\n";
    for (std::size_t r = 0; r < t.numRows(); ++r) {
        g += fmt::format("{:.10g}", t.time()[r]);
        for (int c : cols) g += fmt::format(" {:.10g}", t.columns()[std::size_t(c)].values[r]);
        g += "\n";
    }
    g += "EOD\n";
    auto dataColumn = [&](int c) { return int(std::find(cols.begin(), cols.end(), c) - cols.begin()) + 2; };
    double t0 = t.time().front(), t1 = t.time().back();
    if (!(t1 > t0)) t0 -= 0.5, t1 += 0.5;
    const std::string title = o.title.empty() ? t.origin() : o.title;
    g += fmt::format("set multiplot layout {},1 title {}\n", ps.size(), gnuplotQuote(title));
    g += fmt::format("set xrange [{:.10g}:{:.10g}]\nset grid\nset key top right opaque box width 2\n", t0, t1);
    g += "set lmargin 14\nset rmargin 3\nset tmargin 1\nset bmargin 1.5\n";
    for (std::size_t k = 0; k < ps.size(); ++k) {
        const Panel& p = ps[k];
        const bool last = k + 1 == ps.size();
        g += last ? "set xlabel 'time [s]'\nset format x '%g'\nset bmargin 3.5\n" : "set xlabel ''\nset format x ''\n";
        std::string plot = "plot ";
        if (p.discrete) {
            const TraceColumn& col = t.columns()[std::size_t(p.cols[0])];
            g += "set ytics " + gnuplotLevelTics(col.levels) + "\n";
            g += fmt::format("set yrange [-0.5:{}]\nset ylabel 'state'\n", double(col.levels.size()) - 0.5);
            plot += fmt::format("$trace using 1:{} with steps lw 2 title {}", dataColumn(p.cols[0]), gnuplotQuote(col.name));
        } else {
            double factor = 1;
            std::string label;
            scaleFor(t, p, factor, label);
            g += "set ytics autofreq\nset autoscale y\nset format y '%g'\nset ylabel " + gnuplotQuote(label) + "\n";
            for (std::size_t j = 0; j < p.cols.size(); ++j) {
                const TraceColumn& col = t.columns()[std::size_t(p.cols[j])];
                plot += fmt::format("{}$trace using 1:(${}*{:.17g}) with lines lw 1.5 title {}", j ? ", " : "",
                                    dataColumn(p.cols[j]), factor, gnuplotQuote(col.name));
            }
        }
        g += plot + "\n";
    }
    g += "unset multiplot\n";
    return g;
}

void plotTrace(const TraceTable& t, const std::vector<std::string>& signals, const std::string& pngPath,
               const TracePlotOptions& o) {
    const std::string commands = tracePlotCommands(t, signals, o);  // validates first
    const int n = tracePlotPanels(t, signals, o);
    renderPngWithGnuplot(pngPath, commands, o.width, std::max(400, 80 + n * o.panelHeight));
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
