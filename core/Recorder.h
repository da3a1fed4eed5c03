/** @file
Recorder: samples named signals into a table and writes the trace CSV. */
#pragma once

#include "core/Signal.h"

#include <string>
#include <vector>

namespace amt {

/** Rows of `time` plus every signal, sampled on realized states. Discrete
signals keep their names (Engaged1, locked, ...) in the CSV. */
class Recorder {
public:
    explicit Recorder(std::vector<Signal> signals) : signals_(std::move(signals)) {}

    /** Samples one state (realized to Acceleration stage). */
    void sample(const SimTK::State& s);

    std::size_t getNumRows() const { return time_.size(); }
    const std::vector<double>& getTime() const { return time_; }
    /** Column of a numeric signal by name; throws std::out_of_range if unknown. */
    const std::vector<double>& getColumn(const std::string& name) const;
    /** The names a discrete signal (one with a text form) takes, per row, as the CSV writes them;
    throws std::out_of_range if unknown or not discrete. */
    const std::vector<std::string>& getTextColumn(const std::string& name) const;
    /** Index of a signal, -1 if absent. */
    int findSignal(const std::string& name) const;
    const std::vector<Signal>& getSignals() const { return signals_; }

    /** CSV: header `time,<signal names>` (SI units, MODEL.md §9), one row per
    sample, numbers with 10 significant digits. */
    std::string toCsv() const;

private:
    std::vector<Signal> signals_;
    std::vector<double> time_;
    std::vector<std::vector<double>> values_;      // [signal][row]
    std::vector<std::vector<std::string>> texts_;  // [signal][row] for discrete signals
};

}  // namespace amt
