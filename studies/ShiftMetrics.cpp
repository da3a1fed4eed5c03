#include "studies/ShiftMetrics.h"
#include "core/Interpolate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Inputs whose first change is the shift request (the road load T_w is not).
const std::vector<std::string>& requestInputs() {
    static const std::vector<std::string> n{"T_e", "T_cM", "n_c", "p_cp", "i_1", "i_2", "rank"};
    return n;
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

/** Time within [a, b] during which the piecewise-linear y(t) is below thr. */
double timeBelow(const std::vector<double>& t, const std::vector<double>& y, double thr, double a, double b) {
    double total = 0;
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
        const double t0 = std::max(t[k], a), t1 = std::min(t[k + 1], b);
        if (!(t1 > t0)) continue;
        const double y0 = interpolateTrace(t, y, t0) - thr, y1 = interpolateTrace(t, y, t1) - thr;
        if (y0 < 0 && y1 < 0)
            total += t1 - t0;
        else if (y0 < 0)
            total += (t1 - t0) * y0 / (y0 - y1);  // up-crossing inside
        else if (y1 < 0)
            total += (t1 - t0) * y1 / (y1 - y0);  // down-crossing inside
    }
    return total;
}

double requestFromTrace(const Recorder& tr) {
    const std::vector<double>& t = tr.getTime();
    std::size_t first = t.size();
    for (const std::string& n : requestInputs()) {
        if (tr.findSignal(n) < 0) continue;
        const std::vector<double>& y = tr.getColumn(n);
        for (std::size_t k = 1; k < y.size() && k < first; ++k)
            if (y[k] != y[0]) {
                first = k;
                break;
            }
    }
    return first < t.size() ? t[first - 1] : kNaN;
}

}  // namespace

const std::vector<ShiftMetricInfo>& shiftMetricColumns() {
    static const std::vector<ShiftMetricInfo> c{
        {"shift_time", "s", "shift request to the new gear driving through a locked clutch",
         [](const ShiftMetrics& m) { return m.shiftTime; }},
        {"torque_interruption", "s", "time the output-shaft torque T_gw is below 10 % of its value at the request",
         [](const ShiftMetrics& m) { return m.torqueInterruptionTime; }},
        {"peak_jerk", "rad/s^3", "largest |d/dt (T_gw - T_w)/Jw|, vehicle jerk at the secondary shaft",
         [](const ShiftMetrics& m) { return m.peakJerk; }},
        {"rms_jerk", "rad/s^3", "RMS of the vehicle jerk over the shift (request to end)",
         [](const ShiftMetrics& m) { return m.rmsJerk; }},
        {"lurch", "rad/s^2", "jump of the clutch output shaft's acceleration at the lock that ends the shift",
         [](const ShiftMetrics& m) { return m.lurch; }},
        {"synchro_time", "s", "Synchro<k> entered to Engaged<k>", [](const ShiftMetrics& m) { return m.synchroTime; }},
        {"clutch_energy", "J", "energy dissipated by the slipping clutch",
         [](const ShiftMetrics& m) { return m.clutchEnergy; }},
        {"impacts", "-", "contact impacts (bounces and closures)",
         [](const ShiftMetrics& m) { return double(m.impacts); }},
        {"peak_impact_speed", "m/s", "largest contact approach speed at an impact",
         [](const ShiftMetrics& m) { return m.peakImpactSpeed; }},
        {"peak_impact_impulse", "N*s", "largest rigid-contact impact impulse",
         [](const ShiftMetrics& m) { return m.peakImpactImpulse; }},
    };
    return c;
}

namespace {

/** The controller's shift requests that change the gear (from the initial gear on). */
std::vector<GearRequest> controllerGearRequests(const Scenario& sc) {
    std::vector<GearRequest> out;
    if (!sc.controller) return out;
    int gear = sc.gear0;
    for (const ShiftRequest& q : sc.controller->shifts)
        if (q.gear != gear) out.push_back({q.t, q.gear}), gear = q.gear;
    return out;
}

}  // namespace

std::vector<GearRequest> gearRequests(const Scenario& sc) {
    std::vector<GearRequest> out;
    int gear = sc.gear0;
    for (const auto& [t, g] : sc.gearSchedule)
        if (g != gear) out.push_back({t, g}), gear = g;
    const std::vector<GearRequest> c = controllerGearRequests(sc);
    out.insert(out.end(), c.begin(), c.end());
    std::stable_sort(out.begin(), out.end(), [](const GearRequest& a, const GearRequest& b) { return a.t < b.t; });
    return out;
}

double shiftRequestTime(const Scenario& sc) {
    if (!controllerGearRequests(sc).empty()) return gearRequests(sc).front().t;  // the tables are the driver's demand
    double t = sc.gearSchedule.empty() ? kNaN : sc.gearSchedule.front().first;
    if (sc.controller && !sc.controller->shifts.empty() && !(sc.controller->shifts.front().t >= t))
        t = sc.controller->shifts.front().t;
    for (const std::string& n : requestInputs()) {
        auto it = sc.inputs.find(n);
        if (it == sc.inputs.end()) continue;
        const Table1D& tab = it->second;
        for (std::size_t i = 0; i + 1 < tab.size(); ++i)
            if (tab.y()[i + 1] != tab.y()[i]) {
                if (!(tab.x()[i] >= t)) t = tab.x()[i];  // also replaces NaN
                break;
            }
    }
    return t;
}

ShiftMetrics computeShiftMetrics(const ScenarioRunResult& r, const Parameters& p, const ShiftMetricsOptions& o) {
    const Recorder& tr = r.trace;
    for (const char* n : {"T_gw", "T_w"})
        if (tr.findSignal(n) < 0) throw std::invalid_argument(std::string("shift metrics: the trace has no ") + n);
    const std::vector<double>& t = tr.getTime();
    const std::vector<double>& Tgw = tr.getColumn("T_gw");
    const std::vector<double>& Tw = tr.getColumn("T_w");
    ShiftMetrics m;
    const double w0 = o.windowStart, w1 = o.windowEnd;
    auto inWindow = [&](double time) { return time >= w0 && time < w1; };

    // Instants of the shift (see the header).
    m.requestTime = std::isnan(o.requestTime) ? requestFromTrace(tr) : o.requestTime;
    std::string clutchBeforeIn;  // last clutch state before t_in ("" if it never changed)
    bool endsAtLock = false;     // t_end is a clutch lock event
    for (const LoggedEvent& e : r.events.getEvents()) {
        if (e.time >= w1) continue;
        if (e.subsystem == "gearbox") {
            if (!inWindow(e.time)) continue;
            if (std::isnan(m.gearOutTime)) {
                if (e.to == "Neutral") m.gearOutTime = e.time;
            } else if (std::isnan(m.gearInTime)) {
                if (startsWith(e.to, "Synchro")) m.synchroStartTime = e.time;
                if (startsWith(e.to, "Engaged")) m.gearInTime = e.time, m.engaged = e.to;
            }
        } else if (e.subsystem == "clutch") {
            if (std::isnan(m.gearInTime))
                clutchBeforeIn = e.to;
            else if (std::isnan(m.endTime) && e.to == "locked")
                m.endTime = e.time, endsAtLock = true;
        }
    }
    if (std::isnan(m.gearInTime))
        m.synchroStartTime = kNaN;
    else if (clutchBeforeIn.empty() || clutchBeforeIn == "locked")
        m.endTime = m.gearInTime;
    m.shiftTime = m.endTime - m.requestTime;
    m.synchroTime = m.gearInTime - m.synchroStartTime;
    // The shift's span ends at t_end, or where the run or the window does.
    const double until = std::isnan(m.endTime) ? (t.empty() ? kNaN : std::min(t.back(), w1)) : m.endTime;

    // Torque interruption: T_gw below a fraction of its value at the request.
    if (!t.empty() && !std::isnan(m.requestTime)) {
        const double ref = interpolateTrace(t, Tgw, m.requestTime);
        if (ref > 0) {
            m.torqueInterruptionTime = timeBelow(t, Tgw, o.interruptionFraction * ref, m.requestTime, until);
        }
    }

    // Jerk of the vehicle at the secondary shaft: Jw ω̇w = Tgw − Tw (paper eq. 1).
    if (t.size() >= 2) {
        double peak = 0;
        for (std::size_t k = 0; k + 1 < t.size(); ++k) {
            if (!inWindow(t[k]) || !inWindow(t[k + 1])) continue;
            const double da = ((Tgw[k + 1] - Tw[k + 1]) - (Tgw[k] - Tw[k])) / p.drivetrain.Jw;
            peak = std::max(peak, std::abs(da / (t[k + 1] - t[k])));
        }
        m.peakJerk = peak;
        if (!std::isnan(m.requestTime)) {
            double sum = 0, span = 0;
            for (std::size_t k = 0; k + 1 < t.size(); ++k) {
                if (t[k] < m.requestTime || t[k + 1] > until) continue;
                const double dt = t[k + 1] - t[k];
                const double j = ((Tgw[k + 1] - Tw[k + 1]) - (Tgw[k] - Tw[k])) / p.drivetrain.Jw / dt;
                sum += j * j * dt, span += dt;
            }
            if (span > 0) m.rmsJerk = std::sqrt(sum / span);
        }
    }

    // Lurch: the jump of ω̇c2 across the sample interval that holds the lock.
    if (endsAtLock && tr.findSignal("omega_c2") >= 0) {
        const std::vector<double>& w = tr.getColumn("omega_c2");
        const std::size_t k =
            std::size_t(std::upper_bound(t.begin(), t.end(), m.endTime) - t.begin());  // t[k-1] <= t_end < t[k]
        if (k >= 2 && k + 1 < t.size()) {
            const double before = (w[k - 1] - w[k - 2]) / (t[k - 1] - t[k - 2]);
            const double after = (w[k + 1] - w[k]) / (t[k + 1] - t[k]);
            m.lurch = std::abs(after - before);
        }
    }

    const bool wholeRun = std::isinf(w0) && w0 < 0 && std::isinf(w1) && w1 > 0;
    if (wholeRun) {
        const nlohmann::json& en = r.summary.contains("energy") ? r.summary["energy"] : nlohmann::json();
        if (en.contains("clutch_slip_loss_J")) m.clutchEnergy = en["clutch_slip_loss_J"].get<double>();
    } else if (tr.findSignal("T_c") >= 0 && tr.findSignal("omega_c1") >= 0 && tr.findSignal("omega_c2") >= 0) {
        const std::vector<double>& Tc = tr.getColumn("T_c");
        const std::vector<double>& wc1 = tr.getColumn("omega_c1");
        const std::vector<double>& wc2 = tr.getColumn("omega_c2");
        double E = 0;
        for (std::size_t k = 0; k + 1 < t.size(); ++k) {
            if (!inWindow(t[k]) || !inWindow(t[k + 1])) continue;
            E += 0.5 * (t[k + 1] - t[k]) *
                 (std::abs(Tc[k] * (wc1[k] - wc2[k])) + std::abs(Tc[k + 1] * (wc1[k + 1] - wc2[k + 1])));
        }
        m.clutchEnergy = E;
    }

    for (const LoggedEvent& e : r.events.getEvents()) {
        if (!inWindow(e.time)) continue;
        if (!startsWith(e.subsystem, "contact:") || std::isnan(e.speed)) continue;
        ++m.impacts;
        if (!(e.speed <= m.peakImpactSpeed)) m.peakImpactSpeed = e.speed;
        const std::string stop = e.subsystem.substr(8);
        auto it = std::find_if(m.peakImpactSpeedByContact.begin(), m.peakImpactSpeedByContact.end(),
                               [&](const auto& c) { return c.first == stop; });
        if (it == m.peakImpactSpeedByContact.end())
            m.peakImpactSpeedByContact.emplace_back(stop, e.speed);
        else
            it->second = std::max(it->second, e.speed);
        if (!std::isnan(e.impulse) && !(e.impulse <= m.peakImpactImpulse)) m.peakImpactImpulse = e.impulse;
    }
    return m;
}

std::vector<ShiftMetrics> computeEachShiftMetrics(const ScenarioRunResult& r, const Parameters& p, const Scenario& sc) {
    const std::vector<GearRequest> q = gearRequests(sc);
    std::vector<ShiftMetrics> out;
    if (q.size() < 2) return out;
    for (std::size_t k = 0; k < q.size(); ++k) {
        ShiftMetricsOptions o;
        o.requestTime = o.windowStart = q[k].t;
        if (k + 1 < q.size()) o.windowEnd = q[k + 1].t;
        out.push_back(computeShiftMetrics(r, p, o));
        out.back().targetGear = q[k].gear;
    }
    return out;
}

nlohmann::json shiftMetricsJson(const ShiftMetrics& m) {
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    nlohmann::json j = nlohmann::json::object();
    for (const ShiftMetricInfo& c : shiftMetricColumns()) j[c.name] = num(c.get(m));
    j["request_time_s"] = num(m.requestTime);
    j["gear_out_time_s"] = num(m.gearOutTime);
    j["synchro_start_time_s"] = num(m.synchroStartTime);
    j["gear_in_time_s"] = num(m.gearInTime);
    j["end_time_s"] = num(m.endTime);
    nlohmann::json stops = nlohmann::json::object();
    for (const auto& [name, v] : m.peakImpactSpeedByContact) stops[name] = v;
    j["peak_impact_speed_by_contact"] = stops;
    j["units"] = "SI, as the cases.csv columns of amtsim sweep (docs/sweep.md)";
    return j;
}

bool ShiftMetrics::completed() const {
    if (targetGear == 0) return std::isfinite(gearOutTime);
    return targetGear > 0 && engaged == "Engaged" + std::to_string(targetGear) && std::isfinite(endTime);
}

nlohmann::json eachShiftMetricsJson(const std::vector<ShiftMetrics>& shifts) {
    nlohmann::json out = nlohmann::json::array();
    for (const ShiftMetrics& m : shifts) {
        nlohmann::json j = shiftMetricsJson(m);
        j["target_gear"] = m.targetGear;
        j["completed"] = m.completed();
        out.push_back(std::move(j));
    }
    return out;
}

}  // namespace amt
