// Throughput of `amtsim sweep` (studies/Sweep.h): cases per second of one small
// grid on 1 and 2 threads (in process) and, in an -DAMT_WITH_MPI=ON build, on
// 1 and 2 MPI ranks of one thread each (mpirun, started as a child process:
// its wall time includes MPI start-up). Checks that every run wrote the same
// cases.csv.
//
//   bench_sweep [--scenario FILE] [--cases N] [--amtsim PATH] [--mpirun PATH] [--out DIR]
#include "DefaultScenario.h"
#include "core/Text.h"
#include "model/Parameters.h"
#include "studies/Sweep.h"
#include "studies/SweepMpi.h"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

using namespace amt;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_sweep: amtsim sweep throughput vs threads and MPI ranks"};
    std::string scenarioFile, amtsim, mpirun = "mpirun", outDir = "bench_sweep_out";
    int cases = 4;
    app.add_option("--scenario", scenarioFile, "Scenario file (default: the embedded upshift_1_2)");
    app.add_option("--cases", cases, "Grid size (drivetrain.kcg from 2800 to 3600 N*m/rad)")
        ->check(CLI::Range(1, 1000));
    app.add_option("--amtsim", amtsim, "amtsim program for the MPI runs (default: beside bench/)");
    app.add_option("--mpirun", mpirun, "mpirun program");
    app.add_option("--out", outDir, "Scratch directory");
    CLI11_PARSE(app, argc, argv);
    if (amtsim.empty()) amtsim = (fs::canonical("/proc/self/exe").parent_path().parent_path() / "amtsim").string();

    const std::string grid = fmt::format("grid:\n  drivetrain.kcg: {{from: 2800, to: 3600, steps: {}}}\n", cases);
    const fs::path dir = fs::absolute(outDir);
    fs::create_directories(dir);
    { std::ofstream(dir / "grid.yaml") << grid; }
    const std::string text =
        scenarioFile.empty() ? std::string(defaultScenarioText()) : detail::readTextFile(scenarioFile);
    const SweepStudy study(SweepSpec::loadString(grid, (dir / "grid.yaml").string()), text,
                           scenarioFile.empty() ? "<default upshift_1_2>" : scenarioFile);

    std::cout << fmt::format("bench_sweep: {}, {} cases, {} cores\n", study.getScenario().name, cases,
                             std::thread::hardware_concurrency());
    std::cout << "| run | workers | wall s | cases/s | speed-up |\n|---|---|---|---|---|\n";
    double base = 0;
    std::string reference;
    bool same = true;
    auto report = [&](const std::string& what, int n, double wall, const fs::path& csv) {
        const double rate = cases / wall;
        if (base == 0) base = rate;
        const std::string got = slurp(csv);
        if (reference.empty()) reference = got;
        same = same && got == reference;
        std::cout << fmt::format("| {} | {} | {:.2f} | {:.3f} | {:.2f} |\n", what, n, wall, rate, rate / base);
    };
    for (int threads : {1, 2}) {
        SweepOptions o;
        o.outDir = (dir / fmt::format("threads{}", threads)).string();
        o.threads = threads;
        o.restart = true;
        o.quiet = true;
        o.plots = false;
        const SweepOutcome r = runSweep(study, o);
        report("threads", threads, r.wallSeconds, fs::path(o.outDir) / "cases.csv");
    }
    if (sweepHasMpi()) {
        const std::string root = ::geteuid() == 0 ? "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " : "";
        for (int ranks : {1, 2}) {
            const fs::path out = dir / fmt::format("ranks{}", ranks);
            const std::string sc = scenarioFile.empty() ? "" : " --scenario " + fs::absolute(scenarioFile).string();
            const std::string cmd = fmt::format(
                "{}{} -np {} --oversubscribe --bind-to none {} sweep{} --grid {} --out {} --threads 1 --restart "
                "--quiet --no-plots",
                root, mpirun, ranks, amtsim, sc, (dir / "grid.yaml").string(), out.string());
            const double t0 = now();
            if (std::system(cmd.c_str()) != 0) {
                std::cerr << "bench_sweep: failed: " << cmd << "\n";
                return 1;
            }
            report("MPI ranks (mpirun)", ranks, now() - t0, out / "cases.csv");
        }
    } else {
        std::cout << "(MPI rows: rebuild with -DAMT_WITH_MPI=ON)\n";
    }
    std::cout << "cases.csv identical across runs: " << (same ? "yes" : "NO") << "\n";
    return same ? 0 : 1;
}
