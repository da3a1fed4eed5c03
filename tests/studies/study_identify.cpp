// Identification on the whole model (label `study`: ~10 runs of the full
// Fig. 8 upshift, about a minute): the main-shaft stiffness from the vehicle
// channels of the default run, the model driven by the record's T_e, p_cp,
// i_1, i_2 (studies/Replay.h), every other parameter at the truth's value.
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/Identification.h"
#include "studies/Synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

TEST(IdentifyStudy, ShaftStiffnessOnTheWholeModelFromVehicleData) {
    const amt::Scenario sc =
        amt::Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2.yaml");
    amt::Parameters truth = amt::Parameters::defaults();
    amt::perturbParameters(truth, 1);  // kcg −4.3 %
    amt::SynthOptions so;
    so.origin = "upshift_1_2.csv";
    const amt::MeasuredData d = amt::synthesize(truth, sc, so).data;  // vehicle channels, 5 ms
    amt::Parameters start = truth;
    start.drivetrain.kcg = amt::Parameters::defaults().drivetrain.kcg;
    amt::IdentifyOptions o;
    o.keys = {"drivetrain.kcg"};
    o.fit.threads = 2;
    o.fit.maxEvaluations = 20;
    const amt::IdentifyResult r = amt::identifyParameters(start, sc, {d}, o);
    std::printf("kcg: truth %.7g, start %.7g, fitted %.7g (%+.4f %%), %d evaluations, %.1f s\n", truth.drivetrain.kcg,
                start.drivetrain.kcg, r.fit.value[0], 100 * (r.fit.value[0] / truth.drivetrain.kcg - 1),
                r.fit.evaluations, r.wallSeconds);
    EXPECT_FALSE(r.setups[0].scenario.rig.has_value());  // the driveline
    EXPECT_TRUE(r.fit.identifiable[0]);
    EXPECT_LT(std::abs(r.fit.value[0] / truth.drivetrain.kcg - 1), 0.02);
    EXPECT_LT(r.fit.rms, 0.1 * r.fit.rmsInitial);
}
