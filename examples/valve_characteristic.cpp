// Paper Fig. 6: steady-state current–pressure characteristic of the gearbox
// pressure-control servovalve (MODEL.md §4.1), measured on the valve bench
// (valve → pipeline → blocked chamber, rigs/ValveBench.h) by a slow
// current sweep 0 → 2 A → 0. Writes the CSV `i,p_u` (rising branch, then
// falling branch) and a PNG beside it, and prints the checks.
#include "io/GnuplotPng.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "studies/BenchRuns.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>

int main(int argc, char** argv) {
    CLI::App app{"Paper Fig. 6: servovalve steady-state current-pressure characteristic"};
    std::string out, paramsFile;
    std::vector<std::string> sets;
    amt::CharacteristicOptions opt;
    app.add_option("--out", out, "CSV to write (i,p_u); the PNG goes beside it with extension .png")->required();
    app.add_option("--params", paramsFile, "parameter file (YAML/JSON)");
    app.add_option("--set", sets, "override a parameter, key=value");
    app.add_option("--step", opt.step, "current step of the staircase sweep [A]")->capture_default_str();
    app.add_option("--hold", opt.hold, "hold time of each current level [s]")->capture_default_str();
    app.add_option("--accuracy", opt.accuracy, "integrator relative accuracy")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    try {
        const amt::Parameters p = amt::parametersFromOptions(paramsFile, sets);
        const amt::CharacteristicResult r = amt::runValveCharacteristic(p, opt);

        std::ostringstream csv;
        csv << "i,p_u\n";
        char buf[96];
        for (std::size_t k = 0; k < r.i.size(); ++k) {
            std::snprintf(buf, sizeof buf, "%.6f,%.6f\n", r.i[k], r.pu[k]);
            csv << buf;
        }
        amt::writeFileAtomically(out, csv.str());
        std::string png = out;
        const auto dot = png.find_last_of('.');
        const auto slash = png.find_last_of('/');
        if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) png = png.substr(0, dot);
        png += ".png";
        const std::string rows = std::to_string(r.nRising + 1);  // header + rising rows
        amt::renderPngWithGnuplot(png,
                                  "set title 'Servovalve steady-state characteristic (paper Fig. 6)'\n"
                                  "set xlabel 'current i [A]'\nset ylabel 'user pressure p_u [MPa]'\nset grid\n"
                                  "set key top left\nset datafile separator ','\n"
                                  "plot '" +
                                      out + "' every ::1::" + std::to_string(r.nRising) +
                                      " using 1:($2/1e6) with lines lw 2 title 'rising', '" + out +
                                      "' every ::" + rows + " using 1:($2/1e6) with lines lw 2 dt 2 title 'falling'");

        const double sl = p.valve.kf / p.valve.Ac, band = p.valve.kv * (p.valve.xvf - p.valve.xvd) / p.valve.Ac;
        const double i0 = (p.valve.kv * p.valve.xvf - p.valve.fv0) / p.valve.kf;
        std::printf("wrote %s (%zu rows) and %s; %ld steps, %.2f s wall, %d spool stop events\n", out.c_str(),
                    r.i.size(), png.c_str(), r.stats.steps, r.stats.wallSeconds, r.stopEvents);
        std::printf(
            "dead-zone current: fit intercept %.4f A, first p_u > 5 kPa at %.4f A (MODEL.md %.4f A; "
            "accept 0.64 +- 0.01 A); max |p_u| below it %.3g Pa\n",
            r.deadZoneCurrent, r.onsetCurrent, i0, r.maxBelowOnset);
        std::printf("p_u(1.0 A) = %.4f MPa (accept 1.23 MPa +- 3 %%: %+.2f %%)\n", r.pAt1 / 1e6,
                    100 * (r.pAt1 / 1.23e6 - 1));
        std::printf("p_u(1.5 A) = %.4f MPa (accept 2.94 MPa +- 3 %%: %+.2f %%)\n", r.pAt15 / 1e6,
                    100 * (r.pAt15 / 2.94e6 - 1));
        std::printf("slope rising %.4f MPa/A, falling %.4f MPa/A (kf/Ac = %.4f MPa/A)\n", r.slopeRising / 1e6,
                    r.slopeFalling / 1e6, sl / 1e6);
        std::printf("hysteresis falling - rising: %.2f kPa (kv (xvf - xvd)/Ac = %.2f kPa)\n", r.hysteresis / 1e3,
                    band / 1e3);
        const bool ok = std::abs(r.deadZoneCurrent - 0.64) <= 0.01 && std::abs(r.pAt1 / 1.23e6 - 1) <= 0.03 &&
                        std::abs(r.pAt15 / 2.94e6 - 1) <= 0.03 && std::abs(r.hysteresis / band - 1) <= 0.1;
        std::printf("checks: %s\n", ok ? "PASS" : "FAIL");
        return ok ? 0 : 2;
    } catch (const std::exception& e) {
        std::cerr << "valve_characteristic: " << e.what() << "\n";
        return 1;
    }
}
