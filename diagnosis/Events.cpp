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

using diagnosis_internal::EventTime;

/** Where `v` crosses `level` between samples i − 1 and i (linear), and the
time uncertainty noise σ [the signal's unit] gives it: σ/|slope|, the slope
a least-squares line over the six samples around the crossing (noise-free
records: σ = 0, the interpolation's own error is left to the caller's floor). */
EventTime crossing(const std::vector<double>& t, const std::vector<double>& v, std::size_t i, double level,
                   double sigma) {
    EventTime e;
    const double v0 = v[i - 1], v1 = v[i], t0 = t[i - 1], t1 = t[i];
    e.t = v1 != v0 ? t0 + std::clamp((level - v0) / (v1 - v0), 0.0, 1.0) * (t1 - t0) : t1;
    if (sigma > 0) {
        const std::size_t lo = i >= 3 ? i - 3 : 0, hi = std::min(v.size(), i + 3);
        double st = 0, sv = 0, n = 0;
        for (std::size_t j = lo; j < hi; ++j) st += t[j], sv += v[j], ++n;
        double stt = 0, stv = 0;
        for (std::size_t j = lo; j < hi; ++j) {
            stt += (t[j] - st / n) * (t[j] - st / n);
            stv += (t[j] - st / n) * (v[j] - sv / n);
        }
        const double slope = stt > 0 ? stv / stt : 0.0;
        e.sigma = std::abs(slope) > 0 ? sigma / std::abs(slope) : t.back() - t.front();
    }
    return e;
}

/** Event times [s] from x_p, omega_e, omega_g1 (absent channels: no event),
located between samples; `sigma(c)`: channel c's noise σ (0: noise-free). */
std::map<std::string, EventTime> detectEvents(const std::vector<double>& t,
                                              const std::function<const std::vector<double>*(const std::string&)>& ch,
                                              const std::function<double(const std::string&)>& sigma,
                                              const ActuatorParams& a) {
    std::map<std::string, EventTime> ev;
    if (const std::vector<double>* xp = ch("x_p"); xp && !xp->empty()) {
        const std::vector<double>& x = *xp;
        const bool left = x[0] < 0;
        const double xd = left ? a.xD1 : a.xD2;
        const double sx = sigma("x_p");
        std::size_t i = 0;
        while (i < x.size() && (left ? x[i] <= xd : x[i] >= xd)) ++i;
        if (i < x.size() && i > 0) {
            ev["gear_out"] = crossing(t, x, i, xd, sx);
            // Synchro: the piston held within 0.3 mm of the target gear's
            // synchro position, on the far side from the start (the near
            // side's is only passed on the way out, between two samples or not).
            std::size_t j = i;
            const double xs = left ? a.xS2 : a.xS1;
            std::vector<double> dist(x.size());
            for (std::size_t m = 0; m < x.size(); ++m) dist[m] = std::abs(x[m] - xs);
            auto atSync = [&](std::size_t m) { return dist[m] < 3e-4; };
            while (j < x.size() && !atSync(j)) ++j;
            if (j < x.size()) {
                ev["synchro_start"] = crossing(t, dist, std::max<std::size_t>(j, 1), 3e-4, sx);
                std::size_t k = j;
                while (k < x.size() && atSync(k)) ++k;
                if (k < x.size()) ev["synchro_end"] = crossing(t, dist, k, 3e-4, sx);
            }
        }
    }
    const std::vector<double>* we = ch("omega_e");
    const std::vector<double>* wg = ch("omega_g1");
    if (we && wg && !we->empty()) {
        // Clutch lock: the last return of |ωe − ωg1| below 1.5 rad/s after a slip above 5 rad/s.
        std::vector<double> slip(we->size());
        for (std::size_t i = 0; i < we->size(); ++i) slip[i] = std::abs((*we)[i] - (*wg)[i]);
        bool slipped = false;
        std::size_t lock = 0;
        for (std::size_t i = 0; i < slip.size(); ++i) {
            if (slip[i] > 5) {
                slipped = true;
                lock = 0;
            } else if (slipped && slip[i] < 1.5 && lock == 0) {
                lock = i;
            }
        }
        if (lock > 0) ev["clutch_lock"] = crossing(t, slip, lock, 1.5, std::hypot(sigma("omega_e"), sigma("omega_g1")));
    }
    return ev;
}

}  // namespace

namespace diagnosis_internal {

std::map<std::string, EventTime> eventTimesOfRecord(const MeasuredData& d, const ActuatorParams& a,
                                                    const std::function<double(const std::string&)>& sigma) {
    return detectEvents(
        d.time(), [&](const std::string& c) { return d.has(c) ? &d.channel(c).values : nullptr; }, sigma, a);
}

std::map<std::string, double> eventsOfRecord(const MeasuredData& d, const ActuatorParams& a) {
    std::map<std::string, double> out;
    for (const auto& [name, e] : eventTimesOfRecord(d, a, [](const std::string&) { return 0.0; })) out[name] = e.t;
    return out;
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
