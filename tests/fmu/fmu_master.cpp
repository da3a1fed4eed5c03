// fmu_master OUT.csv DURATION WORKDIR: the C++ master (Fmi2Master.h) runs the FMU on
// the default scenario's inputs (ramped over each 1 ms step) and writes, per
// communication point, the inputs it set, their slopes and the outputs: the
// reference the Python ctypes master (fmu_ctypes_master.py) checks itself against.
#include "fmu/Fmi2Master.h"

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::cerr << "usage: fmu_master OUT.csv DURATION WORKDIR\n";
        return 2;
    }
    try {
        const amt::testing::UnpackedFmu fmu(argv[3]);
        const amt::testing::MasterRun r = amt::testing::runDefaultInputs(fmu, std::stod(argv[2]), 1e-3, true);
        if (r.status != fmi2OK) {
            std::cerr << "fmu_master: the run failed: " << (r.log.empty() ? "" : r.log.back().message) << "\n";
            return 1;
        }
        FILE* f = std::fopen(argv[1], "w");
        if (!f) throw std::runtime_error(std::string("cannot write ") + argv[1]);
        std::fprintf(f, "time");
        for (const auto& [name, v] : r.values) std::fprintf(f, ",%s", name.c_str());
        std::fprintf(f, "\n");
        for (std::size_t k = 0; k < r.time.size(); ++k) {
            std::fprintf(f, "%.17g", r.time[k]);
            for (const auto& [name, v] : r.values) std::fprintf(f, ",%.17g", v[k]);
            std::fprintf(f, "\n");
        }
        std::fclose(f);
    } catch (const std::exception& e) {
        std::cerr << "fmu_master: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
