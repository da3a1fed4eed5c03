#include "diagnosis/DiagnosisPlots.h"

#include "io/GnuplotPng.h"
#include "io/TraceCsv.h"
#include "io/TracePlot.h"
#include "studies/ShiftPhases.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace amt {

std::vector<std::string> writeDiagnosisPlots(const DiagnosisResult& r, const std::string& dir) {
    std::vector<std::string> written;
    // Gap map: signals × phases (in the shift's order), colour = log10 gap.
    const auto& table = r.report["where"]["table"];
    std::vector<std::string> signals, phases;
    for (const auto& c : table)
        if (std::find(signals.begin(), signals.end(), c["signal"].get<std::string>()) == signals.end())
            signals.push_back(c["signal"]);
    // The phases the table has: the shift's in their order, then a bench record's
    // (ShiftPhases::fromCommands) in the order the files list them.
    std::set<std::string> used;
    for (const auto& c : table) used.insert(c["phase"].get<std::string>());
    std::vector<std::string> order = ShiftPhases::names();
    for (const auto& f : r.report["files"])
        for (const auto& ph : f["phases"]) order.push_back(ph["phase"]);
    for (const std::string& ph : order)
        if (used.count(ph) && std::find(phases.begin(), phases.end(), ph) == phases.end()) phases.push_back(ph);
    std::ostringstream g;
    g << "$M << EOD\n";
    for (std::size_t s = 0; s < signals.size(); ++s)
        for (std::size_t p = 0; p < phases.size(); ++p) {
            double v = NAN;
            for (const auto& c : table)
                if (c["signal"] == signals[s] && c["phase"] == phases[p]) v = c["gap"].get<double>();
            // A cell the records do not have (a vehicle signal in a bench phase): blank, marked "-".
            g << fmt::format("{} {} {} {}\n", p, s,
                             std::isnan(v) ? "NaN" : fmt::format("{:.6g}", std::log10(std::max(v, 1e-3))),
                             std::isnan(v) ? "-" : fmt::format("{:.3g}", v));
        }
    g << "EOD\n";
    g << "set title 'normalised gap (measured - model) / sqrt(sigma_sensor^2 + sigma_tolerance^2), training files' "
         "noenhanced\n";
    g << "set xtics (";
    for (std::size_t p = 0; p < phases.size(); ++p) g << (p ? ", " : "") << gnuplotQuote(phases[p]) << " " << p;
    g << ") rotate by -30 noenhanced\nset ytics (";
    for (std::size_t s = 0; s < signals.size(); ++s) g << (s ? ", " : "") << gnuplotQuote(signals[s]) << " " << s;
    g << ") noenhanced\n";
    g << fmt::format("set xrange [-0.5:{}]\nset yrange [-0.5:{}]\n", double(phases.size()) - 0.5,
                     double(signals.size()) - 0.5);
    g << "set cblabel 'log10 gap'\nset cbrange [-1:3]\nset palette defined (-1 '#ffffff', 0 '#ffffcc', 1 '#fd8d3c', 3 "
         "'#800026')\n";
    g << "plot $M using 1:2:3 with image notitle, $M using 1:2:4 with labels notitle\n";
    const std::string map = dir + "/gap_map.png";
    renderPngWithGnuplot(map, g.str(), 1100, 120 + 70 * int(signals.size()));
    written.push_back(map);
    for (const DiagnosisResult::Trace& t : r.traces) {
        std::vector<std::vector<double>> curves{t.nominal};
        std::vector<std::string> names{"nominal"};
        if (!t.corrected.empty()) {
            curves.push_back(t.corrected);
            names.push_back("corrected (" + r.report["verdict"]["effect"].get<std::string>() + ")");
        }
        const std::string f = dir + "/trace_" + t.channel + ".png";
        renderPngWithGnuplot(f,
                             overlayPlotCommands(t.t, t.measured, curves, names, t.channel,
                                                 t.file + ": " + t.channel + " (worst in " + t.phase + ")"),
                             1100, 450);
        written.push_back(f);
    }
    return written;
}

}  // namespace amt
