/** @file
Piecewise-linear tables y(x): engine-torque, current and pressure inputs versus
time, the clutch transmissibility curve TcM(nc) and the diaphragm-spring curve
fcb(xc1) (MODEL.md §2, §3). Units are those of the quantity tabulated; the class
itself is unit-agnostic. */
#pragma once

#include <cstddef>
#include <vector>

namespace amt {

/** Piecewise-linear function y(x) through breakpoints (x[i], y[i]), held
    constant outside [x.front(), x.back()] (an input that ends simply keeps its
    last value). The breakpoints are kinks of the function; a variable-step
    solver must stop at them (nextBreakpointAfter) rather than smear them. */
class Table1D {
public:
    /// Empty table; evaluating it throws std::logic_error.
    Table1D() = default;

    /** @param x breakpoints, finite and strictly increasing
        @param y values at the breakpoints, finite, same size as x (>= 1)
        @throws std::invalid_argument naming the broken rule (and index) */
    Table1D(std::vector<double> x, std::vector<double> y);

    /// One-point table: y(x) = v for every x. @throws std::invalid_argument if v is not finite.
    static Table1D constant(double v);

    /// y(x), linear between breakpoints, clamped outside. NaN in, NaN out.
    /// @throws std::logic_error if the table is empty
    double operator()(double x) const;

    /** Right-derivative dy/dx at x: the slope of the segment [x[i], x[i+1])
        holding x; 0 outside the range (the clamped parts) and at/after the last
        breakpoint. @throws std::logic_error if the table is empty */
    double slope(double x) const;

    const std::vector<double>& x() const noexcept { return x_; }
    const std::vector<double>& y() const noexcept { return y_; }
    std::size_t size() const noexcept { return x_.size(); }
    bool empty() const noexcept { return x_.empty(); }

    /// True if the table has >= 2 points and y is strictly increasing.
    bool isMonotonicIncreasing() const noexcept;
    /// True if the table has >= 2 points and y is strictly decreasing.
    bool isMonotonicDecreasing() const noexcept;

    /// Smallest breakpoint strictly greater than x; +inf if none (or empty).
    double nextBreakpointAfter(double x) const noexcept;

    /** The x with y(x) = y, for a strictly monotonic table (increasing or
        decreasing); y outside the value range gives the end breakpoint (the
        inverse of the clamped function's strictly monotonic part).
        @throws std::domain_error (a std::logic_error) if y(x) is not strictly
        monotonic, the table is empty, or y is NaN */
    double inverse(double y) const;

    bool operator==(const Table1D& o) const noexcept { return x_ == o.x_ && y_ == o.y_; }
    bool operator!=(const Table1D& o) const noexcept { return !(*this == o); }

private:
    /// Index i of the segment [x[i], x[i+1]) holding x, for x[0] <= x < x.back().
    std::size_t segment(double x) const noexcept;

    std::vector<double> x_;
    std::vector<double> y_;
};

}  // namespace amt
