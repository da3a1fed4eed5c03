#include "core/Interpolate.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace amt {

double interpolateTrace(const std::vector<double>& t, const std::vector<double>& y, double tq) {
    if (t.size() != y.size())
        throw std::invalid_argument("interpolateTrace: " + std::to_string(t.size()) + " times but " +
                                    std::to_string(y.size()) + " values");
    if (t.empty()) return std::numeric_limits<double>::quiet_NaN();
    if (tq <= t.front()) return y.front();
    if (tq >= t.back()) return y.back();
    const std::size_t i = std::size_t(std::upper_bound(t.begin(), t.end(), tq) - t.begin());  // t[i-1] <= tq < t[i]
    const double t0 = t[i - 1], t1 = t[i];
    if (t1 == t0) return y[i];
    const double w = (tq - t0) / (t1 - t0);
    return w == 0.0 ? y[i - 1] : y[i - 1] + w * (y[i] - y[i - 1]);
}

}  // namespace amt
