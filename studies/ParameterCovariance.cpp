#include "studies/ParameterCovariance.h"

#include "core/InputError.h"
#include "studies/SensorModel.h"
#include "studies/Synth.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

int ParameterCovariance::indexOf(const std::string& key) const {
    const auto it = std::find(keys.begin(), keys.end(), key);
    return it == keys.end() ? -1 : int(it - keys.begin());
}

nlohmann::json ParameterCovariance::toJson() const {
    nlohmann::json rows = nlohmann::json::array();
    for (Eigen::Index i = 0; i < covariance.rows(); ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (Eigen::Index j = 0; j < covariance.cols(); ++j) row.push_back(covariance(i, j));
        rows.push_back(row);
    }
    return {{"keys", keys}, {"covariance", rows}};
}

ParameterCovariance ParameterCovariance::fromJson(const nlohmann::json& j, const std::string& origin) {
    ParameterCovariance c;
    if (!j.is_object() || !j.contains("keys") || !j["keys"].is_array())
        throw InputError(origin, 0, "keys", "missing: the list of the covariance's parameter keys");
    for (const auto& k : j["keys"]) {
        if (!k.is_string() || !Parameters::info(k.get<std::string>()))
            throw InputError(origin, 0, "keys", fmt::format("{}: not a parameter key", k.dump()));
        if (c.indexOf(k.get<std::string>()) >= 0)
            throw InputError(origin, 0, "keys", k.get<std::string>() + ": given twice");
        c.keys.push_back(k.get<std::string>());
    }
    const Eigen::Index n = Eigen::Index(c.keys.size());
    const nlohmann::json& rows = j.contains("covariance") ? j["covariance"] : nlohmann::json();
    if (!rows.is_array() || Eigen::Index(rows.size()) != n)
        throw InputError(origin, 0, "covariance", fmt::format("must be {} rows of {} numbers (one per key)", n, n));
    c.covariance.resize(n, n);
    for (Eigen::Index i = 0; i < n; ++i) {
        if (!rows[std::size_t(i)].is_array() || Eigen::Index(rows[std::size_t(i)].size()) != n)
            throw InputError(origin, 0, "covariance", fmt::format("row {}: must hold {} numbers", i + 1, n));
        for (Eigen::Index k = 0; k < n; ++k) {
            const nlohmann::json& v = rows[std::size_t(i)][std::size_t(k)];
            if (!v.is_number() || !std::isfinite(v.get<double>()))
                throw InputError(origin, 0, "covariance",
                                 fmt::format("row {}: entry {} is not a finite number", i + 1, k + 1));
            c.covariance(i, k) = v.get<double>();
        }
    }
    const double scale = c.covariance.cwiseAbs().maxCoeff() + 1e-300;
    if ((c.covariance - c.covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
        throw InputError(origin, 0, "covariance", "must be symmetric");
    if (n > 0) {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(c.covariance);
        if (es.eigenvalues().minCoeff() < -1e-9 * scale)
            throw InputError(origin, 0, "covariance", "must be positive semi-definite (a negative variance)");
    }
    return c;
}

nlohmann::json perturbWithCovariance(Parameters& p, std::uint64_t seed, double spread, const ParameterCovariance& cov) {
    const Eigen::Index n = Eigen::Index(cov.keys.size());
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);  // L·Lᵀ = cov (eigen-decomposed: semi-definite is fine)
    if (n > 0) {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov.covariance);
        L = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    }
    GaussianSource rng(seed ^ 0x9e3779b97f4a7c15ull);  // its own stream: the uniform draws stay perturbParameters'
    for (int attempt = 0; attempt < 50; ++attempt) {
        Parameters q = p;
        nlohmann::json values = perturbParameters(q, seed, spread);
        Eigen::VectorXd z(n);
        for (Eigen::Index i = 0; i < n; ++i) z[i] = rng.normal();
        const Eigen::VectorXd d = L * z;
        for (Eigen::Index i = 0; i < n; ++i) {
            const std::string& k = cov.keys[std::size_t(i)];
            Parameters::info(k)->scalar(q) = p.get(k) + d[i];
            values[k] = q.get(k);
        }
        if (!passesValidation(q)) continue;
        p = q;
        return values;
    }
    throw std::runtime_error(
        fmt::format("tolerance draw {}: no draw from the covariance passed validation in 50 tries", seed));
}

}  // namespace amt
