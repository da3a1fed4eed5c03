/** @file
ParameterCovariance: a covariance of named parameters — what a calibration
campaign found (studies/Campaign.h, covariance.json) — and tolerance draws
that use it (`diagnose --tolerance-from`): the keys it names drawn from it,
every other perturbable key within ±spread as before. */
#pragma once

#include "model/Parameters.h"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace amt {

/** A covariance of named parameters [SI], e.g. a calibration campaign's. */
struct ParameterCovariance {
    std::vector<std::string> keys;
    Eigen::MatrixXd covariance;  ///< keys.size() square [unit of key i · unit of key j]
    /** Index of `key` in keys, −1 if absent. */
    int indexOf(const std::string& key) const;
    /** {keys, covariance (rows)}. */
    nlohmann::json toJson() const;
    /** From toJson's form (`origin` for messages). @throws InputError naming the field and rule
    (unknown key, not square, not symmetric positive semi-definite, a non-finite entry). */
    static ParameterCovariance fromJson(const nlohmann::json& j, const std::string& origin);
};

/** A tolerance draw around p (issue 36): perturbParameters(p, seed, spread)
(studies/Synth.h), then each key of `cov` set to its value in p plus a
Gaussian draw of `cov` (x + L·z, L·Lᵀ = cov, z from a stream seeded by
`seed`), so the keys a campaign identified spread as it found and the rest
keep ±spread. A draw that breaks a cross-field rule is drawn again (up to
50 times). Returns {key: value} of the drawn values.
@throws std::runtime_error if no valid draw */
nlohmann::json perturbWithCovariance(Parameters& p, std::uint64_t seed, double spread, const ParameterCovariance& cov);

}  // namespace amt
