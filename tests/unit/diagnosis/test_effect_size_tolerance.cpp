// The diagnosis's fitted effect size with the unit's tolerance (issue 36,
// toleranceStdError): a tolerance draw that moves the residuals along the
// fit's own Jacobian shifts the fitted size by that much; a draw the effect
// cannot imitate (orthogonal to it) does not.
#include "diagnosis/Diagnosis_internal.h"

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <cmath>

TEST(EffectSizeTolerance, SpreadOverTheDrawsOfWhatTheFitAbsorbs) {
    const Eigen::Index m = 200;
    Eigen::MatrixXd J(m, 2);   // two fitted sizes: a ramp and a step signature
    Eigen::VectorXd other(m);  // a deviation neither can imitate: orthogonal to both columns
    for (Eigen::Index i = 0; i < m; ++i) {
        const double t = double(i) / double(m - 1);
        J(i, 0) = 3 * t;
        J(i, 1) = i < m / 2 ? 0.0 : 2.0;
        other[i] = std::cos(40 * M_PI * t);
    }
    other -= J * J.colPivHouseholderQr().solve(other);
    const std::vector<std::pair<double, double>> a{{0.5, -1}, {-1.5, 0.25}, {2, 0.5}};  // each draw's shift
    std::vector<Eigen::VectorXd> draws;
    double s0 = 0, s1 = 0;
    for (const auto& [x, y] : a) {
        draws.push_back(J.col(0) * x + J.col(1) * y + 5 * other);
        s0 += x * x / 3;
        s1 += y * y / 3;
    }
    draws.push_back(Eigen::VectorXd::Ones(3));  // a failed replay's wrong size: skipped
    const std::vector<double> se = amt::toleranceStdError(J, draws);
    ASSERT_EQ(se.size(), 2u);
    EXPECT_NEAR(se[0], std::sqrt(s0), 1e-9);
    EXPECT_NEAR(se[1], std::sqrt(s1), 1e-9);
    EXPECT_NEAR(amt::toleranceStdError(J, {other})[0], 0, 1e-9);
    EXPECT_TRUE(amt::toleranceStdError(J, {Eigen::VectorXd::Ones(3)}).empty());
}
