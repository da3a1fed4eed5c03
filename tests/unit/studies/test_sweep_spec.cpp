// SweepSpec (studies/SweepSpec.h): full-factorial expansion (order, range ends,
// log ranges, name-valued keys), Monte Carlo samples against their
// distributions (mean, variance, Kolmogorov–Smirnov distance), per-case
// determinism, and bad grid files (one line naming file:line and key).
#include "core/Text.h"
#include "model/Parameters.h"
#include "studies/SweepSpec.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

using namespace amt;

namespace {

SweepSpec load(const std::string& text) { return SweepSpec::loadString(text, "grid.yaml"); }

std::vector<double> numbers(const std::vector<std::string>& v) {
    std::vector<double> x;
    for (const std::string& s : v) x.push_back(std::stod(s));
    return x;
}

/** sup |F_n − F| of the samples against a continuous CDF. */
double ksDistance(std::vector<double> x, const std::function<double(double)>& cdf) {
    std::sort(x.begin(), x.end());
    const double n = double(x.size());
    double d = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double F = cdf(x[i]);
        d = std::max({d, std::abs(F - double(i) / n), std::abs(double(i + 1) / n - F)});
    }
    return d;
}

double normalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace

TEST(SweepSpec, GridIsFullFactorialWithTheFirstKeySlowest) {
    const SweepSpec s = load(R"(grid:
  drivetrain.kcg: [2800, 3200]
  clutch.mu_c: {from: 0.27, to: 0.33, steps: 3}
)");
    ASSERT_EQ(s.kind, SweepSpec::Kind::Grid);
    ASSERT_EQ(s.numCases(), 6u);
    EXPECT_EQ(s.keys(), (std::vector<std::string>{"drivetrain.kcg", "clutch.mu_c"}));
    const double mu[3] = {0.27, 0.30, 0.33};
    for (std::size_t id = 0; id < 6; ++id) {
        const std::vector<double> v = numbers(s.caseValues(id));
        EXPECT_EQ(v[0], id < 3 ? 2800 : 3200) << id;
        EXPECT_NEAR(v[1], mu[id % 3], 1e-15) << id;
    }
    EXPECT_EQ(s.caseValues(2)[1], "0.33");  // the range's ends are exact
    EXPECT_EQ(s.caseValues(0)[1], "0.27");
    EXPECT_THROW(s.caseValues(6), std::out_of_range);
}

TEST(SweepSpec, LogRangesAndNameValuedKeys) {
    const SweepSpec s = load(R"(grid:
  actuator.stop_stiffness: {from: 1.0e6, to: 1.0e9, steps: 4, scale: log}
  solver.integrator: [cpodes, rkmerson]
)");
    ASSERT_EQ(s.numCases(), 8u);
    EXPECT_TRUE(s.axes[0].logScale);
    EXPECT_FALSE(s.axes[1].numeric);
    for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(std::stod(s.caseValues(std::size_t(2 * k))[0]), std::pow(10.0, 6 + k),
                    1e-6 * std::pow(10.0, 6 + k));
    EXPECT_EQ(s.caseValues(0)[1], "cpodes");
    EXPECT_EQ(s.caseValues(1)[1], "rkmerson");
}

TEST(SweepSpec, MonteCarloSamplesFollowTheirDistributions) {
    const std::size_t n = 20000;
    const SweepSpec s = load(R"(monte_carlo:
  count: 20000
  seed: 11
  parameters:
    clutch.mu_c: {dist: normal, mean: 0.30, sd: 0.015}
    actuator.restitution: {dist: uniform, min: 0.1, max: 0.3}
    actuator.bvp: {dist: lognormal, mu: 8.41183, sigma: 0.1}
)");
    ASSERT_EQ(s.numCases(), n);
    std::vector<std::vector<double>> x(3);
    for (std::size_t id = 0; id < n; ++id) {
        const std::vector<double> v = numbers(s.caseValues(id));
        for (int k = 0; k < 3; ++k) x[std::size_t(k)].push_back(v[std::size_t(k)]);
    }
    // Mean and variance within 5 standard errors of the exact moments.
    for (int k = 0; k < 3; ++k) {
        const SweepDistribution& d = *s.axes[std::size_t(k)].dist;
        double m = 0, v = 0;
        for (double xi : x[std::size_t(k)]) m += xi;
        m /= double(n);
        for (double xi : x[std::size_t(k)]) v += (xi - m) * (xi - m);
        v /= double(n - 1);
        EXPECT_NEAR(m, d.mean(), 5 * std::sqrt(d.variance() / double(n))) << d.kindName();
        // Var(s²) ≈ (μ4 − σ⁴)/n; μ4 ≤ 10σ⁴ covers these three (lognormal σ = 0.1: 3.1σ⁴).
        EXPECT_NEAR(v, d.variance(), 5 * std::sqrt(9.0 / double(n)) * d.variance()) << d.kindName();
    }
    // Kolmogorov–Smirnov distance below the 0.1 % critical value 1.95/√n.
    const double crit = 1.95 / std::sqrt(double(n));
    EXPECT_LT(ksDistance(x[0], [](double v) { return normalCdf((v - 0.30) / 0.015); }), crit);
    EXPECT_LT(ksDistance(x[1], [](double v) { return (v - 0.1) / 0.2; }), crit);
    EXPECT_LT(ksDistance(x[2], [](double v) { return normalCdf((std::log(v) - 8.41183) / 0.1); }), crit);
    EXPECT_GE(*std::min_element(x[1].begin(), x[1].end()), 0.1);
    EXPECT_LT(*std::max_element(x[1].begin(), x[1].end()), 0.3);
}

TEST(SweepSpec, MonteCarloCaseDependsOnlyOnSeedAndId) {
    const std::string text =
        "monte_carlo:\n  count: 50\n  seed: 5\n  parameters:\n"
        "    clutch.mu_c: {dist: normal, mean: 0.3, sd: 0.01}\n";
    const SweepSpec a = load(text), b = load(text);
    EXPECT_EQ(a.caseValues(17), b.caseValues(17));  // another object, another order of calls
    EXPECT_NE(a.caseValues(17), a.caseValues(18));
    std::string other = text;
    other.replace(other.find("seed: 5"), 7, "seed: 6");
    EXPECT_NE(load(other).caseValues(17), a.caseValues(17));
    // A sample reads back exactly from its text (the value --set applies).
    const std::string v = a.caseValues(3)[0];
    EXPECT_EQ(detail::fmtNum(std::stod(v)), v);
    EXPECT_NE(a.canonical(), load(other).canonical());
    EXPECT_EQ(a.canonical(), b.canonical());
}

TEST(SweepSpec, BadGridFilesNameFileLineAndKey) {
    struct Bad {
        const char* text;
        const char* message;  // expected in what()
    };
    const Bad bad[] = {
        {"grid:\n  drivetrain.kcgg: [1, 2]\n",
         "grid.yaml:2: drivetrain.kcgg: unknown parameter (did you mean 'drivetrain.kcg'?)"},
        {"grid:\n  drivetrain.Je: [0.1,\n    -1]\n", "grid.yaml:3: drivetrain.Je: must be > 0"},
        {"grid:\n  drivetrain.kcg: [1, abc]\n", "grid.yaml:2: drivetrain.kcg: expected a number"},
        {"grid:\n  drivetrain.kcg: {from: 1, to: 2, steps: 2.5}\n",
         "grid.yaml:2: drivetrain.kcg.steps: must be a whole number"},
        {"grid:\n  drivetrain.kcg: {from: 1, steps: 3}\n", "grid.yaml:2: drivetrain.kcg: missing field 'to'"},
        {"grid:\n  drivetrain.kcg: {from: 1, to: 2, step: 3}\n", "unknown field 'step' (did you mean 'steps'?)"},
        {"grid:\n  drivetrain.kcg: {from: 0, to: 2, steps: 3, scale: log}\n", "a log scale needs from > 0"},
        {"grid:\n  drivetrain.kcg: []\n", "grid.yaml:2: drivetrain.kcg: empty list of values"},
        {"grid:\n  clutch.TcM_table: [1, 2]\n", "grid.yaml:2: clutch.TcM_table: is a table or list"},
        {"grid:\n  drivetrain.kcg: [1]\n  drivetrain.kcg: [2]\n", "grid.yaml:3: drivetrain.kcg: parameter given twice"},
        {"grdi:\n  drivetrain.kcg: [1]\n", "grid.yaml:1: grdi: unknown sweep kind (did you mean 'grid'?)"},
        {"grid: {drivetrain.kcg: [1]}\nmonte_carlo: {count: 1}\n", "expected exactly one of grid"},
        {"grid:\n  drivetrain.kcg: [1, 2\n", "grid.yaml:"},  // YAML syntax error with a line
        {"monte_carlo:\n  count: 0\n  seed: 1\n  parameters: {clutch.mu_c: {dist: uniform, min: 0, max: 1}}\n",
         "grid.yaml:2: monte_carlo.count: must be a whole number in [1,"},
        {"monte_carlo:\n  count: 3\n  parameters: {clutch.mu_c: {dist: uniform, min: 0, max: 1}}\n",
         "monte_carlo: missing field 'seed'"},
        {"monte_carlo:\n  count: 3\n  seed: 1\n  parameters:\n    clutch.mu_c: {dist: uniform, min: 1, max: 1}\n",
         "grid.yaml:5: clutch.mu_c: a uniform distribution needs max > min"},
        {"monte_carlo:\n  count: 3\n  seed: 1\n  parameters:\n    clutch.mu_c: {dist: normal, mean: 0.3, sd: 0}\n",
         "grid.yaml:5: clutch.mu_c: sd must be > 0"},
        {"monte_carlo:\n  count: 3\n  seed: 1\n  parameters:\n    clutch.mu_c: {dist: gauss, mean: 0.3, sd: 1}\n",
         "grid.yaml:5: clutch.mu_c: dist must be normal, uniform or lognormal, got 'gauss'"},
        {"monte_carlo:\n  count: 3\n  seed: 1\n  parameters:\n    clutch.mu_c: {dist: normal, mean: 0.3, max: 1}\n",
         "field 'max' does not belong to a normal distribution (it takes mean, sd)"},
        {"monte_carlo:\n  count: 3\n  seed: 1\n  parameters:\n    solver.integrator: {dist: normal, mean: 1, sd: 1}\n",
         "grid.yaml:5: solver.integrator: is a name, not a number"},
    };
    for (const Bad& b : bad) {
        try {
            load(b.text);
            ADD_FAILURE() << "accepted:\n" << b.text;
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(b.message), std::string::npos) << "got: " << what << "\nfor:\n" << b.text;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
            EXPECT_EQ(what.rfind("grid.yaml", 0), 0u) << what;
        }
    }
    EXPECT_THROW(SweepSpec::loadFile("/nonexistent/grid.yaml"), InputError);
}

TEST(SweepSpec, ExampleGridFilesLoad) {
    int n = 0;
    for (const auto& f : std::filesystem::directory_iterator(std::string(AMT_SOURCE_DIR) + "/examples/sweeps")) {
        const SweepSpec s = SweepSpec::loadFile(f.path().string());
        EXPECT_GT(s.numCases(), 1u) << f.path();
        ++n;
    }
    EXPECT_GE(n, 3);
}
