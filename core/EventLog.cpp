#include "core/EventLog.h"

#include <fmt/format.h>

#include <limits>

namespace amt {

double EventLog::firstTime(const std::string& subsystem, const std::string& from, const std::string& to,
                           double after) const {
    for (const auto& e : events_)
        if (e.time >= after && e.subsystem == subsystem && (from.empty() || e.from == from) &&
            (to.empty() || e.to == to))
            return e.time;
    return std::numeric_limits<double>::quiet_NaN();
}

std::string EventLog::toCsv() const {
    std::string out = "time,subsystem,from,to\n";
    for (const auto& e : events_) out += fmt::format("{:.9g},{},{},{}\n", e.time, e.subsystem, e.from, e.to);
    return out;
}

}  // namespace amt
