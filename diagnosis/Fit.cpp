// Fit: the best screened candidates fitted by least squares on the training files
// (studies/LeastSquares: Huber, bounded by the catalogue ranges, primary parameters
// only), judged on the held-out files and against the tolerance draws.
#include "diagnosis/Stages_internal.h"

#include "core/ParallelFor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace amt {

namespace diagnosis_internal {

double fitStartValue(const EffectParam& ep, double alpha, double largest) {
    const double span = ep.typical - ep.off;
    const double lowest = twoSided(ep) ? -(largest + 1) : -2.0;  // a two-sided range was screened on both signs
    const double x0 = std::clamp(ep.off + std::clamp(alpha, lowest, largest + 1) * span, ep.min, ep.max);
    const double pad = 0.02 * (ep.max - ep.min);
    return std::clamp(x0, ep.min + pad, ep.max - pad);
}

bool bicPasses(double chi2Nominal, double chi2, std::size_t k, double n) {
    const double s2 = std::max(1.0, chi2Nominal / n);
    return (chi2Nominal - chi2) / s2 > double(k) * std::log(n);
}

// BIC over the amplitude rows and the events' offsets (each an N(0, 1) row on a right model).
bool bicPassesWithEvents(const Nominal& nom, double chi2, const std::vector<Eigen::VectorXd>& eventZ, std::size_t k) {
    const Eigen::VectorXd e0 = concat(nom.trainEvZ), e1 = concat(eventZ);
    return bicPasses(nom.z0.squaredNorm() + e0.squaredNorm(), chi2 + e1.squaredNorm(), k,
                     double(nom.z0.size() + e0.size()));
}

namespace {

/** One candidate's fit and its held-out gaps. */
void fitOne(Candidate& c, const FileSet& files, const Nominal& nom, int replayThreads, const DiagnosisOptions& o) {
    const std::vector<Prepared>& trainP = files.train;
    const std::vector<Prepared>& holdP = files.hold;
    const Eigen::VectorXd& z0 = nom.z0;
    const double holdGap0 = nom.holdGap0;
    std::vector<FitParameter> fp;
    for (const EffectParam* ep : c.params)
        fp.push_back({ep->key, fitStartValue(*ep, c.alpha, o.screenSizes.back()), ep->min, ep->max,
                      std::abs(ep->typical - ep->off)});
    FitOptions fo;
    fo.loss = FitOptions::Loss::Huber;
    fo.lossScale = 3;
    fo.maxEvaluations = o.maxEvaluations;
    fo.threads = replayThreads;
    fo.relativeStep = 1e-2;
    fo.tolerance = o.fitTolerance;
    try {
        c.fit = fitLeastSquares(
            fp, [&](const std::vector<double>& x) { return stacked(trainP, &c, x, replayThreads); }, fo);
        c.fitted = true;
        c.trainN = long(c.fit.residuals.size());
        c.trainCostNominal = 0.5 * z0.squaredNorm();
        c.trainCost = 0.5 * c.fit.residuals.squaredNorm();
        c.trainGapBefore = rms(z0);
        c.trainGapAfter = rms(c.fit.residuals);
        c.trainZ = c.fit.residuals;
        // The fit's shift events (Evidence.cpp): its point replayed once more for its records.
        std::vector<MeasuredData> recs;
        stacked(trainP, &c, c.fit.value, replayThreads, nullptr, &recs);
        for (std::size_t j = 0; j < trainP.size(); ++j) c.trainEvZ.push_back(eventResiduals(trainP[j], recs[j]));
        c.bicPass = bicPassesWithEvents(nom, c.fit.residuals.squaredNorm(), c.trainEvZ, c.params.size());
        if (!holdP.empty()) {
            std::vector<Eigen::VectorXd> each;
            recs.clear();
            stacked(holdP, &c, c.fit.value, replayThreads, &each, &recs);
            for (std::size_t j = 0; j < holdP.size(); ++j) c.holdEvZ.push_back(eventResiduals(holdP[j], recs[j]));
            c.holdZ = each;
            c.holdBefore = holdGap0;
            c.holdAfter = pooledRms(each);
        } else {
            c.holdBefore = rms(z0);
            c.holdAfter = rms(c.fit.residuals);
        }
        c.shrink = c.holdBefore > 0 ? 1 - c.holdAfter / c.holdBefore : 0;
        c.excessShrink = excessShrinkOf(c.holdBefore, c.holdAfter);
    } catch (const std::exception& e) {
        c.error = e.what();
    }
}

/** The fitted size's standard error with the unit's tolerance (toleranceStdError) joined to the fit's own. */
void addToleranceToStdError(Candidate& c, const std::vector<Eigen::VectorXd>& trainDraws) {
    if (c.fit.jacobian.cols() != Eigen::Index(c.fit.value.size())) return;
    const std::vector<double> tol = toleranceStdError(c.fit.jacobian, trainDraws);
    if (tol.size() != c.fit.value.size()) return;
    c.stdErrorNoise = c.fit.stdError;
    c.stdErrorTolerance = tol;
    for (std::size_t k = 0; k < tol.size(); ++k) c.fit.stdError[k] = std::hypot(c.stdErrorNoise[k], tol[k]);
}

/** Draws [file first, first + count) of every tolerance draw in σ_tot units, stacked (empty: failed on a file). */
std::vector<Eigen::VectorXd> drawsOf(const FileSet& files, const std::vector<Eigen::VectorXd>& sigma, std::size_t first,
                                     std::size_t count, const DiagnosisOptions& o) {
    const std::vector<std::vector<Eigen::VectorXd>>& tolDev = files.tolDev;
    std::vector<Eigen::VectorXd> d(std::size_t(std::max(0, o.toleranceSamples)));
    for (std::size_t s = 0; s < d.size(); ++s) {
        std::vector<Eigen::VectorXd> parts;
        for (std::size_t f = first; f < first + count; ++f)
            if (tolDev[f][s].size()) parts.push_back(tolDev[f][s].cwiseQuotient(sigma[f]));
        if (parts.size() == count) d[s] = concat(parts);
    }
    return d;
}

}  // namespace

void fitCandidates(Screening& scr, const FileSet& files, const Nominal& nom, const DiagnosisOptions& o) {
    std::vector<Candidate>& cands = scr.cands;
    const std::vector<std::size_t>& order = scr.order;
    const int threads = o.threads;
    const int nRefine = std::min<int>(o.refine, int(cands.size()));
    // The fits are independent: run them side by side, each replaying its
    // files on the threads left (three fits of three files on two cores keep
    // both busy, where one fit at a time leaves a core idle for its third file).
    const int cores = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
    const int fitThreads = cores > 1 ? nRefine : 1;
    const int replayThreads = std::max(1, cores / std::max(1, nRefine));
    if (nRefine > 0) say(o, fmt::format("fitting the best {} candidates", nRefine));
    parallelFor(nRefine, fitThreads, [&](int r) {
        Candidate& c = cands[order[std::size_t(r)]];
        if (!c.error.empty()) return;
        say(o, fmt::format("fitting {} ({}/{})", c.effect->name, r + 1, nRefine));
        fitOne(c, files, nom, replayThreads, o);
    });
}

// The tolerance null of each fit's held-out gain (toleranceNullGain): the
// draws' deviations in σ_tot units, stacked like the rows (a draw that
// failed on any file is left out). Calibrated fits are judged against the
// nuisance-only null already.
void setToleranceNulls(std::vector<Candidate>& cands, const FileSet& files, const Nominal& nom,
                       const DiagnosisOptions& o) {
    const std::vector<Prepared>& trainP = files.train;
    const std::vector<Prepared>& holdP = files.hold;
    const Eigen::VectorXd& z0 = nom.z0;
    const std::vector<Eigen::VectorXd>& holdZ0 = nom.holdZ;
    std::vector<Eigen::VectorXd> sigma;  // σ_tot per row of each file, once
    for (const Prepared& f : files.all) sigma.push_back(sigmaRows(f));
    const std::vector<Eigen::VectorXd> trainDraws = drawsOf(files, sigma, 0, trainP.size(), o);
    const std::vector<Eigen::VectorXd> holdDraws =
        holdP.empty() ? std::vector<Eigen::VectorXd>{} : drawsOf(files, sigma, trainP.size(), holdP.size(), o);
    const Eigen::VectorXd hz0 = concat(holdZ0);
    for (Candidate& c : cands) {
        c.tolShrink = c.shrink;  // no draws to judge it by (a failed replay): the plain shrink
        if (!c.fitted || c.trainZ.size() != z0.size()) continue;
        addToleranceToStdError(c, trainDraws);
        const Eigen::VectorXd hz = concat(c.holdZ);
        if (hz.size() != hz0.size()) continue;
        c.tolNull = toleranceNullGain(c.trainZ - z0, holdP.empty() ? Eigen::VectorXd() : Eigen::VectorXd(hz - hz0),
                                      trainDraws, holdDraws);
        const double rows = double(holdP.empty() ? z0.size() : hz0.size());
        c.tolShrink = c.holdBefore > 0 && rows > 0
                          ? 1 - std::sqrt(c.holdAfter * c.holdAfter +
                                          std::max(0.0, c.tolNull.mean + o.toleranceNullSds * c.tolNull.sd) / rows) /
                                    c.holdBefore
                          : 0.0;
    }
}

}  // namespace diagnosis_internal

std::vector<double> toleranceStdError(const Eigen::MatrixXd& jacobian, const std::vector<Eigen::VectorXd>& draws) {
    std::vector<const Eigen::VectorXd*> use;
    for (const Eigen::VectorXd& d : draws)
        if (d.size() == jacobian.rows()) use.push_back(&d);
    if (use.empty()) return {};
    Eigen::MatrixXd D(jacobian.rows(), Eigen::Index(use.size()));
    for (std::size_t s = 0; s < use.size(); ++s) D.col(Eigen::Index(s)) = *use[s];
    const Eigen::MatrixXd G = leastSquaresSensitivity(jacobian, D);  // each draw's shift of the fitted values
    std::vector<double> se;
    for (Eigen::Index k = 0; k < G.rows(); ++k) se.push_back(std::sqrt(G.row(k).squaredNorm() / double(use.size())));
    return se;
}

ToleranceNullGain toleranceNullGain(const Eigen::VectorXd& trainChange, const Eigen::VectorXd& holdChange,
                                    const std::vector<Eigen::VectorXd>& trainDraws,
                                    const std::vector<Eigen::VectorXd>& holdDraws) {
    ToleranceNullGain out;
    const bool onTraining = holdChange.size() == 0 && holdDraws.empty();
    if (!onTraining && holdDraws.size() != trainDraws.size())
        throw std::invalid_argument("toleranceNullGain: as many held-out draws as training draws are needed");
    const double dd = trainChange.squaredNorm();
    if (!(dd > 0)) return out;  // no change: nothing won
    std::vector<double> g;
    for (std::size_t s = 0; s < trainDraws.size(); ++s) {
        const Eigen::VectorXd& dt = trainDraws[s];
        if (dt.size() != trainChange.size()) continue;
        const double beta = -trainChange.dot(dt) / dd;  // the change scaled to fit the draw's training rows
        if (onTraining) {
            g.push_back(beta * beta * dd);
            continue;
        }
        const Eigen::VectorXd& dh = holdDraws[s];
        if (dh.size() != holdChange.size()) continue;
        g.push_back(-2 * beta * dh.dot(holdChange) - beta * beta * holdChange.squaredNorm());
    }
    out.draws = int(g.size());
    if (g.empty()) return out;
    for (double v : g) out.mean += v / double(g.size());
    if (g.size() > 1) {
        double ss = 0;
        for (double v : g) ss += (v - out.mean) * (v - out.mean);
        out.sd = std::sqrt(ss / double(g.size() - 1));
    }
    return out;
}

}  // namespace amt
