// Nuisance calibration (DiagnosisOptions::calibrate): a linearised, Bayesian treatment
// of the parameter tolerance. Every candidate is fitted jointly with the
// relative changes u of a few nuisance keys (prior u ~ N(0, s²)) and judged
// against the nuisance-only null on the training and the held-out files.
#include "diagnosis/Stages_internal.h"

#include "core/InputError.h"
#include "core/ParallelFor.h"
#include "io/ParameterFile.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

namespace diagnosis_internal {

namespace {

/** What the calibration's stages share: its model, the files and the options. */
struct CalRun {
    const Calibration& cal;
    const FileSet& files;
    const DiagnosisOptions& o;
};

// The effect's size a (times the typical one, valueAtMagnitude) → its
// value: linear, or for an inverse parameter (a stiffness whose off is
// rigid) typical/a, so a is the compliance and a = 0 switches it off.
double effectValue(const EffectParam* ep, double a) {
    return ep->inverse && a <= 0 ? ep->off : valueAtMagnitude(*ep, a);
}

double effectStdError(const EffectParam* ep, double a, double aStd) {  // of the value, from a's
    if (ep->inverse) return a > 0 ? ep->typical / (a * a) * aStd : double(INFINITY);
    return std::abs(ep->typical - ep->off) * aStd;
}

/** File f's parameters at θ ([α,] u). */
Parameters paramsAt(const Calibration& cal, const Prepared& f, const Candidate* c, const Eigen::VectorXd& th) {
    const std::vector<std::string>& nKeys = cal.nKeys;
    Parameters q = f.params;
    const int off = c ? 1 : 0;
    for (std::size_t k = 0; k < nKeys.size(); ++k)
        setParameter(
            q, fmt::format("{}={:.17g}", nKeys[k], f.params.get(nKeys[k]) * (1 + th[Eigen::Index(off + int(k))])));
    if (c)
        for (const EffectParam* ep : c->params)
            setParameter(q, fmt::format("{}={:.17g}", ep->key, effectValue(ep, th[0])));
    q.validate();
    return q;
}

/** The nuisance keys (DiagnosisOptions::nuisance or the default list).
@throws InputError for a key without a relative change. */
std::vector<std::string> nuisanceKeys(const Parameters& p, const DiagnosisOptions& o) {
    std::vector<std::string> nKeys = o.nuisance.empty() ? defaultNuisanceKeys() : o.nuisance;
    for (const std::string& k : nKeys) {
        try {
            if (!(std::abs(p.get(k)) > 0)) throw std::runtime_error("zero nominal value (no relative change)");
            if (k.rfind("effects.", 0) == 0 || k.rfind("solver.", 0) == 0)
                throw std::runtime_error("not a physical parameter");
        } catch (const std::exception& e) {
            throw InputError("--nuisance", 0, k, e.what());
        }
    }
    return nKeys;
}

/** [training file][key]: d(measured − sim)/du by a forward step h [SI]; a failed replay gives a zero
column (warned). */
using Sensitivities = std::vector<std::vector<Eigen::VectorXd>>;
Sensitivities nuisanceSensitivities(const std::vector<std::string>& nKeys, const std::vector<Prepared>& trainP,
                                    double h, const DiagnosisOptions& o, std::vector<std::string>& calWarnings) {
    const std::size_t K = nKeys.size(), nT = trainP.size();
    say(o, fmt::format("nuisance calibration: {} keys, {} sensitivity replays", K, K * nT));
    std::vector<std::vector<Eigen::VectorXd>> G(nT, std::vector<Eigen::VectorXd>(K));
    parallelFor(int(nT * K), o.threads, [&](int job) {
        const std::size_t f = std::size_t(job) / K, k = std::size_t(job) % K;
        const Prepared& F = trainP[f];
        try {
            Parameters q = F.params;
            setParameter(q, fmt::format("{}={:.17g}", nKeys[k], F.params.get(nKeys[k]) * (1 + h)));
            q.validate();
            const MeasuredData rec = replayCached(q, F, o.cache.get()).record;
            G[f][k] = (physResiduals(F, F.nominal) - physResiduals(F, rec)) / h;
        } catch (const std::exception&) {
            G[f][k] = Eigen::VectorXd::Zero(Eigen::Index(F.outputs.size() * F.file->data.numSamples()));
        }
    });
    for (std::size_t f = 0; f < nT; ++f)
        for (std::size_t k = 0; k < K; ++k)
            if (G[f][k].squaredNorm() == 0)
                calWarnings.push_back(fmt::format("{}: no sensitivity to {} (replay failed or no effect)",
                                                  trainP[f].file->path, nKeys[k]));
    return G;
}

/** The sensitivities stacked over the training files, each row divided by `sig`. */
Eigen::MatrixXd stackG(const Sensitivities& G, const Eigen::VectorXd& sig) {
    const std::size_t nT = G.size(), K = nT ? G[0].size() : 0;
    Eigen::MatrixXd M(sig.size(), Eigen::Index(K));
    for (std::size_t k = 0; k < K; ++k) {
        std::vector<Eigen::VectorXd> col;
        for (std::size_t f = 0; f < nT; ++f) col.push_back(G[f][k]);
        M.col(Eigen::Index(k)) = concat(col).cwiseQuotient(sig);
    }
    return M;
}

/** Residual tolerance after calibration: each tolerance draw (one
"vehicle" over all files) projected on the nuisance columns (MAP with
the prior, σ_tot weights); ρ_c = RMS of what is left / RMS of the draw. */
struct ResidualTolerance {
    std::map<std::string, double> rhoOf;  // residual tolerance fraction per channel
    Json json = Json::object();
    int drawsUsed = 0;
};
ResidualTolerance residualTolerance(const Sensitivities& G, const FileSet& files, const Eigen::VectorXd& sTs,
                                    double sPrior, const DiagnosisOptions& o) {
    const std::vector<Prepared>& trainP = files.train;
    const std::vector<std::vector<Eigen::VectorXd>>& tolDev = files.tolDev;
    const std::size_t nT = trainP.size(), K = nT ? G[0].size() : 0;
    ResidualTolerance out;
    const Eigen::MatrixXd GT = stackG(G, sTs);
    const Eigen::MatrixXd Pn = Eigen::MatrixXd::Identity(Eigen::Index(K), Eigen::Index(K)) / (sPrior * sPrior);
    std::map<std::string, std::pair<double, double>> acc;  // channel: (left², draw²)
    for (int s = 0; s < o.toleranceSamples; ++s) {
        std::vector<Eigen::VectorXd> d;
        for (std::size_t f = 0; f < nT; ++f)
            if (tolDev[f][std::size_t(s)].size()) d.push_back(tolDev[f][std::size_t(s)]);
        if (d.size() != nT) continue;
        ++out.drawsUsed;
        const Eigen::VectorXd dz = concat(d).cwiseQuotient(sTs);
        const Eigen::VectorXd u = (GT.transpose() * GT + Pn).ldlt().solve(GT.transpose() * dz);
        const Eigen::VectorXd left = (dz - GT * u).cwiseProduct(sTs);
        Eigen::Index o0 = 0;
        for (std::size_t f = 0; f < nT; ++f) {
            const std::size_t n = trainP[f].file->data.numSamples();
            for (std::size_t c = 0; c < trainP[f].outputs.size(); ++c) {
                auto& a = acc[trainP[f].outputs[c]];
                a.first += left.segment(o0 + Eigen::Index(c * n), Eigen::Index(n)).squaredNorm();
                a.second += d[f].segment(Eigen::Index(c * n), Eigen::Index(n)).squaredNorm();
            }
            o0 += d[f].size();
        }
    }
    for (const auto& [c, a] : acc) {
        out.rhoOf[c] = a.second > 0 ? std::clamp(std::sqrt(a.first / a.second), 0.05, 1.0) : 1.0;
        out.json[c] = out.rhoOf[c];
    }
    return out;
}

/** The linearised model in σ_cal units: σ_cal rows, the nuisance columns, the nominal residuals. */
void linearModel(Calibration& cal, const FileSet& files, const Sensitivities& G, std::map<std::string, double>& rhoOf,
                 const Eigen::VectorXd& sTs) {
    const std::vector<Prepared>& trainP = files.train;
    const std::vector<Prepared>& holdP = files.hold;
    const std::size_t nT = trainP.size();
    for (const Prepared& f : files.all) {
        std::vector<double> rho;
        for (const std::string& c : f.outputs) rho.push_back(rhoOf.count(c) ? rhoOf[c] : 1.0);
        cal.sigCal.push_back(sigmaRows(f, rho));
    }
    std::vector<Eigen::VectorXd> sC(cal.sigCal.begin(), cal.sigCal.begin() + long(nT));
    const Eigen::VectorXd sCs = concat(sC);
    cal.Gtr = stackG(G, sCs);
    {
        std::vector<Eigen::VectorXd> z;
        for (std::size_t f = 0; f < nT; ++f)
            z.push_back(physResiduals(trainP[f], trainP[f].nominal).cwiseQuotient(sC[f]));
        cal.z0c = concat(z);
    }
    for (std::size_t h2 = 0; h2 < holdP.size(); ++h2)
        cal.holdZ0c.push_back(physResiduals(holdP[h2], holdP[h2].nominal).cwiseQuotient(cal.sigCal[nT + h2]));
    cal.holdGap0c = holdP.empty() ? rms(cal.z0c) : pooledRms(cal.holdZ0c);
    // Effect columns in σ_cal units (screening: z at typical − z nominal = ∂z/∂α).
    cal.ratio = sTs.cwiseQuotient(sCs);
}

Eigen::MatrixXd columnsOf(const Calibration& cal, const Candidate* c) {
    const std::size_t K = cal.nKeys.size();
    const Eigen::Index np = Eigen::Index(K) + (c ? 1 : 0);
    Eigen::MatrixXd A(cal.z0c.size(), np);
    if (c) A.col(0) = c->screens[0].dz.cwiseProduct(cal.ratio);
    A.rightCols(Eigen::Index(K)) = -cal.Gtr;
    return A;
}

Eigen::VectorXd priorOf(const Calibration& cal, const Candidate* c) {
    const std::size_t K = cal.nKeys.size();
    Eigen::VectorXd d = Eigen::VectorXd::Constant(Eigen::Index(K) + (c ? 1 : 0), 1 / (cal.sPrior * cal.sPrior));
    if (c) d[0] = 1e-9;
    return d;
}

/** Linearised screening with the nuisance: the MAP cost of each candidate. */
double linearCost(const Calibration& cal, const Candidate* c) {
    const Eigen::VectorXd& z0c = cal.z0c;
    const Eigen::MatrixXd A = columnsOf(cal, c);
    const Eigen::VectorXd P = priorOf(cal, c);
    const Eigen::MatrixXd M = A.transpose() * A + Eigen::MatrixXd(P.asDiagonal());
    const Eigen::VectorXd th = M.ldlt().solve(-A.transpose() * z0c);
    return 0.5 * ((z0c + A * th).squaredNorm() + th.dot(P.cwiseProduct(th)));
}

/** The calibrated screen (Candidate::screenCal); it orders scr.order unless flat. */
void calibratedScreen(const Calibration& cal, Screening& scr, std::vector<std::string>& calWarnings,
                      const DiagnosisOptions& o) {
    std::vector<Candidate>& cands = scr.cands;
    std::vector<std::size_t>& order = scr.order;
    double calLo = INFINITY, calHi = -INFINITY;
    int calScreened = 0;
    for (Candidate& c : cands)
        if (c.error.empty() && c.screens[0].dz.size() == cal.z0c.size()) {
            c.screenCal = linearCost(cal, &c);
            calLo = std::min(calLo, c.screenCal);
            calHi = std::max(calHi, c.screenCal);
            ++calScreened;
        }
    // A linearised joint screen whose costs all agree within 1 % cannot
    // order the candidates (a failed shift the linearisation cannot reach:
    // sync_mu 0.4, 142 σ_cal of nominal training gap, every cost within
    // 0.3 %, the truth fourth and never fitted); the plain screen's order,
    // from replays at each size, is kept then.
    if (calScreened >= 2 && calHi - calLo < 1e-2 * calLo) {
        calWarnings.push_back(fmt::format(
            "calibrated screen flat (costs {:.6g} to {:.6g}): the plain screen's order kept", calLo, calHi));
        say(o, calWarnings.back());
    } else {
        std::sort(order.begin(), order.end(),
                  [&](std::size_t a, std::size_t b) { return cands[a].screenCal < cands[b].screenCal; });
    }
}

// Joint fit (Levenberg–Marquardt below) on the MAP cost, each trial
// replayed on the training files, the Jacobian (nuisance columns and
// the screening's effect column) Broyden-updated after each trial. With
// a start (the null's point and Jacobian) its effect column is re-measured there.

/** The held-out files replayed at a fit's θ (the vehicle's u is the same in every file). */
void replayHoldout(const CalRun& x, CalFit& r, const Candidate* c, int thr) {
    const std::vector<Prepared>& trainP = x.files.train;
    const std::vector<Prepared>& holdP = x.files.hold;
    if (holdP.empty()) return;
    try {
        r.holdZ = replayCal(x.cal, x.files, trainP.size(), holdP.size(), c, r.theta, nullptr, thr);
        r.evals += int(holdP.size());
    } catch (const std::exception& e) {
        r.error = e.what();
    }
}

/** A calibrated fit in progress: its point, residual, Jacobian and MAP cost. */
struct LmState {
    Eigen::VectorXd th, z;
    Eigen::MatrixXd A;
    double cost = 0;
};

// Huber (c = 3, as the uncalibrated fit) by reweighting: the event
// samples (clutch lock, synchro), the least linear, weigh less.
double huber2(const Eigen::VectorXd& v) {
    double s = 0;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
        const double a = std::abs(v[i]);
        s += a <= 3 ? a * a : 6 * a - 9;
    }
    return s;
}

/** The fit from the null's fit `start` (its u and Jacobian). */
void startAtNull(const CalRun& x, LmState& s, CalFit& r, const CalFit* start, const Candidate* c, int thr) {
    const std::vector<std::string>& nKeys = x.cal.nKeys;
    const std::vector<Prepared>& trainP = x.files.train;
    Eigen::VectorXd& th = s.th;
    Eigen::VectorXd& z = s.z;
    Eigen::MatrixXd& A = s.A;
    th.tail(Eigen::Index(nKeys.size())) = start->theta;
    z = start->z;
    A.rightCols(Eigen::Index(nKeys.size())) = start->A;
    if (c) {
        // The effect's column re-measured at the null's point (the chord
        // to the typical size; a chord to the screening's size was tried:
        // it lost hysteresis 0.2 A and did not find the tyre 1e4).
        Eigen::VectorXd t1 = th;
        t1[0] = 1;
        try {
            A.col(0) = concat(replayCal(x.cal, x.files, 0, trainP.size(), c, t1, nullptr, thr)) - z;
            r.evals += int(trainP.size());
        } catch (const std::exception&) {
            // keep the screening's column
        }
    }
}

/** The fit from the effect at size aStart with u = 0, its column the local derivative there. */
void startAtSize(const CalRun& x, LmState& s, CalFit& r, const Candidate* c, double aStart, double alo, double ahi,
                 int thr) {
    const std::vector<Prepared>& trainP = x.files.train;
    Eigen::VectorXd& th = s.th;
    Eigen::VectorXd& z = s.z;
    Eigen::MatrixXd& A = s.A;
    th[0] = std::clamp(aStart, alo, ahi);
    try {
        z = concat(replayCal(x.cal, x.files, 0, trainP.size(), c, th, nullptr, thr));
        // The effect's local derivative there (one-sided, inwards).
        Eigen::VectorXd t2 = th;
        const double d = 0.05 * std::abs(th[0]);
        t2[0] += th[0] + d <= ahi ? d : -d;
        A.col(0) = (concat(replayCal(x.cal, x.files, 0, trainP.size(), c, t2, nullptr, thr)) - z) / (t2[0] - th[0]);
        r.evals += 2 * int(trainP.size());
    } catch (const std::exception& e) {
        r.error = e.what();
        th[0] = 0;
        z = x.cal.z0c;
    }
}

// Levenberg–Marquardt (Nielsen's damping, Marquardt's diagonal
// scaling): a rejected trial raises the damping and is retried from
// the same point, so a step the linearisation oversells (the clutch
// lock moving) shortens instead of ending the fit. Every trial is a
// replay of the training files and updates the Jacobian (Broyden).

/** One phase: at most n trials within [bl, bh], numbered from first;
it returns when converged, at a bound or when a replay fails (r.error). */
void trials(const CalRun& x, LmState& s, CalFit& r, const Eigen::VectorXd& P, const Candidate* c, int thr, int first,
            int n, const Eigen::VectorXd& bl, const Eigen::VectorXd& bh) {
    const std::vector<Prepared>& trainP = x.files.train;
    Eigen::VectorXd& th = s.th;
    Eigen::VectorXd& z = s.z;
    Eigen::MatrixXd& A = s.A;
    double& cost = s.cost;
    double lambda = 1e-3, nu = 2;  // relative to diag(H) (Marquardt): dimensionless
    for (int it = first; it < first + n; ++it) {
        const Eigen::VectorXd w = z.cwiseAbs().unaryExpr([](double a) { return a <= 3 ? 1.0 : 3 / a; });
        const Eigen::MatrixXd WA = w.asDiagonal() * A;
        const Eigen::MatrixXd H = A.transpose() * WA + Eigen::MatrixXd(P.asDiagonal());
        const Eigen::VectorXd g = WA.transpose() * z + P.cwiseProduct(th);
        const Eigen::VectorXd tn = dampedBoundedStep(H, g, lambda, th, bl, bh);
        const Eigen::VectorXd dt = tn - th;
        if (dt.norm() < 1e-6 * std::max(1.0, th.norm())) return;  // at a bound or converged
        // Reduction the (reweighted) quadratic model predicts for the clamped step.
        const double predicted = -2 * g.dot(dt) - dt.dot(H * dt);
        Eigen::VectorXd zn;
        try {
            zn = concat(replayCal(x.cal, x.files, 0, trainP.size(), c, tn, nullptr, thr));
        } catch (const std::exception& e) {
            r.error = e.what();
            return;
        }
        r.evals += int(trainP.size());
        A += ((zn - z) - A * dt) * dt.transpose() / dt.squaredNorm();
        const double cn = huber2(zn) + tn.dot(P.cwiseProduct(tn));
        const double gain = predicted > 0 ? (cost - cn) / predicted : NAN;  // NaN: the model predicted no gain
        {
            std::string t;
            for (Eigen::Index k = 0; k < tn.size(); ++k) t += fmt::format(" {:.4g}", tn[k]);
            say(x.o, fmt::format("  {} trial {}: cost {:.6g} -> {:.6g} (gain {:.2f}, damping {:.3g}) at [{}]",
                                 c ? c->effect->name : "null", it + 1, cost, cn, gain, lambda, t));
        }
        if (cn < cost) {
            const double rel = (cost - cn) / cost;
            cost = cn;
            th = tn;
            z = zn;
            if (std::isfinite(gain)) lambda *= std::max(1.0 / 3.0, 1 - std::pow(2 * std::min(gain, 1.0) - 1, 3));
            nu = 2;
            if (rel < 1e-4) return;
        } else {
            lambda *= nu;
            nu *= 2;
        }
    }
}

/** A calibrated fit of candidate c (null: the nuisance-only null). start: the
null's fit (its u and Jacobian); aStart (no start): the effect at that size
with u = 0, its column the local derivative there; neither: the nominal point. */
CalFit fitCal(const CalRun& x, const Candidate* c, const CalFit* start, int iters, int thr, bool holdout = true,
              double aStart = NAN) {
    const Calibration& cal = x.cal;
    CalFit r;
    LmState s;
    s.A = columnsOf(cal, c);
    const Eigen::VectorXd P = priorOf(cal, c);
    const Eigen::Index np = s.A.cols();
    s.th = Eigen::VectorXd::Zero(np);
    s.z = cal.z0c;
    double alo = -1e9, ahi = 1e9;
    if (c)
        for (const EffectParam* ep : c->params) {
            const auto [a1, a2] = magnitudeRange(*ep);
            alo = std::max(alo, a1);
            ahi = std::min(ahi, a2);
        }
    if (start && start->theta.size() == Eigen::Index(cal.nKeys.size())) startAtNull(x, s, r, start, c, thr);
    if (!start && c && std::isfinite(aStart) && std::clamp(aStart, alo, ahi) == 0)
        r.error = "effect-first start at off (the nominal start)";  // not run, never kept
    else if (!start && c && std::isfinite(aStart))
        startAtSize(x, s, r, c, aStart, alo, ahi, thr);
    const double umax = std::sqrt(3.0) * cal.sPrior;  // the prior's support (uniform ±√3·s = ±5 %)
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(np, -umax), hi = Eigen::VectorXd::Constant(np, umax);
    if (c) {
        lo[0] = alo;
        hi[0] = ahi;
    }
    s.cost = huber2(s.z) + s.th.dot(P.cwiseProduct(s.th));
    // From aStart the effect is first fitted alone (u held at 0, as the
    // uncalibrated fit), then jointly: a resonance-matching effect far
    // from its size is found along its own axis, not with 12 keys moving.
    const bool alone = !start && c && s.th[0] != 0;
    if (r.error.empty() && alone) {
        Eigen::VectorXd loAlone = lo, hiAlone = hi;
        loAlone.tail(np - 1).setZero();
        hiAlone.tail(np - 1).setZero();
        trials(x, s, r, P, c, thr, 0, iters, loAlone, hiAlone);
    }
    if (r.error.empty()) trials(x, s, r, P, c, thr, alone ? iters : 0, iters, lo, hi);
    r.theta = s.th;
    r.z = s.z;
    r.cost = s.cost;
    r.A = s.A.rightCols(Eigen::Index(cal.nKeys.size()));
    r.chi2 = s.z.squaredNorm();
    r.prior = s.th.dot(P.cwiseProduct(s.th));
    const double s2 = std::max(1.0, r.chi2 / double(std::max<Eigen::Index>(1, s.z.size() - np)));
    r.cov = s2 * (s.A.transpose() * s.A + Eigen::MatrixXd(P.asDiagonal())).inverse();
    if (holdout) replayHoldout(x, r, c, thr);
    return r;
}

/** The nuisance sensitivities re-measured at the null's point `null` (the
nominal point's are a chord away once the keys moved by their
tolerance), then the null fitted on from there. */
CalFit refreshNull(const CalRun& x, const CalFit& null, double h) {
    const std::vector<std::string>& nKeys = x.cal.nKeys;
    const std::vector<Prepared>& trainP = x.files.train;
    const DiagnosisOptions& o = x.o;
    const std::size_t K = nKeys.size(), nT = trainP.size();
    say(o, fmt::format("calibrated fit: sensitivities refreshed at the null's point ({} replays)",
                       nKeys.size() * trainP.size()));
    std::vector<std::vector<Eigen::VectorXd>> zk(K, std::vector<Eigen::VectorXd>(nT));
    std::vector<Eigen::VectorXd> z0f(nT);  // the null's training residual per file
    for (std::size_t f = 0, o0 = 0; f < nT; ++f) {
        const std::size_t nf = trainP[f].outputs.size() * trainP[f].file->data.numSamples();
        z0f[f] = null.z.segment(Eigen::Index(o0), Eigen::Index(nf));
        o0 += nf;
    }
    auto stepOf = [&](std::size_t k) { return null.theta[Eigen::Index(k)] > 0 ? -h : h; };  // within the support
    parallelFor(int(nT * K), o.threads, [&](int job) {
        const std::size_t f = std::size_t(job) / K, k = std::size_t(job) % K;
        Eigen::VectorXd th = null.theta;
        th[Eigen::Index(k)] += stepOf(k);
        try {
            zk[k][f] = replayCal(x.cal, x.files, f, 1, nullptr, th)[0];
        } catch (const std::exception&) {}
    });
    CalFit start = null;
    for (std::size_t k = 0; k < K; ++k) {
        std::vector<Eigen::VectorXd> col;
        bool ok = true;
        for (std::size_t f = 0; f < nT; ++f) {
            if (zk[k][f].size() != z0f[f].size())
                ok = false;
            else
                col.push_back((zk[k][f] - z0f[f]) / stepOf(k));
        }
        if (ok) start.A.col(Eigen::Index(k)) = concat(col);
    }
    start.evals += int(nT * K);
    CalFit more = fitCal(x, nullptr, &start, o.calibrationIterations, o.threads);
    more.evals += start.evals;
    return more;
}

// Three starts per candidate, the lowest MAP cost kept: the null's
// point (nested: never worse than the null); the nominal one, whose
// first step is the linearised joint fit (from the null's point the
// keys that took up the effect's signature, at their bounds, may not
// come back); and the uncalibrated fit's start with u = 0, for an
// effect the chord from off predicts badly (a tyre's resonance moves:
// rigid → 2e4 points to a negative compliance, and from the other two
// starts the 1e4 N·m/rad tyre fitted rigid).

/** outs[j] for jobs[j] (j ≥ 1), each the best of its three starts, with its held-out replays. */
void fitCandidatesCal(const CalRun& x, const std::vector<const Candidate*>& jobs, std::vector<CalFit>& outs) {
    const DiagnosisOptions& o = x.o;
    constexpr int kStarts = 3;
    say(o, fmt::format("calibrated fits: {} candidates, each from the null's point, the nominal one and the "
                       "uncalibrated fit's start",
                       jobs.size() - 1));
    std::vector<CalFit> tries(kStarts * (jobs.size() - 1));
    parallelFor(int(tries.size()), o.threads, [&](int j) {
        const Candidate* c = jobs[std::size_t(j) / kStarts + 1];
        const int s = j % kStarts;
        tries[std::size_t(j)] = fitCal(
            x, c, s == 0 ? &outs[0] : nullptr, std::max(1, o.calibrationIterations - 1), 1, false,
            s == 2 ? magnitudeOf(*c->params.front(), fitStartValue(*c->params.front(), c->alpha, o.screenSizes.back()))
                   : NAN);
    });
    parallelFor(int(jobs.size()) - 1, o.threads, [&](int j) {
        CalFit* best = nullptr;
        int evals = 0;
        for (int s = 0; s < kStarts; ++s) {
            CalFit& t = tries[kStarts * std::size_t(j) + std::size_t(s)];
            evals += t.evals;
            if (t.error.empty() && (!best || t.cost < best->cost)) best = &t;
        }
        CalFit& r = best ? *best : tries[kStarts * std::size_t(j)];
        r.evals = evals;
        if (r.error.empty()) replayHoldout(x, r, jobs[std::size_t(j) + 1], 1);
        outs[std::size_t(j) + 1] = std::move(r);
    });
}

/** The nuisance-only null's gaps that judge every calibrated fit. */
struct NullGaps {
    double n = 0, s2 = 0;                 // training rows; their scale max(1, χ²/n)
    double holdNull2 = 0, nHoldRows = 0;  // held-out Σz² and rows
    double holdGapNull = 0, s2h = 0;      // held-out gap; its scale
};
NullGaps nullGapsOf(const Calibration& cal, const FileSet& files) {
    const CalFit& nullFit = cal.nullFit;
    NullGaps g;
    g.n = double(cal.z0c.size());
    g.s2 = std::max(1.0, nullFit.chi2 / g.n);
    for (const auto& v : nullFit.holdZ) {
        g.holdNull2 += v.squaredNorm();
        g.nHoldRows += double(v.size());
    }
    g.holdGapNull = files.hold.empty() ? rms(nullFit.z) : (g.nHoldRows ? std::sqrt(g.holdNull2 / g.nHoldRows) : 0.0);
    g.s2h = g.nHoldRows ? std::max(1.0, g.holdNull2 / g.nHoldRows) : 1.0;
    return g;
}

/** Candidate c as its calibrated fit r left it, judged against the null. */
void takeCalibratedFit(Candidate& c, const CalFit& r, const Calibration& cal, const NullGaps& g, bool noHoldout,
                       const std::vector<std::string>& calWarnings) {
    const CalFit& nullFit = cal.nullFit;
    const double n = g.n, s2 = g.s2;
    c.fitted = c.calFitted = true;
    c.alphaCal = r.theta[0];
    c.alphaStd = std::sqrt(std::max(0.0, r.cov(0, 0)));
    c.uCal = r.theta.tail(Eigen::Index(cal.nKeys.size()));
    c.chi2Cal = r.chi2;
    c.priorCal = r.prior;
    c.fit.value.clear();
    c.fit.stdError.clear();
    for (const EffectParam* ep : c.params) {
        c.fit.value.push_back(effectValue(ep, c.alphaCal));
        c.fit.stdError.push_back(effectStdError(ep, c.alphaCal, c.alphaStd));
    }
    c.fit.evaluations = r.evals;
    c.fit.warnings = calWarnings;
    if (!r.error.empty()) c.fit.warnings.push_back(r.error);
    c.trainN = long(n);
    c.trainCostNominal = 0.5 * (nullFit.chi2 + nullFit.prior);  // the nuisance-only null
    c.trainCost = 0.5 * (r.chi2 + r.prior);
    c.bicPass = 2 * (c.trainCostNominal - c.trainCost) / s2 > double(1) * std::log(n);
    c.trainGapBefore = rms(nullFit.z);
    c.trainGapAfter = rms(r.z);
    c.trainZ = r.z;
    c.holdNominalCal = cal.holdGap0c;
    c.holdBefore = g.holdGapNull;
    if (!noHoldout) {
        c.holdZ = r.holdZ;
        c.holdAfter = pooledRms(r.holdZ);
        double after2 = 0;
        for (const auto& v : r.holdZ) after2 += v.squaredNorm();
        c.holdPass = (g.holdNull2 - after2) / g.s2h > std::log(std::max(2.0, g.nHoldRows));
    } else {
        c.holdAfter = rms(r.z);
        c.holdPass = c.bicPass;
    }
    c.shrink = c.holdBefore > 0 ? 1 - c.holdAfter / c.holdBefore : 0;
    c.excessShrink = excessShrinkOf(c.holdBefore, c.holdAfter);
    c.shrinkVsNominal = cal.holdGap0c > 0 ? 1 - c.holdAfter / cal.holdGap0c : 0;
}

/** The report's `calibration`. */
Json calibrationJson(const Calibration& cal, const ResidualTolerance& rt, const NullGaps& g,
                     const std::vector<std::string>& calWarnings, const DiagnosisOptions& o) {
    const std::vector<std::string>& nKeys = cal.nKeys;
    const CalFit& nullFit = cal.nullFit;
    const double sPrior = cal.sPrior, holdGap0c = cal.holdGap0c, holdGapNull = g.holdGapNull;
    const Json& rhoJson = rt.json;
    const int drawsUsed = rt.drawsUsed;
    Json nullU = Json::object();
    for (std::size_t k = 0; k < nKeys.size(); ++k)
        nullU[nKeys[k]] = {{"relative_change", nullFit.theta[Eigen::Index(k)]},
                           {"std_error", std::sqrt(std::max(0.0, nullFit.cov(Eigen::Index(k), Eigen::Index(k))))}};
    Json calJson = {{"nuisance_keys", nKeys},
                    {"prior_sd", sPrior},
                    {"residual_tolerance_fraction", rhoJson},
                    {"tolerance_draws_used", drawsUsed},
                    {"iterations", o.calibrationIterations},
                    {"training_gap_nominal", rms(cal.z0c)},
                    {"training_gap_nuisance_only", rms(nullFit.z)},
                    {"holdout_gap_nominal", holdGap0c},
                    {"holdout_gap_nuisance_only", holdGapNull},
                    {"null_fit", nullU},
                    {"null_evaluations", nullFit.evals},
                    {"warnings", calWarnings},
                    {"gap_unit", "RMS of (measured - model) / sqrt(sigma_sensor^2 + (rho * sigma_tolerance)^2)"}};
    if (!nullFit.error.empty()) calJson["null_error"] = nullFit.error;
    return calJson;
}

/** The nuisance-only null, its sensitivities refreshed at its point (DiagnosisOptions::calibrationRefresh). */
CalFit fitNull(const CalRun& x, double h) {
    const DiagnosisOptions& o = x.o;
    say(o, "calibrated fit: nuisance-only null");
    CalFit null = fitCal(x, nullptr, nullptr, o.calibrationIterations, o.threads, !o.calibrationRefresh);
    if (o.calibrationRefresh && null.error.empty() && null.theta.size() == Eigen::Index(x.cal.nKeys.size()))
        null = refreshNull(x, null, h);
    if (null.holdZ.size() != x.files.hold.size() && null.error.empty()) replayHoldout(x, null, nullptr, o.threads);
    return null;
}

/** The prior sd of each nuisance key's relative change. */
double nuisancePriorSd(const DiagnosisOptions& o) {
    return o.nuisancePrior > 0 ? o.nuisancePrior : o.toleranceSpread / std::sqrt(3.0);
}

}  // namespace

std::vector<Eigen::VectorXd> replayCal(const Calibration& cal, const FileSet& files, std::size_t first,
                                       std::size_t count, const Candidate* c, const Eigen::VectorXd& th,
                                       std::vector<MeasuredData>* recs, int thr) {
    std::vector<Eigen::VectorXd> zs(count);
    std::vector<MeasuredData> rs(count, MeasuredData("", {}, {}));
    parallelFor(int(count), thr, [&](int j) {
        const std::size_t k = first + std::size_t(j);
        const Prepared& f = files.all[k];
        Replayed r = replayRecord(paramsAt(cal, f, c, th), f);
        zs[std::size_t(j)] = physResiduals(f, r.record).cwiseQuotient(cal.sigCal[k]);
        rs[std::size_t(j)] = std::move(r.record);
    });
    if (recs)
        for (MeasuredData& m : rs) recs->push_back(std::move(m));
    return zs;
}

Calibration calibrate(const Parameters& p, const FileSet& files, Screening& scr, const DiagnosisOptions& o) {
    Calibration cal;
    cal.on = true;
    cal.sPrior = nuisancePriorSd(o);
    std::vector<std::string> calWarnings;
    cal.nKeys = nuisanceKeys(p, o);
    const double h = cal.sPrior > 0 ? cal.sPrior : 0.03;
    const Sensitivities G = nuisanceSensitivities(cal.nKeys, files.train, h, o, calWarnings);
    std::vector<Eigen::VectorXd> sT;
    for (const Prepared& f : files.train) sT.push_back(sigmaRows(f));
    const Eigen::VectorXd sTs = concat(sT);
    ResidualTolerance rt = residualTolerance(G, files, sTs, cal.sPrior, o);
    linearModel(cal, files, G, rt.rhoOf, sTs);
    calibratedScreen(cal, scr, calWarnings, o);

    const CalRun x{cal, files, o};
    const std::vector<Candidate>& cands = scr.cands;
    const std::vector<std::size_t>& order = scr.order;
    const int nRef = std::min<int>(o.refine, int(cands.size()));
    std::vector<const Candidate*> jobs{nullptr};
    for (int r = 0; r < nRef; ++r)
        if (cands[order[std::size_t(r)]].error.empty() && std::isfinite(cands[order[std::size_t(r)]].screenCal))
            jobs.push_back(&cands[order[std::size_t(r)]]);
    std::vector<CalFit> outs(jobs.size());
    outs[0] = fitNull(x, h);
    fitCandidatesCal(x, jobs, outs);
    cal.nullFit = outs[0];
    const NullGaps g = nullGapsOf(cal, files);
    for (std::size_t j = 1; j < jobs.size(); ++j) {
        Candidate& c = *const_cast<Candidate*>(jobs[j]);
        const CalFit& r = outs[j];
        if (!r.error.empty() && r.holdZ.size() != files.hold.size()) {
            c.error = r.error;
            continue;
        }
        takeCalibratedFit(c, r, cal, g, files.hold.empty(), calWarnings);
    }
    cal.json = calibrationJson(cal, rt, g, calWarnings, o);
    return cal;
}

}  // namespace diagnosis_internal

const std::vector<std::string>& defaultNuisanceKeys() {
    static const std::vector<std::string> keys{"clutch.Acp",      "clutch.cr0",      "clutch.fc0",  "valve.kf",
                                               "actuator.x1_min", "actuator.x2_max", "valve.Ac",    "actuator.Ap",
                                               "clutch.kc",       "actuator.bvp",    "clutch.mu_c", "gearbox.kgS"};
    return keys;
}

}  // namespace amt
