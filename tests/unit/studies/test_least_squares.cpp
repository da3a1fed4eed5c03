// The fitting layer: a linear model against the exact OLS estimates and
// standard errors, a nonlinear decay, bounds, an unidentifiable product, a
// robust loss against outliers, infeasible points, and parallel = serial.
#include "studies/LeastSquares.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace {

struct Data {
    std::vector<double> t, y;
};

Data line(double c0, double c1, double sigma, int n, unsigned seed, double outlierShare = 0) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0, sigma);
    std::uniform_real_distribution<double> u(0, 1);
    Data d;
    for (int i = 0; i < n; ++i) {
        const double t = double(i) / (n - 1);
        double y = c0 + c1 * t + noise(rng);
        if (u(rng) < outlierShare) y += 40 * sigma;
        d.t.push_back(t);
        d.y.push_back(y);
    }
    return d;
}

/** Residuals of y = x0 + x1·t, normalised by σ. */
amt::ResidualFunction lineResiduals(const Data& d, double sigma) {
    return [d, sigma](const std::vector<double>& x) {
        Eigen::VectorXd r(Eigen::Index(d.t.size()));
        for (std::size_t i = 0; i < d.t.size(); ++i) r[Eigen::Index(i)] = (x[0] + x[1] * d.t[i] - d.y[i]) / sigma;
        return r;
    };
}

}  // namespace

TEST(LeastSquares, LinearModelMatchesOrdinaryLeastSquaresAndItsStandardErrors) {
    const double sigma = 0.1;
    const Data d = line(1.0, 2.0, sigma, 200, 7);
    const amt::FitResult r =
        amt::fitLeastSquares({{"c0", 0.0, -10, 10}, {"c1", 0.0, -10, 10}}, lineResiduals(d, sigma));
    // Exact OLS.
    Eigen::MatrixXd A(200, 2);
    Eigen::VectorXd y(200);
    for (int i = 0; i < 200; ++i) A(i, 0) = 1, A(i, 1) = d.t[std::size_t(i)], y[i] = d.y[std::size_t(i)];
    const Eigen::VectorXd beta = (A.transpose() * A).ldlt().solve(A.transpose() * y);
    const Eigen::VectorXd res = A * beta - y;
    const double s2 = res.squaredNorm() / (200 - 2);
    const Eigen::MatrixXd cov = s2 * (A.transpose() * A).inverse();
    EXPECT_TRUE(r.converged) << r.status;
    EXPECT_NEAR(r.value[0], beta[0], 1e-6);
    EXPECT_NEAR(r.value[1], beta[1], 1e-6);
    EXPECT_NEAR(r.stdError[0], std::sqrt(cov(0, 0)), 0.01 * std::sqrt(cov(0, 0)));
    EXPECT_NEAR(r.stdError[1], std::sqrt(cov(1, 1)), 0.01 * std::sqrt(cov(1, 1)));
    EXPECT_NEAR(r.correlation(0, 1), cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1)), 1e-3);
    EXPECT_NEAR(r.rms, std::sqrt(res.squaredNorm() / 200) / sigma, 1e-6);
    EXPECT_GT(r.rmsInitial, 10 * r.rms);
    EXPECT_TRUE(r.warnings.empty());
}

TEST(LeastSquares, NonlinearDecayRecoversItsParameters) {
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 0.01);
    std::vector<double> t, y;
    for (int i = 0; i < 100; ++i) t.push_back(0.05 * i), y.push_back(2.0 * std::exp(-1.3 * t.back()) + noise(rng));
    const amt::ResidualFunction f = [&](const std::vector<double>& x) {
        Eigen::VectorXd r(100);
        for (int i = 0; i < 100; ++i) r[i] = (x[0] * std::exp(-x[1] * t[std::size_t(i)]) - y[std::size_t(i)]) / 0.01;
        return r;
    };
    const amt::FitResult r = amt::fitLeastSquares({{"a", 1.0, 0.1, 10}, {"b", 0.5, 0.01, 5}}, f);
    EXPECT_TRUE(r.converged) << r.status;
    EXPECT_NEAR(r.value[0], 2.0, 4 * r.stdError[0]);
    EXPECT_NEAR(r.value[1], 1.3, 4 * r.stdError[1]);
    EXPECT_LT(r.stdError[1], 0.02);
    EXPECT_NEAR(r.rms, 1.0, 0.2) << "normalised residuals of a right model are ~ unit";
}

TEST(LeastSquares, BoundsHoldAndAreReported) {
    const Data d = line(1.0, 2.0, 0.1, 50, 11);
    const amt::FitResult r = amt::fitLeastSquares({{"c0", 0.5, 0.0, 0.8}, {"c1", 1.0, -10, 10}}, lineResiduals(d, 0.1));
    EXPECT_LE(r.value[0], 0.8);
    EXPECT_GT(r.value[0], 0.79);
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings[0].find("c0"), std::string::npos);
    EXPECT_NE(r.warnings[0].find("at a bound"), std::string::npos);
    EXPECT_THROW(amt::fitLeastSquares({{"c0", 2.0, 0.0, 1.0}}, lineResiduals(d, 0.1)), std::invalid_argument);
}

TEST(LeastSquares, AProductOfTwoParametersIsFlaggedNotIdentifiable) {
    const Data d = line(0.0, 3.0, 0.05, 60, 5);
    const amt::ResidualFunction f = [&](const std::vector<double>& x) {
        Eigen::VectorXd r(60);
        for (int i = 0; i < 60; ++i) r[i] = (x[0] * x[1] * d.t[std::size_t(i)] - d.y[std::size_t(i)]) / 0.05;
        return r;
    };
    const amt::FitResult r = amt::fitLeastSquares({{"a", 1.0, 0.1, 10}, {"b", 1.0, 0.1, 10}}, f);
    EXPECT_NEAR(r.value[0] * r.value[1], 3.0, 0.05) << "the product is identifiable";
    EXPECT_FALSE(r.identifiable[0]);
    EXPECT_FALSE(r.identifiable[1]);
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings[0].find("not separately identifiable"), std::string::npos) << r.warnings[0];
}

TEST(LeastSquares, HuberLossResistsOutliers) {
    const Data d = line(1.0, 2.0, 0.1, 200, 17, 0.08);
    amt::FitOptions huber;
    huber.loss = amt::FitOptions::Loss::Huber;
    huber.lossScale = 2;
    huber.maxEvaluations = 200;
    const auto start = std::vector<amt::FitParameter>{{"c0", 0.0, -10, 10}, {"c1", 0.0, -10, 10}};
    const amt::FitResult plain = amt::fitLeastSquares(start, lineResiduals(d, 0.1));
    const amt::FitResult robust = amt::fitLeastSquares(start, lineResiduals(d, 0.1), huber);
    EXPECT_GT(std::abs(plain.value[0] - 1.0), 0.2) << "8 % outliers of 40 sigma bias plain least squares";
    EXPECT_LT(std::abs(robust.value[0] - 1.0), 0.1);
    EXPECT_LT(std::abs(robust.value[1] - 2.0), 0.1);
}

TEST(LeastSquares, InfeasiblePointsAreAvoidedAndParallelEqualsSerial) {
    const Data d = line(1.0, 2.0, 0.1, 80, 23);
    const amt::ResidualFunction base = lineResiduals(d, 0.1);
    const amt::ResidualFunction f = [&](const std::vector<double>& x) {
        if (x[1] > 2.5) throw std::runtime_error("the model cannot run here");
        return base(x);
    };
    amt::FitOptions serial, parallel;
    serial.threads = 1;
    parallel.threads = 2;
    const auto start = std::vector<amt::FitParameter>{{"c0", 0.0, -10, 10}, {"c1", 0.0, -10, 10}};
    const amt::FitResult a = amt::fitLeastSquares(start, f, serial);
    const amt::FitResult b = amt::fitLeastSquares(start, f, parallel);
    EXPECT_NEAR(a.value[1], 2.0, 0.1);
    EXPECT_EQ(a.value, b.value);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_LE(a.evaluations, serial.maxEvaluations + 3);
}

TEST(LeastSquares, DampedBoundedStepHoldsTheActiveBoundAndSolvesTheRest) {
    // Quadratic cost gᵀδ + ½δᵀHδ, its minimum at x* = x − H⁻¹g.
    Eigen::MatrixXd H(3, 3);
    H << 4, 1, 0, 1, 3, 1, 0, 1, 2;
    const Eigen::VectorXd x = Eigen::Vector3d(0.0, 0.0, 0.0);
    const Eigen::VectorXd g = Eigen::Vector3d(-1.0, 2.0, -0.5);
    const Eigen::VectorXd wide = Eigen::VectorXd::Constant(3, 10);
    // Undamped, inside the box: the Newton point.
    const Eigen::VectorXd newton = x - H.ldlt().solve(g);
    EXPECT_LT((amt::dampedBoundedStep(H, g, 0, x, -wide, wide) - newton).norm(), 1e-12);
    // Heavy damping: the step tends to −g/(λ·diag H), a scaled gradient step.
    const double lam = 1e6;
    const Eigen::VectorXd s = amt::dampedBoundedStep(H, g, lam, x, -wide, wide) - x;
    for (Eigen::Index k = 0; k < 3; ++k) EXPECT_NEAR(s[k] * lam * H(k, k) / -g[k], 1.0, 1e-4);
    // Parameter 1 at its lower bound with the gradient pushing it down (g > 0):
    // held, and the other two solve their own 2 × 2 system.
    Eigen::VectorXd lo = -wide;
    lo[1] = 0;
    const Eigen::VectorXd held = amt::dampedBoundedStep(H, g, 0, x, lo, wide);
    EXPECT_EQ(held[1], 0.0);
    Eigen::Matrix2d Hr;
    Hr << 4, 0, 0, 2;
    const Eigen::Vector2d r = -Hr.inverse() * Eigen::Vector2d(g[0], g[2]);
    EXPECT_NEAR(held[0], r[0], 1e-12);
    EXPECT_NEAR(held[2], r[1], 1e-12);
    // The same bound with the gradient pointing inwards frees it again.
    Eigen::VectorXd gIn = g;
    gIn[1] = -2;
    EXPECT_GT(amt::dampedBoundedStep(H, gIn, 0, x, lo, wide)[1], 0.0);
    // A free step that overshoots a bound is clamped to it.
    Eigen::VectorXd tight = wide;
    tight[0] = 0.1;
    EXPECT_EQ(amt::dampedBoundedStep(H, g, 0, x, -wide, tight)[0], 0.1);
}
