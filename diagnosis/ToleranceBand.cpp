// Tolerance band: the spread σ_tol the nominal parameters' tolerance gives, per file × output × phase,
// from perturbed replays of each file (studies/Synth.h perturbParameters), and the draws' event offsets.
#include "diagnosis/Stages_internal.h"

#include "core/ParallelFor.h"
#include "studies/ParameterCovariance.h"
#include "studies/Synth.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace amt {

namespace diagnosis_internal {

namespace {

/** Replays every file's tolerance draws (job k·S + s: draw s of file k) into `tolDev`; returns each job's events. */
std::vector<std::map<std::string, double>> runDraws(const std::vector<Prepared>& prep,
                                                    std::vector<std::vector<Eigen::VectorXd>>& tolDev,
                                                    const DiagnosisOptions& o) {
    const int S = std::max(1, o.toleranceSamples), jobs = int(prep.size()) * o.toleranceSamples;
    std::vector<std::map<std::string, double>> evD(std::size_t(std::max(0, jobs)));
    tolDev.assign(prep.size(), std::vector<Eigen::VectorXd>(std::size_t(std::max(0, o.toleranceSamples))));
    parallelFor(jobs, o.threads, [&](int job) {
        const std::size_t k = std::size_t(job / S);
        const int s = job % S;
        const Prepared& f = prep[k];
        Parameters q = f.params;
        try {
            if (o.toleranceCovariance.keys.empty())
                perturbParameters(q, o.toleranceSeed + std::uint64_t(s), o.toleranceSpread);
            else
                perturbWithCovariance(q, o.toleranceSeed + std::uint64_t(s), o.toleranceSpread, o.toleranceCovariance);
        } catch (const std::runtime_error&) {
            return;  // no valid draw: it contributes nothing
        }
        MeasuredData rec("", {}, {});
        try {
            rec = replayCached(q, f, o.cache.get()).record;
        } catch (const std::exception&) {
            return;  // a draw the manoeuvre cannot run contributes nothing
        }
        const std::size_t n = f.file->data.numSamples();
        Eigen::VectorXd& dev = tolDev[k][std::size_t(s)];  // sim_draw − sim_nominal, stacked like the rows
        dev.resize(Eigen::Index(f.outputs.size() * n));
        for (std::size_t c = 0; c < f.outputs.size(); ++c) {
            const auto& a = rec.channel(f.outputs[c]).values;
            const auto& b = f.nominal.channel(f.outputs[c]).values;
            for (std::size_t i = 0; i < n; ++i) dev[Eigen::Index(c * n + i)] = a[i] - b[i];
        }
        evD[std::size_t(job)] = eventsOfRecord(rec, f.params.actuator);
    });
    return evD;
}

/** File k's σ_tol per output × phase and per row, its draws' event offsets and its event checks. */
void bandOfFile(Prepared& f, std::size_t k, const std::vector<std::vector<Eigen::VectorXd>>& tolDev,
                const std::vector<std::map<std::string, double>>& evD, const DiagnosisOptions& o) {
    const int S = std::max(1, o.toleranceSamples);
    const std::size_t n = f.file->data.numSamples();
    // Each cell's RMS over the draws, summed in draw order (not in
    // completion order: the report must not depend on thread timing).
    std::vector<std::vector<double>> sum(f.sigmaTol.size(), std::vector<double>(f.phases.phases().size(), 0.0));
    std::vector<std::vector<long>> cnt(f.sigmaTol.size(), std::vector<long>(f.phases.phases().size(), 0));
    for (int s = 0; s < o.toleranceSamples; ++s) {
        const Eigen::VectorXd& dev = tolDev[k][std::size_t(s)];
        if (dev.size() == 0) continue;  // a failed draw
        for (std::size_t c = 0; c < sum.size(); ++c)
            for (std::size_t i = 0; i < n; ++i)
                if (f.phaseOf[i] >= 0) {
                    sum[c][std::size_t(f.phaseOf[i])] += dev[Eigen::Index(c * n + i)] * dev[Eigen::Index(c * n + i)];
                    ++cnt[c][std::size_t(f.phaseOf[i])];
                }
        const std::size_t job = k * std::size_t(S) + std::size_t(s);
        for (const auto& [name, tn] : f.nominalEvents) {
            const auto it = evD[job].find(name);
            f.drawEventOffsets[name].push_back(it == evD[job].end() ? NAN : it->second - tn);
        }
    }
    for (std::size_t c = 0; c < sum.size(); ++c)
        for (std::size_t ph = 0; ph < sum[c].size(); ++ph)
            if (cnt[c][ph]) f.sigmaTol[c][ph] = std::sqrt(sum[c][ph] / double(cnt[c][ph]));
    f.sigmaTolRow = localToleranceBand(f.sigmaTol, f.phaseOf, tolDev[k], o.toleranceWindow);
    f.eventChecks = checkEvents(f.measuredEvents, f.nominalEvents, f.drawEventOffsets, sampleInterval(f));
}

}  // namespace

std::vector<std::vector<Eigen::VectorXd>> toleranceBand(std::vector<Prepared>& prep, const DiagnosisOptions& o) {
    std::vector<std::vector<Eigen::VectorXd>> tolDev;  // [file][draw], empty if the draw failed
    say(o, fmt::format(
               "tolerance band: {} perturbed replays per file (±{:g} %{})", o.toleranceSamples, 100 * o.toleranceSpread,
               o.toleranceCovariance.keys.empty()
                   ? ""
                   : fmt::format("; {} key(s) from the campaign's covariance", o.toleranceCovariance.keys.size())));
    for (Prepared& f : prep) f.sigmaTol.assign(f.outputs.size(), std::vector<double>(f.phases.phases().size(), 0.0));
    const std::vector<std::map<std::string, double>> evD = runDraws(prep, tolDev, o);
    for (std::size_t k = 0; k < prep.size(); ++k) bandOfFile(prep[k], k, tolDev, evD, o);
    return tolDev;
}

}  // namespace diagnosis_internal

std::vector<double> localToleranceBand(const std::vector<std::vector<double>>& cellSigma,
                                       const std::vector<int>& phaseOf, const std::vector<Eigen::VectorXd>& drawDev,
                                       int window) {
    const std::size_t n = phaseOf.size(), outputs = cellSigma.size();
    std::vector<double> row(outputs * n, 0.0);
    for (std::size_t k = 0; k < outputs; ++k)
        for (std::size_t i = 0; i < n; ++i)
            if (phaseOf[i] >= 0) row[k * n + i] = cellSigma[k][std::size_t(phaseOf[i])];
    if (window <= 0) return row;
    for (std::size_t k = 0; k < outputs; ++k)
        for (std::size_t i = 0; i < n; ++i) {
            if (phaseOf[i] < 0) continue;
            const std::size_t lo = i >= std::size_t(window) ? i - std::size_t(window) : 0;
            const std::size_t hi = std::min(n - 1, i + std::size_t(window));
            double s2 = 0;
            long m = 0;
            for (const Eigen::VectorXd& d : drawDev) {
                if (d.size() != Eigen::Index(outputs * n)) continue;  // a failed draw
                for (std::size_t j = lo; j <= hi; ++j)
                    if (phaseOf[j] == phaseOf[i]) {
                        s2 += d[Eigen::Index(k * n + j)] * d[Eigen::Index(k * n + j)];
                        ++m;
                    }
            }
            if (m) row[k * n + i] = std::max(row[k * n + i], std::sqrt(s2 / double(m)));
        }
    return row;
}

}  // namespace amt
