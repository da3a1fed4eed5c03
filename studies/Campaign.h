/** @file
Campaign: a unit calibrated bench by bench (`amtsim calibrate`, issue 36),
in the paper's order (Section III): valve and pipeline on the blocked valve
bench → actuator mechanics → clutch actuator → clutch dyno → drivetrain
speeds. Each step fits its own keys (studies/Identification.h) from the
values the earlier steps found, their covariance standing in for the ±5 %
tolerance of those keys (IdentifyOptions::known); every other key keeps its
tolerance. A step's fitted values θ err by G·e_φ + noise (G = ∂θ̂/∂φ,
studies/IdentificationUncertainty.h), so the campaign's covariance grows by
the block Cov(θ) of the step and the cross block Cov(θ, K) = √κ·G_K·P_KK
with the keys K found before (one way: a later bench does not refine an
earlier key). An identified value is combined with its own prior, the
nominal ± tolerance/√3 (C' = (P0⁻¹ + C⁻¹)⁻¹; a bench that sees a key less
sharply than its tolerance does not loosen it). A value the data do not determine (its 3-SE interval beyond
10 %) is left at its start and out of the covariance: it keeps ±5 %.

The campaign file (YAML; paths relative to it):

    name: unit_41                     # optional
    params: start.yaml                # optional starting parameter file
    tolerance: 0.05                   # optional, the unfitted keys' ±tolerance
    steps:
      - name: valve and pipeline      # optional
        scenario: valve_step.yaml     # the bench (a `model:` scenario) or a driveline scenario
        subsystem: gearbox            # optional: gearbox | clutch | drivetrain
        data: [valve_step.csv]        # records of the unit on that bench
        fit: [valve.kf, pipeline.beta_p]
        nuisance: [...]               # optional, IdentifyOptions::nuisance
        max_evals: 60                 # optional

Rules (each broken one is `FILE:LINE: KEY: RULE`, before anything runs): a
known top-level and step key only, at least one step, each step's scenario
and data readable, its fit keys fittable and fitted in no other step, and
the steps in the paper's order of their plants (campaignStage). */
#pragma once

#include "io/MeasuredData.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/Identification.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace amt {

/** The paper's order of the benches: 0 valve and pipeline, 1 actuator mechanics (gear actuator
benches), 2 clutch actuator, 3 clutch dyno, 4 drivetrain (the driveline). */
int campaignStage(const Scenario& sc, SubsystemKind sub);
/** "valve and pipeline", "actuator mechanics", "clutch actuator", "clutch dyno", "drivetrain". */
const char* campaignStageName(int stage);

struct CampaignStep {
    std::string name;
    int line = 0;  ///< in the campaign file
    Scenario scenario;
    SubsystemKind subsystem = SubsystemKind::Whole;
    std::vector<MeasuredData> data;
    std::vector<std::string> fit, nuisance;
    int maxEvaluations = 60;
    int stage = 0;  ///< campaignStage
};

struct Campaign {
    std::string origin, name;
    Parameters start;  ///< defaults → params file, validated
    double tolerance = kPerturbSpread;
    std::vector<CampaignStep> steps;
    /** Reads and checks the whole campaign, its scenarios and records. @throws InputError */
    static Campaign loadFile(const std::string& path);
};

struct CampaignResult {
    Parameters calibrated;                  ///< start with every identified key at its value
    ParameterCovariance covariance;         ///< of the identified keys [SI]
    std::vector<std::string> unidentified;  ///< fitted but not identified: start kept, ±tolerance
    std::vector<IdentifyResult> steps;
    double tolerance = kPerturbSpread;
    /** params.yaml: the identified keys nested by section, each with its standard error. */
    std::string paramsYaml() const;
    /** covariance.json: keys, values, units, std_errors, covariance, unidentified, tolerance. */
    nlohmann::json covarianceJson() const;
    /** campaign.json: per step its plant, keys and identify.json. */
    nlohmann::json toJson(const Campaign& c) const;
    std::string toMarkdown(const Campaign& c) const;
};

/** Runs the steps in order (file comment). */
CampaignResult runCampaign(const Campaign& c, int threads, const std::function<void(const std::string&)>& log);

}  // namespace amt
