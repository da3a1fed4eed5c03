// Screen: every catalogue effect not excluded, replayed on the training files at a few sizes
// (DiagnosisOptions::screenSizes), its least cost predicted along the runs (predictAlong).
#include "diagnosis/Stages_internal.h"

#include "core/ParallelFor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace amt {

namespace diagnosis_internal {

std::pair<double, double> magnitudeRange(const EffectParam& ep) {
    if (ep.inverse) return {0.0, ep.typical / ep.min};
    const double a1 = magnitudeOf(ep, ep.min), a2 = magnitudeOf(ep, ep.max);
    return {std::min(a1, a2), std::max(a1, a2)};
}

std::vector<const EffectParam*> primaryParams(const EffectInfo& e) {
    std::vector<const EffectParam*> ps;
    for (const EffectParam& ep : e.params)
        if (std::count(e.primary.begin(), e.primary.end(), ep.name)) ps.push_back(&ep);
    return ps;
}

Candidate candidateOf(const EffectInfo& e) {
    Candidate c;
    c.effect = &e;
    c.params = primaryParams(e);
    return c;
}

bool twoSided(const EffectParam& ep) { return !ep.inverse && ep.min < ep.off && ep.off < ep.max; }

std::vector<double> screenMagnitudes(const Candidate& c, const DiagnosisOptions& o) {
    std::vector<double> m = o.screenSizes;
    if (twoSided(*c.params.front()))  // a range with both signs is screened on both (a falling μ(slip) too)
        for (double v : o.screenSizes) m.push_back(-v);
    return m;
}

namespace {

/** Replays each candidate of `list` at every screening size on the training files (Candidate::screens). */
void runScreens(std::vector<Candidate>& list, const std::vector<Prepared>& trainP, const Eigen::VectorXd& z0,
                const DiagnosisOptions& o) {
    std::vector<std::pair<std::size_t, std::size_t>> jobs;  // (candidate, size)
    for (std::size_t k = 0; k < list.size(); ++k) {
        list[k].screens.assign(screenMagnitudes(list[k], o).size(), Candidate::Screen{});
        for (std::size_t m = 0; m < list[k].screens.size(); ++m) jobs.emplace_back(k, m);
    }
    parallelFor(int(jobs.size()), o.threads, [&](int job) {
        Candidate& c = list[jobs[std::size_t(job)].first];
        const std::size_t size = jobs[std::size_t(job)].second;
        const std::vector<double> mags = screenMagnitudes(c, o);
        auto valuesAt = [&](std::size_t k) {
            std::vector<double> x;
            for (const EffectParam* ep : c.params) x.push_back(valueAtMagnitude(*ep, mags[k]));
            return x;
        };
        Candidate::Screen& sc = c.screens[size];
        sc.values = valuesAt(size);
        if (size > 0 && size != o.screenSizes.size() && sc.values == valuesAt(size - 1)) {
            sc.error = "the range clamps this size to the previous one's value";  // nothing new to run
            return;
        }
        try {
            // Non-typical parameters (e.g. tyre damping) stay at their typical value.
            const Eigen::VectorXd z1 = stacked(trainP, &c, sc.values, 1, nullptr, nullptr,
                                               o.cache.get());  // candidates already run in parallel
            sc.dz = z1 - z0;
        } catch (const std::exception& e) {
            sc.error = e.what();
        }
    });
}

/** The candidate's screened cost and start (the best prediction along its runs), its signature and detectable size. */
void predictFromScreens(Candidate& c, const Eigen::VectorXd& z0, double detectThr) {
    const Candidate::Screen& typ = c.screens[0];
    c.error = typ.error;  // the typical size must run; a failing larger one is only not used
    c.screenCost = std::numeric_limits<double>::infinity();
    if (!c.error.empty()) return;
    const EffectParam& ep = *c.params.front();
    const Candidate::Screen* prev = nullptr;  // the last size that ran (none: from nominal)
    const std::size_t numPositive = twoSided(ep) ? c.screens.size() / 2 : c.screens.size();
    for (std::size_t k = 0; k < c.screens.size(); ++k) {
        const Candidate::Screen& sc = c.screens[k];
        if (k == numPositive) prev = nullptr;  // the other sign's sizes start from nominal again
        if (!sc.error.empty()) continue;
        // What the training files can see of this effect: its signature
        // at each screened size (detectable, below).
        if (sc.dz.size() > 0)
            c.signature.emplace_back(magnitudeOf(ep, sc.values.front()),
                                     sc.dz.norm() / std::sqrt(double(sc.dz.size())));
        // From the previous run (or nominal) along d to this run: z(t) = a + t·d.
        const Eigen::VectorXd a = prev ? Eigen::VectorXd(z0 + prev->dz) : z0;
        const Eigen::VectorXd d = prev ? Eigen::VectorXd(sc.dz - prev->dz) : sc.dz;
        const LinePrediction lp = predictAlong(a, d, prev != nullptr);
        const double from = prev ? prev->values.front() : ep.off;
        prev = &sc;
        if (lp.cost >= c.screenCost) continue;
        c.screenCost = lp.cost;
        c.screenValues = sc.values;
        // The predicted optimum as a scale of (typical − off): the fit's start.
        c.alpha = (from + lp.t * (sc.values.front() - from) - ep.off) / (ep.typical - ep.off);
    }
    // The smallest size whose signature lifts the gap to noneGap, on each side of off.
    c.detectable = detectableMagnitude(c.signature, detectThr, magnitudeRange(ep).second);
    if (twoSided(ep)) {
        std::vector<std::pair<double, double>> neg;
        for (const auto& [m, rmsDz] : c.signature)
            if (m < 0) neg.emplace_back(-m, rmsDz);
        c.detectableNegative = detectableMagnitude(neg, detectThr, -magnitudeRange(ep).first);
    }
}

}  // namespace

void screen(std::vector<Candidate>& list, const std::vector<Prepared>& train, const Eigen::VectorXd& z0,
            double detectThr, const DiagnosisOptions& o) {
    runScreens(list, train, z0, o);
    for (Candidate& c : list) predictFromScreens(c, z0, detectThr);
}

Screening screenCandidates(const FileSet& files, const Nominal& nom, const DiagnosisOptions& o) {
    Screening s;
    std::vector<Candidate>& cands = s.cands;
    for (const EffectInfo& e : effectCatalogue())
        if (!std::count(o.exclude.begin(), o.exclude.end(), e.name)) cands.push_back(candidateOf(e));
    // Each candidate at a few sizes (o.screenSizes: its typical one and
    // larger ones, valueAtMagnitude), the best prediction (predictAlong) kept.
    // A linearisation at the typical size misjudges a nonlinear effect far
    // from it (a 5000 N·m/rad tyre seen from 2e4 ranked fifth; 4 % entrained
    // air from 1 %), and two sizes can straddle the one a play's non-monotonic
    // effect needs (backlash 0.08 between 0.04 and 0.16: docs/diagnosis.md).
    // The signature RMS at which an effect alone lifts a within-tolerance gap to noneGap.
    s.detectThr = std::sqrt(std::max(0.0, o.noneGap * o.noneGap - 1));
    const std::size_t numSizes = o.screenSizes.size();
    say(o, fmt::format("screening {} candidate effects at {} sizes on {} training files", cands.size(), numSizes,
                       files.train.size()));
    screen(cands, files.train, nom.z0, s.detectThr, o);
    std::vector<std::size_t>& order = s.order;
    order.resize(cands.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return cands[a].screenCost < cands[b].screenCost; });
    return s;
}

}  // namespace diagnosis_internal

double detectableMagnitude(const std::vector<std::pair<double, double>>& screened, double threshold, double mMax) {
    if (!(threshold > 0)) return 0;
    double m0 = 0, s0 = 0, slope = 0;
    for (const auto& [m, s] : screened) {
        if (!(m > m0) || !std::isfinite(s)) continue;
        if (s >= threshold) return m0 + (threshold - s0) / (s - s0) * (m - m0);
        slope = (s - s0) / (m - m0);
        m0 = m;
        s0 = s;
    }
    if (!(slope > 0)) return NAN;
    const double m = m0 + (threshold - s0) / slope;
    return m <= mMax ? m : NAN;
}

LinePrediction predictAlong(const Eigen::VectorXd& a, const Eigen::VectorXd& d, bool between) {
    const double dd = d.squaredNorm();
    LinePrediction out;
    out.t = dd > 0 ? -a.dot(d) / dd : 0.0;
    if (between) out.t = std::clamp(out.t, 0.0, 1.0);
    out.cost = std::min(0.5 * (a + d).squaredNorm(), 0.5 * (a + out.t * d).squaredNorm());
    return out;
}

}  // namespace amt
