// GearActuator (model/GearActuator.h) with its chambers (hydraulics/
// ActuatorChambers.h): the left → neutral → right → neutral → left pressure
// sequence keeps every contact complementary, equal pressures centre the
// piston, the oil mass of the closed chambers is conserved while the piston
// moves (also through cavitation), the compliant stops converge to the rigid
// ones, impact counts stay bounded; the printed goa runs with CPodes; the
// actuator mechanics fed by pressure supplies stroke at the speed of paper
// eq. 9 with and without a seal friction; the hold force with tappet 1 on the
// piston is MODEL.md §5's fg1.
#include "core/Simulation.h"
#include "model/GearActuator.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

using namespace amt;

namespace {

using Law = UnilateralContactSpec::Law;
constexpr int kN = GearActuatorSpec::NumContacts;

/** Pressure command {p1_ref, p2_ref}(t) [Pa]. */
using Command = std::function<std::array<double, 2>(double t)>;

/** Piecewise-constant command with linear ramps of `ramp` seconds. */
struct Sequence {
    std::vector<double> t;                 // switch times
    std::vector<std::array<double, 2>> p;  // levels (p.size() == t.size() + 1)
    double ramp = 5e-3;
    std::array<double, 2> operator()(double time) const {
        std::array<double, 2> v = p[0];
        for (std::size_t k = 0; k < t.size(); ++k) {
            const double u = std::clamp((time - t[k]) / ramp, 0.0, 1.0);
            for (int j = 0; j < 2; ++j) v[j] += u * (p[k + 1][j] - p[k][j]);
        }
        return v;
    }
    std::vector<double> breakpoints() const {
        std::vector<double> b;
        for (double x : t) b.push_back(x), b.push_back(x + ramp);
        return b;
    }
};

/** The actuator fed by two ideal pressure sources through laminar
restrictors G (q_k = G·(p_ref,k − p_k)), standing in for valve + line. */
struct Rig {
    Parameters P = Parameters::defaults();
    Plant plant{1.0};
    std::unique_ptr<GearActuator> act;
    State s;
    Rig(const GearActuatorSpec& spec, Sequence seq, double G, std::function<void(Parameters&)> edit = {}) {
        if (edit) edit(P);
        act = std::make_unique<GearActuator>(plant, P, spec);
        if (G > 0) {
            const GearActuator* a = act.get();
            for (int k = 1; k <= 2; ++k)
                act->setInflow(k, [a, seq, G, k](const State& st) {
                    return G * (seq(st.getTime())[k - 1] -
                                a->getPressure(st, k == 1 ? ActuatorChambers::P1 : ActuatorChambers::P2));
                });
            plant.addBreakpoints(seq.breakpoints());
        }
        s = plant.finalize();
        plant.updAux().applyZWeights(s);
    }
};

SolverOptions cpodes(double acc = 1e-6, double dt = 1e-4) {
    SolverOptions o;
    o.integrator = "cpodes";
    o.accuracy = acc;
    o.maxStep = 1e-3;
    o.outputDt = dt;
    return o;
}

struct Complementarity {
    double minGap = 1e9, minForce = 1e9, maxProduct = 0, maxClosedGap = 0;
    void sample(const GearActuator& a, const State& s) {
        for (int c = 0; c < kN; ++c) {
            const auto& k = a.getContact(c);
            const double g = k.getGap(s), f = k.getForce(s);
            minGap = std::min(minGap, g);
            minForce = std::min(minForce, f);
            maxProduct = std::max(maxProduct, std::abs(g * f));
            if (k.isClosed(s) && k.getSpec().law == Law::Rigid) maxClosedGap = std::max(maxClosedGap, std::abs(g));
        }
    }
};

const double P0 = 3e6;  // commanded working pressure [Pa]

/** left → neutral → right → neutral → left, 0.15 s per phase. */
Sequence fullSequence() {
    Sequence q;
    q.t = {0.05, 0.20, 0.35, 0.50};
    q.p = {{{0, P0}}, {{P0, P0}}, {{P0, 0}}, {{P0, P0}}, {{0, P0}}};
    return q;
}

struct SequenceRun {
    Complementarity comp;
    std::vector<double> t, xp, x1, x2;
    double xpEndNeutral1 = 0, xpEndNeutral2 = 0, xpRight = 0, xpLeft = 0;
    int impacts = 0, events = 0;
    double peakImpact = 0;
    RunStats stats;
};

SequenceRun runSequence(const GearActuatorSpec& spec, double tEnd = 0.65, std::function<void(Parameters&)> edit = {},
                        double acc = 1e-6) {
    Rig r(spec, fullSequence(), 2e-10, edit);
    const ActuatorParams& a = r.P.actuator;
    r.act->initialize(r.s, a.x1_min, a.x1_min, 0.0, {{0, P0, 0, P0}});
    SequenceRun out;
    Simulation sim(r.plant.getSystem(), cpodes(acc));
    const GearActuator& act = *r.act;
    sim.setModeDescriber([&act](const State& st) { return act.describeContacts(st); });
    if (std::getenv("AMT_DEBUG")) {
        auto w0 = std::chrono::steady_clock::now();
        sim.setProgress([w0, &r](double t, double) {
            static int n = 0;
            if (++n % 200 == 0)
                std::printf("t %.4f wall %.2f events %zu\n", t,
                            std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(),
                            r.plant.getEventLog().getEvents().size());
        });
    }
    out.stats = sim.run(r.s, tEnd, [&](const State& st) {
        out.comp.sample(act, st);
        out.t.push_back(st.getTime());
        out.xp.push_back(act.getPistonPosition(st));
        out.x1.push_back(act.getTappet1Position(st));
        out.x2.push_back(act.getTappet2Position(st));
        const double t = st.getTime();
        auto at = [t](double x) { return std::abs(t - x) < 1e-9; };
        if (at(0.20)) out.xpEndNeutral1 = act.getPistonPosition(st);
        if (at(0.35)) out.xpRight = act.getPistonPosition(st);
        if (at(0.50)) out.xpEndNeutral2 = act.getPistonPosition(st);
        if (at(0.65)) out.xpLeft = act.getPistonPosition(st);
    });
    for (int c = 0; c < kN; ++c) {
        out.impacts += act.getContact(c).getNumImpacts();
        out.peakImpact = std::max(out.peakImpact, act.getContact(c).getPeakImpactSpeed());
        std::printf("  %-17s impacts %3d  peak impact speed %.4f m/s\n", GearActuatorSpec::contactName(c),
                    act.getContact(c).getNumImpacts(), act.getContact(c).getPeakImpactSpeed());
    }
    out.events = int(r.plant.getEventLog().getEvents().size());
    return out;
}

}  // namespace

TEST(GearActuator, PressureSequenceKeepsContactsComplementaryAndCentres) {
    const Parameters P = Parameters::defaults();
    const auto t0 = std::chrono::steady_clock::now();
    SequenceRun r = runSequence(GearActuatorSpec::from(P.actuator));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("rigid sequence: min gap %.3e m, min force %.3e N, max |g·F| %.3e N·m, max closed |g| %.3e m\n",
                r.comp.minGap, r.comp.minForce, r.comp.maxProduct, r.comp.maxClosedGap);
    std::printf("  xp: neutral %.3e / %.3e m, right %.5e, left %.5e; impacts %d, events %d, steps %ld, wall %.2f s\n",
                r.xpEndNeutral1, r.xpEndNeutral2, r.xpRight, r.xpLeft, r.impacts, r.events, r.stats.steps, wall);
    EXPECT_GE(r.comp.minGap, -1e-7);
    EXPECT_GE(r.comp.minForce, 0.0);
    EXPECT_LT(r.comp.maxProduct, 1e-6);
    EXPECT_LT(r.comp.maxClosedGap, 1e-8);
    EXPECT_NEAR(r.xpEndNeutral1, 0.0, 1e-4);
    EXPECT_NEAR(r.xpEndNeutral2, 0.0, 1e-4);
    EXPECT_NEAR(r.xpRight, P.actuator.x2_max, 1e-6);
    EXPECT_NEAR(r.xpLeft, P.actuator.x1_min, 1e-6);
    EXPECT_GT(r.impacts, 4);
    EXPECT_LT(r.impacts, 200);
    EXPECT_LT(r.peakImpact, 2.0);
}

namespace {

struct MassRun {
    double m0 = 0, worstRel = 0, xpMoved = 0, pMin = 1e300, pMax = -1e300;
    RunStats stats;
};

/** Closed chambers (valves shut: no line flow), the piston driven by an
initial pressure imbalance and an optional fork force. */
MassRun runClosed(std::array<double, 4> p0, double fork, double tEnd, double acc) {
    const Parameters P = Parameters::defaults();
    Rig r(GearActuatorSpec::from(P.actuator), Sequence{}, 0.0);
    r.act->setForkForce([fork](const State&) { return fork; });
    r.act->initialize(r.s, -5e-3, -5e-3, 0.0, p0);
    const ActuatorChambers& ch = r.act->getChambers();
    MassRun out;
    out.m0 = ch.getTotalOilMass(r.s);
    const double xp0 = r.act->getPistonPosition(r.s);
    SolverOptions o = cpodes(acc, 1e-4);
    Simulation sim(r.plant.getSystem(), o);
    out.stats = sim.run(r.s, tEnd, [&](const State& st) {
        out.worstRel = std::max(out.worstRel, std::abs(ch.getTotalOilMass(st) - out.m0) / out.m0);
        out.xpMoved = std::max(out.xpMoved, std::abs(r.act->getPistonPosition(st) - xp0));
        for (int j = 0; j < 4; ++j) {
            const double p = ch.getPressure(st, ActuatorChambers::Chamber(j));
            out.pMin = std::min(out.pMin, p);
            out.pMax = std::max(out.pMax, p);
        }
    });
    return out;
}

}  // namespace

TEST(GearActuator, ClosedChambersConserveOilMassWhileThePistonMoves) {
    // p1 = p1i = 3 MPa against p2 = p2i = 0.5 MPa: tappet 1 and the piston move
    // right, compressing chamber 2i and expanding 1 and 1i, until the oil
    // springs balance; the orifices exchange oil all along.
    const MassRun r = runClosed({{3e6, 0.5e6, 3e6, 0.5e6}}, 0.0, 0.05, 1e-8);
    std::printf("closed set: piston moved %.3e m, |dm|/m %.3e, p in [%.3e, %.3e] Pa, steps %ld\n", r.xpMoved,
                r.worstRel, r.pMin, r.pMax, r.stats.steps);
    EXPECT_GT(r.xpMoved, 2e-4);
    EXPECT_LT(r.worstRel, 1e-9);
}

TEST(GearActuator, CavitationPinsPressureAtVapourLimitAndConservesMass) {
    // From ambient pressure a 1.5 kN fork force pulls the piston right: chamber
    // 1i (and through the orifice chamber 1) expand, the oil cavitates; the
    // pressure stays above the vapour limit without clamping, mass is kept.
    const Parameters P = Parameters::defaults();
    const MassRun r = runClosed({{0, 0, 0, 0}}, 1500.0, 0.03, 1e-8);
    std::printf("cavitation: piston moved %.3e m, |dm|/m %.3e, p in [%.6e, %.3e] Pa, steps %ld\n", r.xpMoved,
                r.worstRel, r.pMin, r.pMax, r.stats.steps);
    EXPECT_GT(r.xpMoved, 1e-3);
    EXPECT_GT(r.pMin, P.oil.p_vapour);
    EXPECT_LT(r.pMin, P.oil.p_vapour + 1e3);
    // Exact in the ODE; the integrator's error shows where ρ(p) is steep
    // (4e-9 … 1.2e-8 at accuracy 1e-8 depending on the step sequence, which
    // every contact event restarts), and shrinks with the accuracy.
    EXPECT_LT(r.worstRel, 3e-8);
    const MassRun tight = runClosed({{0, 0, 0, 0}}, 1500.0, 0.03, 1e-9);
    std::printf("cavitation at accuracy 1e-9: |dm|/m %.3e, steps %ld\n", tight.worstRel, tight.stats.steps);
    EXPECT_LT(tight.worstRel, 0.5 * r.worstRel);
    EXPECT_LT(tight.worstRel, 5e-9);
}

// The hold force with tappet 1 on the piston (MODEL.md §5): the force that
// keeps the assembly at rest, −calcPistonAssemblyForce, is
// fg1 = −(Ap − Ati)p1i − At p1 + Ap p2i; raising p1i alone lowers it by
// (Ap − Ati) per pascal (the first term's sign, which the paper misprints).
TEST(GearActuator, HoldForceWithTappet1IsFg1WithItsFirstTermNegative) {
    const Parameters P = Parameters::defaults();
    Rig r(GearActuatorSpec::from(P.actuator), Sequence{}, 0.0);
    const ActuatorParams& a = r.P.actuator;
    auto holdAt = [&](double p1, double p1i) {
        const double p2 = 0.4e6, p2i = 0.3e6;
        r.act->initialize(r.s, -5e-3, -5e-3, 0.0, {{p1, p2, p1i, p2i}});  // {p1, p2, p1i, p2i}
        EXPECT_TRUE(r.act->getContact(GearActuatorSpec::PistonTappet1).isClosed(r.s));
        EXPECT_FALSE(r.act->getContact(GearActuatorSpec::PistonTappet2).isClosed(r.s));
        r.plant.getSystem().realize(r.s, Stage::Dynamics);
        const double fg1 = -(a.Ap - a.Ati) * p1i - a.At * p1 + a.Ap * p2i;
        const double hold = -r.act->calcPistonAssemblyForce(r.s);
        EXPECT_NEAR(hold, fg1, 1e-9 * std::abs(fg1)) << "p1 " << p1 << " p1i " << p1i;
        return hold;
    };
    const double dp = 1e5, h0 = holdAt(2e6, 1.5e6), h1 = holdAt(2e6, 1.5e6 + dp);
    std::printf("hold force %.3f N; d/dp1i %.4e m^2 (-(Ap - Ati) = %.4e)\n", h0, (h1 - h0) / dp, -(a.Ap - a.Ati));
    EXPECT_LT(h1, h0);
    EXPECT_NEAR((h1 - h0) / dp, -(a.Ap - a.Ati), 1e-6 * (a.Ap - a.Ati));
    EXPECT_NEAR((holdAt(2e6 + dp, 1.5e6) - h0) / dp, -a.At, 1e-6 * a.At);
}

TEST(GearActuator, CompliantStopsConvergeToRigidAsStiffnessGrows) {
    // The whole sequence with every stop compliant (damping actuator.stop_damping)
    // against the rigid run: max |xp − xp_rigid| over the trace shrinks as k grows
    // (roughly like the static penetration F/k plus contact-duration effects).
    const Parameters P = Parameters::defaults();
    const double tEnd = 0.35;
    SequenceRun rigid = runSequence(GearActuatorSpec::from(P.actuator), tEnd);
    double prev = 1e9;
    for (double k : {1e6, 1e7, 1e8, 1e9}) {
        Parameters pk = P;
        pk.actuator.stop_stiffness = k;
        SequenceRun c = runSequence(GearActuatorSpec::from(pk.actuator, Law::Compliant), tEnd);
        ASSERT_EQ(c.xp.size(), rigid.xp.size());
        double err = 0;
        for (std::size_t i = 0; i < c.xp.size(); ++i) err = std::max(err, std::abs(c.xp[i] - rigid.xp[i]));
        std::printf("compliant k = %.0e N/m: max |xp - xp_rigid| = %.3e m, min gap %.3e m, impacts %d, steps %ld\n", k,
                    err, c.comp.minGap, c.impacts, c.stats.steps);
        EXPECT_LT(err, prev) << "k = " << k;
        EXPECT_GE(c.comp.minForce, 0.0);
        prev = err;
    }
    EXPECT_LT(prev, 1e-5);
}

#include "model/GearboxHydraulics.h"

TEST(GearboxHydraulics, ValvesLinesAndActuatorShiftLeftToNeutralToRight) {
    // i2 = 1.5 A holds the piston left; i1 rises to 1.5 A at 0.05 s (equal
    // pressures: neutral), i2 drops to 0 at 0.25 s (right).
    const Parameters P = Parameters::defaults();
    auto ramp = [](double t, double t0, double a, double b) {
        const double u = std::clamp((t - t0) / 5e-3, 0.0, 1.0);
        return a + u * (b - a);
    };
    Plant plant(1.0);
    GearboxHydraulics h(
        plant, P, [ramp](double t) { return ramp(t, 0.05, 0.0, 1.5); },
        [ramp](double t) { return ramp(t, 0.25, 1.5, 0.0); }, GearboxHydraulicsSpec::from(P));
    plant.addBreakpoints({0.05, 0.055, 0.25, 0.255});
    State s = plant.finalize();
    const ActuatorParams& a = P.actuator;
    h.initialize(s, a.x1_min, a.x1_min, 0.0);
    const GearActuator& act = h.actuator();
    Simulation sim(plant.getSystem(), cpodes(1e-6, 1e-4));
    sim.setModeDescriber([&act](const State& st) { return act.describeContacts(st); });
    Complementarity comp;
    double xpNeutral = 1, xpRight = 0, p2Left = 0;
    const auto w0 = std::chrono::steady_clock::now();
    const RunStats st = sim.run(s, 0.45, [&](const State& x) {
        comp.sample(act, x);
        const double t = x.getTime();
        if (std::abs(t - 0.049) < 1e-9) p2Left = act.getPressure(x, ActuatorChambers::P2);
        if (std::abs(t - 0.25) < 1e-9) xpNeutral = act.getPistonPosition(x);
        if (std::abs(t - 0.45) < 1e-9) xpRight = act.getPistonPosition(x);
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    std::printf(
        "circuit: p2 (left, 1.5 A) %.4e Pa, xp neutral %.3e m, right %.5e m, min gap %.2e, min F %.2e,"
        " steps %ld, wall %.2f s\n",
        p2Left, xpNeutral, xpRight, comp.minGap, comp.minForce, st.steps, wall);
    EXPECT_NEAR(p2Left, h.valve(2).calcSteadyPressure(1.5, true), 0.1e6);
    EXPECT_NEAR(xpNeutral, 0.0, 1e-4);
    EXPECT_NEAR(xpRight, a.x2_max, 1e-6);
    EXPECT_GE(comp.minGap, -1e-7);
    EXPECT_GE(comp.minForce, 0.0);
}

#include "core/InputError.h"
#include "io/Scenario.h"
#include "rigs/ActuatorMechanicsRig.h"
#include "studies/SubsystemReplay.h"

namespace {
/** The mechanics bench centred, chamber 1 at `p1` from t = 0, chamber 2 dumped. */
Scenario mechanicsAt(double p1) {
    return Scenario::loadString(
        "model: gear_actuator_mechanics\nduration: 0.5\ninitial: {gear: 0}\n"
        "inputs: {p_1: " +
            std::to_string(p1) + ", p_2: 0}\n",
        "mechanics.yaml");
}
}  // namespace

// The actuator mechanics fed by pressure supplies (gear_actuator_mechanics):
// from neutral, chamber 1 at 0.3 MPa holds tappet 1 on its internal stop and
// the piston pushes tappet 2 out (p_2 = 0), so the pair moves at the steady
// speed of paper eq. 9, v = (Ap·p1 − F_s)/(bvp + bvk) — 11.67 mm/s without a
// seal, 7.96 mm/s with the 20 N seal friction of the catalogue. The supplies
// feed the chambers' volume change forward, so p_1 does not sag with the
// stroke; inner chamber 1 lags by A1i·v/goa ≈ 5 Pa (measured 2e-5 slower).
TEST(GearActuatorMechanics, SteadyStrokeIsThePressureForceLessTheSealOverBothDampers) {
    const double P = 3e5;
    for (double seal : {0.0, 20.0}) {
        Parameters p = Parameters::defaults();
        p.effects.seal_friction_force = seal;
        p.validate();
        const ScenarioRunResult r = runModelScenario(p, mechanicsAt(P), {0, 0.1, 0.2, 0.3, 0.4, 0.5});
        const std::vector<double>& xp = r.trace.getColumn("x_p");
        const std::vector<double>& x1 = r.trace.getColumn("x_1");
        const std::vector<double>& x2 = r.trace.getColumn("x_2");
        const std::vector<double>& p1 = r.trace.getColumn("p_1");
        const ActuatorParams& a = p.actuator;
        const double vOracle = (a.Ap * P - seal) / (a.bvp + a.bvk);
        const double v = (xp[5] - xp[1]) / 0.4;
        std::printf("seal %.0f N: v %.6e m/s (oracle %.6e), x_p(0.5) %.4e m, p_1 %.2f Pa below the supply\n", seal, v,
                    vOracle, xp[5], P - p1[3]);
        EXPECT_NEAR(v, vOracle, 1e-4 * vOracle);
        EXPECT_NEAR(x2[5], xp[5], 1e-9);  // tappet 2 rides on the piston
        EXPECT_NEAR(x1[5], 0.0, 1e-9);    // tappet 1 on its internal stop
        EXPECT_NEAR(p1[3], P, 1.0);
    }
}

// The supply pressures are inputs of the mechanics bench only, and it needs both.
TEST(GearActuatorMechanics, SupplyPressuresBelongToTheMechanicsBench) {
    auto message = [](const std::string& yaml) {
        try {
            (void)Scenario::loadString(yaml, "s.yaml");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string driveline =
        message("duration: 0.1\ninitial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}\ninputs: {p_1: 1.0e5}\n");
    EXPECT_NE(driveline.find("inputs.p_1"), std::string::npos) << driveline;
    EXPECT_NE(driveline.find("gear_actuator_mechanics only"), std::string::npos) << driveline;
    const std::string currents = message("model: gear_actuator_mechanics\nduration: 0.1\ninputs: {i_1: 1.0}\n");
    EXPECT_NE(currents.find("inputs.i_1"), std::string::npos) << currents;
    EXPECT_NE(
        message("model: gear_actuator_mechanics\nduration: 0.1\ninputs: {p_1: -2.0e5, p_2: 0}\n").find("above vacuum"),
        std::string::npos);
    const Scenario one =
        Scenario::loadString("model: gear_actuator_mechanics\nduration: 0.1\ninputs: {p_1: 1.0e5}\n", "one.yaml");
    try {
        (void)runModelScenario(Parameters::defaults(), one);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("inputs.p_2"), std::string::npos) << e.what();
    }
}

// The mechanics bench's supply holds chamber 1 at its set point as a first-order
// lag of kMechanicsSupplyLag whatever the piston does: a 0.3 MPa step (a 10 µs
// ramp) that sets the piston moving is followed as the lag's exact ramp
// response, p − p0 = ΔP·(1 − (τ/r)(e^{r/τ} − 1)·e^{−(t − t0)/τ}) after it.
TEST(GearActuatorMechanics, SupplyFollowsItsSetPointAsAFirstOrderLag) {
    const double t0 = 0.01, r = 1e-5, p0 = 3e4, dP = 3e5, tau = kMechanicsSupplyLag;
    const Scenario sc = Scenario::loadString(
        "model: gear_actuator_mechanics\nduration: 0.02\ninitial: {gear: 1}\ninputs:\n  p_1: [[0, 3.0e4], [0.01, "
        "3.0e4], "
        "[0.01001, 3.3e5]]\n  p_2: 3.0e4\n",
        "step.yaml");
    std::vector<double> times{0, t0};
    for (int k = 1; k <= 4; ++k) times.push_back(t0 + r + k * tau);
    const ScenarioRunResult run = runModelScenario(Parameters::defaults(), sc, times);
    const std::vector<double>& p1 = run.trace.getColumn("p_1");
    const std::vector<double>& xp = run.trace.getColumn("x_p");
    EXPECT_NEAR(p1[1], p0, 1.0);
    for (std::size_t i = 2; i < times.size(); ++i) {
        const double oracle = p0 + dP * (1 - tau / r * std::expm1(r / tau) * std::exp(-(times[i] - t0) / tau));
        std::printf("t - t0 = %.2f tau: p_1 %.1f Pa (oracle %.1f), x_p %.4e m\n", (times[i] - t0) / tau, p1[i], oracle,
                    xp[i]);
        EXPECT_NEAR(p1[i], oracle, 5.0) << i;  // measured within 1 Pa
    }
    EXPECT_GT(xp.back(), xp[1] + 1e-6);  // the piston is on its way
}
