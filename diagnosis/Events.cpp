// Shift events of a record (gear out, synchro start/end, clutch lock), detected by
// the same rules on measured and simulated channels, and the checks against nominal.
#include "diagnosis/Stages_internal.h"

#include "core/Interpolate.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace amt {

namespace {

/** Event times [s] from x_p, omega_e, omega_g1 (absent channels: no event). */
std::map<std::string, double> detectEvents(const std::vector<double>& t,
                                           const std::function<const std::vector<double>*(const std::string&)>& ch,
                                           const ActuatorParams& a) {
    std::map<std::string, double> ev;
    if (const std::vector<double>* xp = ch("x_p"); xp && !xp->empty()) {
        const std::vector<double>& x = *xp;
        const bool left = x[0] < 0;
        const double xd = left ? a.xD1 : a.xD2;
        std::size_t i = 0;
        while (i < x.size() && (left ? x[i] <= xd : x[i] >= xd)) ++i;
        if (i < x.size() && i > 0) {
            ev["gear_out"] = t[i];
            // Synchro: the piston held within 0.3 mm of the target gear's
            // synchro position, on the far side from the start (the near
            // side's is only passed on the way out, between two samples or not).
            std::size_t j = i;
            const double xs = left ? a.xS2 : a.xS1;
            auto atSync = [&](double v) { return std::abs(v - xs) < 3e-4; };
            while (j < x.size() && !atSync(x[j])) ++j;
            if (j < x.size()) {
                ev["synchro_start"] = t[j];
                std::size_t k = j;
                while (k < x.size() && atSync(x[k])) ++k;
                if (k < x.size()) ev["synchro_end"] = t[k];
            }
        }
    }
    const std::vector<double>* we = ch("omega_e");
    const std::vector<double>* wg = ch("omega_g1");
    if (we && wg && !we->empty()) {
        // Clutch lock: the last return of |ωe − ωg1| below 1.5 rad/s after a slip above 5 rad/s.
        bool slipped = false;
        double lock = std::numeric_limits<double>::quiet_NaN();
        for (std::size_t i = 0; i < we->size(); ++i) {
            const double d = std::abs((*we)[i] - (*wg)[i]);
            if (d > 5) {
                slipped = true;
                lock = std::numeric_limits<double>::quiet_NaN();
            } else if (slipped && d < 1.5 && std::isnan(lock)) {
                lock = t[i];
            }
        }
        if (!std::isnan(lock)) ev["clutch_lock"] = lock;
    }
    return ev;
}

}  // namespace

namespace diagnosis_internal {

std::map<std::string, double> eventsOfRecord(const MeasuredData& d, const ActuatorParams& a) {
    return detectEvents(
        d.time(), [&](const std::string& c) { return d.has(c) ? &d.channel(c).values : nullptr; }, a);
}

Eigen::VectorXd alignedResiduals(const Prepared& f, const MeasuredData& sim, const std::map<std::string, double>& meas,
                                 const std::map<std::string, double>& simEv) {
    std::vector<std::pair<double, double>> knots{{f.file->data.time().front(), sim.time().front()}};
    for (const auto& [name, tm] : meas)
        if (auto it = simEv.find(name); it != simEv.end()) knots.emplace_back(tm, it->second);
    knots.emplace_back(f.file->data.time().back(), sim.time().back());
    std::sort(knots.begin(), knots.end());
    // Keep a monotone map.
    std::vector<double> km, ks;
    for (const auto& [a, b] : knots)
        if (km.empty() || (a > km.back() && b > ks.back())) {
            km.push_back(a);
            ks.push_back(b);
        }
    std::vector<MeasuredChannel> chans;
    for (const std::string& c : f.outputs) {
        MeasuredChannel mc = sim.channel(c);
        for (std::size_t i = 0; i < mc.values.size(); ++i)
            mc.values[i] =
                interpolateTrace(sim.time(), sim.channel(c).values, interpolateTrace(km, ks, f.file->data.time()[i]));
        chans.push_back(mc);
    }
    return residuals(f, MeasuredData(sim.origin(), sim.time(), chans));
}

}  // namespace diagnosis_internal

std::vector<EventCheck> checkEvents(const std::map<std::string, double>& measured,
                                    const std::map<std::string, double>& nominal,
                                    const std::map<std::string, std::vector<double>>& drawOffsets, double dt) {
    std::vector<EventCheck> out;
    for (const auto& [name, tn] : nominal) {
        EventCheck e;
        e.event = name;
        e.nominal = tn;
        double s2 = 0;
        int n = 0;
        if (const auto it = drawOffsets.find(name); it != drawOffsets.end())
            for (double d : it->second) {
                if (std::isnan(d)) {
                    ++e.drawsMissing;
                } else {
                    s2 += d * d;
                    ++n;
                }
            }
        e.tolerance = n ? std::sqrt(s2 / n) : 0.0;
        if (const auto m = measured.find(name); m != measured.end()) {
            e.measured = m->second;
            // 3 σ of the draws (four draws underestimate the tails) plus the
            // detection's quantisation of one sample on either record.
            if (std::abs(e.measured - tn) > 3 * e.tolerance + 2 * dt) e.kind = "beyond_tolerance";
        } else if (e.drawsMissing == 0) {
            e.kind = "missing";
        }
        out.push_back(e);
    }
    for (const auto& [name, tm] : measured)
        if (!nominal.count(name)) {
            EventCheck e;
            e.event = name;
            e.measured = tm;
            e.kind = "extra";
            out.push_back(e);
        }
    return out;
}

}  // namespace amt
