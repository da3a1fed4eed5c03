// The whole plant's energy balance (issue 5): inputs = Δstored + dissipated
// with the boundary at the real inputs (engine and load torques, p_cp on the
// clutch piston, the valves' supply/tank ports and solenoids), every store
// and loss of valves, lines and chambers booked inside. Checked on the
// default run, on a valve bench, on a pipeline alone, and for convergence
// with the integrator's accuracy.
#include "core/SimTKUsing.h"
#include "rigs/ValveBench.h"
#include "studies/ScenarioRun.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

using namespace amt;

namespace {

ScenarioRunResult runDefault(double accuracy) {
    const Scenario sc = Scenario::loadFile(AMT_SOURCE_DIR "/examples/scenarios/upshift_1_2.yaml");
    Parameters p = Parameters::defaults();
    sc.applyParameterOverrides(p);
    p.solver.accuracy = accuracy;
    p.validate();
    return runScenario(p, sc);
}

const EnergyTerm* find(const EnergyAccount& e, const std::string& label) {
    for (const EnergyTerm& t : e.terms)
        if (t.label == label) return &t;
    return nullptr;
}

double term(const EnergyAccount& e, const std::string& label) {
    const EnergyTerm* t = find(e, label);
    return t ? t->value : NAN;
}

/** Σ of the breakdown equals the channel totals the balance uses. */
void expectBreakdownAddsUp(const EnergyAccount& e) {
    double in = 0, ex = 0, loss = 0, stored = 0;
    for (const EnergyTerm& t : e.terms) {
        if (t.kind == EnergyTerm::Kind::Store)
            stored += t.value;
        else if (t.kind == EnergyTerm::Kind::Impulse)
            loss += t.value;
        else if (t.channel == EnergyChannel::Input)
            in += t.value;
        else if (t.channel == EnergyChannel::Exchange)
            ex += t.value;
        else
            loss += t.value;
    }
    const double tol = 1e-12 * (std::abs(e.inputWork) + e.dissipated() + 1);
    EXPECT_NEAR(in, e.boundaryWork, tol);
    EXPECT_NEAR(ex, e.exchangeWork, tol);
    EXPECT_NEAR(in + ex, e.inputWork, tol);
    EXPECT_NEAR(loss, e.dissipated(), tol);
    // Labelled stores are the registered (non-Simbody) part of the totals.
    EXPECT_LE(stored, e.stored() + tol);
}

}  // namespace

// The acceptance: the default run closes to 1e-3 of its throughput.
// Stronger: the residual is also far below the hydraulic work alone (the
// supply's 64 J), which the old boundary at the chamber inflow missed by
// 0.3 J (valve, line and sensing-chamber energies unbooked).
TEST(EnergyBalance, DefaultRunClosesOverTheWholeDriveline) {
    const ScenarioRunResult r = runDefault(1e-6);
    const EnergyAccount &e0 = r.initialEnergy, &e1 = r.finalEnergy;
    const double res = e1.residual(e0), rel = e1.relativeResidual(e0);
    std::printf(
        "default run: input %.6f J (boundary %.6f, exchange %.6f), stored change %.6f J, losses %.6f J, "
        "throughput %.3f J, residual %.3g J, relative %.3g\n",
        e1.inputWork, e1.boundaryWork, e1.exchangeWork, e1.stored() - e0.stored(), e1.dissipated(), e1.throughput(e0),
        res, rel);
    for (const char* k : {"T_e_work", "T_w_work", "clutch_pressure_work", "supply_work", "solenoid_work",
                          "valve_throttling_loss", "valve_sensing_loss", "valve_flow_force_loss", "valve_damping_loss",
                          "line_loss", "chamber_orifice_loss", "compressibility_work"})
        std::printf("  %-24s %.6g J\n", k, term(e1, k));
    EXPECT_LE(rel, 1e-3);
    const double supply = term(e1, "supply_work");
    EXPECT_GT(supply, 10.0);  // the valves did deliver oil
    EXPECT_LT(std::abs(res), 1e-4 * supply);
    // Signs of the boundary: the engine drives, the road load takes.
    EXPECT_GT(term(e1, "T_e_work"), 0);
    EXPECT_LT(term(e1, "T_w_work"), 0);
    EXPECT_GT(term(e1, "valve_throttling_loss"), 0);
    EXPECT_GT(term(e1, "line_loss"), 0);
    EXPECT_GT(term(e1, "chamber_orifice_loss"), 0);
    expectBreakdownAddsUp(e1);
    // summary.json carries the same numbers and the boundary text.
    const auto& j = r.summary.at("energy");
    EXPECT_DOUBLE_EQ(j.at("residual_J").get<double>(), res);
    EXPECT_DOUBLE_EQ(j.at("supply_work_J").get<double>(), supply);
    EXPECT_NE(j.at("boundary").get<std::string>().find("supply_work"), std::string::npos);
    for (const char* k : {"valve_spring_final_J", "line_capacitive_final_J", "line_inductive_final_J",
                          "chamber_fluid_final_J", "valve_sensing_fluid_final_J", "throughput_J"})
        EXPECT_TRUE(j.contains(k)) << k;
}

// Tightening the integrator shrinks the residual: it is the integration
// error, not a term left out.
TEST(EnergyBalance, ResidualShrinksWithTighterAccuracy) {
    double prev = 0;
    double first = 0;
    // Three decades apart: a decade or two is within the residual's scatter
    // (1e-7 → 1e-8 shrank it 2.7×, 1e-6 → 1e-7 6×, on the tree before the
    // contacts' apex witness was watched only while disarmed).
    for (double acc : {1e-5, 1e-8}) {
        const ScenarioRunResult r = runDefault(acc);
        const double res = std::abs(r.finalEnergy.residual(r.initialEnergy));
        std::printf("accuracy %.0e: residual %.3g J, relative %.3g, %ld steps\n", acc, res,
                    r.finalEnergy.relativeResidual(r.initialEnergy), r.stats.steps);
        EXPECT_LE(r.finalEnergy.relativeResidual(r.initialEnergy), 1e-3);
        if (acc == 1e-5) first = res;
        prev = res;
    }
    EXPECT_LT(prev, 0.1 * first);
}

namespace {

/** Valve → line → blocked chamber with a leak, the current stepped so the
spool fills, hits its upper stop, meters, dumps and hits it again. */
struct BenchRun {
    EnergyAccount e0, e1;
    int impacts = 0;
    double steadySupply = 0, steadyLosses = 0;  // instantaneous powers at the end [W]
    long steps = 0;
};

BenchRun runBench(double accuracy) {
    const Parameters P = Parameters::defaults();
    ValveBenchOptions o;
    o.leakConductance = 1e-12;  // 3 cm³/s at 3 MPa: the steady state keeps a supply flow
    const auto current = [](double t) {
        if (t < 0.005) return 0.0;
        if (t < 0.040) return 2.5;  // spool driven onto xv_max
        if (t < 0.080) return 1.2;  // metering near 1.9 MPa
        if (t < 0.110) return 0.3;  // below the dead zone: dumps to tank
        return 1.5;                 // fills again and settles near 2.9 MPa
    };
    ValveBench b(P, current, o);
    b.getPlant().addBreakpoints({0.005, 0.040, 0.080, 0.110});
    State s = b.makeInitialState();
    SolverOptions so;
    so.accuracy = accuracy;
    so.outputDt = 1e-3;
    so.maxStep = 1e-4;
    BenchRun r;
    r.e0 = b.getPlant().getEnergy(s);
    Simulation sim(b.getPlant().getSystem(), so);
    r.steps = sim.run(s, 0.4, [](const State&) {}).steps;
    r.e1 = b.getPlant().getEnergy(s);
    r.impacts = b.getValve().getNumImpacts();
    b.getPlant().getSystem().realize(s, Stage::Acceleration);
    const PressureControlValve& v = b.getValve();
    r.steadySupply = v.getSupplyPower(s) + v.getTankPower(s);
    r.steadyLosses = v.getMeteringLoss(s) + v.getSensingLoss(s) + b.getPipeline().getDissipatedPower(s) +
                     b.getLeakFlow(s) * (b.getChamberPressure(s) - P.valve.p0);
    return r;
}

}  // namespace

TEST(EnergyBalance, ValveBenchBalances) {
    const BenchRun r = runBench(1e-8);
    const EnergyAccount &e0 = r.e0, &e1 = r.e1;
    std::printf(
        "valve bench: supply %.6g J, solenoid %.3g J, stored change %.6g J, throttling %.6g J, sensing "
        "%.3g J, flow force %.3g J, damping %.3g J, line %.3g J, leak %.6g J, stop impacts %.3g J (%d), "
        "residual %.3g J, relative %.3g\n",
        term(e1, "supply_work"), term(e1, "solenoid_work"), e1.stored() - e0.stored(),
        term(e1, "valve_throttling_loss"), term(e1, "valve_sensing_loss"), term(e1, "valve_flow_force_loss"),
        term(e1, "valve_damping_loss"), term(e1, "line_loss"), term(e1, "bench_leak_loss"),
        term(e1, "valve_stop_impact_loss"), r.impacts, e1.residual(e0), e1.relativeResidual(e0));
    ASSERT_GE(r.impacts, 1);  // the stop impact path is exercised
    EXPECT_GT(term(e1, "valve_stop_impact_loss"), 0);
    EXPECT_GT(term(e1, "supply_work"), 0);
    EXPECT_GT(term(e1, "solenoid_work"), 0);
    EXPECT_NE(term(e1, "valve_flow_force_loss"), 0);
    EXPECT_GT(term(e1, "bench_leak_loss"), 0);
    EXPECT_LE(e1.relativeResidual(e0), 1e-6);
    expectBreakdownAddsUp(e1);
    // Steady state at the end (0.29 s after the last step): the supply's
    // power goes entirely into the metering edge, the sensing orifice, the
    // line and the leak (independent of the integrals above).
    std::printf("steady: supply power %.6g W, losses %.6g W\n", r.steadySupply, r.steadyLosses);
    EXPECT_GT(r.steadySupply, 1.0);
    EXPECT_NEAR(r.steadyLosses, r.steadySupply, 1e-3 * r.steadySupply);
}

TEST(EnergyBalance, ValveBenchResidualShrinksWithAccuracy) {
    const BenchRun loose = runBench(1e-5), tight = runBench(1e-8);
    const double a = std::abs(loose.e1.residual(loose.e0)), b = std::abs(tight.e1.residual(tight.e0));
    std::printf("valve bench residual: %.3g J at 1e-5 (%ld steps), %.3g J at 1e-8 (%ld steps)\n", a, loose.steps, b,
                tight.steps);
    EXPECT_LT(b, 0.1 * a);
}

// A line alone, driven from outside: a rig books its port powers pu·qu and
// −pk·q as the boundary. A flow step into a line at 1 MPa that rings down to
// steady flow, then a dump that pulls the inlet into cavitation (column
// separation and slams, the hardest part for the integrator: the residual
// there is ~1e-7 of the throughput at accuracy 1e-8, not converging cleanly
// as β_eff collapses near p_v). Run at 1e-9: the CVODE driver's tolerance
// on a pressure is accuracy × 1 MPa (0.01 Pa at 1e-8, where CPodes held every
// state to 1e-9 absolute), and its residual falls with it — 1.5e-6, 2.1e-7,
// 3.9e-8 of the throughput at 1e-8, 1e-9, 1e-10.
TEST(EnergyBalance, PipelineAloneBalances) {
    const Parameters P = Parameters::defaults();
    Plant plant;
    OilModel oil(P.oil);
    Pipeline line("line1", plant, P.pipeline, oil);
    const double q0 = 1e-5, pk0 = 1e6, tDump = 0.4;
    line.setUpstreamFlow([&](const State& s) { return s.getTime() < tDump ? q0 : -3 * q0; });
    line.setDownstreamPressure([&](const State& s) { return s.getTime() < tDump ? pk0 : 0.0; });
    plant.addPower(
        EnergyChannel::Input, [&](const State& s) { return line.getInletPower(s); }, "inlet_work");
    plant.addPower(
        EnergyChannel::Input, [&](const State& s) { return -line.getOutletPower(s); }, "outlet_work");
    plant.addBreakpoints({tDump});
    State s = plant.finalize();
    plant.updAux().applyZWeights(s);
    line.setState(s, pk0, 0.0);
    SolverOptions so;
    so.accuracy = 1e-9;
    so.outputDt = 1e-4;
    so.maxStep = 1e-4;
    Simulation sim(plant.getSystem(), so);
    const EnergyAccount e0 = plant.getEnergy(s);
    double lossAtDump = NAN, minPu = 0;
    sim.run(s, 0.5, [&](const State& st) {
        if (std::isnan(lossAtDump) && st.getTime() >= tDump - 2e-4) {  // the last sample before the dump
            plant.getSystem().realize(st, Stage::Acceleration);
            lossAtDump = line.getDissipatedPower(st);
        }

        minPu = std::min(minPu, line.getModalPressure(st));
    });
    const EnergyAccount e1 = plant.getEnergy(s);
    const double R = line.getResistance();
    std::printf(
        "pipeline: inlet %.6g J, outlet %.6g J, stored change %.6g J, loss %.6g J, residual %.3g J "
        "(relative %.3g); steady loss %.6g W vs R q^2 = %.6g W; lowest pu %.0f Pa\n",
        term(e1, "inlet_work"), term(e1, "outlet_work"), e1.stored() - e0.stored(), term(e1, "line_loss"),
        e1.residual(e0), e1.relativeResidual(e0), lossAtDump, R * q0 * q0, minPu);
    EXPECT_LE(e1.relativeResidual(e0), 1e-6);
    // Steady flow (0.4 s ≈ 10 decay times of the ringing): the modal loss
    // (Rm + ΔR) q² is the Hagen–Poiseuille R q².
    EXPECT_NEAR(lossAtDump, R * q0 * q0, 1e-3 * R * q0 * q0);
    // The dump reached the cavitation range (below p_v + Δ) and stayed above p_v.
    EXPECT_LT(minPu, P.oil.p_vapour + oil.getOptions().cavitation.width);
    EXPECT_GT(minPu, P.oil.p_vapour);
    expectBreakdownAddsUp(e1);
}
