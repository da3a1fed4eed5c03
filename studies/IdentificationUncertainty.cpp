#include "studies/IdentificationUncertainty.h"

#include "core/InputError.h"
#include "core/ParallelFor.h"
#include "studies/Synth.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace amt {

namespace {

/** Integrated autocorrelation 1 + 2Σρₖ of one segment, the positive sequence (ρ about 0 ends it). */
double autocorrelationTime(const Eigen::VectorXd& r) {
    const double r0 = r.squaredNorm();
    if (!(r0 > 0)) return 1;
    double tau = 1;
    for (Eigen::Index k = 1; k < r.size() / 2; ++k) {
        const double rho = r.head(r.size() - k).dot(r.tail(r.size() - k)) / r0;
        if (rho < 0.05) break;
        tau += 2 * rho;
    }
    return tau;
}

/** Σφ and s_φ of the nuisance keys: uniform ±tolerance, a known key's covariance instead. */
Eigen::MatrixXd priorCovariance(const std::vector<std::string>& keys, const Parameters& p, double tolerance,
                                const ParameterCovariance* known) {
    const Eigen::Index k = Eigen::Index(keys.size());
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(k, k);
    for (Eigen::Index a = 0; a < k; ++a) {
        const int ka = known ? known->indexOf(keys[std::size_t(a)]) : -1;
        if (ka < 0) {
            const double sd = tolerance * std::abs(p.get(keys[std::size_t(a)])) / std::sqrt(3.0);
            S(a, a) = sd * sd;
            continue;
        }
        for (Eigen::Index b = 0; b < k; ++b) {
            const int kb = known->indexOf(keys[std::size_t(b)]);
            if (kb >= 0) S(a, b) = known->covariance(ka, kb);
        }
    }
    return S;
}

}  // namespace

Misfit assessMisfit(const Eigen::VectorXd& r, const std::vector<ResidualSegment>& segments) {
    Misfit m;
    const double total = r.squaredNorm();
    m.rms = r.size() ? std::sqrt(total / double(r.size())) : 0.0;
    m.flagged = m.rms > kMisfitRms;
    if (!m.flagged) return m;
    double tauWeighted = 0;
    for (const ResidualSegment& s : segments) {
        const Eigen::VectorXd seg = r.segment(Eigen::Index(s.offset), Eigen::Index(s.length));
        tauWeighted += seg.squaredNorm() * autocorrelationTime(seg);
        std::vector<double> ss(s.phaseNames.size(), 0.0);
        std::vector<std::size_t> n(s.phaseNames.size(), 0);
        for (std::size_t i = 0; i < s.length; ++i)
            if (s.phaseOf[i] >= 0) {
                ss[std::size_t(s.phaseOf[i])] += seg[Eigen::Index(i)] * seg[Eigen::Index(i)];
                ++n[std::size_t(s.phaseOf[i])];
            }
        for (std::size_t ph = 0; ph < ss.size(); ++ph) {
            const double rms = n[ph] ? std::sqrt(ss[ph] / double(n[ph])) : 0.0;
            if (rms > kMisfitRms) m.cells.push_back({s.file, s.channel, s.phaseNames[ph], n[ph], rms, ss[ph] / total});
        }
    }
    std::sort(m.cells.begin(), m.cells.end(),
              [](const MisfitCell& a, const MisfitCell& b) { return a.share > b.share; });
    m.widen = std::sqrt(std::max(1.0, tauWeighted / total));
    return m;
}

Uncertainty assessUncertainty(const UncertaintyInputs& in) {
    const FitResult& fit = *in.fit;
    const Eigen::Index n = Eigen::Index(fit.names.size());
    Uncertainty u;
    u.misfit = assessMisfit(fit.residuals, in.segments);
    u.covarianceNoise = fit.covariance * (u.misfit.widen * u.misfit.widen);

    // The nuisance columns at the fitted point, one rerun per key.
    std::vector<std::string> cand;
    for (const std::string& k : in.nuisance.empty() ? perturbableKeys() : in.nuisance)
        if (std::find(fit.names.begin(), fit.names.end(), k) == fit.names.end()) cand.push_back(k);
    const Eigen::MatrixXd prior = priorCovariance(cand, in.point, in.tolerance, in.known);
    std::vector<Eigen::VectorXd> cols(cand.size());
    std::vector<std::string> failed(cand.size());
    if (in.tolerance > 0 || in.known) {
        if (in.log)
            in.log(
                fmt::format("tolerance: {} nuisance parameter(s) moved by one standard deviation each", cand.size()));
        parallelFor(int(cand.size()), in.threads, [&](int j) {
            const double sd = std::sqrt(std::max(0.0, prior(j, j)));
            if (!(sd > 0)) return;
            for (const double step : {sd, -sd}) {
                Parameters q = in.point;
                Parameters::info(cand[std::size_t(j)])->scalar(q) += step;
                try {
                    q.validate();
                    const Eigen::VectorXd r = in.residual(q);
                    cols[std::size_t(j)] = (r - fit.residuals) / step;
                    return;
                } catch (const std::exception& e) {
                    failed[std::size_t(j)] = e.what();
                }
            }
        });
    }
    std::vector<Eigen::Index> kept;
    for (std::size_t j = 0; j < cand.size(); ++j) {
        if (cols[j].size() == fit.residuals.size() && cols[j].squaredNorm() > 0) kept.push_back(Eigen::Index(j));
        if (cols[j].size() == 0 && !failed[j].empty())
            u.warnings.push_back(
                fmt::format("tolerance of {} not assessed (neither ±1 sd runs: {})", cand[j], failed[j]));
    }
    const Eigen::Index k = Eigen::Index(kept.size());
    Eigen::MatrixXd Jn(fit.residuals.size(), k);
    u.nuisanceCovariance.resize(k, k);
    for (Eigen::Index a = 0; a < k; ++a) {
        Jn.col(a) = cols[std::size_t(kept[std::size_t(a)])];
        u.nuisanceKeys.push_back(cand[std::size_t(kept[std::size_t(a)])]);
        for (Eigen::Index b = 0; b < k; ++b)
            u.nuisanceCovariance(a, b) = prior(kept[std::size_t(a)], kept[std::size_t(b)]);
        u.nuisanceSd.push_back(std::sqrt(u.nuisanceCovariance(a, a)));
    }
    u.sensitivity = k ? leastSquaresSensitivity(fit.jacobian, Jn) : Eigen::MatrixXd::Zero(n, 0);
    u.covarianceTolerance = u.sensitivity * u.nuisanceCovariance * u.sensitivity.transpose();
    // The residual the tolerance leaves after the fit, against the one left (κ, file comment).
    const double m = double(fit.residuals.size()), dof = std::max(1.0, m - double(n));
    double predicted = 0;
    if (k) {
        const Eigen::MatrixXd perp = Jn + fit.jacobian * u.sensitivity;  // P⊥·Jφ
        predicted = (perp * u.nuisanceCovariance).cwiseProduct(perp).sum();
    }
    u.residualPredicted = std::sqrt((dof + predicted) / m);
    const double kappa = predicted > 0 ? (fit.residuals.squaredNorm() - dof) / predicted : 1.0;
    if (kappa > 1) {
        u.toleranceWiden = std::sqrt(kappa);
        u.covarianceTolerance *= kappa;
    }
    u.covariance = u.covarianceNoise + u.covarianceTolerance;
    for (Eigen::Index i = 0; i < n; ++i) {
        u.stdErrorNoise.push_back(std::sqrt(std::max(0.0, u.covarianceNoise(i, i))));
        u.stdErrorTolerance.push_back(std::sqrt(std::max(0.0, u.covarianceTolerance(i, i))));
        u.stdError.push_back(std::sqrt(std::max(0.0, u.covariance(i, i))));
        std::vector<NuisanceShare> shares;
        for (Eigen::Index a = 0; a < k; ++a)
            shares.push_back(
                {u.nuisanceKeys[std::size_t(a)], std::abs(u.sensitivity(i, a)) * u.nuisanceSd[std::size_t(a)]});
        std::sort(shares.begin(), shares.end(),
                  [](const NuisanceShare& a, const NuisanceShare& b) { return a.stdError > b.stdError; });
        if (shares.size() > 3) shares.resize(3);
        u.dominant.push_back(shares);
        const double v = fit.value[std::size_t(i)];
        const bool det = fit.identifiable[std::size_t(i)] && 3 * u.stdError.back() <= kDeterminedFraction * std::abs(v);
        u.determined.push_back(det);
        if (fit.identifiable[std::size_t(i)] && !det)
            u.warnings.push_back(
                fmt::format("{}: not determined by these data: 3 standard errors are {:.3g} % of the "
                            "value (more than {:g} %){}",
                            fit.names[std::size_t(i)], 300 * u.stdError.back() / std::abs(v), 100 * kDeterminedFraction,
                            shares.empty() ? "" : ", mostly from the tolerance of " + shares[0].key));
    }
    if (u.toleranceWiden > 1 && u.misfit.flagged)
        u.warnings.push_back(
            fmt::format("the residual after the fit ({:.3g} σ RMS) exceeds what noise and the "
                        "tolerance predict ({:.3g} σ): tolerance standard errors widened ×{:.3g}",
                        u.misfit.rms, u.residualPredicted, u.toleranceWiden));
    if (u.misfit.flagged) {
        std::string where;
        for (std::size_t c = 0; c < std::min<std::size_t>(4, u.misfit.cells.size()); ++c)
            where += fmt::format("{}{} in {} ({:.3g} σ)", c ? ", " : "", u.misfit.cells[c].channel,
                                 u.misfit.cells[c].phase, u.misfit.cells[c].rms);
        u.warnings.push_back(
            fmt::format("misfit: the residual after the fit is {:.3g} σ RMS, more than noise explains "
                        "(a model or parameter error the fit cannot absorb){}; noise standard errors "
                        "widened ×{:.3g} for the residuals' correlation",
                        u.misfit.rms, where.empty() ? "" : ", carried by " + where, u.misfit.widen));
    }
    return u;
}

}  // namespace amt
