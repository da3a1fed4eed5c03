// The paper's upshift scenario and its effective parameters, shared by the
// data tests (replay, synth, signatures, shift phases).
#pragma once

#include "io/Scenario.h"
#include "model/Parameters.h"

#include <string>

namespace amt::testing {

/** examples/scenarios/upshift_1_2.yaml, optionally cut to `duration` [s] (> 0). */
inline Scenario paperUpshift(double duration = 0) {
    Scenario sc = Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2.yaml");
    if (duration > 0) sc.duration = duration;
    return sc;
}

/** Defaults with the scenario's overrides, validated. */
inline Parameters paramsOf(const Scenario& sc) {
    Parameters p = Parameters::defaults();
    sc.applyParameterOverrides(p);
    p.validate();
    return p;
}

}  // namespace amt::testing
