/** @file
EventLog: the record of located mode changes (events.csv, MODEL.md §10). */
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace amt {

/** One mode change: at `time` [s] `subsystem` went from `from` to `to`.
subsystem is `clutch`, `gearbox` or `contact:<name>`. */
struct LoggedEvent {
    double time = 0;
    std::string subsystem, from, to;
    /// Contact impacts only: approach speed −ġ⁻ [m/s] and impulse [N·s]; NaN otherwise.
    double speed = std::numeric_limits<double>::quiet_NaN();
    double impulse = std::numeric_limits<double>::quiet_NaN();
};

/** Append-only log written by the event handlers. Handlers are const inside
Simbody, so they hold a pointer to this (non-State) record; Simbody calls a
handler once per accepted event, never speculatively, so the log is exact. */
class EventLog {
public:
    void add(double time, std::string subsystem, std::string from, std::string to) {
        events_.push_back({time, std::move(subsystem), std::move(from), std::move(to)});
    }
    /** A contact impact with its approach speed [m/s] and impulse [N·s]. */
    void add(double time, std::string subsystem, std::string from, std::string to, double speed, double impulse) {
        events_.push_back({time, std::move(subsystem), std::move(from), std::move(to), speed, impulse});
    }
    const std::vector<LoggedEvent>& getEvents() const { return events_; }
    /** Number of events whose subsystem equals `subsystem`. */
    int count(const std::string& subsystem) const {
        int n = 0;
        for (const auto& e : events_) n += (e.subsystem == subsystem);
        return n;
    }
    /** First time subsystem went from→to at or after `after`; NaN if never. */
    double firstTime(const std::string& subsystem, const std::string& from, const std::string& to,
                     double after = -1e300) const;
    /** CSV text with header `time,subsystem,from,to`. */
    std::string toCsv() const;
    void clear() { events_.clear(); }

private:
    std::vector<LoggedEvent> events_;
};

}  // namespace amt
