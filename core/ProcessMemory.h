/** @file
Memory of this process, for soak runs (bench/bench_soak, tests/study_soak):
Linux /proc and getrusage readings, in MB (2^20 bytes). */
#pragma once

#include <sys/resource.h>

#include <cmath>
#include <fstream>
#include <string>

namespace amt {

/** Resident set size now [MB], from /proc/self/status VmRSS (kB); NaN if unreadable. */
inline double residentSetMB() {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    return NAN;
}

/** Peak resident set size so far [MB] (getrusage ru_maxrss, kB on Linux). */
inline double peakResidentSetMB() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_maxrss) / 1024.0;
}

}  // namespace amt
