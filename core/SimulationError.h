/** @file
SimulationError: a solver failure or an impossible state, reported with the
simulated time, the discrete mode and the offending variable. */
#pragma once

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace amt {

class SimulationError : public std::runtime_error {
public:
    SimulationError(double time, std::string mode, std::string what)
        // fmt::runtime: this header may be included where `using namespace
        // SimTK` is active, whose catch-all comparisons break fmt's constexpr check.
        : std::runtime_error(
              oneLine(fmt::format(fmt::runtime("simulation failed at t = {:.9g} s (mode: {}): {}"), time, mode, what))),
          time_(time),
          mode_(std::move(mode)) {}
    double getTime() const { return time_; }
    const std::string& getMode() const { return mode_; }

private:
    // Simbody's exception texts span several lines; a failure is one line
    // (docs/verification.md "Robustness"), so runs of line breaks and indentation fold to one space.
    static std::string oneLine(const std::string& s) {
        std::string r;
        bool gap = false;
        for (char c : s) {
            if (c == '\n' || c == '\r') {
                gap = true;
                continue;
            }
            if (gap && c == ' ') continue;
            if (gap && !r.empty() && r.back() != ' ') r += ' ';
            gap = false;
            r += c;
        }
        return r;
    }
    double time_;
    std::string mode_;
};

}  // namespace amt
