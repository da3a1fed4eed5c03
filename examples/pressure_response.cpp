// Paper Fig. 7: dynamic response of the gearbox circuit's pressure with the
// actuator held at a mechanical stop, for a current profile shaped like the
// paper's: rise to 1.5 A, hold, step down. Default: the real circuit
// (studies/ActuatorPressureResponse.h: valve 1 → pipeline 1 → the four actuator
// chambers → piston and tappets held at the stop the pressure itself closes);
// --bench: the blocked-chamber bench (rigs/ValveBench.h). Writes
// DIR/pressure_response.csv (time,i_1,x_v1,p_c1,p_u1,q_1,p_1[,p_1i,x_p]),
// DIR/pressure_response.png and DIR/events.csv, and reports rise time,
// overshoot, settled value vs Fig. 6.
#include "io/GnuplotPng.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "studies/ActuatorPressureResponse.h"
#include "studies/BenchRuns.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
    CLI::App app{"Paper Fig. 7: servovalve + pipeline pressure response, actuator at a stop"};
    std::string out, paramsFile;
    std::vector<std::string> sets;
    amt::PressureResponseOptions opt;
    bool bench = false;
    app.add_option("--out", out, "output directory")->required();
    app.add_option("--params", paramsFile, "parameter file (YAML/JSON)");
    app.add_option("--set", sets, "override a parameter, key=value");
    app.add_option("--current", opt.iHigh, "hold current [A]")->capture_default_str();
    app.add_option("--t-on", opt.tOn, "start of the rise [s]")->capture_default_str();
    app.add_option("--t-off", opt.tOff, "start of the step down [s]")->capture_default_str();
    app.add_option("--ramp-time", opt.rampTime, "current ramp duration [s]")->capture_default_str();
    app.add_option("--t-end", opt.tEnd, "end time [s]")->capture_default_str();
    app.add_option("--accuracy", opt.accuracy, "integrator relative accuracy")->capture_default_str();
    app.add_flag("--bench", bench, "blocked-chamber bench (ValveBench) instead of the real actuator at a stop");
    CLI11_PARSE(app, argc, argv);

    try {
        const amt::Parameters p = amt::parametersFromOptions(paramsFile, sets);
        amt::ensureDirectory(out);
        const amt::PressureResponseResult r =
            bench ? amt::runPressureResponse(p, opt) : amt::runActuatorPressureResponse(p, opt);
        const std::string csv = out + "/pressure_response.csv";
        amt::writeFileAtomically(csv, r.toCsv(1));
        std::string ev = "time,subsystem,from,to\n";
        for (const auto& e : r.events) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.9f", e.time);
            ev += std::string(buf) + "," + e.subsystem + "," + e.from + "," + e.to + "\n";
        }
        amt::writeFileAtomically(out + "/events.csv", ev);
        const std::string png = out + "/pressure_response.png";
        const std::string what = bench ? "blocked-chamber bench" : "actuator held at its stop";
        const std::string d = "'" + csv + "'";
        std::string gp =
            "set datafile separator ','\nset termoption noenhanced\nset encoding utf8\n"
            "set multiplot layout " +
            std::string(bench ? "2" : "3") + ",1 title 'Pressure response, " + what +
            " (paper Fig. 7)'\n"
            "set grid\nset lmargin 12\nset ylabel 'current [A]'\nset xlabel ''\n"
            "plot " +
            d +
            " using 1:2 every ::1 with lines lw 2 title 'i_1'\n"
            "set ylabel 'pressure [MPa]'\nset key bottom center\n";
        if (bench) gp += "set xlabel 'time [s]'\n";
        gp += "plot " + d + " using 1:($5/1e6) every ::1 with lines title 'p_u1', " + d +
              " using 1:($7/1e6) every ::1 with lines lw 2 title 'p_1', " + d +
              " using 1:($4/1e6) every ::1 with lines dt 2 title 'p_c1'";
        if (!bench)
            gp += ", " + d +
                  " using 1:($8/1e6) every ::1 with lines dt 3 lw 2 title 'p_1i'\n"
                  "set ylabel 'piston x_p [mm]'\nset xlabel 'time [s]'\nset key top right\n"
                  "set yrange [-15:15]\nplot " +
                  d + " using 1:($9*1e3) every ::1 with lines lw 2 title 'x_p'";
        amt::renderPngWithGnuplot(png, gp + "\nunset multiplot", 1000, bench ? 700 : 900);
        std::printf("%s\n", bench ? "blocked-chamber bench (ValveBench)"
                                  : "real actuator (GearboxHydraulics) held at xp = x2 = x2_max, x1 = 0");
        if (!bench) {
            double lo = 1e300, hi = -1e300;
            for (const auto& x : r.trace) lo = std::min(lo, x.xp), hi = std::max(hi, x.xp);
            std::printf("piston x_p in [%.6f, %.6f] mm (stop at %.6f mm)\n", 1e3 * lo, 1e3 * hi,
                        1e3 * p.actuator.x2_max);
        }
        std::printf("wrote %s, %s, %s/events.csv; %ld steps, %.2f s wall\n", csv.c_str(), png.c_str(), out.c_str(),
                    r.stats.steps, r.stats.wallSeconds);
        std::printf("current profile: 0 -> %.2f A at %.3f s (ramp %.1f ms), step down at %.3f s\n", opt.iHigh, opt.tOn,
                    1e3 * opt.rampTime, opt.tOff);
        std::printf("settled p_1 = %.4f MPa vs Fig. 6 steady value %.4f MPa (%+.2f %%), ripple %.2f kPa p-p\n",
                    r.settled / 1e6, r.steadyFig6 / 1e6, 100 * (r.settled / r.steadyFig6 - 1), r.ripple / 1e3);
        std::printf("rise time 10-90 %%: p_1 %.2f ms, p_u1 %.2f ms; overshoot %.2f %%; fall 90-10 %% %.2f ms\n",
                    1e3 * r.riseTime, 1e3 * r.riseTimeUser, 100 * r.overshoot, 1e3 * r.fallTime);
        std::printf("spool stop events %d; lowest pressure %.4g Pa (vapour limit %.4g Pa)\n", r.stopEvents,
                    r.minPressure, p.oil.p_vapour);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "pressure_response: " << e.what() << "\n";
        return 1;
    }
}
