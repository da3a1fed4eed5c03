#include "studies/LeastSquares.h"

#include <unsupported/Eigen/LevenbergMarquardt>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace {

constexpr double kInfeasible = 1e6;  // residual of a point the model cannot run

bool bounded(const FitParameter& p) { return std::isfinite(p.lower) && std::isfinite(p.upper); }

/** Bounded physical value ↔ unbounded internal variable (MINUIT sin transform). */
double toPhysical(const FitParameter& p, double z) {
    return bounded(p) ? p.lower + (p.upper - p.lower) * 0.5 * (1.0 + std::sin(z)) : z;
}
double toInternal(const FitParameter& p, double x) {
    if (!bounded(p)) return x;
    const double u = std::clamp(2.0 * (x - p.lower) / (p.upper - p.lower) - 1.0, -1.0, 1.0);
    return std::asin(u);
}

double rho(FitOptions::Loss loss, double c, double r) {
    const double a = std::abs(r);
    switch (loss) {
        case FitOptions::Loss::Linear: return 0.5 * r * r;
        case FitOptions::Loss::Huber: return a <= c ? 0.5 * r * r : c * a - 0.5 * c * c;
        case FitOptions::Loss::Cauchy: return 0.5 * c * c * std::log1p((r / c) * (r / c));
    }
    return 0.5 * r * r;
}

/** Eigen LM functor on the internal variables; counts evaluations. */
struct Functor : Eigen::DenseFunctor<double> {
    const std::vector<FitParameter>& params;
    const ResidualFunction& f;
    const FitOptions& opt;
    std::atomic<int>& evaluations;

    Functor(int n, int m, const std::vector<FitParameter>& p, const ResidualFunction& rf, const FitOptions& o,
            std::atomic<int>& evals)
        : Eigen::DenseFunctor<double>(n, m), params(p), f(rf), opt(o), evaluations(evals) {}

    std::vector<double> physical(const Eigen::VectorXd& z) const {
        std::vector<double> x(params.size());
        for (std::size_t i = 0; i < params.size(); ++i) x[i] = toPhysical(params[i], z[Eigen::Index(i)]);
        return x;
    }
    /** Plain residuals at physical x (infeasible → large). */
    Eigen::VectorXd plain(const std::vector<double>& x) const {
        ++evaluations;
        try {
            Eigen::VectorXd r = f(x);
            if (r.size() != values()) throw std::runtime_error("residual length changed");
            for (Eigen::Index i = 0; i < r.size(); ++i)
                if (!std::isfinite(r[i])) r[i] = kInfeasible;
            return r;
        } catch (const std::exception&) {
            return Eigen::VectorXd::Constant(values(), kInfeasible);
        }
    }
    Eigen::VectorXd robust(const Eigen::VectorXd& r) const {
        Eigen::VectorXd out(r.size());
        for (Eigen::Index i = 0; i < r.size(); ++i)
            out[i] = (r[i] < 0 ? -1.0 : 1.0) * std::sqrt(2.0 * rho(opt.loss, opt.lossScale, r[i]));
        return out;
    }
    // Eigen evaluates f at a point and then asks for df there: keep the last
    // evaluation so the Jacobian does not rerun the base point (a simulation).
    mutable Eigen::VectorXd lastZ, lastF;

    int operator()(const Eigen::VectorXd& z, Eigen::VectorXd& fvec) const {
        fvec = robust(plain(physical(z)));
        lastZ = z;
        lastF = fvec;
        return 0;
    }
    /** Forward differences in the physical step, columns in parallel. */
    int df(const Eigen::VectorXd& z, Eigen::MatrixXd& jac) const {
        const Eigen::VectorXd f0 =
            lastZ.size() == z.size() && lastZ == z ? lastF : Eigen::VectorXd(robust(plain(physical(z))));
        jac.resize(values(), inputs());
        parallelFor(inputs(), opt.threads, [&](int j) {
            const FitParameter& p = params[std::size_t(j)];
            Eigen::VectorXd zj = z;
            const double x = toPhysical(p, z[j]);
            const double h =
                bounded(p) ? opt.relativeStep * (p.upper - p.lower) : opt.relativeStep * std::max(std::abs(x), p.scale);
            // Step in z that moves x by about h, away from the nearer bound.
            double dz;
            if (bounded(p)) {
                const double dxdz = std::max(0.5 * (p.upper - p.lower) * std::abs(std::cos(z[j])), 1e-12);
                dz = h / dxdz;
                zj[j] += dz;
            } else {
                dz = h;
                zj[j] += h;
            }
            jac.col(j) = (robust(plain(physical(zj))) - f0) / dz;
        });
        return 0;
    }
};

/** ∂r/∂x of the plain residuals at physical x (for the covariance). */
Eigen::MatrixXd physicalJacobian(const Functor& fn, const std::vector<double>& x, const Eigen::VectorXd& r0) {
    const int n = int(x.size());
    Eigen::MatrixXd J(r0.size(), n);
    parallelFor(n, fn.opt.threads, [&](int j) {
        const FitParameter& p = fn.params[std::size_t(j)];
        double h = bounded(p) ? fn.opt.relativeStep * (p.upper - p.lower)
                              : fn.opt.relativeStep * std::max(std::abs(x[std::size_t(j)]), p.scale);
        std::vector<double> xj = x;
        if (bounded(p) && xj[std::size_t(j)] + h > p.upper) h = -h;  // stay inside
        xj[std::size_t(j)] += h;
        J.col(j) = (fn.plain(xj) - r0) / h;
    });
    return J;
}

double cost(const FitOptions& o, const Eigen::VectorXd& r) {
    double c = 0;
    for (Eigen::Index i = 0; i < r.size(); ++i) c += rho(o.loss, o.lossScale, r[i]);
    return c;
}

}  // namespace

int boundSide(double value, double lower, double upper) {
    const double tol = 1e-3 * (upper - lower);
    if (value - lower < tol) return -1;
    if (upper - value < tol) return 1;
    return 0;
}

Eigen::VectorXd dampedBoundedStep(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double lambda,
                                  const Eigen::VectorXd& x, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    std::vector<Eigen::Index> freeIdx;
    for (Eigen::Index k = 0; k < x.size(); ++k)
        if (!((x[k] <= lo[k] && g[k] > 0) || (x[k] >= hi[k] && g[k] < 0))) freeIdx.push_back(k);
    const Eigen::Index nf = Eigen::Index(freeIdx.size());
    Eigen::MatrixXd Hf(nf, nf);
    Eigen::VectorXd gf(nf);
    for (Eigen::Index i = 0; i < nf; ++i) {
        const Eigen::Index a = freeIdx[std::size_t(i)];
        gf[i] = g[a];
        for (Eigen::Index j = 0; j < nf; ++j) Hf(i, j) = H(a, freeIdx[std::size_t(j)]);
        Hf(i, i) += lambda * std::max(H(a, a), 1e-12);
    }
    const Eigen::VectorXd df = Hf.ldlt().solve(-gf);
    Eigen::VectorXd xn = x;
    for (Eigen::Index i = 0; i < nf; ++i) {
        const Eigen::Index a = freeIdx[std::size_t(i)];
        xn[a] = std::clamp(x[a] + df[i], lo[a], hi[a]);
    }
    return xn;
}

Eigen::MatrixXd leastSquaresSensitivity(const Eigen::MatrixXd& J, const Eigen::MatrixXd& Jn) {
    const Eigen::Index n = J.cols();
    Eigen::VectorXd colScale(n);
    for (Eigen::Index j = 0; j < n; ++j) colScale[j] = std::max(J.col(j).norm(), 1e-300);
    const Eigen::MatrixXd Js = J * colScale.cwiseInverse().asDiagonal();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    const double smax = sv.size() ? sv[0] : 0;
    Eigen::MatrixXd pinv = Eigen::MatrixXd::Zero(n, J.rows());  // (Js)⁺
    for (Eigen::Index k = 0; k < sv.size(); ++k)
        if (sv[k] > 1e-6 * smax) pinv += svd.matrixV().col(k) * svd.matrixU().col(k).transpose() / sv[k];
    return -(colScale.cwiseInverse().asDiagonal() * pinv * Jn);
}

FitResult fitLeastSquares(const std::vector<FitParameter>& params, const ResidualFunction& residuals,
                          const FitOptions& options) {
    const int n = int(params.size());
    if (n == 0) throw std::invalid_argument("fitLeastSquares: no parameters to fit");
    for (const FitParameter& p : params) {
        if (!(p.lower < p.upper) && !(std::isinf(p.lower) && std::isinf(p.upper)))
            throw std::invalid_argument("fitLeastSquares: " + p.name + ": lower bound must be below the upper bound");
        if (!(p.initial >= p.lower && p.initial <= p.upper) || !std::isfinite(p.initial))
            throw std::invalid_argument(fmt::format("fitLeastSquares: {}: initial value {} outside [{}, {}]", p.name,
                                                    p.initial, p.lower, p.upper));
    }
    FitResult res;
    for (const FitParameter& p : params) res.names.push_back(p.name), res.initial.push_back(p.initial);

    std::atomic<int> evaluations{0};
    res.residualsInitial = residuals(res.initial);  // may throw: the start must run
    ++evaluations;
    const int m = int(res.residualsInitial.size());
    if (m < n) throw std::invalid_argument(fmt::format("fitLeastSquares: {} residuals for {} parameters", m, n));
    Functor fn(n, m, params, residuals, options, evaluations);

    Eigen::VectorXd z(n);
    for (int i = 0; i < n; ++i) z[i] = toInternal(params[std::size_t(i)], params[std::size_t(i)].initial);
    Eigen::LevenbergMarquardt<Functor> lm(fn);
    lm.setFtol(options.tolerance);
    lm.setXtol(options.tolerance);
    lm.setMaxfev(std::max(1, options.maxEvaluations / (n + 1)));  // Eigen counts f calls, not df columns
    Eigen::LevenbergMarquardtSpace::Status st = lm.minimizeInit(z);
    if (st != Eigen::LevenbergMarquardtSpace::ImproperInputParameters) {
        do {
            st = lm.minimizeOneStep(z);
            ++res.iterations;
            if (options.progress) options.progress(evaluations.load(), 0.5 * lm.fvec().squaredNorm());
            if (evaluations.load() >= options.maxEvaluations && st == Eigen::LevenbergMarquardtSpace::Running) {
                st = Eigen::LevenbergMarquardtSpace::TooManyFunctionEvaluation;
                break;
            }
        } while (st == Eigen::LevenbergMarquardtSpace::Running);
    }
    using S = Eigen::LevenbergMarquardtSpace::Status;
    switch (st) {
        case S::RelativeReductionTooSmall: res.status = "relative cost reduction below tolerance"; break;
        case S::RelativeErrorTooSmall: res.status = "relative step below tolerance"; break;
        case S::RelativeErrorAndReductionTooSmall: res.status = "cost reduction and step below tolerance"; break;
        case S::CosinusTooSmall: res.status = "gradient orthogonal to the residuals"; break;
        case S::TooManyFunctionEvaluation: res.status = "evaluation budget used up"; break;
        case S::FtolTooSmall:
        case S::XtolTooSmall:
        case S::GtolTooSmall: res.status = "no further improvement possible at machine precision"; break;
        default: res.status = "optimiser stopped (status " + std::to_string(int(st)) + ")"; break;
    }
    res.converged = st == S::RelativeReductionTooSmall || st == S::RelativeErrorTooSmall ||
                    st == S::RelativeErrorAndReductionTooSmall || st == S::CosinusTooSmall || st == S::FtolTooSmall ||
                    st == S::XtolTooSmall || st == S::GtolTooSmall;

    res.value = fn.physical(z);
    res.residuals = fn.plain(res.value);
    // Never report a worse point than the start (an infeasible or stalled search).
    if (cost(options, res.residuals) > cost(options, res.residualsInitial)) {
        res.value = res.initial;
        res.residuals = res.residualsInitial;
        res.converged = false;
        res.status += "; no improvement on the initial point";
    }
    res.costInitial = cost(options, res.residualsInitial);
    res.cost = cost(options, res.residuals);
    res.rmsInitial = std::sqrt(res.residualsInitial.squaredNorm() / m);
    res.rms = std::sqrt(res.residuals.squaredNorm() / m);

    // Uncertainty from the physical Jacobian of the plain residuals.
    const Eigen::MatrixXd J = physicalJacobian(fn, res.value, res.residuals);
    Eigen::VectorXd colScale(n);
    for (int j = 0; j < n; ++j) colScale[j] = std::max(J.col(j).norm(), 1e-300);
    const Eigen::MatrixXd Js = J * colScale.cwiseInverse().asDiagonal();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js, Eigen::ComputeThinV);
    const Eigen::VectorXd sv = svd.singularValues();
    const double smax = sv.size() ? sv[0] : 0, smin = sv.size() ? sv[sv.size() - 1] : 0;
    res.conditionNumber = smin > 0 ? (smax / smin) * (smax / smin) : std::numeric_limits<double>::infinity();
    const double s2 = m > n ? res.residuals.squaredNorm() / double(m - n) : res.residuals.squaredNorm();
    // Pseudo-inverse of the scaled normal matrix: unidentifiable directions get no variance, and are flagged.
    Eigen::MatrixXd Cs = Eigen::MatrixXd::Zero(n, n);
    const Eigen::MatrixXd V = svd.matrixV();
    for (int k = 0; k < sv.size(); ++k)
        if (sv[k] > 1e-6 * smax) Cs += V.col(k) * V.col(k).transpose() / (sv[k] * sv[k]);
    const Eigen::MatrixXd C = s2 * colScale.cwiseInverse().asDiagonal() * Cs * colScale.cwiseInverse().asDiagonal();
    res.jacobian = J;
    res.covariance = C;
    res.stdError.resize(std::size_t(n));
    res.identifiable.assign(std::size_t(n), true);
    res.correlation = Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i) res.stdError[std::size_t(i)] = std::sqrt(std::max(C(i, i), 0.0));
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (i != j && C(i, i) > 0 && C(j, j) > 0) res.correlation(i, j) = C(i, j) / std::sqrt(C(i, i) * C(j, j));
    // Near-null directions of the scaled Jacobian: every parameter with weight in one is not identifiable.
    for (int k = 0; k < sv.size(); ++k)
        if (!(sv[k] > 1e-6 * smax))
            for (int i = 0; i < n; ++i)
                if (std::abs(V(i, k)) > 0.1) res.identifiable[std::size_t(i)] = false;
    for (int i = 0; i < n; ++i) {
        if (J.col(i).norm() == 0) res.identifiable[std::size_t(i)] = false;
        for (int j = i + 1; j < n; ++j)
            if (std::abs(res.correlation(i, j)) > 0.95) {
                res.identifiable[std::size_t(i)] = res.identifiable[std::size_t(j)] = false;
                res.warnings.push_back(
                    fmt::format("{} and {} are correlated ({:+.3f}): not separately identifiable "
                                "from these data",
                                res.names[std::size_t(i)], res.names[std::size_t(j)], res.correlation(i, j)));
            }
    }
    for (int i = 0; i < n; ++i) {
        if (!res.identifiable[std::size_t(i)] &&
            std::none_of(res.warnings.begin(), res.warnings.end(),
                         [&](const std::string& w) { return w.find(res.names[std::size_t(i)]) != std::string::npos; }))
            res.warnings.push_back(res.names[std::size_t(i)] +
                                   " does not change the residuals measurably: not identifiable from these data");
        const FitParameter& p = params[std::size_t(i)];
        const double v = res.value[std::size_t(i)];
        if (bounded(p) && boundSide(v, p.lower, p.upper) != 0)
            res.warnings.push_back(
                fmt::format("{} = {:.6g} is at a bound of [{:.6g}, {:.6g}]", p.name, v, p.lower, p.upper));
    }
    res.evaluations = evaluations.load();
    return res;
}

}  // namespace amt
