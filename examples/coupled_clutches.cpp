// External benchmark: Modelica.Mechanics.Rotational.Examples.CoupledClutches
// on ShaftNetwork (rigs/CoupledClutches.h). Writes the 1 ms trace as CSV and
// prints the max deviation from every tool's reference spot values.
#include "core/SimulationError.h"
#include "rigs/CoupledClutches.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

namespace {
// The reference data lives in the tests' data folder (tests/data, the tests'
// AMT_TEST_DATA_DIR); CMake passes absolute source paths, so __FILE__ finds it.
std::string defaultSpotValues() {
    std::string f = __FILE__;
    for (int up = 0; up < 2; ++up) {
        const auto slash = f.find_last_of('/');
        f = slash == std::string::npos ? std::string(".") : f.substr(0, slash);
    }
    return f + "/tests/data/coupled_clutches/spot_values.csv";
}
}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Modelica CoupledClutches benchmark on amt::ShaftNetwork"};
    std::string out;
    std::string spots = defaultSpotValues();
    amt::SolverOptions opt;
    opt.accuracy = 1e-8;
    opt.outputDt = 1e-3;
    opt.maxStep = 1e-3;
    app.add_option("--out", out, "CSV trace to write (time,J1_w,J2_w,J3_w,J4_w every 1 ms)")->required();
    app.add_option("--accuracy", opt.accuracy, "integrator relative accuracy")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--integrator", opt.integrator, "cpodes | rkmerson")
        ->check(CLI::IsMember({"cpodes", "rkmerson"}))
        ->capture_default_str();
    app.add_option("--spot-values", spots, "reference spot values CSV")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    try {
        const amt::CoupledClutchesResult r = amt::runCoupledClutches(opt);
        amt::writeCoupledClutchesCsv(r, out);
        std::printf("wrote %s (%zu rows), %s accuracy %g: %ld steps, %zu clutch events, %.3f s wall\n", out.c_str(),
                    r.t.size(), opt.integrator.c_str(), opt.accuracy, r.stats.steps, r.events.size(),
                    r.stats.wallSeconds);
        for (const auto& e : r.events)
            std::printf("  event t=%.9f %s %s -> %s\n", e.time, e.subsystem.c_str(), e.from.c_str(), e.to.c_str());
        const double scale = std::abs(r.energy1.inputWork) + std::abs(r.energy0.kinetic);
        std::printf(
            "energy: input %.9g J, dKE %.9g J, clutch loss %.9g J, impulse loss %.3g J, "
            "residual %.3g (relative %.3g)\n",
            r.energy1.inputWork, r.energy1.kinetic - r.energy0.kinetic, r.energy1.clutchLoss, r.energy1.impulseLoss,
            r.energyResidual(), r.energyResidual() / scale);

        const auto rows = amt::readSpotValues(spots);
        const auto dev = amt::compareSpotValues(r, rows);
        std::printf("max |deviation| [rad/s] from the spot values of %s\n", spots.c_str());
        std::printf("%-24s %5s %10s %10s %10s %10s\n", "tool", "rows", "J1_w", "J2_w", "J3_w", "J4_w");
        for (const auto& d : dev)
            std::printf("%-24s %5d %10.3g %10.3g %10.3g %10.3g\n", d.tool.c_str(), d.rows, d.maxAbs[0], d.maxAbs[1],
                        d.maxAbs[2], d.maxAbs[3]);
    } catch (const std::exception& e) {
        std::cerr << "coupled_clutches: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
