// Oil model (hydraulics/Oil.h): β_eff(p) limits and smoothness, closed-form
// stored volume/energy, entrained air; cavitation handled physically (no
// pressure below the vapour limit in a column separation and a sudden dump);
// oil volume balance on the valve bench at steady flow and in a transient.
#include "core/SimTKUsing.h"
#include "core/Simulation.h"
#include "hydraulics/Oil.h"
#include "hydraulics/Pipeline.h"
#include "rigs/ValveBench.h"
#include "studies/BenchRuns.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace amt;

namespace {
const Parameters P;
}

TEST(OilModel, BulkModulusLimits) {
    const OilModel oil(P.oil);
    const double b = P.oil.beta, pv = P.oil.p_vapour, D = oil.getOptions().cavitation.width;
    // well above the vapour pressure, exactly the liquid's β (air off)
    for (double p : {pv + D, -1e4, 0.0, 1e6, 5e6}) EXPECT_EQ(oil.calcBulkModulus(p), b) << p;
    // falls smoothly and monotonically toward zero at the vapour pressure
    double prev = 0;
    for (double y = 1e-2; y <= D; y *= 1.5) {
        const double be = oil.calcBulkModulus(pv + y);
        EXPECT_GT(be, prev) << y;
        EXPECT_LE(be, b);
        prev = be;
    }
    EXPECT_LT(oil.calcBulkModulus(pv + 1.0), 1.0);  // ~ y²/(x_n Δ): 0.2 Pa at 1 Pa above p_v
    EXPECT_LT(oil.calcBulkModulus(pv + 100.0), 1e4);
    EXPECT_GT(oil.calcBulkModulus(pv - 1.0), 0.0);  // the C¹ continuation stays positive
    // C¹ at the onset: compliance and its slope continuous
    const double h = 1e-3;
    EXPECT_NEAR(oil.calcCompliance(pv + D - h), 1 / b, 1e-12 / b);
    const double s1 = (oil.calcCompliance(pv + D - h) - oil.calcCompliance(pv + D - 2 * h)) / h;
    EXPECT_LT(std::abs(s1), 1e-6 * (1 / b) / D);
    // density and viscosity
    EXPECT_EQ(oil.getDensity(), P.oil.rho);
    EXPECT_EQ(oil.getViscosity(), P.oil.nu);
}

TEST(OilModel, StoredVolumeAndEnergyAreTheIntegrals) {
    OilModelOptions o;
    o.airFraction = 0.005;
    for (const OilModel& oil : {OilModel(P.oil), OilModel(P.oil, o)}) {
        const double pv = P.oil.p_vapour;
        for (double p : {pv + 0.5, pv + 3.0, pv + 200.0, pv + 3e4, -2e4, 0.0, 3e5, 2e6}) {
            const double h = std::max(1e-4, 1e-6 * std::abs(p - pv));
            const double dPhi = (oil.calcStoredVolume(p + h) - oil.calcStoredVolume(p - h)) / (2 * h);
            const double dE = (oil.calcStoredEnergy(p + h) - oil.calcStoredEnergy(p - h)) / (2 * h);
            const double k = oil.calcCompliance(p);
            EXPECT_NEAR(dPhi, k, 1e-5 * k) << p;
            EXPECT_NEAR(dE, p * k, 1e-5 * std::abs(p * k) + 1e-12) << p;
        }
        EXPECT_EQ(oil.calcStoredVolume(0.0), 0.0);
        EXPECT_EQ(oil.calcStoredEnergy(0.0), 0.0);
    }
}

TEST(OilModel, EntrainedAirLowersTheModulus) {
    OilModelOptions o;
    o.airFraction = 0.01;
    const OilModel air(P.oil, o);
    const double b = P.oil.beta, pa = o.pAtm;
    // Boyle: κ = 1/β + x_a p_atm/(p + p_atm)²
    for (double p : {0.0, 1e5, 1e6})
        EXPECT_NEAR(air.calcCompliance(p), 1 / b + 0.01 * pa / ((p + pa) * (p + pa)), 1e-12 / b) << p;
    EXPECT_LT(air.calcBulkModulus(0.0), 0.02 * b);  // 1 % air at 1 atm: ~1e7 Pa
    EXPECT_GT(air.calcBulkModulus(5e6), 0.9 * b);   // compressed away at 5 MPa
    EXPECT_THROW(OilModel(P.oil, OilModelOptions{1.0}), std::invalid_argument);
}

TEST(OilModel, ColumnSeparationNeverBelowVapourPressure) {
    // A line flowing 1e-4 m³/s into a held pressure whose valve shuts at t = 0
    // (qu = 0): the inlet pressure collapses, the oil cavitates, the column
    // decelerates, rejoins, and the vapour collapses.
    Plant plant;
    const OilModel oil(P.oil);
    Pipeline line("line1", plant, P.pipeline, oil, PipelineOptions{});
    line.setUpstreamFlow([](const State&) { return 0.0; });
    line.setDownstreamPressure([](const State&) { return 1e5; });
    State s = plant.finalize();
    plant.updAux().applyZWeights(s);
    const double q0 = 1e-4;
    line.setState(s, 1e5 + line.getBranchResistance() * q0, q0);
    SolverOptions so;
    so.outputDt = 1e-5;
    so.maxStep = 1e-4;
    Simulation sim(plant.getSystem(), so);
    double pmin = 1e300, vmax = 0, pmax = -1e300;
    sim.run(s, 0.06, [&](const State& st) {
        const double p = line.getModalPressure(st);
        pmin = std::min(pmin, p);
        pmax = std::max(pmax, p);
        vmax = std::max(vmax, oil.calcVapourFraction(p));
    });
    std::printf("column separation: min p %.6g Pa (vapour %.6g), max vapour fraction %.3g, rejoin peak %.4g MPa\n",
                pmin, P.oil.p_vapour, vmax, pmax / 1e6);
    EXPECT_GT(pmin, P.oil.p_vapour);
    EXPECT_LT(pmin, P.oil.p_vapour + 1e3) << "the line must really cavitate";
    EXPECT_GT(vmax, 0.01) << "a vapour volume forms";
    EXPECT_GT(pmax, 1e5) << "the vapour collapses when the column rejoins";
}

TEST(OilModel, SuddenDumpStaysAboveVapourPressure) {
    // Bench at 4.6 MPa (2 A), then the current is cut: the valve dumps fast.
    PressureResponseOptions o;
    o.iHigh = 2.0;
    o.rampTime = 1e-4;
    o.tOff = 0.2;
    o.tEnd = 0.3;
    o.sampleDt = 2e-5;
    const PressureResponseResult r = runPressureResponse(P, o);
    std::printf("sudden dump: lowest pressure %.6g Pa\n", r.minPressure);
    EXPECT_GT(r.minPressure, P.oil.p_vapour);
    EXPECT_LT(std::abs(r.trace.back().pk), 2e4);
}

namespace {
/** Bench with a chamber leak and the flow integrals ∫(qu − qoc) dt, ∫leak dt as extra Z states. */
struct BalanceRig {
    ValveBench bench;
    ZBlock zi;
    BalanceRig(PressureControlValve::Current i, double gLeak)
        : bench(P, std::move(i), [&] {
              ValveBenchOptions o;
              o.leakConductance = gLeak;
              return o;
          }()) {
        Plant& pl = bench.getPlant();
        zi = pl.updAux().addZBlock("balance", Vector(2, 0.0), Vector(2, 1e-6), [this](const State& s, VectorView zd) {
            zd[0] = bench.getValve().getDeliveredFlow(s);
            zd[1] = bench.getLeakFlow(s);
        });
    }
};
}  // namespace

TEST(OilVolumeBalance, SteadyFlowInflowEqualsOutflow) {
    const double g = 3e-12;  // leak ≈ 9e-6 m³/s at 3 MPa
    BalanceRig rig([](double t) { return t < 1e-3 ? 1.5 * t / 1e-3 : 1.5; }, g);
    rig.bench.getPlant().addBreakpoints({1e-3});
    State s = rig.bench.makeInitialState();
    SolverOptions so;
    so.accuracy = 1e-8;
    so.outputDt = 1e-3;
    Simulation sim(rig.bench.getPlant().getSystem(), so);
    State last;
    double lo = 1e300, hi = -1e300;
    sim.run(s, 0.6, [&](const State& st) {
        last = st;
        if (st.getTime() > 0.5) {
            lo = std::min(lo, rig.bench.getChamberPressure(st));
            hi = std::max(hi, rig.bench.getChamberPressure(st));
        }
    });
    std::printf("pk range over the last 0.1 s: %.9g .. %.9g Pa\n", lo, hi);
    const PressureControlValve& v = rig.bench.getValve();
    const double qs = v.getSupplyFlow(last), qd = v.getDeliveredFlow(last), q = rig.bench.getPipeline().getQ(last),
                 ql = rig.bench.getLeakFlow(last);
    std::printf("steady flow: supply %.9g, delivered %.9g, line %.9g, leak %.9g m^3/s\n", qs, qd, q, ql);
    ASSERT_GT(ql, 1e-6);
    EXPECT_NEAR(qs, ql, 1e-6 * ql);
    EXPECT_NEAR(qd, ql, 1e-6 * ql);
    EXPECT_NEAR(q, ql, 1e-6 * ql);
    EXPECT_GT(v.getXv(last), P.valve.xvf) << "the filling edge stays open to feed the leak";
}

TEST(OilVolumeBalance, TransientStoredVolumeMatchesNetFlow) {
    PressureResponseOptions prof;
    prof.tOn = 0.01;
    prof.tOff = 0.12;
    BalanceRig rig([prof](double t) { return prof.current(t); }, 1e-12);
    rig.bench.getPlant().addBreakpoints({prof.tOn, prof.tOn + prof.rampTime, prof.tOff, prof.tOff + prof.rampTime});
    State s = rig.bench.makeInitialState();
    const double v0 = rig.bench.getStoredVolume(s);
    SolverOptions so;
    so.outputDt = 1e-3;
    Simulation sim(rig.bench.getPlant().getSystem(), so);
    double worst = 0, scale = 0;
    sim.run(s, 0.2, [&](const State& st) {
        const VectorView z = rig.zi.get(st);
        const double net = z[0] - z[1], stored = rig.bench.getStoredVolume(st) - v0;
        scale = std::max(scale, std::abs(z[0]));
        worst = std::max(worst, std::abs(net - stored));
    });
    std::printf("transient balance: max |int(q_in - q_out) - dV_stored| = %.3g m^3 of %.3g m^3 (%.3g relative)\n",
                worst, scale, worst / scale);
    ASSERT_GT(scale, 1e-7);
    EXPECT_LT(worst, 1e-9 * scale);
}
