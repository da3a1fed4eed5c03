// Table1D: piecewise-linear, clamped tables (core/Table.h).
#include "core/Table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

using amt::Table1D;

namespace {
const double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The invalid_argument message of a constructor call (fails the test if none).
std::string ctorError(std::vector<double> x, std::vector<double> y) {
    try {
        Table1D t(std::move(x), std::move(y));
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    ADD_FAILURE() << "no std::invalid_argument";
    return "";
}
}  // namespace

TEST(Table, InterpolatesLinearlyBetweenBreakpoints) {
    const Table1D t({0.0, 1.0, 3.0}, {10.0, 20.0, 0.0});
    EXPECT_DOUBLE_EQ(t(0.0), 10.0);
    EXPECT_DOUBLE_EQ(t(0.25), 12.5);
    EXPECT_DOUBLE_EQ(t(1.0), 20.0);
    EXPECT_DOUBLE_EQ(t(2.0), 10.0);
    EXPECT_DOUBLE_EQ(t(2.5), 5.0);
    EXPECT_DOUBLE_EQ(t(3.0), 0.0);
}

TEST(Table, ClampsOutsideRange) {
    const Table1D t({0.01, 0.05}, {200.0, 90.0});
    EXPECT_DOUBLE_EQ(t(-1.0), 200.0);
    EXPECT_DOUBLE_EQ(t(0.0), 200.0);
    EXPECT_DOUBLE_EQ(t(0.06), 90.0);
    EXPECT_DOUBLE_EQ(t(1e9), 90.0);
    EXPECT_DOUBLE_EQ(t(-kInf), 200.0);
    EXPECT_DOUBLE_EQ(t(kInf), 90.0);
    EXPECT_TRUE(std::isnan(t(kNaN)));
}

TEST(Table, AccessorsAndConstant) {
    const Table1D t({0.0, 2.0}, {1.0, 5.0});
    EXPECT_EQ(t.size(), 2u);
    EXPECT_FALSE(t.empty());
    EXPECT_EQ(t.x(), (std::vector<double>{0.0, 2.0}));
    EXPECT_EQ(t.y(), (std::vector<double>{1.0, 5.0}));

    const Table1D c = Table1D::constant(42.0);
    EXPECT_EQ(c.size(), 1u);
    EXPECT_DOUBLE_EQ(c(-100.0), 42.0);
    EXPECT_DOUBLE_EQ(c(0.0), 42.0);
    EXPECT_DOUBLE_EQ(c(100.0), 42.0);
    EXPECT_DOUBLE_EQ(c.slope(0.0), 0.0);
    EXPECT_EQ(c.nextBreakpointAfter(-1.0), 0.0);
    EXPECT_EQ(c.nextBreakpointAfter(0.0), kInf);
    EXPECT_THROW(Table1D::constant(kNaN), std::invalid_argument);
    EXPECT_THROW(Table1D::constant(kInf), std::invalid_argument);
}

TEST(Table, SlopeIsRightDerivative) {
    const Table1D t({0.0, 1.0, 3.0}, {10.0, 20.0, 0.0});
    EXPECT_DOUBLE_EQ(t.slope(-0.5), 0.0);  // clamped part
    EXPECT_DOUBLE_EQ(t.slope(0.0), 10.0);  // right-derivative at the first breakpoint
    EXPECT_DOUBLE_EQ(t.slope(0.5), 10.0);
    EXPECT_DOUBLE_EQ(t.slope(1.0), -10.0);  // at a kink: the segment to the right
    EXPECT_DOUBLE_EQ(t.slope(2.9), -10.0);
    EXPECT_DOUBLE_EQ(t.slope(3.0), 0.0);  // at/after the last breakpoint: held constant
    EXPECT_DOUBLE_EQ(t.slope(10.0), 0.0);
}

TEST(Table, MonotonicityFlags) {
    EXPECT_TRUE(Table1D({0, 1, 2}, {0, 1, 3}).isMonotonicIncreasing());
    EXPECT_FALSE(Table1D({0, 1, 2}, {0, 1, 1}).isMonotonicIncreasing());  // flat segment
    EXPECT_FALSE(Table1D({0, 1, 2}, {0, 2, 1}).isMonotonicIncreasing());
    EXPECT_FALSE(Table1D({0}, {1}).isMonotonicIncreasing());
    EXPECT_FALSE(Table1D().isMonotonicIncreasing());
    EXPECT_TRUE(Table1D({0, 1, 2}, {3, 1, 0}).isMonotonicDecreasing());
    EXPECT_FALSE(Table1D({0, 1, 2}, {0, 1, 3}).isMonotonicDecreasing());
}

TEST(Table, InverseOfIncreasingTable) {
    const Table1D t({0.0, 1.0, 3.0}, {0.0, 10.0, 20.0});
    EXPECT_DOUBLE_EQ(t.inverse(0.0), 0.0);
    EXPECT_DOUBLE_EQ(t.inverse(5.0), 0.5);
    EXPECT_DOUBLE_EQ(t.inverse(10.0), 1.0);
    EXPECT_DOUBLE_EQ(t.inverse(15.0), 2.0);
    EXPECT_DOUBLE_EQ(t.inverse(20.0), 3.0);
    EXPECT_DOUBLE_EQ(t.inverse(-5.0), 0.0);  // clamped to the range
    EXPECT_DOUBLE_EQ(t.inverse(50.0), 3.0);
    for (double x : {0.1, 0.7, 1.3, 2.2, 2.99}) EXPECT_NEAR(t.inverse(t(x)), x, 1e-12);
}

TEST(Table, InverseOfDecreasingTable) {
    const Table1D t({0.0, 2.0}, {8.0, 4.0});
    EXPECT_DOUBLE_EQ(t.inverse(6.0), 1.0);
    EXPECT_DOUBLE_EQ(t.inverse(8.0), 0.0);
    EXPECT_DOUBLE_EQ(t.inverse(4.0), 2.0);
    EXPECT_DOUBLE_EQ(t.inverse(100.0), 0.0);
    EXPECT_DOUBLE_EQ(t.inverse(-100.0), 2.0);
}

TEST(Table, InverseThrowsWhenNotStrictlyMonotonic) {
    EXPECT_THROW(Table1D({0, 1, 2}, {0, 1, 1}).inverse(0.5), std::domain_error);
    EXPECT_THROW(Table1D({0, 1, 2}, {0, 2, 1}).inverse(0.5), std::logic_error);
    EXPECT_THROW(Table1D::constant(1.0).inverse(1.0), std::logic_error);
    EXPECT_THROW(Table1D().inverse(1.0), std::logic_error);
    EXPECT_THROW(Table1D({0, 1}, {0, 1}).inverse(kNaN), std::logic_error);
}

TEST(Table, NextBreakpointAfter) {
    const Table1D t({0.0, 0.01, 0.05}, {200.0, 200.0, 90.0});
    EXPECT_DOUBLE_EQ(t.nextBreakpointAfter(-1.0), 0.0);
    EXPECT_DOUBLE_EQ(t.nextBreakpointAfter(0.0), 0.01);  // strictly after
    EXPECT_DOUBLE_EQ(t.nextBreakpointAfter(0.005), 0.01);
    EXPECT_DOUBLE_EQ(t.nextBreakpointAfter(0.01), 0.05);
    EXPECT_EQ(t.nextBreakpointAfter(0.05), kInf);
    EXPECT_EQ(t.nextBreakpointAfter(1.0), kInf);
    EXPECT_EQ(Table1D().nextBreakpointAfter(0.0), kInf);
}

TEST(Table, EmptyTableThrowsOnUse) {
    const Table1D t;
    EXPECT_TRUE(t.empty());
    EXPECT_EQ(t.size(), 0u);
    EXPECT_THROW(t(0.0), std::logic_error);
    EXPECT_THROW(t.slope(0.0), std::logic_error);
}

TEST(Table, ConstructorErrorsNameTheRule) {
    EXPECT_NE(ctorError({}, {}).find("empty"), std::string::npos);
    {
        const std::string m = ctorError({0, 1, 2}, {0, 1});
        EXPECT_NE(m.find("3"), std::string::npos) << m;
        EXPECT_NE(m.find("2"), std::string::npos) << m;
        EXPECT_NE(m.find("sizes"), std::string::npos) << m;
    }
    EXPECT_NE(ctorError({}, {1}).find("sizes"), std::string::npos);
    {
        const std::string m = ctorError({0, kNaN}, {0, 1});
        EXPECT_NE(m.find("x[1]"), std::string::npos) << m;
        EXPECT_NE(m.find("not finite"), std::string::npos) << m;
    }
    {
        const std::string m = ctorError({0, 1}, {kInf, 1});
        EXPECT_NE(m.find("y[0]"), std::string::npos) << m;
        EXPECT_NE(m.find("not finite"), std::string::npos) << m;
    }
    {
        const std::string m = ctorError({0, 1, 1}, {0, 1, 2});  // repeated x
        EXPECT_NE(m.find("strictly increasing"), std::string::npos) << m;
        EXPECT_NE(m.find("x[2]"), std::string::npos) << m;
    }
    {
        const std::string m = ctorError({0, 2, 1}, {0, 1, 2});  // decreasing x
        EXPECT_NE(m.find("x[2]"), std::string::npos) << m;
        EXPECT_NE(m.find("x[1]"), std::string::npos) << m;
    }
}

TEST(Table, Equality) {
    EXPECT_EQ(Table1D({0, 1}, {2, 3}), Table1D({0, 1}, {2, 3}));
    EXPECT_NE(Table1D({0, 1}, {2, 3}), Table1D({0, 1}, {2, 4}));
    EXPECT_EQ(Table1D(), Table1D());
}
