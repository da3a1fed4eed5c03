/** @file
TraceCsv: reads a trace CSV (header `time,<signals>`, MODEL.md §9) — a
simulated trace.csv or a measured data file with the same column names — into
a checked table. Used by `amtsim plot`; the sim-to-real diagnosis reuses it
for measured data.

File format and rules (each violation is an InputError `FILE:LINE: COLUMN:
RULE`, one line):
- Line 1 is the header: comma-separated (a `;` or tab separator is named as
  such), non-empty, unique column names, the first one `time`. Surrounding blanks and a trailing CR (CRLF files) are
  ignored everywhere.
- Every further line is a row with exactly as many fields as the header.
  Blank lines and lines starting with `#` are skipped (they still count for
  line numbers).
- Numeric columns hold finite decimal numbers (`1e-3`, `-0.5`; no NaN/inf,
  no empty fields).
- Discrete columns (by default `gear_state` and `clutch_state`, the names of
  MODEL.md §9; configurable) hold state names (non-empty, no blanks). Each is
  stored as the index of its name in the column's order of first appearance
  (0, 1, 2, …) with the list of names in that order.
- `time` is numeric and strictly increasing.
- At least one data row. */
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace amt {

/** Options of the reader. */
struct TraceCsvOptions {
    /** Columns that hold state names rather than numbers: the automaton's, the
    clutch's and a sampled controller's phase (control/ControlLoop.h). */
    std::vector<std::string> discreteColumns{"gear_state", "clutch_state", "ctrl_mode"};
};

/** One signal column. */
struct TraceColumn {
    std::string name;
    bool discrete = false;
    /** Numbers (SI, as written) or, for a discrete column, the level index
    into `levels` of each row. */
    std::vector<double> values;
    /** Discrete column: the state names in order of first appearance. */
    std::vector<std::string> levels;
};

/** A checked trace table: time plus the signal columns, in file order. */
class TraceTable {
public:
    /** Reads and checks a file. @throws InputError (file, line, column, rule) */
    static TraceTable readFile(const std::string& path, const TraceCsvOptions& o = {});
    /** Reads and checks CSV text; `origin` names it in messages (e.g. a path). */
    static TraceTable readString(const std::string& text, const std::string& origin, const TraceCsvOptions& o = {});

    const std::string& origin() const noexcept { return origin_; }
    std::size_t numRows() const noexcept { return time_.size(); }
    const std::vector<double>& time() const noexcept { return time_; }
    /** The signal columns (without `time`), in file order. */
    const std::vector<TraceColumn>& columns() const noexcept { return columns_; }
    /** Signal names (without `time`), in file order. */
    std::vector<std::string> names() const;
    /** Index of a signal in columns(), -1 if absent. */
    int find(const std::string& name) const;
    /** A signal by name. @throws InputError naming the origin, the unknown
    signal and the available ones. */
    const TraceColumn& column(const std::string& name) const;
    /** "a, b, c": the available signal names, for messages. */
    std::string availableList() const;

private:
    std::string origin_;
    std::vector<double> time_;
    std::vector<TraceColumn> columns_;
};

/** SI unit of a MODEL.md §9 signal name ("rad/s", "N·m", "Pa", "m", "m/s",
"m³/s", "A", "N", "s"); "" for discrete or unknown names. */
std::string signalUnit(const std::string& name);
/** Physical quantity of a §9 signal name ("angular speed", "torque",
"pressure", "position", …); "state" for discrete, "" if unknown. */
std::string signalQuantity(const std::string& name);

}  // namespace amt
