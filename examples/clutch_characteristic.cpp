// The clutch actuator's release characteristic (MODEL.md §3): a slow sweep of
// the clutch pressure pcp 0 -> pMax -> 0 on the actuator alone. Writes the CSV
// p_cp,x_c1,x_c2,n_c,T_cM and prints the located lift-off and landing against
// the analytic lift-off point cr(xc1)·fcb(xc1) = fc0.
#include "core/InputError.h"
#include "io/OutputFiles.h"
#include "io/ParameterFile.h"
#include "rigs/ClutchCharacteristic.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    CLI::App app{"Clutch actuator release characteristic: slow pcp sweep 0 -> pMax -> 0"};
    std::string out, paramsFile;
    std::vector<std::string> sets;
    amt::ClutchCharacteristicOptions o;
    app.add_option("--out", out, "CSV to write (p_cp,x_c1,x_c2,n_c,T_cM)")->required();
    app.add_option("--params", paramsFile, "parameter file (YAML or JSON, any subset)");
    app.add_option("--set", sets, "override one parameter: section.symbol=value (repeatable)");
    app.add_option("--p-max", o.pMax, "peak pressure [Pa]")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--ramp-time", o.rampTime, "duration of each ramp [s]")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--sample", o.solver.outputDt, "sample interval [s]")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--accuracy", o.solver.accuracy, "integrator relative accuracy")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    try {
        const amt::Parameters p = amt::parametersFromOptions(paramsFile, sets);
        const amt::ClutchCharacteristicResult r = amt::runClutchCharacteristic(p, o);
        amt::writeFileAtomically(out, amt::clutchCharacteristicCsv(r));

        const double pdot = o.pMax / o.rampTime;
        const double x0 = amt::clutchLiftOffPosition(p), p0 = amt::clutchLiftOffPressure(p, 0),
                     pUp = amt::clutchLiftOffPressure(p, pdot), pDown = amt::clutchLiftOffPressure(p, -pdot);
        double minX2 = INFINITY, maxNc = 0, minNc = INFINITY, maxCompl = 0;
        for (const auto& row : r.rows) {
            minX2 = std::min(minX2, row.x_c2);
            minNc = std::min(minNc, row.n_c);
            maxNc = std::max(maxNc, row.n_c);
            maxCompl = std::max(maxCompl, std::abs(row.n_c * row.x_c2));
        }
        std::printf("wrote %s (%zu rows); %ld steps, %.3f s wall\n", out.c_str(), r.rows.size(), r.stats.steps,
                    r.stats.wallSeconds);
        std::printf("lift-off: t = %.6f s, p_cp = %.6g Pa, x_c1 = %.6g m\n", r.liftOffTime, r.liftOffPressure,
                    r.liftOffPiston);
        std::printf(
            "  analytic: cr*fcb = fc0 at x_c1 = %.6g m, p = fcb/Acp = %.6g Pa (friction-free); "
            "with seal friction at %.3g Pa/s: %.6g Pa up, %.6g Pa down\n",
            x0, p0, pdot, pUp, pDown);
        std::printf("  deviation: %.3g %% from the friction-free value, %.3g %% from the friction-corrected one\n",
                    100 * (r.liftOffPressure / p0 - 1), 100 * (r.liftOffPressure / pUp - 1));
        std::printf("landing: t = %.6f s, p_cp = %.6g Pa (%.3g %% from the friction-corrected %.6g Pa)\n",
                    r.landingTime, r.landingPressure, 100 * (r.landingPressure / pDown - 1), pDown);
        std::printf("events: plate %d, piston_home %d, piston_end %d\n", r.plateEvents, r.homeEvents, r.endEvents);
        for (const auto& e : r.events)
            std::printf("  t = %.9f %s %s -> %s\n", e.time, e.subsystem.c_str(), e.from.c_str(), e.to.c_str());
        std::printf("min x_c2 = %.3g m, n_c in [%.6g, %.6g] N, max |n_c*x_c2| = %.3g N*m\n", minX2, minNc, maxNc,
                    maxCompl);
        std::printf("energy: input %.9g J, stored change %.9g J, dissipated %.9g J, residual %.3g J (relative %.3g)\n",
                    r.e1.inputWork, r.e1.stored() - r.e0.stored(), r.e1.dissipated(), r.energyResidual(),
                    r.energyResidual() / r.energyScale());
    } catch (const amt::InputError& e) {
        std::cerr << "clutch_characteristic: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "clutch_characteristic: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
