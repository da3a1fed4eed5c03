#include "core/Table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace amt {

namespace {
std::string num(double v) {
    // %g-like but with enough digits to tell close breakpoints apart.
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}
}  // namespace

Table1D::Table1D(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
    if (x_.empty() && y_.empty()) throw std::invalid_argument("table is empty: it needs at least one point");
    if (x_.size() != y_.size())
        throw std::invalid_argument("table x has " + std::to_string(x_.size()) + " values but y has " +
                                    std::to_string(y_.size()) + ": sizes must be equal");
    for (std::size_t i = 0; i < x_.size(); ++i) {
        if (!std::isfinite(x_[i]))
            throw std::invalid_argument("table x[" + std::to_string(i) + "] = " + num(x_[i]) + " is not finite");
        if (!std::isfinite(y_[i]))
            throw std::invalid_argument("table y[" + std::to_string(i) + "] = " + num(y_[i]) + " is not finite");
        if (i > 0 && !(x_[i] > x_[i - 1]))
            throw std::invalid_argument("table x must be strictly increasing: x[" + std::to_string(i) + "] = " +
                                        num(x_[i]) + " <= x[" + std::to_string(i - 1) + "] = " + num(x_[i - 1]));
    }
}

Table1D Table1D::constant(double v) { return Table1D({0.0}, {v}); }

std::size_t Table1D::segment(double x) const noexcept {
    // upper_bound gives the first breakpoint > x, so x[i] <= x < x[i+1].
    const auto it = std::upper_bound(x_.begin(), x_.end(), x);
    return static_cast<std::size_t>(it - x_.begin()) - 1;
}

double Table1D::operator()(double x) const {
    if (x_.empty()) throw std::logic_error("Table1D: evaluating an empty table");
    if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
    if (x <= x_.front()) return y_.front();
    if (x >= x_.back()) return y_.back();
    const std::size_t i = segment(x);
    const double f = (x - x_[i]) / (x_[i + 1] - x_[i]);
    return y_[i] + f * (y_[i + 1] - y_[i]);
}

double Table1D::slope(double x) const {
    if (x_.empty()) throw std::logic_error("Table1D: slope of an empty table");
    if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
    if (x < x_.front() || x >= x_.back()) return 0.0;
    const std::size_t i = segment(x);
    return (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
}

bool Table1D::isMonotonicIncreasing() const noexcept {
    if (y_.size() < 2) return false;
    for (std::size_t i = 1; i < y_.size(); ++i)
        if (!(y_[i] > y_[i - 1])) return false;
    return true;
}

bool Table1D::isMonotonicDecreasing() const noexcept {
    if (y_.size() < 2) return false;
    for (std::size_t i = 1; i < y_.size(); ++i)
        if (!(y_[i] < y_[i - 1])) return false;
    return true;
}

double Table1D::nextBreakpointAfter(double x) const noexcept {
    const auto it = std::upper_bound(x_.begin(), x_.end(), x);
    return it == x_.end() ? std::numeric_limits<double>::infinity() : *it;
}

double Table1D::inverse(double y) const {
    const bool inc = isMonotonicIncreasing();
    if (!inc && !isMonotonicDecreasing())
        throw std::domain_error(empty() ? "Table1D::inverse: the table is empty"
                                        : "Table1D::inverse: y is not strictly monotonic (needs >= 2 points "
                                          "with strictly increasing or strictly decreasing y)");
    if (std::isnan(y)) throw std::domain_error("Table1D::inverse: y is NaN");
    // Work on an increasing view: for a decreasing table, search -y.
    const double s = inc ? 1.0 : -1.0;
    const double v = s * y;
    if (v <= s * y_.front()) return x_.front();
    if (v >= s * y_.back()) return x_.back();
    std::size_t i = 0;
    while (!(v < s * y_[i + 1])) ++i;  // s*y_[i] <= v < s*y_[i+1]
    const double f = (v - s * y_[i]) / (s * y_[i + 1] - s * y_[i]);
    return x_[i] + f * (x_[i + 1] - x_[i]);
}

}  // namespace amt
