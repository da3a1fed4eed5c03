// The diagnosis's evidence beside the global gap (issue 38): shift events located
// between samples with their noise σ, the strongest cells against a Satterthwaite null
// with a correction for how many cells there are, and the verdict's tests on them.
#include "diagnosis/Stages_internal.h"
#include "model/Effects.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace amt;
using namespace amt::diagnosis_internal;

namespace {

MeasuredData shiftRecord(double dt) {
    // x_p from the gear 1 side at 0.1 m/s, held at the gear 2 synchro
    // position from 0.1283 s to 0.2 s, then on; the slip 20 − 200 t.
    std::vector<double> t, x, we, wg;
    for (double s = 0; s <= 0.3 + 1e-12; s += dt) {
        t.push_back(s);
        x.push_back(s < 0.2 ? std::min(-8.03e-3 + 0.1 * s, 4.8e-3) : 4.8e-3 + 0.1 * (s - 0.2));
        we.push_back(300 + std::max(0.0, 20 - 200 * s));
        wg.push_back(300);
    }
    std::vector<MeasuredChannel> ch(3);
    ch[0].name = "x_p";
    ch[0].values = x;
    ch[1].name = "omega_e";
    ch[1].values = we;
    ch[2].name = "omega_g1";
    ch[2].values = wg;
    return MeasuredData("test", t, ch);
}

}  // namespace

TEST(Evidence, ShiftEventsAreLocatedBetweenSamplesWithTheirNoiseSigma) {
    const ActuatorParams a = Parameters{}.actuator;
    const MeasuredData d = shiftRecord(1e-3);
    const auto ev = eventTimesOfRecord(d, a, [](const std::string& c) { return c == "x_p" ? 1e-5 : 0.3; });
    // The crossings of the piecewise-linear signals, not the next sample.
    ASSERT_EQ(ev.size(), 4u);
    EXPECT_NEAR(ev.at("gear_out").t, (a.xD1 + 8.03e-3) / 0.1, 1e-12);
    EXPECT_NEAR(ev.at("synchro_start").t, (a.xS2 - 3e-4 + 8.03e-3) / 0.1, 1e-12);
    EXPECT_NEAR(ev.at("synchro_end").t, 0.2 + 3e-4 / 0.1, 1e-12);
    EXPECT_NEAR(ev.at("clutch_lock").t, (20 - 1.5) / 200, 1e-12);
    // σ_t = σ / |slope|: the ramps are exact lines.
    EXPECT_NEAR(ev.at("gear_out").sigma, 1e-5 / 0.1, 1e-12);
    EXPECT_NEAR(ev.at("synchro_end").sigma, 1e-5 / 0.1, 1e-12);
    EXPECT_NEAR(ev.at("clutch_lock").sigma, std::hypot(0.3, 0.3) / 200, 1e-12);
    // The times alone (noise-free records) agree, at a coarser sampling too.
    const auto t5 = eventsOfRecord(shiftRecord(5e-3), a);
    EXPECT_NEAR(t5.at("gear_out"), ev.at("gear_out").t, 1e-12);
    EXPECT_NEAR(t5.at("clutch_lock"), ev.at("clutch_lock").t, 1e-12);
}

TEST(Evidence, SatterthwaiteMatchesTheMeanAndVarianceOfTheCellsSumOfSquares) {
    // White noise alone: χ²_n.
    const Satterthwaite white = satterthwaite(Eigen::MatrixXd(40, 0), Eigen::VectorXd::Ones(40));
    EXPECT_NEAR(white.nu, 40, 1e-12);
    EXPECT_NEAR(white.kappa, 1, 1e-12);
    // The draws as one mode, however many rows: one squared Gaussian.
    Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(40, 0.1, 1.0);
    Eigen::MatrixXd one(40, 3);
    for (int s = 0; s < 3; ++s) one.col(s) = (s + 1.0) * u;
    const Satterthwaite mode = satterthwaite(one, Eigen::VectorXd::Zero(40));
    EXPECT_NEAR(mode.nu, 1, 1e-12);
    EXPECT_NEAR(mode.kappa, (1 + 4 + 9) / 3.0 * u.squaredNorm(), 1e-9);
    // Two modes of different size plus noise, against a Monte Carlo of
    // z = D ξ / √S + √η ε: Q = |z|² has mean κν and variance 2κ²ν.
    const int n = 30, S = 4;
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, S);
    for (int i = 0; i < n; ++i) {
        D(i, 0) = 2.0 * std::sin(0.2 * i);
        D(i, 1) = 0.7 * std::cos(0.5 * i);
        D(i, 2) = 1.1 * std::sin(0.05 * i);
    }
    Eigen::VectorXd eta = Eigen::VectorXd::Constant(n, 0.3);
    const Satterthwaite st = satterthwaite(D, eta);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g;
    const int trials = 40000;
    double m1 = 0, m2 = 0;
    for (int k = 0; k < trials; ++k) {
        Eigen::VectorXd xi(S), e(n);
        for (int s = 0; s < S; ++s) xi[s] = g(rng);
        for (int i = 0; i < n; ++i) e[i] = g(rng);
        const Eigen::VectorXd z = D * xi / std::sqrt(double(S)) + eta.cwiseSqrt().cwiseProduct(e);
        const double q = z.squaredNorm();
        m1 += q / trials;
        m2 += q * q / trials;
    }
    EXPECT_NEAR(m1 / (st.kappa * st.nu), 1, 0.02);
    EXPECT_NEAR((m2 - m1 * m1) / (2 * st.kappa * st.kappa * st.nu), 1, 0.05);
    EXPECT_GT(st.nu, 1);
    EXPECT_LT(st.nu, n);
    // The draws' part of tr C is estimated from S = 4 draws: finite dof.
    EXPECT_TRUE(std::isfinite(st.meanDof));
    EXPECT_TRUE(std::isinf(white.meanDof));
}

TEST(Evidence, ANullEstimatedFromFewDrawsHasHeavierTails) {
    // A t of 2.228 with 10 dof has the two-sided tail of a normal 1.960 (tables).
    EXPECT_NEAR(normalEquivalent(2.228, 10), 1.960, 2e-3);
    EXPECT_NEAR(normalEquivalent(-2.228, 10), -1.960, 2e-3);
    EXPECT_EQ(normalEquivalent(2.228, INFINITY), 2.228);
    EXPECT_NEAR(normalEquivalent(2.5, 1e9), 2.5, 1e-6);
    // χ²_1 at 3.841: p = 0.05 (tables); its scale known from 5 draws only: larger p.
    Satterthwaite s{1, 1};
    EXPECT_NEAR(nullSurvival(3.841, s), 0.05, 1e-4);
    s.meanDof = 1e12;
    EXPECT_NEAR(nullSurvival(3.841, s), 0.05, 1e-4);
    s.meanDof = 5;
    EXPECT_GT(nullSurvival(3.841, s), 0.09);  // F(1, 5) at 3.841: 0.107
    EXPECT_LT(nullSurvival(3.841, s), 0.12);
}

namespace {

std::vector<NullCell> whiteCells(int cells, int rows) {
    std::vector<NullCell> out(static_cast<std::size_t>(cells));
    for (int c = 0; c < cells; ++c) {
        out[std::size_t(c)].signal = "cell" + std::to_string(c);
        out[std::size_t(c)].null = {double(rows), 1};
        for (int r = 0; r < rows; ++r) out[std::size_t(c)].rows.push_back(Eigen::Index(c * rows + r));
    }
    return out;
}

Eigen::VectorXd noise(int n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g;
    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i) z[i] = g(rng);
    return z;
}

}  // namespace

TEST(Evidence, OneStrongCellIsNotDilutedAndTheCellCountIsPaidFor) {
    const int rows = 50;
    Eigen::VectorXd z = noise(10 * rows, 3);
    z.segment(3 * rows, rows) *= 2.0;  // one cell at twice the floor
    const SetEvidence e = setEvidence(whiteCells(10, rows), z, {}, 1e-3, 2.0);
    EXPECT_LT(e.gap, 1.4);  // the global RMS dilutes it below noneGap
    EXPECT_FALSE(e.globalSignificant);
    ASSERT_TRUE(e.localSignificant);
    ASSERT_FALSE(e.strongCells.empty());
    EXPECT_EQ(e.strongCells.front(), 3);
    // The same cell among a hundred times more null cells: Bonferroni pays for them.
    Eigen::VectorXd many = noise(1000 * rows, 5);
    many.head(10 * rows) = z;
    const SetEvidence m = setEvidence(whiteCells(1000, rows), many, {}, 1e-3, 2.0);
    EXPECT_NEAR(m.cellP[3], std::min(1.0, 100 * e.cellP[3]), 1e-12 + 1e-9 * e.cellP[3]);
    // The false-alarm rate on null cells stays at most the level asked for.
    int alarms = 0;
    const int trials = 400;
    for (int k = 0; k < trials; ++k)
        if (setEvidence(whiteCells(20, rows), noise(20 * rows, 100 + std::uint64_t(k)), {}, 0.05, 2.0).localSignificant)
            ++alarms;
    EXPECT_LE(double(alarms) / trials, 0.05 + 3 * std::sqrt(0.05 * 0.95 / trials));
}

TEST(Evidence, EventOffsetsInTheirSigmaAreAChiSquareTest) {
    Eigen::VectorXd off(8);
    off << 1.6, 3.3, 2.9, 2.6, 1.0, -0.5, 1.2, 0.8;  // the dead-time shifts
    const SetEvidence e = setEvidence({}, Eigen::VectorXd::Ones(10), {off}, 1e-3, 2.0);
    EXPECT_NEAR(e.eventGap, std::sqrt(off.squaredNorm() / 8), 1e-12);
    EXPECT_TRUE(e.eventsSignificant);
    EXPECT_FALSE(e.globalSignificant);
    const SetEvidence r = setEvidence({}, Eigen::VectorXd::Ones(10), {noise(8, 9)}, 1e-3, 2.0);
    EXPECT_FALSE(r.eventsSignificant);
    EXPECT_GT(r.eventP, 1e-3);
}

TEST(Evidence, LocalExcessShrinkIsOfTheStrongCellsExcessOverTheirNullMean) {
    const std::vector<NullCell> cells = whiteCells(4, 50);
    Eigen::VectorXd before = Eigen::VectorXd::Ones(200);
    before.segment(50, 50) *= 2;  // Q = 200 against a mean of 50
    const SetEvidence b = setEvidence(cells, before, {}, 1e-3, 2.0);
    ASSERT_EQ(b.strongCells, std::vector<int>{1});
    Eigen::VectorXd after = Eigen::VectorXd::Ones(200);
    after.segment(50, 50) *= std::sqrt(87.5 / 50);  // Q = 87.5: an excess of 37.5 of 150 left
    EXPECT_NEAR(localExcessShrink(cells, b, setEvidence(cells, after, {}, 1e-3, 2.0)), 0.5, 1e-12);
    EXPECT_NEAR(localExcessShrink(cells, b, setEvidence(cells, Eigen::VectorXd::Ones(200), {}, 1e-3, 2.0)), 1, 1e-12);
}

TEST(Evidence, EventsOrCellsCarryTheHeldOutTestWhereTheGlobalGapIsWithinNoneGap) {
    DiagnosisOptions o;
    NamingEvidence e;  // the dead-time unit: global gaps 1.23 / 1.29
    e.trainingGapBefore = 1.23;
    e.trainingGapAfter = 1.05;
    e.holdoutGapBefore = 1.29;
    e.holdoutGapAfter = 1.10;
    e.bicPass = e.beyondTolerance = true;
    // Before: the global gaps alone, and it fails.
    EXPECT_FALSE(passesVerdictTests(e, o));
    e.trainingGlobalSignificant = false;
    e.holdoutAltSignificant = true;
    e.trainingAltShrink = 0.7;
    e.holdoutAltShrink = 0.8;
    EXPECT_TRUE(passesVerdictTests(e, o));
    NamingEvidence f = e;
    f.holdoutAltShrink = 0.3;  // the events stay off
    EXPECT_FALSE(passesVerdictTests(f, o));
    f = e;
    f.holdoutGapAfter = e.holdoutGapBefore + 2 * kNoHarmGap;  // the amplitudes get worse
    EXPECT_FALSE(passesVerdictTests(f, o));
    f = e;
    f.trainingAltShrink = NAN;              // no training events or cells beyond α: the global training test decides
    EXPECT_TRUE(passesVerdictTests(f, o));  // 1.23 → 1.05 removes 55 % of the training excess
    f.trainingGapAfter = 1.15;              // 21 %: the fit does not explain its own files
    EXPECT_FALSE(passesVerdictTests(f, o));
    f = e;
    f.bicPass = false;
    EXPECT_FALSE(passesVerdictTests(f, o));
    // A held-out gap beyond noneGap keeps the global tests, whatever the events say.
    f = e;
    f.holdoutGapBefore = 3;
    f.holdoutGapAfter = 2.9;
    EXPECT_FALSE(passesVerdictTests(f, o));
}

TEST(Evidence, ARangeWithBothSignsIsScreenedOnBoth) {
    DiagnosisOptions o;
    const Candidate mu = candidateOf(findEffect("clutch_mu_slip", "test"));
    EXPECT_EQ(screenMagnitudes(mu, o), (std::vector<double>{1, 4, -1, -4}));
    const Candidate dt = candidateOf(findEffect("valve_deadtime", "test"));
    EXPECT_EQ(screenMagnitudes(dt, o), (std::vector<double>{1, 4}));
}
