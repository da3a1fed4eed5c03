#include "studies/BenchRuns.h"

#include "core/SimTKUsing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace amt {

namespace {
/** Least-squares line y = a + b x over samples with x in [lo, hi]. */
void fitLine(const std::vector<double>& x, const std::vector<double>& y, std::size_t b0, std::size_t b1, double lo,
             double hi, double& a, double& b) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = b0; k < b1; ++k) {
        if (x[k] < lo || x[k] > hi) continue;
        n += 1;
        sx += x[k];
        sy += y[k];
        sxx += x[k] * x[k];
        sxy += x[k] * y[k];
    }
    if (n < 3) throw std::runtime_error("characteristic: too few samples in the fit range");
    b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    a = (sy - b * sx) / n;
}
}  // namespace

double CharacteristicResult::branchPressure(bool rising, double ic) const {
    const std::size_t b0 = rising ? 0 : nRising, b1 = rising ? nRising : i.size();
    for (std::size_t k = b0; k + 1 < b1; ++k) {
        const double a = i[k], b = i[k + 1];
        if ((a - ic) * (b - ic) <= 0 && a != b) return pu[k] + (pu[k + 1] - pu[k]) * (ic - a) / (b - a);
    }
    return std::numeric_limits<double>::quiet_NaN();
}

CharacteristicResult runValveCharacteristic(const Parameters& p, const CharacteristicOptions& o) {
    if (!(o.step > 0 && o.hold > 0 && o.iMax > 0)) throw std::invalid_argument("characteristic: bad sweep options");
    const int N = int(std::lround(o.iMax / o.step));
    const double h = o.hold, di = o.iMax / N;
    // Level k applies on ((k−1)h, kh]: the sample at t = kh sees level k settled.
    auto current = [N, h, di](double t) {
        const int k = std::max(0, int(std::ceil(t / h - 1e-9)));
        return k <= N ? k * di : std::max(0.0, (2 * N - k) * di);
    };
    ValveBench bench(p, current, o.bench);
    std::vector<double> bp;
    for (int k = 0; k <= 2 * N; ++k) bp.push_back(k * h);
    bench.getPlant().addBreakpoints(bp);
    State s = bench.makeInitialState();
    SolverOptions so;
    so.accuracy = o.accuracy;
    so.outputDt = h;
    so.maxStep = h;
    Simulation sim(bench.getPlant().getSystem(), so);
    CharacteristicResult r;
    const Pipeline& line = bench.getPipeline();
    r.stats = sim.run(s, 2 * N * h, [&](const State& st) {
        r.i.push_back(current(st.getTime()));
        r.pu.push_back(line.getPu(st));
    });
    r.nRising = std::size_t(N + 1);
    r.stopEvents = bench.getValve().getNumStopEvents();

    double a, b;
    fitLine(r.i, r.pu, 0, r.nRising, o.fitLow, o.fitHigh, a, b);
    r.slopeRising = b;
    r.deadZoneCurrent = -a / b;
    double af, bf;
    fitLine(r.i, r.pu, r.nRising, r.i.size(), o.fitLow, o.fitHigh, af, bf);
    r.slopeFalling = bf;
    r.onsetCurrent = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < r.nRising; ++k)
        if (r.pu[k] > 5e3) {
            r.onsetCurrent = r.i[k];
            break;
        }
    r.maxBelowOnset = 0;
    for (std::size_t k = 0; k < r.nRising; ++k)
        if (r.i[k] < r.onsetCurrent - 0.01) r.maxBelowOnset = std::max(r.maxBelowOnset, std::abs(r.pu[k]));
    r.pAt1 = r.branchPressure(true, 1.0);
    r.pAt15 = r.branchPressure(true, 1.5);
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < r.nRising; ++k) {
        if (r.i[k] < o.fitLow || r.i[k] > o.fitHigh) continue;
        const double pf = r.branchPressure(false, r.i[k]);
        if (std::isnan(pf)) continue;
        sum += pf - r.pu[k];
        ++n;
    }
    r.hysteresis = n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
    return r;
}

double PressureResponseOptions::current(double t) const {
    if (t <= tOn) return 0;
    if (t <= tOn + rampTime) return iHigh * (t - tOn) / rampTime;
    if (t <= tOff) return iHigh;
    if (t <= tOff + rampTime) return iHigh * (1 - (t - tOff) / rampTime);
    return 0;
}

std::string PressureResponseResult::toCsv(int k) const {
    std::ostringstream os;
    const std::string n = std::to_string(k);
    os << "time,i_" << n << ",x_v" << n << ",p_c" << n << ",p_u" << n << ",q_" << n << ",p_" << n;
    if (withActuator) os << ",p_" << n << "i,x_p";
    os << "\n";
    char buf[256];
    for (const ResponseSample& r : trace) {
        std::snprintf(buf, sizeof buf, "%.6f,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g", r.t, r.i, r.xv, r.pc, r.pu, r.q, r.pk);
        os << buf;
        if (withActuator) {
            std::snprintf(buf, sizeof buf, ",%.9g,%.9g", r.pki, r.xp);
            os << buf;
        }
        os << "\n";
    }
    return os.str();
}

PressureResponseResult runPressureResponse(const Parameters& p, const PressureResponseOptions& o) {
    const PressureResponseOptions opt = o;
    ValveBench bench(
        p, [opt](double t) { return opt.current(t); }, o.bench);
    bench.getPlant().addBreakpoints({o.tOn, o.tOn + o.rampTime, o.tOff, o.tOff + o.rampTime});
    State s = bench.makeInitialState();
    SolverOptions so;
    so.accuracy = o.accuracy;
    so.outputDt = o.sampleDt;
    so.maxStep = 1e-3;
    Simulation sim(bench.getPlant().getSystem(), so);
    PressureResponseResult r;
    const PressureControlValve& v = bench.getValve();
    const Pipeline& line = bench.getPipeline();
    r.minPressure = std::numeric_limits<double>::infinity();
    r.stats = sim.run(s, o.tEnd, [&](const State& st) {
        ResponseSample x{st.getTime(),
                         v.getCurrent(st),
                         v.getXv(st),
                         v.getPc(st),
                         line.getPu(st),
                         line.getQ(st),
                         bench.getChamberPressure(st)};
        r.trace.push_back(x);
        r.minPressure = std::min({r.minPressure, x.pu, x.pc, x.pk, line.getModalPressure(st)});
    });
    r.stopEvents = v.getNumStopEvents();
    r.events = bench.getPlant().getEventLog().getEvents();
    r.steadyFig6 = v.calcSteadyPressure(o.iHigh, true);
    evaluatePressureResponse(r, o);
    return r;
}

void evaluatePressureResponse(PressureResponseResult& r, const PressureResponseOptions& o) {
    // settled value and ripple: last 20 % of the hold
    const double tHold0 = o.tOn + o.rampTime, tHold1 = o.tOff;
    const double tS = tHold1 - 0.2 * (tHold1 - tHold0);
    double sum = 0, lo = 1e300, hi = -1e300, peak = -1e300;
    int n = 0;
    for (const ResponseSample& x : r.trace) {
        if (x.t >= o.tOn && x.t <= tHold1) peak = std::max(peak, x.pk);
        if (x.t < tS || x.t > tHold1) continue;
        sum += x.pk;
        lo = std::min(lo, x.pk);
        hi = std::max(hi, x.pk);
        ++n;
    }
    r.settled = sum / std::max(n, 1);
    r.ripple = hi - lo;
    r.overshoot = (peak - r.settled) / r.settled;
    auto crossing = [&](double level, double after, bool rising, bool user) {
        for (std::size_t k = 1; k < r.trace.size(); ++k) {
            const ResponseSample &a = r.trace[k - 1], &b = r.trace[k];
            if (a.t < after) continue;
            const double pa = user ? a.pu : a.pk, pb = user ? b.pu : b.pk;
            if (rising ? (pa < level && pb >= level) : (pa > level && pb <= level))
                return a.t + (b.t - a.t) * (level - pa) / (pb - pa);
        }
        return std::numeric_limits<double>::quiet_NaN();
    };
    const double p10 = 0.1 * r.settled, p90 = 0.9 * r.settled;
    r.riseTime = crossing(p90, o.tOn, true, false) - crossing(p10, o.tOn, true, false);
    r.riseTimeUser = crossing(p90, o.tOn, true, true) - crossing(p10, o.tOn, true, true);
    r.fallTime = crossing(p10, o.tOff, false, false) - crossing(p90, o.tOff, false, false);
}

}  // namespace amt
