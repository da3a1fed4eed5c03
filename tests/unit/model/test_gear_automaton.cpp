// Gear-engagement automaton (MODEL.md §5, paper Fig. 5) coupled with the
// gearbox hydraulics (MODEL.md §4) and the drivetrain (§1–2) in one Plant
// (model/Driveline with i_1, i_2 inputs): the quasi-static holding-force
// estimate equals the hold multiplier; a current-driven 1st → 2nd sequence
// visits Engaged1 → Disengagement1 → Neutral → Synchro2 → Engaged2 with each
// transition at its analytic condition; the synchroniser torque is kgS·|fg|;
// reversals of the holding force return to Engaged1 / Neutral; rank 2 picks
// gears 3/4; the 2nd → 1st downshift mirrors it (Disengagement2 at xD2,
// Synchro1 entered from the right, the cone speeding the main shaft up); a
// rank change in neutral gives Synchro3, while rank changes outside neutral
// are ignored; the energy account of the coupled plant closes; strokes that
// turn back between xSk and xDk are held where they turned (Disengagement k
// from Engaged k, Synchro k from Neutral); bad input is a one-line InputError.
#include "core/InputError.h"
#include "core/Simulation.h"
#include "io/Scenario.h"
#include "model/Driveline.h"
#include "studies/DrivelineSetup.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

using namespace amt;

namespace {

/** A transition seen by the automaton's observer, with the state just before it. */
struct Transition {
    double t = 0;
    std::string from, to;
    double fg = 0, estimate = 0, Tg = 0, slip = 0, xp = 0, vp = 0;
};

struct Sample {
    double t = 0;
    std::string state;
    double fg = 0, estimate = 0, syncTorque = 0, xp = 0;
};

struct Outcome {
    std::vector<Transition> transitions;
    std::vector<Sample> samples;
    std::vector<LoggedEvent> gearEvents;
    EnergyAccount e0, e1;
    RunStats stats;
    double wall = 0;
    Parameters P;

    const Transition* find(const std::string& from, const std::string& to) const {
        for (const auto& x : transitions)
            if (x.from == from && x.to == to) return &x;
        return nullptr;
    }
    /** The logged gearbox transitions as "from>to". */
    std::vector<std::string> logged() const {
        std::vector<std::string> names;
        for (const auto& e : gearEvents) names.push_back(e.from + ">" + e.to);
        return names;
    }
    std::string sequence() const {
        std::string s;
        for (const auto& x : transitions) s += (s.empty() ? x.from : std::string()) + " -> " + x.to;
        return s;
    }
};

Outcome simulate(const std::string& yaml, double duration) {
    Outcome r;
    const Scenario sc = Scenario::loadString(yaml, "test");
    r.P = Parameters::defaults();
    sc.applyParameterOverrides(r.P);
    Driveline dl(r.P, drivelineConfig(sc));
    GearAutomaton& ga = *dl.updAutomaton();
    const GearPair& gp = dl.getGearbox();
    const GearActuator& act = dl.getGearboxHydraulics()->actuator();
    ga.setTransitionObserver([&](const State& s, const std::string& from, const std::string& to) {
        Transition x;
        x.t = s.getTime();
        x.from = from;
        x.to = to;
        x.fg = ga.getForkForce(s);
        x.estimate = ga.isHeld(s) ? ga.getHoldingForceEstimate(s) : 0.0;
        x.Tg = gp.getTorque(s);
        x.slip = ga.getSynchroSlip(s);
        x.xp = act.getPistonPosition(s);
        x.vp = act.getPistonSpeed(s);
        r.transitions.push_back(x);
    });
    State s = dl.makeInitialState();
    r.e0 = dl.getPlant().getEnergy(s);
    SolverOptions o;
    o.accuracy = r.P.solver.accuracy;
    o.maxStep = r.P.solver.max_step;
    o.outputDt = 1e-3;
    Simulation sim(dl.getPlant().getSystem(), o);
    sim.setModeDescriber([&dl](const State& st) { return dl.describeMode(st); });
    const auto w0 = std::chrono::steady_clock::now();
    r.stats = sim.run(s, duration, [&](const State& st) {
        Sample m;
        m.t = st.getTime();
        m.state = ga.getStateName(st);
        m.fg = ga.getForkForce(st);
        m.estimate = ga.isHeld(st) ? ga.getHoldingForceEstimate(st) : 0.0;
        m.syncTorque = ga.getSynchroniser().getPrimaryTorque(st);
        m.xp = act.getPistonPosition(st);
        r.samples.push_back(m);
    });
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    r.e1 = dl.getPlant().getEnergy(s);
    for (const auto& e : dl.getPlant().getEventLog().getEvents())
        if (e.subsystem == "gearbox") r.gearEvents.push_back(e);
    std::printf("  %s\n  steps %ld, wall %.2f s\n", r.sequence().c_str(), r.stats.steps, r.wall);
    for (const auto& x : r.transitions)
        std::printf("  t %.6f %-15s -> %-15s fg %9.3f est %9.3f Tg %8.3f slip %9.3e xp %.6e\n", x.t, x.from.c_str(),
                    x.to.c_str(), x.fg, x.estimate, x.Tg, x.slip, x.xp);
    return r;
}

const char* kHeader = R"(
duration: 0.35
initial: {engine_speed_rpm: 4020, gear: GEAR, clutch: locked, steady: true}
)";

std::string scenario(const std::string& body, int gear = 1) {
    std::string h = kHeader;
    h.replace(h.find("GEAR"), 4, std::to_string(gear));
    return h + body;
}

/** 1st → 2nd driven by the currents: i1 1.0 A presses the piston onto the
first-gear detent at xD1 (fg ≤ 554 N/MPa · 1.23 MPa ≈ 680 N < kgD·|Tg| ≈
880 N while the locked clutch transmits the 90 N·m); from 0.12 s the clutch
capacity ramps down, the clutch slips and |Tg| falls until kgD·|Tg| = |fg|;
i1 then rises to 2 A for the travel and the synchronisation. */
const char* kUpshift = R"(
inputs:
  T_e: [[0, 200], [0.01, 200], [0.05, 90]]
  T_w: 20
  T_cM: [[0, 576], [0.02, 576], [0.12, 300], [0.16, 0]]
  i_1: [[0, 0], [0.01, 0], [0.02, 1.0], [0.15, 1.0], [0.16, 2.0]]
  i_2: 0
)";

const double kUpshiftDuration = 0.35;

const Outcome& upshift() {
    static const Outcome r = simulate(scenario(kUpshift), kUpshiftDuration);
    return r;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

}  // namespace

TEST(GearAutomaton, UpshiftVisitsEveryStateInOrder) {
    const Outcome& r = upshift();
    const std::vector<std::string> names = r.logged();
    const std::vector<std::string> want{"Engaged1>Disengagement1", "Disengagement1>Neutral", "Neutral>Synchro2",
                                        "Synchro2>Engaged2"};
    EXPECT_EQ(names, want) << r.sequence();
    // Event log and observer agree (every logged transition was observed once).
    ASSERT_EQ(r.transitions.size(), r.gearEvents.size());
    for (std::size_t i = 0; i < r.gearEvents.size(); ++i) EXPECT_EQ(r.transitions[i].t, r.gearEvents[i].time);
    EXPECT_LT(r.wall, 60.0);
}

namespace {

/** The located conditions of a shift from gear `from` to gear `to` (MODEL.md
§5; odd gears left, even right): Engaged → Disengagement when the piston
reaches xD(from) moving toward neutral; Disengagement → Neutral at |fg| =
kgD·|Tg| with the detent resisting the push, the piston still at xD;
Neutral → Synchro when it reaches xS(to) moving away from neutral;
Synchro → Engaged at zero slip ωg1 − r·ωg2, still at xS; in that order. */
void expectShiftConditions(const Outcome& r, int from, int to) {
    const ActuatorParams& a = r.P.actuator;
    const double xD = from % 2 ? a.xD1 : a.xD2, xS = to % 2 ? a.xS1 : a.xS2;
    const double towardNeutral = from % 2 ? 1.0 : -1.0, awayFromNeutral = to % 2 ? -1.0 : 1.0;
    const std::string f = std::to_string(from), t = std::to_string(to);
    const Transition* d = r.find("Engaged" + f, "Disengagement" + f);
    ASSERT_TRUE(d) << r.sequence();
    EXPECT_NEAR(d->xp, xD, 1e-8);
    EXPECT_GT(towardNeutral * d->vp, 0.0);
    const Transition* n = r.find("Disengagement" + f, "Neutral");
    ASSERT_TRUE(n) << r.sequence();
    EXPECT_LT(rel(std::abs(n->fg), r.P.gearbox.kgD * std::abs(n->Tg)), 1e-6) << "fg " << n->fg << " Tg " << n->Tg;
    EXPECT_GT(std::abs(n->Tg), 10.0);  // a real crossing, not a trivially unloaded box
    EXPECT_NEAR(n->xp, xD, 1e-10);
    EXPECT_LT(towardNeutral * n->fg, 0.0);  // the detent resists the push toward neutral
    const Transition* sy = r.find("Neutral", "Synchro" + t);
    ASSERT_TRUE(sy) << r.sequence();
    EXPECT_NEAR(sy->xp, xS, 1e-8);
    EXPECT_GT(awayFromNeutral * sy->vp, 0.0);
    const Transition* e = r.find("Synchro" + t, "Engaged" + t);
    ASSERT_TRUE(e) << r.sequence();
    EXPECT_NEAR(e->xp, xS, 1e-10);
    EXPECT_LT(std::abs(e->slip), 1e-3) << "slip at engagement";
    EXPECT_LT(d->t, n->t);
    EXPECT_LT(n->t, sy->t);
    EXPECT_LT(sy->t, e->t);
}

}  // namespace

TEST(GearAutomaton, TransitionsHappenAtTheirAnalyticConditions) {
    const Outcome& r = upshift();
    expectShiftConditions(r, 1, 2);
    EXPECT_NEAR(r.samples.back().xp, r.P.actuator.x2_max, 1e-6);  // on to the right end in Engaged2
}

TEST(GearAutomaton, HoldingForceEstimateEqualsHoldMultiplier) {
    const Outcome& r = upshift();
    int held = 0;
    double worst = 0;
    for (const auto& m : r.samples) {
        if (m.state.rfind("Disengagement", 0) != 0 && m.state.rfind("Synchro", 0) != 0) continue;
        ++held;
        worst = std::max(worst, rel(m.estimate, m.fg));
    }
    for (const auto& x : r.transitions)
        if (x.from.rfind("Disengagement", 0) == 0 || x.from.rfind("Synchro", 0) == 0)
            worst = std::max(worst, rel(x.estimate, x.fg));
    std::printf("  held samples %d, worst |estimate − multiplier| / |multiplier| = %.3e\n", held, worst);
    EXPECT_GT(held, 20);
    EXPECT_LT(worst, 1e-6);
}

TEST(GearAutomaton, SynchroniserTorqueIsKgSTimesForkForce) {
    const Outcome& r = upshift();
    const double kgS = r.P.gearbox.kgS;
    int n = 0;
    for (const auto& m : r.samples) {
        if (m.state != "Synchro2") {
            EXPECT_EQ(m.syncTorque, 0.0) << m.state << " at " << m.t;
            continue;
        }
        ++n;
        EXPECT_GT(std::abs(m.fg), 100.0);
        EXPECT_LT(rel(std::abs(m.syncTorque), kgS * std::abs(m.fg)), 1e-6) << "t " << m.t;
        EXPECT_GT(m.syncTorque, 0.0);  // main shaft faster than r2·ωg2: braked
    }
    EXPECT_GT(n, 10);
}

namespace {
/** |input work − stored change − dissipated| / the largest of the three. */
double energyResidual(const Outcome& r) {
    const double stored = r.e1.stored() - r.e0.stored();
    const double scale = std::max({std::abs(r.e1.inputWork), std::abs(stored), r.e1.dissipated()});
    return std::abs(r.e1.inputWork - stored - r.e1.dissipated()) / scale;
}
}  // namespace

TEST(GearAutomaton, CoupledPlantEnergyBalanceCloses) {
    const Outcome& r = upshift();
    const double stored = r.e1.stored() - r.e0.stored();
    const double residual = r.e1.inputWork - stored - r.e1.dissipated();
    const double scale = std::max({std::abs(r.e1.inputWork), std::abs(stored), r.e1.dissipated()});
    std::printf(
        "  input %.4f J, stored change %.4f J (fluid %.4f -> %.4f), dissipated %.4f J "
        "(damping %.4f, clutch %.4f, friction %.4f, hydraulic %.4f, impulse %.4f); residual %.3e J = "
        "%.3e relative\n",
        r.e1.inputWork, stored, r.e0.fluid, r.e1.fluid, r.e1.dissipated(), r.e1.dampingLoss, r.e1.clutchLoss,
        r.e1.frictionLoss, r.e1.hydraulicLoss, r.e1.impulseLoss, residual, std::abs(residual) / scale);
    EXPECT_GT(r.e1.frictionLoss, 1.0);  // the synchroniser dissipated the slip energy
    EXPECT_LT(energyResidual(r), 1e-3);
}

TEST(GearAutomaton, HoldForceReversalReturnsToEngaged1) {
    // Clutch locked at 200 N·m: kgD·|Tg| ≈ 1950 N > the 1630 N that 1.5 A gives,
    // so the gear stays in; then i1 falls and i2 rises: the hydraulics pull the
    // piston back, the hold force reverses and first gear is kept.
    const Outcome r = simulate(scenario(R"(
inputs:
  T_e: 200
  T_w: 20
  T_cM: 576
  i_1: [[0, 0], [0.01, 0], [0.02, 1.5], [0.12, 1.5], [0.13, 0]]
  i_2: [[0, 0], [0.12, 0], [0.13, 1.5]]
)"),
                               0.35);
    const std::vector<std::string> names = r.logged();
    EXPECT_EQ(names, (std::vector<std::string>{"Engaged1>Disengagement1", "Disengagement1>Engaged1"}));
    const Transition* back = r.find("Disengagement1", "Engaged1");
    ASSERT_TRUE(back);
    double peak = 0;
    for (const auto& m : r.samples) peak = std::max(peak, std::abs(m.fg));
    EXPECT_GT(peak, 300.0);
    EXPECT_LT(peak, r.P.gearbox.kgD * std::abs(back->Tg));  // never enough to pull the gear out
    EXPECT_LT(std::abs(back->fg), 1e-6 * peak);             // reversal located at fg = 0
    EXPECT_GT(back->t, 0.12);
    EXPECT_NEAR(r.samples.back().xp, r.P.actuator.x1_min, 1e-6);  // back at the first-gear end
}

TEST(GearAutomaton, HoldForceReversalInSynchroReturnsToNeutral) {
    // Engine torque off with the clutch locked: the box unloads and first gear
    // comes out; the synchroniser then has to slow the engine as well (slow),
    // and before the slip closes the currents reverse: back to Neutral.
    const Outcome r = simulate(scenario(R"(
inputs:
  T_e: [[0, 200], [0.01, 200], [0.05, 0]]
  T_w: 20
  T_cM: 576
  i_1: [[0, 0], [0.01, 0], [0.02, 1.5], [0.22, 1.5], [0.23, 0]]
  i_2: [[0, 0], [0.22, 0], [0.23, 1.5]]
)"),
                               0.3);
    const std::vector<std::string> names = r.logged();
    ASSERT_GE(names.size(), 4u) << r.sequence();
    EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 4),
              (std::vector<std::string>{"Engaged1>Disengagement1", "Disengagement1>Neutral", "Neutral>Synchro2",
                                        "Synchro2>Neutral"}));
    const Transition* back = r.find("Synchro2", "Neutral");
    ASSERT_TRUE(back);
    EXPECT_GT(back->t, 0.22);
    EXPECT_GT(std::abs(back->slip), 1.0);  // released by the force, not by the slip
    double peak = 0;
    for (const auto& m : r.samples)
        if (m.state == "Synchro2") peak = std::max(peak, std::abs(m.fg));
    EXPECT_GT(peak, 300.0);
    EXPECT_LT(std::abs(back->fg), 1e-6 * peak);
}

TEST(GearAutomaton, RankTwoSelectsGearsThreeAndFour) {
    const Outcome r = simulate(scenario(std::string(kUpshift) + "  rank: 2\n", 3), kUpshiftDuration);
    const std::vector<std::string> names = r.logged();
    ASSERT_GE(names.size(), 3u) << r.sequence();
    EXPECT_EQ(names[0], "Engaged3>Disengagement3");
    EXPECT_EQ(names[1], "Disengagement3>Neutral");
    EXPECT_EQ(names[2], "Neutral>Synchro4");
    if (names.size() > 3) EXPECT_EQ(names[3], "Synchro4>Engaged4");
}

/** 2nd → 1st, the mirror of kUpshift: i2 1.0 A presses the piston onto the
second-gear detent at xD2 while the locked clutch transmits 90 N·m
(kgD·|Tg| ≈ 900 N > 680 N); the clutch capacity ramps down from 0.12 s until
|fg| = kgD·|Tg|; then i2 2 A drives the piston left across neutral to xS1,
where first gear is synchronised from the right: the main shaft must be
sped up to r1·ωg2 (negative slip). */
std::string downshift(const std::string& rank = "") {
    return R"(
duration: 0.35
initial: {engine_speed_rpm: 2500, gear: 2, clutch: locked, steady: true}
inputs:
  T_e: 90
  T_w: 20
  T_cM: [[0, 576], [0.02, 576], [0.12, 300], [0.16, 0]]
  i_1: 0
  i_2: [[0, 0], [0.01, 0], [0.02, 1.0], [0.15, 1.0], [0.16, 2.0]]
)" + rank;
}

TEST(GearAutomaton, DownshiftSynchronisesFirstGearFromTheRight) {
    const Outcome r = simulate(downshift(), 0.35);
    EXPECT_EQ(r.logged(), (std::vector<std::string>{"Engaged2>Disengagement2", "Disengagement2>Neutral",
                                                    "Neutral>Synchro1", "Synchro1>Engaged1"}))
        << r.sequence();
    expectShiftConditions(r, 2, 1);
    const double kgS = r.P.gearbox.kgS;
    int held = 0;
    for (const auto& m : r.samples) {
        if (m.state != "Synchro1") continue;
        ++held;
        // The main shaft is slower than r1·ωg2: the cone drives it forward,
        // Tg1 < 0 (−Tg1 acts on g1), |Tg1| = kgS·|fg|; the hold resists the push left.
        EXPECT_LT(m.syncTorque, 0.0) << "t " << m.t;
        EXPECT_LT(rel(std::abs(m.syncTorque), kgS * std::abs(m.fg)), 1e-6) << "t " << m.t;
        EXPECT_GT(m.fg, 0.0);
    }
    EXPECT_GT(held, 10);
    EXPECT_NEAR(r.samples.back().xp, r.P.actuator.x1_min, 1e-6);  // on to the first-gear end
    EXPECT_GT(r.e1.frictionLoss, 1.0);                            // the cone dissipated the slip energy
}

TEST(GearAutomaton, RankChangeInNeutralSelectsThirdGear) {
    // Rank 2 from 0.18 s, while the piston crosses neutral (0.154 → 0.22 s).
    const Outcome r = simulate(downshift("  rank: [[0, 1], [0.18, 1], [0.181, 2]]\n"), 0.35);
    EXPECT_EQ(r.logged(), (std::vector<std::string>{"Engaged2>Disengagement2", "Disengagement2>Neutral",
                                                    "Neutral>Synchro3", "Synchro3>Engaged3"}))
        << r.sequence();
    expectShiftConditions(r, 2, 3);  // third gear on the left, like first
    EXPECT_GT(r.find("Neutral", "Synchro3")->t, 0.181);
    for (const auto& m : r.samples)
        if (m.state == "Synchro3") EXPECT_GT(m.syncTorque, 0.0);  // 2 → 3 upshift: the main shaft is braked
}

TEST(GearAutomaton, RankCountsOnlyWhenThePistonLeavesNeutral) {
    // Rank 2 while second gear is engaged and disengaged (ignored: the gear
    // of the Engaged and Disengagement states is the one engaged), back to 1
    // in neutral, 3 during Synchro1 (ignored: the synchroniser is engaged).
    const Outcome r = simulate(downshift("  rank: [[0, 2], [0.17, 2], [0.171, 1], [0.23, 1], [0.231, 3]]\n"), 0.35);
    EXPECT_EQ(r.logged(), (std::vector<std::string>{"Engaged2>Disengagement2", "Disengagement2>Neutral",
                                                    "Neutral>Synchro1", "Synchro1>Engaged1"}))
        << r.sequence();
    const Transition* sy = r.find("Neutral", "Synchro1");
    ASSERT_TRUE(sy);
    EXPECT_LT(sy->t, 0.23);  // the rank-3 change comes during Synchro1
    EXPECT_GT(r.find("Synchro1", "Engaged1")->t, 0.231);
}

TEST(GearAutomaton, InputErrors) {
    const Parameters P = Parameters::defaults();
    auto build = [&](const std::string& body) {
        const Scenario sc = Scenario::loadString(scenario(body), "bad");
        Driveline dl(P, drivelineConfig(sc));
    };
    // gear_schedule and currents together.
    try {
        build("inputs: {T_e: 200, i_1: 0, i_2: 0}\ngear_schedule: [[0.1, 0]]\n");
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("gear_schedule"), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    // One current only.
    EXPECT_THROW(build("inputs: {T_e: 200, i_1: 0}\n"), InputError);
    // rank without the automaton.
    EXPECT_THROW(build("inputs: {T_e: 200, rank: 1}\n"), InputError);
}

namespace {
/** Every sample in `state` has the piston at `x` (held where it turned), and
the speed hold's multiplier is the quasi-static fork force the synchroniser uses. */
void expectHeldAt(const Outcome& r, const std::string& state, double x) {
    int n = 0;
    for (const auto& m : r.samples)
        if (m.state == state) {
            ++n;
            EXPECT_NEAR(m.xp, x, 1e-9) << state << " at " << m.t;
            EXPECT_LT(rel(m.estimate, m.fg), 1e-6) << state << " at " << m.t;
        }
    EXPECT_GT(n, 0) << "no sample in " << state;
}

/** The turn `from` → `to`, located strictly between the thresholds lo < hi
at the piston speed −kTurnSpeed (nullptr, failed, if it did not happen). */
const Transition* expectTurn(const Outcome& r, const std::string& from, const std::string& to, double lo, double hi) {
    const Transition* turn = r.find(from, to);
    if (!turn) {
        ADD_FAILURE() << "no " << from << " -> " << to << " in " << r.sequence();
        return nullptr;
    }
    EXPECT_GT(turn->xp, lo + 1e-4);  // between the thresholds, not at one
    EXPECT_LT(turn->xp, hi - 1e-4);
    EXPECT_NEAR(turn->vp, -GearAutomaton::kTurnSpeed, 0.05 * GearAutomaton::kTurnSpeed);  // located turn
    return turn;
}

/** On to first gear's end stop in Engaged1, the energy account closed. */
void expectEndsEngaged1(const Outcome& r, const Transition& turn) {
    EXPECT_NEAR(r.samples.back().xp, r.P.actuator.x1_min, 1e-6);
    EXPECT_EQ(r.samples.back().state, "Engaged1");
    std::printf("  turn at xp %.4e m, vp %.4e m/s; energy residual %.2e relative\n", turn.xp, turn.vp,
                energyResidual(r));
    EXPECT_LT(energyResidual(r), 1e-6);  // the speed hold does no work; its enabling impulse is booked
}

/** The upshift's engine torque, load and clutch capacity (kUpshift) with other currents. */
std::string upshiftLoads(const std::string& i1, const std::string& i2) {
    return scenario(
        "\ninputs:\n  T_e: [[0, 200], [0.01, 200], [0.05, 90]]\n  T_w: 20\n"
        "  T_cM: [[0, 576], [0.02, 576], [0.12, 300], [0.16, 0]]\n  i_1: " +
        i1 + "\n  i_2: " + i2 + "\n");
}
}  // namespace

TEST(GearAutomaton, StrokeTurningBackBeforeXD2DisengagesWhereItTurned) {
    // The 1.3 A stroke synchronises second gear slowly; its current is cut
    // just after the engagement, before the piston reaches xD2, and i2 drives
    // it back. The sleeve is part-way in: Disengagement2 where the piston
    // turned, out at |fg| = kgD·|Tg| as at xD2, and on to first gear (before
    // the turn was handled, Engaged2 stayed on through neutral to x1_min).
    const Outcome r =
        simulate(upshiftLoads("[[0, 0], [0.01, 0], [0.02, 1.0], [0.15, 1.0], [0.16, 1.3], [0.386, 1.3], [0.39, 0]]",
                              "[[0, 0], [0.386, 0], [0.39, 1.6]]"),
                 0.7);
    const std::vector<std::string> names = r.logged();
    EXPECT_EQ(names, (std::vector<std::string>{"Engaged1>Disengagement1", "Disengagement1>Neutral", "Neutral>Synchro2",
                                               "Synchro2>Engaged2", "Engaged2>Disengagement2", "Disengagement2>Neutral",
                                               "Neutral>Synchro1", "Synchro1>Engaged1"}));
    const Transition* turn = expectTurn(r, "Engaged2", "Disengagement2", r.P.actuator.xS2, r.P.actuator.xD2);
    ASSERT_TRUE(turn);
    expectHeldAt(r, "Disengagement2", turn->xp);
    const Transition* out = r.find("Disengagement2", "Neutral");
    ASSERT_TRUE(out);
    EXPECT_NEAR(out->xp, turn->xp, 1e-9);
    EXPECT_GT(std::abs(out->Tg), 5.0);
    EXPECT_LT(rel(std::abs(out->fg), r.P.gearbox.kgD * std::abs(out->Tg)), 1e-6) << "fg " << out->fg;
    EXPECT_GT(out->fg, 0.0);  // the dog teeth resist the pull toward neutral
    expectEndsEngaged1(r, *turn);
}

TEST(GearAutomaton, StrokeTurningBackBeforeXS1ResynchronisesWhereItTurned) {
    // First gear comes out at xD1 and the currents reverse before the piston
    // reaches xS1: the cone meets the ring where it turned (Synchro1 held
    // there), the slip is still small and first gear is back in (before the
    // turn was handled, Neutral stayed on to x1_min with no ratio).
    const Outcome r = simulate(upshiftLoads("[[0, 0], [0.01, 0], [0.02, 1.0], [0.155, 1.0], [0.158, 0]]",
                                            "[[0, 0], [0.155, 0], [0.158, 1.6]]"),
                               0.3);
    const std::vector<std::string> names = r.logged();
    EXPECT_EQ(names, (std::vector<std::string>{"Engaged1>Disengagement1", "Disengagement1>Neutral", "Neutral>Synchro1",
                                               "Synchro1>Engaged1"}));
    const Transition* turn = expectTurn(r, "Neutral", "Synchro1", r.P.actuator.xD1, r.P.actuator.xS1);
    ASSERT_TRUE(turn);
    const Transition* in = r.find("Synchro1", "Engaged1");
    ASSERT_TRUE(in);
    EXPECT_NEAR(in->xp, turn->xp, 1e-9);  // held where it turned
    EXPECT_LT(rel(in->estimate, in->fg), 1e-6);
    EXPECT_LT(std::abs(in->slip), 1e-3);  // in at zero slip
    EXPECT_GT(in->fg, 0.0);               // the cone resists the push away from neutral
    expectEndsEngaged1(r, *turn);
}
