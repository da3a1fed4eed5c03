/** @file
Identification: model parameters fitted to measured data (`amtsim
identify`, paper Section III: "numerical estimation based on least square
optimization", sub-system by sub-system on bench and vehicle data).

Each data file is replayed through the chosen subsystem
(studies/SubsystemReplay.h) — or the whole model — at its own sample times;
the residual of a fitted channel c at sample i is (y_sim − y_meas)/σ_c, all
channels of all files stacked. σ_c is the sidecar's σ (io/MeasuredData.h),
else the default scale: the channel's sensor σ of studies/SensorModel.h
(sqrt(σ² + q²/12)), else 1 % of the channel's measured range (1 SI unit for
a flat channel). Fitted channels are the data's continuous channels that the
run produces, minus the boundary channels it imposes and the commanded
inputs (T_e T_w p_cp i_1 i_2). The fit is studies/LeastSquares (bounded
Levenberg–Marquardt, Huber loss by default, c = 3 σ), with the bounds of
Parameters::fitRange from each key's rule and starting value. */
#pragma once

#include "io/MeasuredData.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/IdentificationUncertainty.h"
#include "studies/LeastSquares.h"
#include "studies/ScenarioRun.h"
#include "studies/SubsystemReplay.h"
#include "studies/Synth.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace amt {

struct IdentifyOptions {
    std::vector<std::string> keys;                   ///< parameter keys to fit (`--fit`)
    SubsystemKind subsystem = SubsystemKind::Whole;  ///< `--subsystem`
    FitOptions fit = [] {
        FitOptions o;
        o.loss = FitOptions::Loss::Huber;
        return o;
    }();
    /// Relative half-width [-] of the uniform tolerance of every parameter not
    /// fitted (`--tolerance`; studies/IdentificationUncertainty.h); 0: noise only.
    double tolerance = kPerturbSpread;
    /// Nuisance keys (`--nuisance`); empty: every perturbable key not fitted of the
    /// sections the plant is built from (a gearbox bench: valve, pipeline, oil,
    /// actuator, gearbox; a clutch bench: clutch, oil, drivetrain; the driveline: all).
    std::vector<std::string> nuisance;
    /// Keys whose uncertainty is known (a campaign's earlier steps): their covariance replaces ±tolerance.
    ParameterCovariance known;
    /** Progress lines (e.g. to stderr); may be empty. */
    std::function<void(const std::string&)> log;
};

/** One fitted channel of one file. */
struct ChannelFit {
    std::size_t file = 0;  ///< index into the data files
    std::string channel;
    double sigma = 0;         ///< residual scale [SI]
    std::string sigmaSource;  ///< "sidecar" | "sensor model" | "1 % of range"
    std::size_t samples = 0;
    double rmsBefore = 0, rmsAfter = 0;  ///< RMS of (y_sim − y_meas) [SI]
};

struct IdentifyResult {
    FitResult fit;
    std::vector<std::string> units;                 ///< per key
    std::vector<std::pair<double, double>> bounds;  ///< per key [SI]
    std::vector<ChannelFit> channels;
    std::vector<std::string> files;  ///< data origins
    SubsystemKind subsystem = SubsystemKind::Whole;
    std::vector<SubsystemSetup> setups;            ///< per file
    std::vector<ScenarioRunResult> before, after;  ///< runs at the start and the fitted values, per file
    Parameters start, fitted;                      ///< fitted: identified keys at their fitted values
    Uncertainty uncertainty;                       ///< standard errors with tolerance and misfit
    double tolerance = 0;                          ///< IdentifyOptions::tolerance used
    double wallSeconds = 0;

    /** Key j is identified: identifiable and determined (its value is reported and written). */
    bool identified(std::size_t j) const { return fit.identifiable[j] && uncertainty.determined[j]; }

    /** identify.json (see docs/identify.md). */
    nlohmann::json toJson() const;
    /** identify.md: a short report for an engineer. */
    std::string toMarkdown() const;
    /** params.yaml: the identifiable fitted keys, nested by section,
    loadable with --params; a key that is not identifiable is a comment. */
    std::string paramsYaml() const;
};

/** Fits `o.keys` starting from `start` (validated; includes the scenario's
overrides). @throws InputError (bad key, missing channels, nothing to fit),
std::runtime_error if the start cannot be simulated */
IdentifyResult identifyParameters(const Parameters& start, const Scenario& base, const std::vector<MeasuredData>& data,
                                  const IdentifyOptions& o);

}  // namespace amt
