#include "model/InputEffects.h"

#include <algorithm>
#include <cmath>

namespace amt {

Table1D delayTable(const Table1D& u, double delay) {
    if (delay == 0) return u;
    std::vector<double> x = u.x();
    for (double& t : x) t += delay;
    return Table1D(std::move(x), u.y());
}

Table1D playTable(const Table1D& u, double width) {
    if (width == 0 || u.x().size() < 2) return u;
    const std::vector<double>& tx = u.x();
    const std::vector<double>& ux = u.y();
    const double h = 0.5 * width;
    std::vector<double> x{tx[0]}, y{ux[0]};
    double out = ux[0];
    for (std::size_t k = 0; k + 1 < tx.size(); ++k) {
        const double u0 = ux[k], u1 = ux[k + 1], du = u1 - u0;
        // Where the input reaches the edge of the band in this segment's direction.
        const double edge = du > 0 ? out + h : out - h;
        const bool follows = (du > 0 && u1 > edge) || (du < 0 && u1 < edge);
        if (follows) {
            const double frac = std::clamp((edge - u0) / du, 0.0, 1.0);
            const double ts = tx[k] + frac * (tx[k + 1] - tx[k]);
            if (ts > x.back() && ts < tx[k + 1]) {
                x.push_back(ts);
                y.push_back(out);
            }
            out = du > 0 ? u1 - h : u1 + h;
        }
        x.push_back(tx[k + 1]);
        y.push_back(out);
    }
    return Table1D(std::move(x), std::move(y));
}

Table1D actingEngineTorque(const Table1D& Te, const EffectsParams& e) { return delayTable(Te, e.engine_delay); }

Table1D actingValveCurrent(const Table1D& i, const EffectsParams& e) {
    return playTable(delayTable(i, e.valve_deadtime), e.valve_hysteresis_width);
}

}  // namespace amt
