// Evidence beyond the global gap (issue 38): the shift events' offsets in their own σ,
// and the strongest cells against their null distribution, so that one subsystem's clear
// gap or a re-timed shift is not averaged away by the many cells an effect does not touch.
#include "diagnosis/Stages_internal.h"

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/gamma.hpp>

#include <algorithm>
#include <cmath>

namespace amt::diagnosis_internal {

double sampleInterval(const Prepared& f) {
    const std::vector<double>& t = f.file->data.time();
    return t.size() > 1 ? (t.back() - t.front()) / double(t.size() - 1) : 0.0;
}

namespace {

std::string subsystemOfChannel(const Prepared& f, const std::string& c) {
    return isBench(f) ? std::string("bench ") + f.replay.scenario.modelName() : channelOwner(c);
}

}  // namespace

EventSigma eventSigma(const Prepared& f, const std::string& name) {
    double s2 = 0;
    int n = 0;
    if (const auto it = f.drawEventOffsets.find(name); it != f.drawEventOffsets.end())
        for (double d : it->second)
            if (!std::isnan(d)) {
                s2 += d * d;
                ++n;
            }
    const auto m = f.measuredEventSigma.find(name);
    const double noise = m == f.measuredEventSigma.end() ? 0.0 : m->second;
    const double floor = sampleInterval(f) / 5;  // the linear interpolation's error between samples
    const double tol2 = n ? s2 / n : 0.0;
    EventSigma e;
    e.sigma = std::sqrt(tol2 + noise * noise + floor * floor);
    if (n && tol2 > 0) e.dof = std::pow(e.sigma, 4) / (tol2 * tol2 / n);
    return e;
}

Eigen::VectorXd eventResiduals(const Prepared& f, const MeasuredData& sim) {
    std::vector<double> z;
    if (!f.nominalEvents.empty()) {
        const std::map<std::string, double> simEv = eventsOfRecord(sim, f.params.actuator);
        for (const auto& [name, tn] : f.nominalEvents) {
            const auto m = f.measuredEvents.find(name);
            if (m == f.measuredEvents.end()) continue;  // the record lacks it: an event flag, not an offset
            const auto s = simEv.find(name);
            const double ts = s == simEv.end() ? sim.time().back() : s->second;
            const EventSigma es = eventSigma(f, name);
            z.push_back(normalEquivalent((m->second - ts) / es.sigma, es.dof));
        }
    }
    return Eigen::Map<Eigen::VectorXd>(z.data(), Eigen::Index(z.size()));
}

// Satterthwaite: on a unit within tolerance the cell's residuals are the
// tolerance deviation (covariance C_tol, estimated by the draws about nominal)
// plus sensor noise (diagonal N), both in σ_tot units: Q = Σz² has mean tr C and
// variance 2 tr C², C = C_tol + N; κχ²_ν with κ = tr C²/tr C, ν = (tr C)²/tr C²
// matches both. A cell the tolerance moves as one mode gets ν ≈ 1 (its Q is
// one squared Gaussian, however many samples), a noise-dominated one ν ≈ n.
std::vector<NullCell> nullCellsOf(const std::vector<Prepared>& files, const FileSet& set, std::size_t first) {
    std::vector<NullCell> cells;
    Eigen::Index offset = 0;
    for (std::size_t j = 0; j < files.size(); ++j) {
        const Prepared& f = files[j];
        const std::size_t n = f.file->data.numSamples(), np = f.phases.phases().size();
        const Eigen::VectorXd sig = sigmaRows(f);
        std::vector<const Eigen::VectorXd*> draws;
        for (const Eigen::VectorXd& d : set.tolDev[first + j])
            if (d.size() == sig.size()) draws.push_back(&d);
        for (std::size_t k = 0; k < f.outputs.size(); ++k)
            for (std::size_t ph = 0; ph < np; ++ph) {
                NullCell c;
                c.file = f.file->path;
                c.signal = f.outputs[k];
                c.phase = f.phases.phases()[ph].name;
                c.subsystem = subsystemOfChannel(f, f.outputs[k]);
                std::vector<Eigen::Index> local;
                for (std::size_t i = 0; i < n; ++i)
                    if (f.phaseOf[i] == int(ph)) local.push_back(Eigen::Index(k * n + i));
                if (local.size() < 3) continue;
                Eigen::MatrixXd D(Eigen::Index(local.size()), Eigen::Index(draws.size()));
                Eigen::VectorXd eta(Eigen::Index(local.size()));
                for (std::size_t r = 0; r < local.size(); ++r) {
                    const Eigen::Index row = local[r];
                    eta[Eigen::Index(r)] = sig[row] > 0 ? std::pow(f.sigmaSensor[k] / sig[row], 2) : 0.0;
                    for (std::size_t s = 0; s < draws.size(); ++s)
                        D(Eigen::Index(r), Eigen::Index(s)) = sig[row] > 0 ? (*draws[s])[row] / sig[row] : 0.0;
                }
                c.null = satterthwaite(D, eta);
                if (!(c.null.nu > 0)) continue;
                for (Eigen::Index r : local) c.rows.push_back(offset + r);
                cells.push_back(std::move(c));
            }
        offset += sig.size();
    }
    return cells;
}

SetEvidence setEvidence(const std::vector<NullCell>& cells, const Eigen::VectorXd& z,
                        const std::vector<Eigen::VectorXd>& eventZ, double alpha, double noneGap) {
    SetEvidence e;
    e.gap = rms(z);
    e.globalSignificant = e.gap > noneGap;
    e.eventZ = concat(eventZ);
    const double m = double(e.eventZ.size());
    if (m > 0) {
        e.eventGap = std::sqrt(e.eventZ.squaredNorm() / m);
        e.eventP = nullSurvival(e.eventZ.squaredNorm(), Satterthwaite{m, 1});  // χ²_m
        e.eventsSignificant = e.eventP < alpha;
    }
    const double M = double(cells.size());
    for (const NullCell& c : cells) {
        double q = 0;
        for (Eigen::Index r : c.rows)
            if (r < z.size()) q += z[r] * z[r];
        e.cellQ.push_back(q);
        e.cellP.push_back(std::min(1.0, M * nullSurvival(q, c.null)));  // Bonferroni over the cells
    }
    for (std::size_t k = 0; k < cells.size(); ++k) {
        e.localP = std::min(e.localP, e.cellP[k]);
        if (e.cellP[k] < alpha) e.strongCells.push_back(int(k));
    }
    std::sort(e.strongCells.begin(), e.strongCells.end(),
              [&](int a, int b) { return e.cellP[std::size_t(a)] < e.cellP[std::size_t(b)]; });
    e.localSignificant = e.localP < alpha;
    return e;
}

double localExcessShrink(const std::vector<NullCell>& cells, const SetEvidence& before, const SetEvidence& after) {
    double b = 0, a = 0;
    for (int k : before.strongCells) {
        const std::size_t c = std::size_t(k);
        const double mean = cells[c].null.kappa * cells[c].null.nu;
        b += std::max(0.0, before.cellQ[c] - mean);
        if (c < after.cellQ.size()) a += std::max(0.0, after.cellQ[c] - mean);
    }
    return b > 0 ? 1 - std::sqrt(a / b) : 0.0;
}

std::pair<SetEvidence, SetEvidence> hypothesisEvidence(const Nominal& nom, const FileSet& files,
                                                       const Eigen::VectorXd& trainZ,
                                                       const std::vector<Eigen::VectorXd>& trainEvZ,
                                                       const Eigen::VectorXd& holdZ,
                                                       const std::vector<Eigen::VectorXd>& holdEvZ,
                                                       const DiagnosisOptions& o) {
    const NominalEvidence& ne = nom.evidence;
    SetEvidence tr = setEvidence(ne.trainCells, trainZ, trainEvZ, ne.alpha, o.noneGap);
    SetEvidence ho = files.hold.empty() ? tr : setEvidence(ne.holdCells, holdZ, holdEvZ, ne.alpha, o.noneGap);
    return {std::move(tr), std::move(ho)};
}

namespace {
/** The best excess shrink a hypothesis makes of a set's significant events or strongest cells (NaN: neither). */
double altShrink(const SetEvidence& before, const SetEvidence& after, const std::vector<NullCell>& cells) {
    double best = NAN;
    if (before.eventsSignificant && after.eventZ.size() == before.eventZ.size())
        best = std::fmax(best, excessShrinkOf(before.eventGap, after.eventGap));
    if (before.localSignificant) best = std::fmax(best, localExcessShrink(cells, before, after));
    return best;
}
}  // namespace

void addAltEvidence(NamingEvidence& e, const Nominal& nom, const std::pair<SetEvidence, SetEvidence>& after) {
    const NominalEvidence& ne = nom.evidence;
    e.trainingGlobalSignificant = ne.train.globalSignificant;
    e.holdoutAltSignificant = ne.hold.eventsSignificant || ne.hold.localSignificant;
    e.trainingAltShrink = altShrink(ne.train, after.first, ne.trainCells);
    e.holdoutAltShrink = altShrink(ne.hold, after.second, ne.holdCells);
    e.holdoutAfterSignificant = after.second.significant();
}

void addEvidence(Nominal& nom, const FileSet& files, const DiagnosisOptions& o) {
    NominalEvidence& ev = nom.evidence;
    ev.alpha = o.evidenceAlpha;
    nom.trainEvZ.clear();
    nom.holdEvZ.clear();
    for (const Prepared& f : files.train) nom.trainEvZ.push_back(eventResiduals(f, f.nominal));
    for (const Prepared& f : files.hold) nom.holdEvZ.push_back(eventResiduals(f, f.nominal));
    ev.trainCells = nullCellsOf(files.train, files, 0);
    ev.train = setEvidence(ev.trainCells, nom.z0, nom.trainEvZ, ev.alpha, o.noneGap);
    if (files.hold.empty()) {
        ev.holdCells = ev.trainCells;
        ev.hold = ev.train;
        return;
    }
    ev.holdCells = nullCellsOf(files.hold, files, files.train.size());
    ev.hold = setEvidence(ev.holdCells, concat(nom.holdZ), nom.holdEvZ, ev.alpha, o.noneGap);
}

}  // namespace amt::diagnosis_internal

namespace amt {

Satterthwaite satterthwaite(const Eigen::MatrixXd& D, const Eigen::VectorXd& eta) {
    const double S = double(D.cols());
    double trC = eta.sum(), trC2 = eta.squaredNorm();
    if (S > 0) {
        const Eigen::MatrixXd G = D.transpose() * D;  // d_s·d_r
        trC += G.trace() / S;
        trC2 += G.squaredNorm() / (S * S) + 2 * (D.array().square().matrix().transpose() * eta).sum() / S;
    }
    if (!(trC > 0) || !(trC2 > 0)) return {0, 0};
    Satterthwaite out{trC * trC / trC2, trC2 / trC};
    const double trTol = S > 0 ? (trC - eta.sum()) : 0.0;
    if (trTol > 0) out.meanDof = trC * trC / (trTol * trTol / S);
    return out;
}

double nullSurvival(double q, const Satterthwaite& s) {
    if (!(q > 0)) return 1.0;
    if (!std::isfinite(s.meanDof)) return boost::math::gamma_q(s.nu / 2, q / (2 * s.kappa));  // κχ²_ν
    const boost::math::fisher_f_distribution<double> f(s.nu, s.meanDof);
    return boost::math::cdf(boost::math::complement(f, q / (s.kappa * s.nu)));
}

double normalEquivalent(double t, double dof) {
    if (!std::isfinite(dof) || !std::isfinite(t) || t == 0) return t;
    const boost::math::students_t_distribution<double> st(dof);
    const double tail = boost::math::cdf(boost::math::complement(st, std::abs(t)));
    if (!(tail > 1e-300)) return t;  // beyond any doubt either way
    const double z = boost::math::quantile(boost::math::complement(boost::math::normal_distribution<double>(), tail));
    return t < 0 ? -z : z;
}

}  // namespace amt
