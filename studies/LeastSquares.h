/** @file
LeastSquares: the one fitting layer of the project — bounded, robust
nonlinear least squares on an expensive residual (each evaluation is one or
more simulations), used by `amtsim identify` (parameters) and `amtsim
diagnose` (effect parameters).

Method: Levenberg–Marquardt of Eigen (unsupported/Eigen/LevenbergMarquardt,
Debian libeigen3-dev) on unbounded internal variables z with the bounded
physical values x = lo + (hi − lo)·(1 + sin z)/2 (the MINUIT transform; a
parameter with lo = hi = ±inf is left unbounded). The Jacobian is a forward
difference with step `relativeStep·(hi − lo)` (or ·max(|x|, scale) when
unbounded), its columns evaluated in parallel threads. A robust loss ρ
replaces each residual r by sign(r)·√(2ρ(r)) so the minimised cost is Σρ(rᵢ):
Huber ρ = r²/2 for |r| ≤ c, c|r| − c²/2 beyond; Cauchy ρ = c²/2·ln(1 + (r/c)²).

Uncertainty: at the solution the physical Jacobian J (∂r/∂x, plain residuals)
gives the covariance s²·(JᵀJ)⁻¹ with s² = Σr²/(m − n) (the residuals should
be normalised by the sensor σ, then s² ≈ 1 for a right model); standard
errors, the correlation matrix and the condition number of the scaled JᵀJ.
A parameter is flagged not identifiable when a singular value of the scaled
Jacobian is below 1e-6 of the largest or a correlation exceeds 0.95 in
magnitude. */
#pragma once

#include "core/ParallelFor.h"

#include <Eigen/Dense>

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace amt {

/** One fitted parameter (physical units). */
struct FitParameter {
    std::string name;  ///< e.g. a parameter key `actuator.bvp`
    double initial;    ///< starting value, inside [lower, upper]
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
    double scale = 1;  ///< typical magnitude, for unbounded steps and scaling
};

struct FitOptions {
    enum class Loss { Linear, Huber, Cauchy };
    Loss loss = Loss::Linear;
    double lossScale = 3;        ///< c of the robust loss, in residual units (σ when normalised)
    int maxEvaluations = 60;     ///< residual evaluations (Jacobian columns included)
    double relativeStep = 1e-3;  ///< finite-difference step, fraction of the bound range
    double tolerance = 1e-6;     ///< relative cost and step tolerance
    int threads = 0;             ///< Jacobian columns in parallel; 0 = all cores
    /// Called after each accepted iteration: (evaluations so far, cost).
    std::function<void(int, double)> progress;
};

/** The residual vector for physical values x (fixed length m). Must be
thread-safe. Throwing makes the point infeasible (a large residual). */
using ResidualFunction = std::function<Eigen::VectorXd(const std::vector<double>& x)>;

struct FitResult {
    std::vector<std::string> names;
    std::vector<double> initial, value, stdError;
    Eigen::MatrixXd correlation;     ///< n × n
    double costInitial = 0;          ///< ½Σρ(r) at the start
    double cost = 0;                 ///< ½Σρ(r) at the solution
    double rmsInitial = 0, rms = 0;  ///< √(Σr²/m) of the plain residuals
    Eigen::VectorXd residualsInitial, residuals;
    int evaluations = 0;  ///< residual evaluations in all
    int iterations = 0;
    bool converged = false;
    std::string status;                 ///< the optimiser's stop reason
    double conditionNumber = 0;         ///< of the scaled JᵀJ
    std::vector<bool> identifiable;     ///< per parameter
    std::vector<std::string> warnings;  ///< identifiability and bound warnings, one line each
    Eigen::MatrixXd jacobian;           ///< ∂r/∂x of the plain residuals at the solution (m × n)
    Eigen::MatrixXd covariance;         ///< s²·(JᵀJ)⁺ (n × n), the noise part of the uncertainty
    int dof() const { return int(residuals.size()) - int(value.size()); }
};

/** The bound of [lower, upper] that `value` lies at, within 1e-3 of the
range (FitResult's bound warning uses it): −1 lower, +1 upper, 0 neither. */
int boundSide(double value, double lower, double upper);

/** One Levenberg–Marquardt step on the quadratic model gᵀδ + ½δᵀHδ of a cost
at x, within the box [lo, hi]: a parameter at its bound whose gradient g
pushes it outwards is held there (the active set), the step
(H + λ·diag(H))δ = −g is solved for the others (Marquardt's scaling: λ is
dimensionless) and the new point clamped to the box. For fits whose
residual is too costly for fitLeastSquares's finite differences (the
diagnosis's calibrated fits update their Jacobian by Broyden). Returns the
new point. */
Eigen::VectorXd dampedBoundedStep(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double lambda,
                                  const Eigen::VectorXd& x, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);

/** How the least-squares solution of J moves with columns Jn of other
inputs: −J⁺·Jn (n × k), the pseudo-inverse J⁺ of the column-scaled J
truncated as the fit's covariance is (singular values below 1e-6 of the
largest dropped). Row i, column j: ∂x̂ᵢ/∂uⱼ when the residuals change by
Jn·Δu (linearised). */
Eigen::MatrixXd leastSquaresSensitivity(const Eigen::MatrixXd& J, const Eigen::MatrixXd& Jn);

/** Minimises ½Σρ(rᵢ(x)) over the bounded parameters. @throws
std::invalid_argument for bad bounds or an initial value outside them, and
std::runtime_error if the initial point cannot be evaluated. */
FitResult fitLeastSquares(const std::vector<FitParameter>& params, const ResidualFunction& residuals,
                          const FitOptions& options = {});

}  // namespace amt
