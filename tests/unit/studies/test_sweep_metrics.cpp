// ShiftMetrics (studies/ShiftMetrics.h): every metric on an analytic trace and
// event log; the shift request read from scenario tables; impact speed and
// impulse of rigid contacts against m·v·(1 + e) (one body on a stop, two free
// bodies: effective mass m1·m2/(m1 + m2)); the clutch energy of a real run
// against the trace's ∫|Tc·(ωc1 − ωc2)| dt.
#include "core/Simulation.h"
#include "core/WitnessEvent.h"
#include "forces/UnilateralContact.h"
#include "io/Scenario.h"
#include "model/Parameters.h"
#include "studies/ScenarioRun.h"
#include "studies/ShiftMetrics.h"

#include "core/SimTKUsing.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <memory>

using namespace amt;

namespace {

/** Piecewise-linear f(t) through (t, y) points. */
std::function<double(double)> pwl(std::vector<std::pair<double, double>> pts) {
    return [pts](double t) {
        if (t <= pts.front().first) return pts.front().second;
        for (std::size_t i = 1; i < pts.size(); ++i)
            if (t <= pts[i].first) {
                const double u = (t - pts[i - 1].first) / (pts[i].first - pts[i - 1].first);
                return pts[i - 1].second + u * (pts[i].second - pts[i - 1].second);
            }
        return pts.back().second;
    };
}

/** A run result with a synthetic trace of T_gw, T_w, T_e sampled every 1 ms. */
/** A run result whose trace holds `sig` sampled every 1 ms over [0, 0.6] s. */
ScenarioRunResult sampledRun(std::vector<Signal> sig) {
    ScenarioRunResult r;
    r.trace = Recorder(std::move(sig));
    MultibodySystem sys;  // an empty system: only the state's time is used
    SimbodyMatterSubsystem matter(sys);
    State s = sys.realizeTopology();
    for (int k = 0; k <= 600; ++k) {
        s.setTime(k * 1e-3);
        r.trace.sample(s);
    }
    return r;
}

ScenarioRunResult syntheticRun(const std::function<double(double)>& Tgw) {
    const auto Te = pwl({{0, 200}, {0.01, 200}, {0.05, 90}});
    ScenarioRunResult r = sampledRun({{"T_gw", "N*m", [Tgw](const State& s) { return Tgw(s.getTime()); }},
                                      {"T_w", "N*m", [](const State&) { return 20.0; }},
                                      {"T_e", "N*m", [Te](const State& s) { return Te(s.getTime()); }}});
    r.summary = {{"energy", {{"clutch_slip_loss_J", 1234.5}}}};
    return r;
}

/** A slider of mass m on Ground with a generalized force f(s). */
class SliderForce : public Force::Custom::Implementation {
public:
    SliderForce(const MobilizedBody& b, double f) : b_(b), f_(f) {}
    void calcForce(const State& s, Vector_<SpatialVec>&, Vector_<Vec3>&, Vector& mf) const override {
        b_.applyOneMobilityForce(s, 0, f_, mf);
    }
    Real calcPotentialEnergy(const State&) const override { return 0; }

private:
    MobilizedBody b_;
    double f_;
};

MobilizedBody::Slider addSlider(Plant& p, double m) {
    Body::Rigid body(MassProperties(m, Vec3(0), Inertia(1e-3)));
    return MobilizedBody::Slider(p.updMatter().Ground(), Transform(), body, Transform());
}

/** Runs a finalized plant from `s` to tEnd (RK-Merson, accuracy 1e-9); its event log. */
const std::vector<LoggedEvent>& runPlant(Plant& plant, State& s, double tEnd) {
    plant.updAux().applyZWeights(s);
    SolverOptions o;
    o.integrator = "rkmerson";
    o.accuracy = 1e-9;
    Simulation(plant.getSystem(), o).run(s, tEnd, [](const State&) {});
    return plant.getEventLog().getEvents();
}

}  // namespace

TEST(ShiftMetrics, AnalyticTraceAndEvents) {
    // T_gw: 600 N·m, down to 0 over 0.05–0.10 s, 0 through neutral, up to 700 over 0.25–0.35 s.
    ScenarioRunResult r = syntheticRun(pwl({{0, 600}, {0.05, 600}, {0.10, 0}, {0.25, 0}, {0.35, 700}}));
    r.events.add(0.08, "clutch", "locked", "slipping");
    r.events.add(0.09, "gearbox", "Engaged1", "Disengagement1");
    r.events.add(0.10, "gearbox", "Disengagement1", "Neutral");
    r.events.add(0.11, "contact:a", "open", "impact", 0.1, 0.02);
    r.events.add(0.12, "contact:a", "closed", "open");  // a release: no impact
    r.events.add(0.13, "contact:b", "open", "closed");  // closing at rest: no impact
    r.events.add(0.15, "gearbox", "Neutral", "Synchro2");
    r.events.add(0.20, "gearbox", "Synchro2", "Engaged2");
    r.events.add(0.21, "contact:b", "open", "closed", 0.3, 0.05);
    r.events.add(0.45, "clutch", "slipping", "locked");
    const Parameters p;
    const ShiftMetrics m = computeShiftMetrics(r, p);  // t_req from the trace's T_e column
    EXPECT_NEAR(m.requestTime, 0.01, 1e-12);
    EXPECT_NEAR(m.gearOutTime, 0.10, 1e-15);
    EXPECT_NEAR(m.gearInTime, 0.20, 1e-15);
    EXPECT_NEAR(m.shiftTime, 0.45 - 0.01, 1e-12);
    EXPECT_NEAR(m.synchroTime, 0.05, 1e-12);
    // Below 10 % of 600 N·m: from 0.05 + 0.05·540/600 to 0.25 + 0.10·60/700.
    EXPECT_NEAR(m.torqueInterruptionTime, (0.25 + 0.1 * 60.0 / 700.0) - (0.05 + 0.05 * 0.9), 1e-9);
    // Steepest T_gw slope 600/0.05 N·m/s over Jw.
    EXPECT_NEAR(m.peakJerk, 12000.0 / p.drivetrain.Jw, 1e-6);
    EXPECT_EQ(m.clutchEnergy, 1234.5);
    EXPECT_EQ(m.impacts, 2);
    EXPECT_EQ(m.peakImpactSpeed, 0.3);
    EXPECT_EQ(m.peakImpactImpulse, 0.05);

    // A clutch locked when the new gear goes in ends the shift there; an
    // explicit request time wins over the trace.
    ScenarioRunResult r2 = syntheticRun(pwl({{0, 600}}));
    r2.events.add(0.10, "gearbox", "Engaged1", "Neutral");
    r2.events.add(0.20, "gearbox", "Neutral", "Engaged2");
    ShiftMetricsOptions o;
    o.requestTime = 0.02;
    const ShiftMetrics m2 = computeShiftMetrics(r2, p, o);
    EXPECT_NEAR(m2.shiftTime, 0.18, 1e-12);
    EXPECT_TRUE(std::isnan(m2.synchroTime));    // no synchroniser state
    EXPECT_EQ(m2.torqueInterruptionTime, 0.0);  // T_gw never dropped
    EXPECT_EQ(m2.peakJerk, 0.0);
    EXPECT_EQ(m2.impacts, 0);
    EXPECT_TRUE(std::isnan(m2.peakImpactSpeed));

    // No gear in: the shift never ends, torque interruption runs to the end.
    ScenarioRunResult r3 = syntheticRun(pwl({{0, 600}, {0.05, 600}, {0.10, 0}}));
    r3.events.add(0.10, "gearbox", "Engaged1", "Neutral");
    const ShiftMetrics m3 = computeShiftMetrics(r3, p);
    EXPECT_TRUE(std::isnan(m3.shiftTime));
    EXPECT_NEAR(m3.torqueInterruptionTime, 0.6 - 0.095, 1e-9);
}

TEST(ShiftMetrics, RequestTimeFromScenarioTables) {
    const Scenario a = Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2.yaml");
    EXPECT_EQ(shiftRequestTime(a), 0.01);  // T_e and i_1 leave their t = 0 values at 0.01 s
    const Scenario b = Scenario::loadString(R"(name: x
duration: 0.3
initial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}
inputs: {T_e: [[0, 100], [0.05, 100], [0.1, 50]], T_w: [[0, 10], [0.01, 20]], T_cM: [[0, 500], [0.03, 500], [0.04, 0]]}
gear_schedule: [[0.08, 0], [0.2, 2]]
)",
                                            "b");
    EXPECT_EQ(shiftRequestTime(b), 0.03);  // T_cM first; the road load T_w does not count
}

TEST(ShiftMetrics, ImpactImpulseIsMomentumChange) {
    for (double e : {0.0, 0.5}) {
        // One body (m = 0.5 kg) dropped from L = 10 mm onto a stop by F = 10 N: v = √(2FL/m), J = m·v·(1 + e).
        const double m = 0.5, F = 10, L = 0.01;
        Plant plant;
        MobilizedBody::Slider body = addSlider(plant, m);
        UnilateralContactSpec spec;
        spec.restitution = e;
        spec.localizationWindow = eventWindowFor(plant.getSystem(), 1e-12, 1e-9);
        UnilateralContact stop("stop", plant, {body}, {1.0}, 0.0, spec);
        Force::Custom(plant.updForces(), new SliderForce(body, -F));
        State s = plant.finalize();
        body.setOneQ(s, 0, L);
        stop.initialize(s);
        const auto& ev = runPlant(plant, s, 0.06);
        ASSERT_FALSE(ev.empty());
        const double v = std::sqrt(2 * F * L / m);
        EXPECT_NEAR(ev[0].speed, v, 1e-6 * v) << "e = " << e;
        EXPECT_NEAR(ev[0].impulse, m * v * (1 + e), 1e-6 * m * v) << "e = " << e;
    }
    // Two free bodies: m1 = 0.3 kg at 0.2 m/s onto m2 = 0.1 kg at rest, 1 cm apart, e = 0.4.
    const double m1 = 0.3, m2 = 0.1, v = 0.2, e = 0.4;
    Plant plant;
    MobilizedBody::Slider a = addSlider(plant, m1), b = addSlider(plant, m2);
    UnilateralContactSpec spec;
    spec.restitution = e;
    spec.localizationWindow = eventWindowFor(plant.getSystem(), 1e-12, 1e-9);
    UnilateralContact c("ab", plant, {a, b}, {-1.0, 1.0}, 0.0, spec);  // g = x_b − x_a
    State s = plant.finalize();
    b.setOneQ(s, 0, 0.01);
    a.setOneU(s, 0, v);
    c.initialize(s);
    const auto& ev = runPlant(plant, s, 0.1);
    ASSERT_EQ(ev.size(), 1u);
    const double J = m1 * m2 / (m1 + m2) * v * (1 + e);
    EXPECT_NEAR(ev[0].speed, v, 1e-9);
    EXPECT_NEAR(ev[0].impulse, J, 1e-6 * J);
    EXPECT_NEAR(b.getOneU(s, 0), J / m2, 1e-9);  // the impulse is what body b received
}

TEST(ShiftMetrics, ClutchEnergyIsTheSlipLossOfTheTrace) {
    Scenario sc = Scenario::loadFile(std::string(AMT_SOURCE_DIR) + "/examples/scenarios/upshift_1_2_drivetrain.yaml");
    Parameters p = Parameters::defaults();
    sc.applyParameterOverrides(p);
    p.validate();
    const ScenarioRunResult r = runScenario(p, sc);
    ShiftMetricsOptions o;
    o.requestTime = shiftRequestTime(sc);
    const ShiftMetrics m = computeShiftMetrics(r, p, o);
    const auto& t = r.trace.getTime();
    const auto& Tc = r.trace.getColumn("T_c");
    const auto& w1 = r.trace.getColumn("omega_c1");
    const auto& w2 = r.trace.getColumn("omega_c2");
    double E = 0;
    for (std::size_t k = 0; k + 1 < t.size(); ++k)
        E += 0.5 * (t[k + 1] - t[k]) *
             (std::abs(Tc[k] * (w1[k] - w2[k])) + std::abs(Tc[k + 1] * (w1[k + 1] - w2[k + 1])));
    ASSERT_GT(E, 100.0);
    EXPECT_NEAR(m.clutchEnergy, E, 1e-3 * E);
    // The shift ends when the clutch locks in second gear.
    EXPECT_NEAR(m.endTime, r.events.firstTime("clutch", "slipping", "locked", m.gearInTime), 0);
    EXPECT_NEAR(m.shiftTime, m.endTime - 0.01, 1e-12);
}

TEST(ShiftMetrics, AControllersGearRequestIsTheRequestAndTheDriversDemandIsNot) {
    // A drive cycle lifts the throttle (T_e table) before the controller's request.
    const Scenario a = Scenario::loadString(R"(name: a
duration: 0.6
initial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}
inputs: {T_e: [[0, 250], [0.05, 250], [0.08, 200]]}
controller: {type: amt_shift, shifts: [[0.1, 2], [0.2, 2], [0.4, 3]]}
)",
                                            "a");
    EXPECT_EQ(shiftRequestTime(a), 0.1);
    const std::vector<GearRequest> q = gearRequests(a);  // the repeated request for 2 is no shift
    ASSERT_EQ(q.size(), 2u);
    EXPECT_EQ(q[0].t, 0.1);
    EXPECT_EQ(q[0].gear, 2);
    EXPECT_EQ(q[1].t, 0.4);
    EXPECT_EQ(q[1].gear, 3);
    // A launch's request keeps the engaged gear: the driver's demand starts it.
    const Scenario b = Scenario::loadString(R"(name: b
duration: 0.6
initial: {engine_speed_rpm: 800, gear: 1, clutch: open}
inputs: {T_e: [[0, 0], [0.05, 0], [0.35, 440]]}
controller: {type: amt_shift, shifts: [[0.3, 1]]}
)",
                                            "b");
    EXPECT_EQ(shiftRequestTime(b), 0.05);
    EXPECT_TRUE(gearRequests(b).empty());
    const std::string dir = std::string(AMT_SOURCE_DIR) + "/examples/scenarios/";
    EXPECT_EQ(shiftRequestTime(Scenario::loadFile(dir + "drive_cycle_120s_closed_loop.yaml")), 8.01);
    EXPECT_EQ(gearRequests(Scenario::loadFile(dir + "drive_cycle_120s_closed_loop.yaml")).size(), 12u);
    EXPECT_EQ(shiftRequestTime(Scenario::loadFile(dir + "launch_1_closed_loop.yaml")), 0.05);
    EXPECT_EQ(shiftRequestTime(Scenario::loadFile(dir + "upshift_1_2_closed_loop.yaml")), 0.01);
}

TEST(ShiftMetrics, EachShiftOfARunIsMeasuredInItsOwnWindow) {
    const Scenario sc = Scenario::loadString(R"(name: two
duration: 0.6
initial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}
inputs: {T_e: 200}
controller: {type: amt_shift, shifts: [[0.1, 2], [0.4, 3]]}
)",
                                             "two");
    // Slip ω_c1 − ω_c2: a triangle of 10 rad/s over [0.12, 0.30] and one of
    // 20 rad/s over [0.42, 0.55], under T_c = 100 N·m: 90 J and 130 J.
    const auto slip = pwl({{0.12, 0}, {0.2, 10}, {0.3, 0}, {0.42, 0}, {0.5, 20}, {0.55, 0}});
    const auto Tgw = pwl({{0, 600}, {0.12, 600}, {0.15, 0}, {0.3, 600}, {0.42, 600}, {0.45, 0}, {0.55, 500}});
    ScenarioRunResult r = sampledRun({{"T_gw", "N*m", [Tgw](const State& s) { return Tgw(s.getTime()); }},
                                      {"T_w", "N*m", [](const State&) { return 20.0; }},
                                      {"T_c", "N*m", [](const State&) { return 100.0; }},
                                      {"omega_c1", "rad/s", [slip](const State& s) { return 300 + slip(s.getTime()); }},
                                      {"omega_c2", "rad/s", [](const State&) { return 300.0; }}});
    r.summary = {{"energy", {{"clutch_slip_loss_J", 220.0}}}};
    // One shift's events: clutch open, gear out, an impact, synchro, gear in, clutch locked [s].
    auto addShift = [&r](int from, int to, std::array<double, 6> t, double impactSpeed) {
        const std::string g = std::to_string(to);
        r.events.add(t[0], "clutch", "locked", "slipping");
        r.events.add(t[1], "gearbox", "Engaged" + std::to_string(from), "Neutral");
        r.events.add(t[2], "contact:a", "open", "closed", impactSpeed, 0.01);
        r.events.add(t[3], "gearbox", "Neutral", "Synchro" + g);
        r.events.add(t[4], "gearbox", "Synchro" + g, "Engaged" + g);
        r.events.add(t[5], "clutch", "slipping", "locked");
    };
    addShift(1, 2, {0.12, 0.15, 0.16, 0.17, 0.20, 0.30}, 0.5);
    addShift(2, 3, {0.42, 0.45, 0.46, 0.48, 0.51, 0.55}, 0.2);
    const Parameters p;
    const std::vector<ShiftMetrics> m = computeEachShiftMetrics(r, p, sc);
    ASSERT_EQ(m.size(), 2u);
    EXPECT_NEAR(m[0].shiftTime, 0.30 - 0.1, 1e-12);
    EXPECT_NEAR(m[0].synchroTime, 0.03, 1e-12);
    EXPECT_NEAR(m[0].clutchEnergy, 90.0, 1e-9);
    EXPECT_EQ(m[0].impacts, 1);
    EXPECT_EQ(m[0].peakImpactSpeed, 0.5);
    EXPECT_NEAR(m[1].requestTime, 0.4, 0);
    EXPECT_NEAR(m[1].gearOutTime, 0.45, 0);
    EXPECT_NEAR(m[1].shiftTime, 0.55 - 0.4, 1e-12);
    EXPECT_NEAR(m[1].synchroTime, 0.03, 1e-12);
    EXPECT_NEAR(m[1].clutchEnergy, 130.0, 1e-9);
    EXPECT_EQ(m[1].impacts, 1);
    EXPECT_EQ(m[1].peakImpactSpeed, 0.2);
    // Peak jerk within each window: T_gw's steepest fall, 600 N·m over 30 ms in both.
    EXPECT_NEAR(m[0].peakJerk, 600 / 0.03 / p.drivetrain.Jw, 1e-6 * m[0].peakJerk);
    EXPECT_NEAR(m[1].peakJerk, 600 / 0.03 / p.drivetrain.Jw, 1e-6 * m[1].peakJerk);
    nlohmann::json j = eachShiftMetricsJson(m);
    ASSERT_EQ(j.size(), 2u);
    EXPECT_EQ(j[1]["target_gear"], 3);
    EXPECT_EQ(j[1]["completed"], true);

    // The second shift's clutch never locks again: it is not completed, and
    // the first's figures do not change.
    ScenarioRunResult r2 = r;
    r2.events = EventLog();
    for (const LoggedEvent& e : r.events.getEvents())
        if (e.time < 0.55) r2.events.add(e.time, e.subsystem, e.from, e.to, e.speed, e.impulse);
    const std::vector<ShiftMetrics> m2 = computeEachShiftMetrics(r2, p, sc);
    ASSERT_EQ(m2.size(), 2u);
    EXPECT_EQ(m2[0].shiftTime, m[0].shiftTime);
    EXPECT_TRUE(std::isnan(m2[1].shiftTime));
    EXPECT_EQ(eachShiftMetricsJson(m2)[1]["completed"], false);

    // The first shift's clutch never locks: its span ends with its window
    // (0.4 s), so the second shift's torque dip is not counted in it.
    ScenarioRunResult r3 = r;
    r3.events = EventLog();
    for (const LoggedEvent& e : r.events.getEvents())
        if (e.time != 0.30) r3.events.add(e.time, e.subsystem, e.from, e.to, e.speed, e.impulse);
    const std::vector<ShiftMetrics> m3 = computeEachShiftMetrics(r3, p, sc);
    ASSERT_EQ(m3.size(), 2u);
    EXPECT_FALSE(m3[0].completed());
    EXPECT_TRUE(m3[1].completed());
    // T_gw below 60 N·m from 0.12 + 0.03·0.9 to 0.15 + 0.15·0.1 only.
    EXPECT_NEAR(m3[0].torqueInterruptionTime, 0.165 - 0.147, 1e-9);
}
