/** @file
IdentificationUncertainty: what a fitted value is worth on a real unit
(issue 36). The fit's own standard error s²·(JᵀJ)⁺ covers sensor noise
only; every parameter the fit does not touch is also off its nominal
value on a real unit (the documented ±5 %, or what an earlier bench found),
and the fit absorbs that error into the fitted keys.

- **Tolerance.** Each nuisance key φⱼ (default: every perturbable key of
  studies/Synth.h not fitted) is moved by its standard deviation sⱼ
  (uniform ±tol: sⱼ = tol·|φⱼ|/√3; a key of `known`: its variance) at the
  fitted point and the residuals rerun: the column Jφⱼ = Δr/sⱼ (a secant over
  the tolerance, not a derivative: it keeps the curvature a ±5 % change
  sees). The fitted values move by G = ∂x̂/∂φ = −J⁺·Jφ
  (leastSquaresSensitivity), so the covariance the tolerance gives is
  G·Σφ·Gᵀ; a key whose change leaves the residuals unchanged (not on this
  bench) has no column. The dominant nuisance keys of a fitted value are
  the largest |Gᵢⱼ|·sⱼ.
- **Misfit.** The residual RMS after the fit beyond kMisfitRms σ is more
  than noise explains: the report names the channels and phases carrying
  it (phases: studies/ShiftPhases.h, the shift's from recorded states, a
  bench's from its commands) and the noise covariance, which assumes
  independent residuals, is widened by the residuals' integrated
  autocorrelation τ = 1 + 2Σρₖ (a systematic misfit is correlated over τ
  samples: m/τ independent ones).
- **Misfit beyond the tolerance.** The tolerance also predicts the residual
  it leaves after the fit: E|r|² = (m − n) + tr(P⊥·Jφ·Σφ·Jφᵀ·P⊥), P⊥ the
  projection off J's columns. Where the residual is larger (a ±5 % change
  that acts nonlinearly, a model error), the tolerance covariance is scaled
  by κ = (|r|² − (m − n)) / tr(…) ≥ 1 (a Birge ratio on the tolerance part):
  what moved the residuals that far moved the fitted values in proportion.
- **Determined.** A value is identified only if its 3-standard-error
  interval is within kDeterminedFraction of it; else the report says the
  data do not determine it. */
#pragma once

#include "model/Parameters.h"
#include "studies/LeastSquares.h"
#include "studies/ParameterCovariance.h"

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace amt {

/** RMS residual [σ] after the fit above which it is a misfit. */
constexpr double kMisfitRms = 1.5;
/** 3 SE / |value| [-] at or below which the data determine a value. */
constexpr double kDeterminedFraction = 0.10;

/** One stretch of the stacked residuals: a channel of a file, and its samples' phase. */
struct ResidualSegment {
    std::size_t file = 0;
    std::string channel;
    std::size_t offset = 0, length = 0;  ///< rows [offset, offset + length) of the residual vector
    std::vector<std::string> phaseNames;
    std::vector<int> phaseOf;  ///< per sample: index into phaseNames, −1 outside every phase
};

/** A channel × phase cell that carries the misfit. */
struct MisfitCell {
    std::size_t file = 0;
    std::string channel, phase;
    std::size_t samples = 0;
    double rms = 0;    ///< RMS residual [σ]
    double share = 0;  ///< of the residuals' Σr² [-]
};

struct Misfit {
    bool flagged = false;
    double rms = 0;                 ///< RMS residual after the fit [σ]
    double widen = 1;               ///< factor on the noise standard errors, √τ when flagged [-]
    std::vector<MisfitCell> cells;  ///< cells above kMisfitRms, largest share first
};

/** A nuisance key's part of a fitted value's standard error. */
struct NuisanceShare {
    std::string key;
    double stdError = 0;  ///< |∂x̂/∂φ|·s_φ [unit of the fitted key]
};

struct Uncertainty {
    std::vector<std::string> nuisanceKeys;                             ///< the keys whose change moved the residuals
    std::vector<double> nuisanceSd;                                    ///< their s_φ [SI]
    Eigen::MatrixXd sensitivity;                                       ///< G = ∂x̂/∂φ (fitted × nuisance)
    Eigen::MatrixXd nuisanceCovariance;                                ///< Σφ (nuisance × nuisance)
    Eigen::MatrixXd covarianceNoise, covarianceTolerance, covariance;  ///< fitted × fitted; total = sum
    std::vector<double> stdErrorNoise, stdErrorTolerance, stdError;    ///< per fitted key
    std::vector<std::vector<NuisanceShare>> dominant;                  ///< per fitted key, the largest three
    std::vector<bool> determined;                                      ///< per fitted key
    double residualPredicted = 0;  ///< RMS residual [σ] noise and the tolerance predict after the fit
    double toleranceWiden = 1;     ///< √κ, the factor on the tolerance standard errors [-]
    Misfit misfit;
    std::vector<std::string> warnings;
};

struct UncertaintyInputs {
    const FitResult* fit = nullptr;
    Parameters point;  ///< every fitted key at fit->value, the rest at the fit's start
    /** Plain normalised residuals of a parameter set (as the fit's). Thread-safe. */
    std::function<Eigen::VectorXd(const Parameters&)> residual;
    std::vector<ResidualSegment> segments;
    double tolerance = 0;               ///< relative half-width of the unfitted keys' uniform tolerance; 0: none
    std::vector<std::string> nuisance;  ///< empty: perturbableKeys() not fitted
    const ParameterCovariance* known = nullptr;  ///< replaces ±tolerance for its keys (may be null)
    int threads = 0;
    std::function<void(const std::string&)> log;
};

/** The standard errors with tolerance and misfit (file comment). */
Uncertainty assessUncertainty(const UncertaintyInputs& in);

/** The misfit of residuals r cut into segments (file comment). */
Misfit assessMisfit(const Eigen::VectorXd& r, const std::vector<ResidualSegment>& segments);

}  // namespace amt
