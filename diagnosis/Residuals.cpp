// Residuals and gaps of the diagnosis: measured − model, in σ_tot units, stacked per file.
#include "diagnosis/Stages_internal.h"

#include "core/ParallelFor.h"
#include "io/ParameterFile.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace amt::diagnosis_internal {

void say(const DiagnosisOptions& o, const std::string& s) {
    if (o.progress) o.progress(s);
}

std::vector<std::vector<double>> cellGaps(const Prepared& f, const Eigen::VectorXd& z) {
    const std::size_t n = f.file->data.numSamples(), np = f.phases.phases().size();
    std::vector<std::vector<double>> g(f.outputs.size(), std::vector<double>(np, -1));
    for (std::size_t k = 0; k < f.outputs.size(); ++k)
        for (std::size_t ph = 0; ph < np; ++ph) {
            double s = 0;
            long c = 0;
            for (std::size_t i = 0; i < n; ++i)
                if (f.phaseOf[i] == int(ph)) {
                    s += z[Eigen::Index(k * n + i)] * z[Eigen::Index(k * n + i)];
                    ++c;
                }
            if (c) g[k][ph] = std::sqrt(s / double(c));
        }
    return g;
}

double rms(const Eigen::VectorXd& z) { return z.size() ? std::sqrt(z.squaredNorm() / double(z.size())) : 0.0; }

double pooledRms(const std::vector<Eigen::VectorXd>& zs) {
    double s = 0;
    long n = 0;
    for (const auto& z : zs) {
        s += z.squaredNorm();
        n += long(z.size());
    }
    return n ? std::sqrt(s / double(n)) : 0.0;
}

Eigen::VectorXd physResiduals(const Prepared& f, const MeasuredData& sim) {
    const std::size_t n = f.file->data.numSamples();
    Eigen::VectorXd r(Eigen::Index(f.outputs.size() * n));
    for (std::size_t k = 0; k < f.outputs.size(); ++k) {
        const std::vector<double>& m = f.file->data.channel(f.outputs[k]).values;
        const std::vector<double>& s = sim.channel(f.outputs[k]).values;
        for (std::size_t i = 0; i < n; ++i) r[Eigen::Index(k * n + i)] = m[i] - s[i];
    }
    return r;
}

Eigen::VectorXd sigmaRows(const Prepared& f, const std::vector<double>& rho) {
    const std::size_t n = f.file->data.numSamples();
    Eigen::VectorXd s(Eigen::Index(f.outputs.size() * n));
    for (std::size_t k = 0; k < f.outputs.size(); ++k)
        for (std::size_t i = 0; i < n; ++i) {
            const double tol = f.sigmaTolRow[k * n + i] * (rho.empty() ? 1.0 : rho[k]);
            s[Eigen::Index(k * n + i)] = std::sqrt(f.sigmaSensor[k] * f.sigmaSensor[k] + tol * tol);
        }
    return s;
}

Eigen::VectorXd residuals(const Prepared& f, const MeasuredData& sim) {
    return physResiduals(f, sim).cwiseQuotient(sigmaRows(f));
}

Eigen::VectorXd concat(const std::vector<Eigen::VectorXd>& v) {
    Eigen::Index n = 0;
    for (const Eigen::VectorXd& x : v) n += x.size();
    Eigen::VectorXd z(n);
    Eigen::Index o = 0;
    for (const Eigen::VectorXd& x : v) {
        z.segment(o, x.size()) = x;
        o += x.size();
    }
    return z;
}

Parameters withValues(const Parameters& base, const Candidate& c, const std::vector<double>& x) {
    Parameters q = base;
    for (std::size_t k = 0; k < c.params.size(); ++k)
        setParameter(q, fmt::format("{}={:.17g}", c.params[k]->key, x[k]));
    q.validate();
    return q;
}

Eigen::VectorXd stacked(const std::vector<Prepared>& files, const Candidate* c, const std::vector<double>& x,
                        int threads, std::vector<Eigen::VectorXd>* each, std::vector<MeasuredData>* records,
                        ReplayCache* cache) {
    // The files are independent replays: in parallel (a one-parameter fit
    // has a single Jacobian column, so this is where its parallelism is).
    std::vector<Eigen::VectorXd> zs(files.size());
    std::vector<MeasuredData> recs(files.size(), MeasuredData("", {}, {}));
    std::vector<std::string> errors(files.size());
    parallelFor(int(files.size()), threads, [&](int k) {
        const Prepared& f = files[std::size_t(k)];
        try {
            const Parameters q = c ? withValues(f.params, *c, x) : f.params;
            Replayed r = replayCached(q, f, cache);
            zs[std::size_t(k)] = residuals(f, r.record);
            recs[std::size_t(k)] = std::move(r.record);
        } catch (const std::exception& e) {
            errors[std::size_t(k)] = f.file->path + ": " + e.what();
        }
    });
    for (const std::string& e : errors)
        if (!e.empty()) throw std::runtime_error(e);
    if (records) *records = std::move(recs);
    Eigen::VectorXd z = concat(zs);
    if (each) *each = zs;
    return z;
}

}  // namespace amt::diagnosis_internal
