#include "studies/ShiftPhases.h"

#include "core/InputError.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace amt {

namespace {
bool startsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }

/** Column of state names of a discrete trace column. */
std::vector<std::string> stateNames(const TraceColumn& c) {
    std::vector<std::string> out;
    out.reserve(c.values.size());
    for (double v : c.values) out.push_back(c.levels.at(std::size_t(v)));
    return out;
}

/** Engagement ends when the piston has settled: within this distance of its final position [m]. */
constexpr double kSettled = 0.5e-3;
}  // namespace

const std::vector<std::string>& ShiftPhases::names() {
    static const std::vector<std::string> n{"engaged_before", "clutch_opening", "disengagement",  "neutral",
                                            "synchro",        "engagement",     "clutch_closing", "engaged_after"};
    return n;
}

ShiftPhases ShiftPhases::fromStates(const std::vector<double>& time, const std::vector<std::string>& gear,
                                    const std::vector<std::string>& clutch, const std::vector<double>& x_p) {
    ShiftPhases sp;
    const std::size_t n = time.size();
    if (n == 0 || gear.size() != n || clutch.size() != n || (!x_p.empty() && x_p.size() != n)) return sp;
    constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
    // First sample index >= from satisfying pred; none if never.
    auto first = [&](std::size_t from, auto pred) {
        for (std::size_t i = from; i < n; ++i)
            if (pred(i)) return i;
        return none;
    };
    const std::string gear0 = gear[0];
    const bool engaged0 = startsWith(gear0, "Engaged");
    std::vector<std::size_t> b(8, none);  // boundary sample index of each phase
    std::size_t cursor = 0;
    auto mark = [&](int phase, std::size_t idx) {
        b[phase] = idx;
        if (idx != none) cursor = idx;
    };
    mark(0, (engaged0 && clutch[0] == "locked") ? 0 : none);
    // The clutch opening counts only before the gear leaves: an unlock in neutral is part of neutral.
    const std::size_t gearOut = first(0, [&](std::size_t i) { return gear[i] != gear0; });
    std::size_t opening = first(0, [&](std::size_t i) { return clutch[i] != "locked"; });
    if (gearOut != none && opening != none && opening >= gearOut) opening = none;
    mark(1, opening);
    mark(2, first(cursor, [&](std::size_t i) { return startsWith(gear[i], "Disengagement"); }));
    mark(3, first(cursor, [&](std::size_t i) { return gear[i] == "Neutral"; }));
    mark(4, first(cursor, [&](std::size_t i) { return startsWith(gear[i], "Synchro"); }));
    const std::size_t gearIn =
        first(cursor, [&](std::size_t i) { return startsWith(gear[i], "Engaged") && gear[i] != gear0; });
    if (gearIn != none) {
        cursor = gearIn;
        std::size_t settled = none;
        if (!x_p.empty()) {
            // Last sample farther than kSettled from the final position; settled just after it.
            std::size_t last = gearIn;
            for (std::size_t i = gearIn; i < n; ++i)
                if (std::abs(x_p[i] - x_p[n - 1]) > kSettled) last = i + 1;
            settled = last < n ? last : n - 1;
        }
        if (settled != none && settled > gearIn) {
            b[5] = gearIn;
            cursor = settled;
        }
        b[6] = cursor;
    } else if (b[1] == 0 && b[2] == none) {
        // A launch: the clutch starts not locked and no gear changes.
        b[1] = none;
        b[6] = 0;
        cursor = 0;
    }
    // engaged_after: the first lock after a non-locked sample, from the cursor on.
    const std::size_t from = cursor;
    b[7] = first(from == 0 ? 1 : from,
                 [&](std::size_t i) { return clutch[i] == "locked" && (i == 0 || clutch[i - 1] != "locked"); });
    if (b[7] == none && from > 0 && clutch[from] == "locked" && b[6] != none && b[6] == from) {
        // Locked already at gear in: no clutch_closing, engaged from there.
        b[7] = b[6];
        b[6] = none;
    }
    const double tEnd = time[n - 1];
    for (int k = 0; k < 8; ++k) {
        if (b[k] == none) continue;
        double t1 = tEnd;
        for (int j = k + 1; j < 8; ++j)
            if (b[j] != none) {
                t1 = time[b[j]];
                break;
            }
        const double t0 = time[b[k]];
        if (t1 > t0) sp.phases_.push_back(ShiftPhase{names()[std::size_t(k)], t0, t1});
    }
    return sp;
}

ShiftPhases ShiftPhases::fromTrace(const TraceTable& t) {
    const std::vector<double> xp = t.find("x_p") >= 0 ? t.column("x_p").values : std::vector<double>{};
    return fromStates(t.time(), stateNames(t.column("gear_state")), stateNames(t.column("clutch_state")), xp);
}

ShiftPhases ShiftPhases::fromMeasured(const MeasuredData& d) {
    auto names = [](const MeasuredChannel& c) {
        std::vector<std::string> out;
        for (double v : c.values) out.push_back(c.levels.at(std::size_t(v)));
        return out;
    };
    const std::vector<double> xp = d.has("x_p") ? d.channel("x_p").values : std::vector<double>{};
    return fromStates(d.time(), names(d.channel("gear_state")), names(d.channel("clutch_state")), xp);
}

ShiftPhases ShiftPhases::fromCommands(const std::vector<double>& time,
                                      const std::vector<std::pair<std::string, std::vector<double>>>& commands) {
    constexpr std::size_t kHalf = 5;  // samples either side of the slope test
    constexpr double kMoving = 5e-3;  // of a command's range
    ShiftPhases sp;
    const std::size_t n = time.size();
    if (n == 0) return sp;
    std::vector<double> range;  // of each command over the record (0: unusable, never moves)
    for (const auto& c : commands) {
        const auto [lo, hi] = std::minmax_element(c.second.begin(), c.second.end());
        range.push_back(c.second.size() == n ? *hi - *lo : 0.0);
    }
    std::vector<std::string> label(n, "hold");
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t a = i >= kHalf ? i - kHalf : 0, b = std::min(n - 1, i + kHalf);
        for (std::size_t c = 0; c < commands.size(); ++c) {
            const std::vector<double>& u = commands[c].second;
            const double d = range[c] > 0 ? u[b] - u[a] : 0.0;
            if (!(std::abs(d) > kMoving * range[c])) continue;
            label[i] = commands[c].first + (d > 0 ? "_rising" : "_falling");
            break;
        }
    }
    // Runs of labels; a short run joins the one before it.
    std::vector<std::pair<std::size_t, std::string>> runs;  // first sample, label
    for (std::size_t i = 0; i < n; ++i)
        if (runs.empty() || label[i] != runs.back().second) runs.emplace_back(i, label[i]);
    std::vector<std::pair<std::size_t, std::string>> merged;
    for (std::size_t k = 0; k < runs.size(); ++k) {
        const std::size_t end = k + 1 < runs.size() ? runs[k + 1].first : n;
        if (!merged.empty() && (end - runs[k].first < kHalf || runs[k].second == merged.back().second)) continue;
        merged.push_back(runs[k]);
    }
    for (std::size_t k = 0; k < merged.size(); ++k) {
        const double t0 = time[merged[k].first], t1 = k + 1 < merged.size() ? time[merged[k + 1].first] : time[n - 1];
        if (t1 > t0) sp.phases_.push_back(ShiftPhase{merged[k].second, t0, t1});
    }
    return sp;
}

ShiftPhases ShiftPhases::fromScenarioCommands(const std::vector<double>& time,
                                              const std::vector<const Scenario*>& scenarios) {
    std::vector<std::pair<std::string, std::vector<double>>> commands;
    for (const char* name : {"i_1", "i_2", "p_cp", "p_1", "p_2"}) {
        const Table1D* command = nullptr;
        for (const Scenario* sc : scenarios)
            if (!command && sc->hasInput(name)) command = &sc->inputs.at(name);
        if (!command) continue;
        std::vector<double> u;
        for (double ti : time) u.push_back((*command)(ti));
        commands.emplace_back(name, std::move(u));
    }
    return fromCommands(time, commands);
}

const ShiftPhase* ShiftPhases::find(const std::string& name) const {
    for (const ShiftPhase& p : phases_)
        if (p.name == name) return &p;
    return nullptr;
}

std::string ShiftPhases::phaseAt(double t) const {
    for (std::size_t k = 0; k < phases_.size(); ++k) {
        const bool last = k + 1 == phases_.size();
        if (t >= phases_[k].t0 && (t < phases_[k].t1 || (last && t <= phases_[k].t1))) return phases_[k].name;
    }
    return "";
}

std::vector<int> ShiftPhases::indexOf(const std::vector<double>& times) const {
    std::vector<int> out;
    out.reserve(times.size());
    for (double t : times) {
        int idx = -1;
        for (std::size_t k = 0; k < phases_.size(); ++k) {
            const bool last = k + 1 == phases_.size();
            if (t >= phases_[k].t0 && (t < phases_[k].t1 || (last && t <= phases_[k].t1))) {
                idx = int(k);
                break;
            }
        }
        out.push_back(idx);
    }
    return out;
}

nlohmann::json ShiftPhases::toJson() const {
    nlohmann::json j = nlohmann::json::array();
    for (const ShiftPhase& p : phases_) j.push_back({{"phase", p.name}, {"t0_s", p.t0}, {"t1_s", p.t1}});
    return j;
}

}  // namespace amt
