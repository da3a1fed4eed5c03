#include "io/TraceCsv.h"

#include "core/InputError.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

namespace amt {

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::string::size_type start = 0;
    for (;;) {
        const auto comma = line.find(',', start);
        out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

/** Strict finite decimal number: the whole cell, no NaN/inf, not empty. */
bool parseNumber(const std::string& cell, double& v) {
    if (cell.empty()) return false;
    const char c0 = cell[0];
    if (!(std::isdigit(static_cast<unsigned char>(c0)) || c0 == '-' || c0 == '+' || c0 == '.')) return false;
    if (cell.find_first_of("xXpP") != std::string::npos) return false;  // no hexadecimal floats
    char* end = nullptr;
    errno = 0;
    v = std::strtod(cell.c_str(), &end);
    if (end != cell.c_str() + cell.size()) return false;
    if (errno == ERANGE && std::abs(v) > 1) return false;  // overflow (underflow to ~0 is fine)
    return std::isfinite(v);
}

bool startsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

}  // namespace

TraceTable TraceTable::readFile(const std::string& path, const TraceCsvOptions& o) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "", "cannot open the trace file (missing or unreadable)");
    std::stringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "", "cannot read the trace file");
    return readString(ss.str(), path, o);
}

TraceTable TraceTable::readString(const std::string& text, const std::string& origin, const TraceCsvOptions& o) {
    TraceTable t;
    t.origin_ = origin;
    std::istringstream in(text);
    std::string line;
    int lineNo = 0;
    if (!std::getline(in, line)) throw InputError(origin, 1, "", "empty file: expected a header `time,<signals>`");
    ++lineNo;
    if (startsWith(line, "\xEF\xBB\xBF")) line.erase(0, 3);  // UTF-8 byte-order mark
    const std::vector<std::string> head = split(line);
    // A ';' or tab inside the first field: another separator, not a misnamed first column.
    for (const auto& [sep, name] : {std::pair<char, const char*>{';', "';'"}, {'\t', "a tab"}})
        if (head[0].find(sep) != std::string::npos)
            throw InputError(origin, 1, "header", std::string("columns must be separated by ',' (found ") + name + ")");
    if (head[0] != "time")
        throw InputError(origin, 1, head[0].empty() ? "header" : head[0],
                         "the first column of the header must be `time` (header `time,<signals>`)");
    if (head.size() < 2) throw InputError(origin, 1, "header", "no signal columns after `time`");
    std::set<std::string> seen;
    for (std::size_t c = 0; c < head.size(); ++c) {
        if (head[c].empty())
            throw InputError(origin, 1, "header", "column " + std::to_string(c + 1) + " has an empty name");
        if (!seen.insert(head[c]).second) throw InputError(origin, 1, head[c], "duplicate column name");
    }
    for (std::size_t c = 1; c < head.size(); ++c) {
        TraceColumn col;
        col.name = head[c];
        col.discrete =
            std::find(o.discreteColumns.begin(), o.discreteColumns.end(), head[c]) != o.discreteColumns.end();
        t.columns_.push_back(std::move(col));
    }
    const std::size_t n = head.size();
    std::string previousTime;
    std::string discreteNames;
    for (const auto& d : o.discreteColumns) discreteNames += (discreteNames.empty() ? "" : ", ") + d;
    if (discreteNames.empty()) discreteNames = "none";
    while (std::getline(in, line)) {
        ++lineNo;
        const std::string tl = trim(line);
        if (tl.empty() || tl[0] == '#') continue;
        const std::vector<std::string> cell = split(line);
        if (cell.size() != n)
            throw InputError(origin, lineNo, "",
                             "expected " + std::to_string(n) + " comma-separated fields (as in the header), found " +
                                 std::to_string(cell.size()));
        double time = 0;
        if (!parseNumber(cell[0], time))
            throw InputError(origin, lineNo, "time", "'" + cell[0] + "' is not a finite number");
        if (!t.time_.empty() && !(time > t.time_.back()))
            throw InputError(origin, lineNo, "time",
                             "time must be strictly increasing (" + cell[0] + " does not follow " + previousTime + ")");
        t.time_.push_back(time);
        previousTime = cell[0];
        for (std::size_t c = 1; c < n; ++c) {
            TraceColumn& col = t.columns_[c - 1];
            const std::string& x = cell[c];
            if (col.discrete) {
                if (x.empty() || x.find_first_of(" \t") != std::string::npos)
                    throw InputError(origin, lineNo, col.name,
                                     "'" + x + "' is not a state name (non-empty, no blanks)");
                auto it = std::find(col.levels.begin(), col.levels.end(), x);
                if (it == col.levels.end()) it = col.levels.insert(col.levels.end(), x);
                col.values.push_back(double(it - col.levels.begin()));
            } else {
                double v = 0;
                if (!parseNumber(x, v))
                    throw InputError(origin, lineNo, col.name,
                                     "'" + x +
                                         "' is not a finite number (numeric column; the columns holding "
                                         "state names are " +
                                         discreteNames + ")");
                col.values.push_back(v);
            }
        }
    }
    if (t.time_.empty()) throw InputError(origin, lineNo, "", "no data rows after the header");
    return t;
}

std::vector<std::string> TraceTable::names() const {
    std::vector<std::string> v;
    for (const auto& c : columns_) v.push_back(c.name);
    return v;
}

int TraceTable::find(const std::string& name) const {
    for (std::size_t i = 0; i < columns_.size(); ++i)
        if (columns_[i].name == name) return int(i);
    return -1;
}

std::string TraceTable::availableList() const {
    std::string s;
    for (const auto& c : columns_) s += (s.empty() ? "" : ", ") + c.name;
    return s;
}

const TraceColumn& TraceTable::column(const std::string& name) const {
    const int i = find(name);
    if (i < 0)
        throw InputError(origin_, 0, name,
                         name == "time" ? "`time` is the abscissa, not a signal; available: " + availableList()
                                        : "unknown signal; available: " + availableList());
    return columns_[std::size_t(i)];
}

std::string signalUnit(const std::string& n) {
    if (n == "time") return "s";
    if (n == "gear_state" || n == "clutch_state") return "";
    if (startsWith(n, "omega_")) return "rad/s";
    if (startsWith(n, "T_")) return "N·m";
    if (startsWith(n, "p_")) return "Pa";
    if (startsWith(n, "x_")) return "m";
    if (startsWith(n, "v_")) return "m/s";
    if (startsWith(n, "q_")) return "m³/s";
    if (startsWith(n, "i_")) return "A";
    if (n == "n_c" || n == "f_g") return "N";
    return "";
}

std::string signalQuantity(const std::string& n) {
    if (n == "time") return "time";
    if (n == "gear_state" || n == "clutch_state") return "state";
    if (startsWith(n, "omega_")) return "angular speed";
    if (startsWith(n, "T_")) return "torque";
    if (startsWith(n, "p_")) return "pressure";
    if (startsWith(n, "x_")) return "position";
    if (startsWith(n, "v_")) return "speed";
    if (startsWith(n, "q_")) return "flow";
    if (startsWith(n, "i_")) return "current";
    if (n == "n_c" || n == "f_g") return "force";
    return "";
}

}  // namespace amt
