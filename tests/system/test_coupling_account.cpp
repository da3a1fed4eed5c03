// The coupling check (core/CouplingAccount.h) can fail where the energy
// balance cannot: the balance books the chambers' area mismatch and the
// clutch lever from the very forces they balance, so a force with a wrong
// sign still closes it. A gear actuator stroked left → neutral → right by
// two pressure sources, once as built and once with the tappets' inner-face
// force mis-signed (Ati → −Ati in the force element only, the chambers'
// volume law and wall areas as declared): the balance closes in both, the
// coupling residual only in the first. And on the default run the check
// closes at every port, the lever's included.
#include "core/Simulation.h"
#include "model/ElementParams.h"
#include "model/GearActuator.h"
#include "studies/ScenarioRun.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace amt;

namespace {

struct StrokeRun {
    double balanceRelative = 0, couplingRelative = 0, strokeFrom = 0, strokeTo = 0;
    CouplingAccount coupling{{}};
};

StrokeRun stroke(bool misSigned) {
    const Parameters P = Parameters::defaults();
    Plant plant(1.0);
    ActuatorParams a = P.actuator;
    const ActuatorChambersParams cp = actuatorChambersParams(P);  // volume laws and wall areas as declared
    if (misSigned) a.Ati = -a.Ati;                                // the planted sign error, in the force only
    GearActuator act(plant, a, cp, makeChamberOil(OilModel(P.oil)), GearActuatorSpec{});
    // Pressure sources through laminar restrictors: p1 rises at 0.02 s, p2 falls at 0.15 s.
    const double P0 = 3e6, G = 2e-10;
    auto ref = [P0](int k, double t) {
        const double u = std::clamp((t - (k == 1 ? 0.02 : 0.15)) / 5e-3, 0.0, 1.0);
        return k == 1 ? P0 * u : P0 * (1 - u);
    };
    const GearActuator* ap = &act;
    for (int k = 1; k <= 2; ++k)
        act.setInflow(k, [ap, ref, G, k](const State& st) {
            return G *
                   (ref(k, st.getTime()) - ap->getPressure(st, k == 1 ? ActuatorChambers::P1 : ActuatorChambers::P2));
        });
    plant.addBreakpoints({0.02, 0.025, 0.15, 0.155});
    State s = plant.finalize();
    plant.updAux().applyZWeights(s);
    act.initialize(s, a.x1_min, a.x1_min, 0.0, {{0, P0, 0, P0}});
    const EnergyAccount e0 = plant.getEnergy(s);
    SolverOptions o;
    o.accuracy = 1e-6;
    o.outputDt = 1e-4;
    Simulation sim(plant.getSystem(), o);
    StrokeRun r;
    r.coupling = CouplingAccount(plant.getCouplingPorts());
    r.strokeFrom = act.getPistonPosition(s);
    sim.run(s, 0.3, [&r](const State& st) { r.coupling.sample(st); });
    r.strokeTo = act.getPistonPosition(s);
    r.balanceRelative = plant.getEnergy(s).relativeResidual(e0);
    r.couplingRelative = r.coupling.relativeResidual();
    return r;
}

}  // namespace

TEST(CouplingAccount, APlantedSignErrorFailsTheCouplingCheckButNotTheBalance) {
    for (bool misSigned : {false, true}) {
        const StrokeRun r = stroke(misSigned);
        std::printf("%s: stroke %.4f -> %.4f m, balance relative residual %.3g, coupling relative residual %.3g\n",
                    misSigned ? "mis-signed Ati" : "as built", r.strokeFrom, r.strokeTo, r.balanceRelative,
                    r.couplingRelative);
        for (const CouplingAccount::Term& t : r.coupling.getTerms())
            std::printf("  %-14s %s %.6g J, %s %.6g J, residual %.3g J\n", t.label.c_str(), t.sideA.c_str(), t.workA,
                        t.sideB.c_str(), t.workB, t.residual);
        EXPECT_GT(std::abs(r.strokeTo - r.strokeFrom), 1e-3);  // the piston did move
        EXPECT_LT(r.balanceRelative, 1e-5);                    // the balance closes either way
        if (misSigned)
            EXPECT_GT(r.couplingRelative, 1e-2);
        else
            EXPECT_LT(r.couplingRelative, 1e-12);
    }
}

TEST(CouplingAccount, DefaultRunClosesAtEveryPort) {
    const Scenario sc = Scenario::loadFile(AMT_SOURCE_DIR "/examples/scenarios/upshift_1_2.yaml");
    Parameters p = Parameters::defaults();
    sc.applyParameterOverrides(p);
    p.validate();
    const ScenarioRunResult r = runScenario(p, sc);
    const auto& c = r.summary.at("energy").at("coupling");
    std::printf("%s\n", c.dump(2).c_str());
    EXPECT_LT(c.at("relative_residual").get<double>(), 1e-12);
    for (const char* port : {"chamber_p_1", "chamber_p_2", "chamber_p_1i", "chamber_p_2i", "clutch_lever"})
        EXPECT_TRUE(c.at("ports").contains(port)) << port;
    // The lever lifts the plate while the clutch opens and lets it down again: work flows both ways.
    EXPECT_GT(std::abs(c.at("ports").at("clutch_lever").at("plate_work_J").get<double>()), 0);
    EXPECT_GT(c.at("throughput_J").get<double>(), 0.1);
}
