// Complementarity of every unilateral contact over the full gear shift (the
// default scenario, examples/scenarios/upshift_1_2.yaml: drivetrain, clutch
// actuator, gearbox hydraulics, automaton) and two variants of its valve
// currents built here: i_1 eased from 2.1 A to 1 A after the engagement (the
// run where the piston used to pass through tappet 2 and end in NaN), and a
// reversal (i_1 off, i_2 on: back to first gear). At every integrator step
// and after every event: 0 ≤ g ⊥ F ≥ 0 for the six actuator contacts and the
// clutch actuator's three, a finite state, the piston between its tappets.
// Then the default run with compliant stops (actuator.stop_law) against the
// rigid one.
#include "model/Driveline.h"
#include "studies/DrivelineSetup.h"
#include "studies/ScenarioRun.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace amt;

namespace {

// Tolerances of the rigid checks (the worst values measured are printed):
// a closed contact sits on g = 0 up to the integrator's constraint tolerance
// (min(1e-8, accuracy/100) = 1e-8 m at the default accuracy: Simbody projects
// only when the drift exceeds it; measured −3.4e-9 m after 0.6 s on a stop);
// an open one left at a shut gap penetrates by the touch hysteresis (1e-10 m)
// before its event is located. F is a multiplier that crosses zero at a
// located release (measured −8e-13 N); it is 0 exactly while open, so |g·F|
// is bounded by the gap tolerance times the contact force: the actuator's
// contacts carry < 2 kN (the clutch plate's 8 kN clamp sits within 1e-13 m).
constexpr double kGapTol = 1e-8;      // m
constexpr double kForceTol = 1e-6;    // N: UnilateralContactSpec::releaseTolerance (a contact closed at rest
                                      // under no load opens when F falls through −tol)
constexpr double kProductTol = 2e-5;  // N·m, kGapTol · 2 kN (measured 1.5e-6)

/** Worst complementarity values of one contact over a run. */
struct ContactWorst {
    double minGap = 1e300, minForce = 1e300, maxProduct = 0, maxForce = 0;
    double tMinGap = 0, tMinForce = 0, tMaxProduct = 0;
    void add(double t, double g, double F) {
        maxForce = std::max(maxForce, F);
        if (g < minGap) minGap = g, tMinGap = t;
        if (F < minForce) minForce = F, tMinForce = t;
        if (std::abs(g * F) > maxProduct) maxProduct = std::abs(g * F), tMaxProduct = t;
    }
};

struct ShiftRun {
    std::map<std::string, ContactWorst> contacts;
    long samples = 0;
    bool finite = true;
    double nonFiniteTime = -1;
    double maxPassThrough = 0;          ///< max of x1 − xp and xp − x2 [m] (> 0: piston beyond a tappet)
    std::vector<double> t, xp, x1, x2;  ///< at output times
    EventLog events;
    std::string finalGear;
    long steps = 0;
};

std::string readFile(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string defaultScenarioText() {
    const std::string text = readFile(AMT_SOURCE_DIR "/examples/scenarios/upshift_1_2.yaml");
    EXPECT_FALSE(text.empty());
    return text;
}

/** The scenario with an input table replaced by, or extended with, `rows`
(appended after the table's last row, which must come earlier; a constant
input becomes the table [[0, value]] first). */
std::string withCurrent(const std::string& text, const std::string& input,
                        const std::vector<std::pair<double, double>>& rows, bool replace) {
    YAML::Node doc = YAML::Load(text);
    const YAML::Node in = doc["inputs"][input];
    YAML::Node table(YAML::NodeType::Sequence);
    double tLast = -1;
    if (!replace && in.IsScalar()) {
        table.push_back(std::vector<double>{0.0, in.as<double>()});
        tLast = 0;
    } else if (!replace) {
        for (const auto& r : in) {
            table.push_back(std::vector<double>{r[0].as<double>(), r[1].as<double>()});
            tLast = r[0].as<double>();
        }
    }
    for (const auto& [t, v] : rows) {
        EXPECT_GT(t, tLast) << input << ": the variant's rows must follow the scenario's table";
        table.push_back(std::vector<double>{t, v});
        tLast = t;
    }
    doc["inputs"][input] = table;
    YAML::Emitter out;
    out << doc;
    return out.c_str();
}

/** Runs a scenario text with the given actuator stop law and the solver
settings of the default run, checking every contact at every internal step
of the integrator, after every event and at every output time. */
ShiftRun runShift(const std::string& text, const std::string& origin, const std::string& stopLaw) {
    const Scenario sc = Scenario::loadString(text, origin);
    Parameters p;
    sc.applyParameterOverrides(p);
    p.actuator.stop_law = stopLaw;
    p.validate();
    Driveline dl(p, drivelineConfig(sc));
    State s = dl.makeInitialState();
    const GearActuator& act = dl.getGearboxHydraulics()->actuator();
    std::vector<std::pair<std::string, const UnilateralContact*>> contacts;
    for (int c = 0; c < GearActuatorSpec::NumContacts; ++c)
        contacts.emplace_back(GearActuatorSpec::contactName(c), &act.getContact(c));
    if (const ClutchActuator* ca = dl.getClutchActuator())
        for (const UnilateralContact* c : {&ca->getPlateContact(), &ca->getHomeStop(), &ca->getEndStop()})
            contacts.emplace_back(c->getName(), c);

    const SolverOptions o = solverOptionsFrom(p, sc);
    const MultibodySystem& sys = dl.getPlant().getSystem();
    CPodesIntegrator integ(sys, CPodes::BDF, CPodes::Newton);  // Simulation's settings for "cpodes"
    integ.setAccuracy(o.accuracy);
    integ.setConstraintTolerance(std::min(1e-8, o.accuracy * 1e-2));
    integ.setMaximumStepSize(o.maxStep);
    integ.setMinimumStepSize(o.minStep);
    integ.setProjectInterpolatedStates(true);
    integ.setReturnEveryInternalStep(true);  // every step and every post-event state
    TimeStepper ts(sys, integ);
    ts.setReportAllSignificantStates(true);
    ts.initialize(s);

    ShiftRun r;
    auto check = [&](const State& st) {
        if (st.getSystemStage() < Stage::Acceleration) sys.realize(st, Stage::Acceleration);  // cache only
        ++r.samples;
        const Vector& y = st.getY();
        for (int i = 0; i < y.size(); ++i)
            if (!std::isfinite(y[i]) && r.finite) r.finite = false, r.nonFiniteTime = st.getTime();
        for (const auto& [name, c] : contacts) r.contacts[name].add(st.getTime(), c->getGap(st), c->getForce(st));
        const double xp = act.getPistonPosition(st), x1 = act.getTappet1Position(st), x2 = act.getTappet2Position(st);
        r.maxPassThrough = std::max({r.maxPassThrough, x1 - xp, xp - x2});
    };
    auto record = [&](const State& st) {
        r.t.push_back(st.getTime());
        r.xp.push_back(act.getPistonPosition(st));
        r.x1.push_back(act.getTappet1Position(st));
        r.x2.push_back(act.getTappet2Position(st));
    };
    check(ts.getState());
    record(ts.getState());
    const long nOut = long(std::ceil(sc.duration / o.outputDt - 1e-9));
    for (long k = 1; k <= nOut && r.finite; ++k) {
        const double tOut = std::min(sc.duration, k * o.outputDt);
        while (ts.getTime() < tOut - 1e-14 && r.finite) {
            try {
                ts.stepTo(tOut);
            } catch (const std::exception& e) {
                ADD_FAILURE() << origin << " (" << stopLaw << "): solver failed at t = " << ts.getTime() << ": "
                              << e.what();
                r.finite = false, r.nonFiniteTime = ts.getTime();
                break;
            }
            check(ts.getState());
            if (std::abs(ts.getTime() - tOut) < 1e-14) record(ts.getState());
        }
    }
    r.events = dl.getPlant().getEventLog();
    r.finalGear = dl.gearStateName(ts.getState());
    r.steps = integ.getNumStepsTaken();
    return r;
}

void report(const char* label, const ShiftRun& r) {
    std::printf("%s: %ld checked states, %ld steps, %zu events, final %s, max pass-through %.3e m\n", label, r.samples,
                r.steps, r.events.getEvents().size(), r.finalGear.c_str(), r.maxPassThrough);
    for (const auto& [name, w] : r.contacts)
        std::printf(
            "  %-17s min g %+.2e m (t %.6f)  min F %+.2e N (t %.6f)  max F %.0f N  max |g F| %.2e N m (t %.6f)\n",
            name.c_str(), w.minGap, w.tMinGap, w.minForce, w.tMinForce, w.maxForce, w.maxProduct, w.tMaxProduct);
}

/** The rigid complementarity checks of one run. */
void expectComplementary(const char* label, const ShiftRun& r) {
    report(label, r);
    EXPECT_TRUE(r.finite) << label << ": non-finite state or failure at t = " << r.nonFiniteTime;
    EXPECT_GT(r.samples, 1000) << label;
    EXPECT_EQ(r.contacts.size(), 9u) << label;
    for (const auto& [name, w] : r.contacts) {
        EXPECT_GE(w.minGap, -kGapTol) << label << " " << name << " at t = " << w.tMinGap;
        EXPECT_GE(w.minForce, -kForceTol) << label << " " << name << " at t = " << w.tMinForce;
        EXPECT_LE(w.maxProduct, kProductTol) << label << " " << name << " at t = " << w.tMaxProduct;
    }
    // The piston stays between its tappets: x1 ≤ xp ≤ x2.
    EXPECT_LE(r.maxPassThrough, kGapTol) << label;
}

double gearEvent(const ShiftRun& r, const std::string& from, const std::string& to) {
    return r.events.firstTime("gearbox", from, to);
}

/** The default run, shared by the tests of one process. */
const ShiftRun& rigidDefault() {
    static const ShiftRun r = runShift(defaultScenarioText(), "upshift_1_2.yaml", "rigid");
    return r;
}

}  // namespace

TEST(ShiftContacts, DefaultUpshiftIsComplementaryThroughout) {
    const ShiftRun& r = rigidDefault();
    expectComplementary("default upshift", r);
    EXPECT_EQ(r.finalGear, "Engaged2");
    // The piston carries tappet 2 to its external stop (x2 = x̄2) in second.
    const Parameters p;
    // Within Simbody's position-constraint tolerance (two closed contacts in series drift ~1e-9 m).
    EXPECT_NEAR(r.x2.back(), p.actuator.x2_max, 1e-8);
    EXPECT_NEAR(r.xp.back(), p.actuator.x2_max, 1e-8);
    EXPECT_GT(r.events.count("contact:piston_tappet2"), 0);
}

TEST(ShiftContacts, EasedCurrentAfterEngagementKeepsPistonOnTappet) {
    // The repro of the zero-gap bug: i_1 eased from 2.1 A to 1 A at 0.30 s
    // (the piston used to pass through tappet 2 and fail at 0.335 s).
    const std::string text = withCurrent(defaultScenarioText(), "i_1", {{0.30, 2.1}, {0.31, 1.0}}, false);
    const ShiftRun r = runShift(text, "upshift_1_2 (i_1 eased)", "rigid");
    expectComplementary("i_1 eased", r);
    EXPECT_EQ(r.finalGear, "Engaged2");
    const Parameters p;
    EXPECT_NEAR(r.xp.back(), p.actuator.x2_max, 1e-6);  // 1 A still holds it at the stop
}

TEST(ShiftContacts, CurrentReversalReturnsToFirstComplementary) {
    // Downshift-like reversal once second is engaged: i_1 off, i_2 on.
    std::string text = withCurrent(defaultScenarioText(), "i_1", {{0.30, 2.1}, {0.31, 0.0}}, false);
    text = withCurrent(text, "i_2", {{0.0, 0.0}, {0.30, 0.0}, {0.31, 2.1}}, true);
    const ShiftRun r = runShift(text, "upshift_1_2 (current reversal)", "rigid");
    expectComplementary("current reversal", r);
    EXPECT_LT(gearEvent(r, "Synchro2", "Engaged2"), 0.29) << "the reversal must come after the engagement";
    // Back through Disengagement2, Neutral and Synchro1 into first gear.
    EXPECT_GT(gearEvent(r, "Engaged2", "Disengagement2"), 0.30);
    EXPECT_GT(gearEvent(r, "Neutral", "Synchro1"), gearEvent(r, "Disengagement2", "Neutral"));
    EXPECT_EQ(r.finalGear, "Engaged1");
    const Parameters p;
    EXPECT_NEAR(r.xp.back(), p.actuator.x1_min, 1e-6);
}

TEST(ShiftContacts, CompliantStopsStayCloseToRigid) {
    // The same default run with every actuator stop compliant (k = 1e8 N/m,
    // c = 2e3 N·s/m): it must complete, pass the automaton through the same
    // states at nearly the same instants (measured: within 0.43 ms — with
    // compliant stops the gear comes out at the very instant the piston is
    // held at the detent, 0.44 ms before the rigid run) and follow the rigid
    // piston and tappets to within 0.1 mm (measured 4.7e-5 m at 0.096 s;
    // penetrations F/k reach 1.7e-5 m).
    const ShiftRun& rigid = rigidDefault();
    const ShiftRun c = runShift(defaultScenarioText(), "upshift_1_2.yaml", "compliant");
    report("compliant", c);
    ASSERT_TRUE(c.finite) << "compliant run failed at t = " << c.nonFiniteTime;
    EXPECT_EQ(c.finalGear, "Engaged2");
    ASSERT_EQ(c.t.size(), rigid.t.size());
    double dx = 0, tdx = 0;
    for (std::size_t i = 0; i < c.t.size(); ++i)
        for (double d :
             {std::abs(c.xp[i] - rigid.xp[i]), std::abs(c.x1[i] - rigid.x1[i]), std::abs(c.x2[i] - rigid.x2[i])})
            if (d > dx) dx = d, tdx = c.t[i];
    std::printf("compliant vs rigid: max |dx| %.3e m at t = %.3f s\n", dx, tdx);
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{{"Engaged1", "Disengagement1"},
                                                                                   {"Disengagement1", "Neutral"},
                                                                                   {"Neutral", "Synchro2"},
                                                                                   {"Synchro2", "Engaged2"}}) {
        const double tr = gearEvent(rigid, from, to), tc = gearEvent(c, from, to);
        std::printf("  %s -> %s: rigid %.6f s, compliant %.6f s\n", from.c_str(), to.c_str(), tr, tc);
        EXPECT_NEAR(tc, tr, 1e-3) << from << " -> " << to;
    }
    EXPECT_LT(dx, 1e-4);
}
