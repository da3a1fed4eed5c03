// Clutch actuator (MODEL.md §3, paper eq. 3): element oracles, the static
// release characteristic against cr·fcb = fc0, the quasi-static clamp load
// against the contact multiplier, energy closure, and the event-driven
// lift-off / landing against an independent dense hybrid RK4 reference.
#include "core/InputError.h"
#include "core/Simulation.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "model/ClutchActuator.h"
#include "rigs/ClutchCharacteristic.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

using namespace amt;
using SimTK::Stage;
using SimTK::State;

namespace {

// ---------------------------------------------------------------------------
// An independent reference: paper eq. 3 integrated by classical RK4 on a
// uniform 1 µs grid, each contact an explicit hybrid mode, every switch
// located by bisection on the RK4 step from its start (rounding-level roots).
// ---------------------------------------------------------------------------
struct RefEvent {
    double t;
    std::string name, from, to;
    bool zeroForce = false;  ///< a capture at (numerically) zero contact force: open or closed alike
    double speed = 0;        ///< approach speed of an impact [m/s]
};
struct RefSample {
    double t, x1, v1, x2, v2;
};

class Reference {
public:
    Reference(const Parameters& p, Table1D pcp) : p_(p), c_(p.clutch), pcp_(std::move(pcp)) {}

    void run(double tEnd, double h, double sampleDt, std::vector<RefEvent>& events, std::vector<RefSample>& out) {
        Y y{0, 0, 0, 0};
        // Static start at pcp(0) = 0: piston home (zero force, open), plate clamped.
        closed_[kPlate] = true;
        closed_[kHome] = closed_[kEnd] = false;
        const long n = std::lround(tEnd / h), every = std::lround(sampleDt / h);
        out.push_back({0, y[0], y[1], y[2], y[3]});
        for (long k = 0; k < n; ++k) {
            double t = k * h;
            const double tNext = (k + 1) * h;
            for (int guard = 0; guard < 1000 && t < tNext; ++guard) {
                // Just after a bounce the gap is 0: a first short step lifts it
                // above 0 so that the end of a hop shorter than h is seen.
                const double dt = std::min(tNext - t, hop_ > 0 ? hop_ : tNext - t);
                hop_ = 0;
                Y w0 = witnesses(t, y);
                Y y1 = rk4(t, y, dt);
                Y w1 = witnesses(t + dt, y1);
                int first = -1;
                double thFirst = dt;
                for (int i = 0; i < 3; ++i) {
                    if (!(w0[i] > 0 && w1[i] <= 0)) continue;
                    double lo = 0, hi = dt;  // w(lo) > 0 >= w(hi)
                    for (int it = 0; it < 80; ++it) {
                        const double mid = 0.5 * (lo + hi);
                        (witnesses(t + mid, rk4(t, y, mid))[i] > 0 ? lo : hi) = mid;
                    }
                    if (hi < thFirst || first < 0) {
                        thFirst = hi;
                        first = i;
                    }
                }
                if (first < 0) {
                    y = y1;
                    t += dt;
                    continue;
                }
                y = rk4(t, y, thFirst);
                t += thFirst;
                handle(first, t, y, events);
            }
            if ((k + 1) % every == 0) out.push_back({tNext, y[0], y[1], y[2], y[3]});
        }
    }

private:
    using Y = std::array<double, 4>;  // x1 v1 x2 v2 (or three witnesses)
    enum { kPlate = 0, kHome = 1, kEnd = 2 };

    double fcb(double x) const { return p_.clutchSpringForce(x); }
    double b1(double v) const { return c_.bc1_visc * v + c_.bc1_coulomb * std::tanh(v / c_.bc1_vsmooth); }
    double pistonForce(double t, const Y& y) const { return -b1(y[1]) - fcb(y[0]) + c_.Acp * pcp_(t); }
    double plateForce(const Y& y) const {
        return -c_.bc2_visc * y[3] + p_.clutchLeverRatio(y[0]) * fcb(y[0]) - c_.kc * y[2] - c_.fc0;
    }
    Y deriv(double t, const Y& y) const {
        const bool pistonHeld = closed_[kHome] || closed_[kEnd];
        return {y[1], pistonHeld ? 0.0 : pistonForce(t, y) / c_.mc1, y[3],
                closed_[kPlate] ? 0.0 : plateForce(y) / c_.mc2};
    }
    Y rk4(double t, const Y& y, double h) const {
        auto add = [](const Y& a, const Y& b, double s) {
            return Y{a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2], a[3] + s * b[3]};
        };
        const Y k1 = deriv(t, y), k2 = deriv(t + h / 2, add(y, k1, h / 2)), k3 = deriv(t + h / 2, add(y, k2, h / 2)),
                k4 = deriv(t + h, add(y, k3, h));
        Y r;
        for (int i = 0; i < 4; ++i) r[i] = y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        return r;
    }
    /** Positive while the current mode persists. */
    Y witnesses(double t, const Y& y) const {
        return {closed_[kPlate] ? -plateForce(y) : y[2],                // nc, or the lift
                closed_[kHome] ? -pistonForce(t, y) : y[0],             // home stop force, or the gap
                closed_[kEnd] ? pistonForce(t, y) : c_.xc1_max - y[0],  // end stop force, or the gap
                0};
    }
    void handle(int i, double t, Y& y, std::vector<RefEvent>& events) {
        static const char* names[] = {"contact:plate", "contact:piston_home", "contact:piston_end"};
        if (closed_[i]) {
            closed_[i] = false;
            events.push_back({t, names[i], "closed", "open"});
            return;
        }
        const int xi = i == kPlate ? 2 : 0, vi = xi + 1;
        const double dir = i == kEnd ? -1 : 1;  // gap = dir·x + offset
        const double approach = -dir * y[vi];
        y[xi] = i == kEnd ? c_.xc1_max : 0.0;
        if (approach > c_.capture_speed && c_.restitution > 0) {
            y[vi] = -c_.restitution * y[vi];
            events.push_back({t, names[i], "open", "impact", false, approach});
            // Hop duration ~ 2·v·m/|F|; take its first eighth as the next step.
            const double F = i == kPlate ? plateForce(y) : pistonForce(t, y);
            const double m = i == kPlate ? c_.mc2 : c_.mc1;
            hop_ = 0.25 * c_.restitution * approach * m / std::max(std::abs(F), 1e-300);
            return;
        }
        // Captured: it closes if the contact can hold the bodies together
        // (closed force >= 0); otherwise it stays open at rest on the stop.
        y[vi] = 0;
        const double F = i == kPlate ? -plateForce(y) : (i == kHome ? -pistonForce(t, y) : pistonForce(t, y));
        closed_[i] = F >= 0;
        events.push_back({t, names[i], "open", closed_[i] ? "closed" : "impact", std::abs(F) < 1e-6, approach});
    }

    const Parameters& p_;
    const ClutchParams& c_;
    Table1D pcp_;
    bool closed_[3] = {true, false, false};
    double hop_ = 0;
};

/** A pressure step 0 -> pHigh -> 0 (0.5 ms rise, 1 ms fall; on the reference's grid). */
Table1D stepTable(double pHigh) { return Table1D({0, 0.005, 0.0055, 0.06, 0.061, 0.12}, {0, 0, pHigh, pHigh, 0, 0}); }

struct SimSample {
    double t, x1, v1, x2, v2, nc, ncMult;
    bool plateClosed;
};
struct SimRun {
    std::vector<LoggedEvent> events;
    std::vector<SimSample> samples;
    EnergyAccount e0, e1;
    RunStats stats;
    int plateImpacts = 0;
    double peakImpact = 0;
};

SimRun runActuator(const Parameters& params, const Table1D& pcp, double tEnd, double accuracy, double dt,
                   const std::string& integrator = "cpodes") {
    Parameters p = params;
    p.solver.accuracy = accuracy;
    Plant plant;
    ClutchActuator act(plant, p, [pcp](double t) { return pcp(t); });
    plant.addBreakpoints(pcp.x());
    State s = plant.finalize();
    s.setTime(0);
    act.settle(s);
    plant.updAux().applyZWeights(s);
    SimRun r;
    r.e0 = plant.getEnergy(s);
    SolverOptions o;
    o.accuracy = accuracy;
    o.outputDt = dt;
    o.maxStep = 1e-3;
    o.integrator = integrator;
    Simulation sim(plant.getSystem(), o);
    r.stats = sim.run(s, tEnd, [&](const State& st) {
        r.samples.push_back({st.getTime(), act.getPistonPosition(st), act.getPistonSpeed(st), act.getPlateLift(st),
                             act.getPlateSpeed(st), act.getNormalForce(st), act.getContactMultiplier(st),
                             act.getPlateContact().isClosed(st)});
    });
    r.e1 = plant.getEnergy(s);
    r.events = plant.getEventLog().getEvents();
    r.plateImpacts = act.getPlateContact().getNumImpacts();
    r.peakImpact = act.getPlateContact().getPeakImpactSpeed();
    return r;
}

double residual(const EnergyAccount& e0, const EnergyAccount& e1) {
    return e1.inputWork - (e1.stored() - e0.stored()) - e1.dissipated();
}

void printEvents(const char* title, const std::vector<LoggedEvent>& ev) {
    std::cout << title << ": " << ev.size() << " events\n";
    for (const auto& e : ev)
        std::printf("  %.9f %s %s -> %s\n", e.time, e.subsystem.c_str(), e.from.c_str(), e.to.c_str());
}

}  // namespace

// ---------------------------------------------------------------------------
// Elements and statics
// ---------------------------------------------------------------------------

TEST(ClutchActuatorElements, DiaphragmSpringForceLeverAndEnergy) {
    Parameters p = Parameters::defaults();
    Plant plant;
    ClutchActuator act(plant, p, [](double) { return 0.0; });
    const DiaphragmSpring& d = act.getDiaphragm();
    // MODEL.md §3 polynomial: V(10 mm) = 6e5·x²/2 − 6e7·x³/3 + 2.5e9·x⁴/4 = 30 − 20 + 6.25 J.
    EXPECT_NEAR(d.springEnergy(0.01), 16.25, 1e-12);
    EXPECT_EQ(d.springEnergy(0.0), 0.0);
    for (double x : {0.0, 1e-3, 5.0258e-3, 0.01, 0.012}) {
        EXPECT_NEAR(d.springForce(x), p.clutchSpringForce(x), 1e-9) << x;
        EXPECT_NEAR(d.leverRatio(x), p.clutchLeverRatio(x), 1e-15) << x;
        const double h = 1e-6;  // V' = fcb
        EXPECT_NEAR((d.springEnergy(x + h) - d.springEnergy(x - h)) / (2 * h), d.springForce(x), 1e-4) << x;
    }
    // A table: its energy is the exact trapezoid area, clamped outside.
    Parameters q = p;
    q.clutch.fcb_table = Table1D({0.0, 0.004, 0.012}, {0.0, 2000.0, 3000.0});
    Plant plant2;
    ClutchActuator act2(plant2, q, [](double) { return 0.0; });
    const DiaphragmSpring& t = act2.getDiaphragm();
    EXPECT_NEAR(t.springEnergy(0.004), 0.5 * 2000 * 0.004, 1e-12);
    EXPECT_NEAR(t.springEnergy(0.008), 4.0 + 0.5 * (2000 + 2500) * 0.004, 1e-12);
    EXPECT_NEAR(t.springEnergy(0.013), 4.0 + 0.5 * (2000 + 3000) * 0.008 + 3000 * 0.001, 1e-12);
    EXPECT_NEAR(t.springForce(0.008), 2500, 1e-9);
}

TEST(ClutchActuatorStatics, SettleIsAStaticEquilibriumOfTheAssembledSystem) {
    const Parameters p = Parameters::defaults();
    const ClutchParams& c = p.clutch;
    for (double pcp : {0.0, 1e6, 2.5e6, 2.9e6, 4e6, 5e6}) {
        Plant plant;
        ClutchActuator act(plant, p, [pcp](double) { return pcp; });
        State s = plant.finalize();
        act.settle(s);
        plant.getSystem().realize(s, Stage::Acceleration);
        const double x1 = act.getPistonPosition(s), fcb = p.clutchSpringForce(x1);
        if (c.Acp * pcp >= p.clutchSpringForce(c.xc1_max)) {
            EXPECT_EQ(x1, c.xc1_max);
            EXPECT_TRUE(act.getEndStop().isClosed(s));
            EXPECT_NEAR(act.getEndStop().getForce(s), c.Acp * pcp - fcb, 1e-9 * fcb);  // stop carries the excess
        } else {
            EXPECT_NEAR(fcb, c.Acp * pcp, 1e-9 * (1 + fcb)) << pcp;  // Acp·pcp = fcb(xc1)
            EXPECT_FALSE(act.getEndStop().isClosed(s));
        }
        EXPECT_FALSE(act.getHomeStop().isClosed(s));  // pcp = 0: home at zero force stays open
        const double lift = p.clutchLeverRatio(x1) * fcb;
        EXPECT_EQ(act.getPlateContact().isClosed(s), lift < c.fc0) << pcp;
        if (lift < c.fc0)
            EXPECT_NEAR(act.getContactMultiplier(s), c.fc0 - lift, 1e-9 * c.fc0);
        else
            EXPECT_NEAR(act.getPlateLift(s), (lift - c.fc0) / c.kc, 1e-15);
        // Nothing moves: both sliders' accelerations vanish.
        EXPECT_NEAR(act.getPiston().getOneUDot(s, 0), 0, 1e-9) << pcp;
        EXPECT_NEAR(act.getPlate().getOneUDot(s, 0), 0, 1e-9) << pcp;
    }
}

TEST(ClutchActuatorStatics, QuasiStaticClampLoadEqualsContactMultiplier) {
    // nc = fc0 + kc·xc2 − cr·fcb + bc2(ẋc2) from positions and speeds (what the
    // friction clutch sees at Dynamics stage) against the multiplier Simbody
    // computes at Acceleration stage, over random closed-contact states.
    const Parameters p = Parameters::defaults();
    const Table1D pcp = stepTable(4e6);
    Plant plant;
    ClutchActuator act(plant, p, [pcp](double t) { return pcp(t); });
    State s0 = plant.finalize();
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(0, 1);
    double worst = 0;
    for (int k = 0; k < 200; ++k) {
        State s = s0;
        s.setTime(0.12 * U(rng));
        act.settle(s);
        act.getPlateContact().setClosed(s, true);
        act.getPiston().setOneQ(s, 0, p.clutch.xc1_max * U(rng));
        act.getPiston().setOneU(s, 0, 2 * U(rng) - 1);
        act.getPlate().setOneQ(s, 0, 1e-9 * (2 * U(rng) - 1));
        act.getPlate().setOneU(s, 0, 1e-3 * (2 * U(rng) - 1));
        plant.getSystem().realize(s, Stage::Dynamics);
        const double nc = act.getNormalForce(s);
        plant.getSystem().realize(s, Stage::Acceleration);
        const double lambda = act.getContactMultiplier(s);
        worst = std::max(worst, std::abs(nc - lambda) / p.clutch.fc0);
        EXPECT_NEAR(act.getPlate().getOneUDot(s, 0), 0, 1e-9);
    }
    std::cout << "max |nc - multiplier| / fc0 over 200 random states: " << worst << "\n";
    EXPECT_LT(worst, 1e-9);
}

// ---------------------------------------------------------------------------
// The release characteristic (examples/clutch_characteristic)
// ---------------------------------------------------------------------------

namespace {
void checkCharacteristic(const Parameters& p, const ClutchCharacteristicResult& r, const char* what) {
    const ClutchParams& c = p.clutch;
    ASSERT_FALSE(std::isnan(r.liftOffTime)) << what;
    ASSERT_FALSE(std::isnan(r.landingTime)) << what;
    // cr(xc1)·fcb(xc1) = fc0 where the plate lifts (the event is the zero of nc).
    const double xStar = clutchLiftOffPosition(p);
    EXPECT_NEAR(r.liftOffPiston, xStar, 1e-4 * xStar) << what;
    double minX2 = 1, minNc = 1e300, maxCompl = 0;
    for (const auto& row : r.rows) {
        minX2 = std::min(minX2, row.x_c2);
        minNc = std::min(minNc, row.n_c);
        maxCompl = std::max(maxCompl, std::abs(row.n_c * row.x_c2));
        if (row.plateClosed)
            EXPECT_NEAR(row.n_c, row.n_c_multiplier, 1e-9 * c.fc0) << what << " t=" << row.t;
        else
            EXPECT_EQ(row.n_c, 0.0);
        EXPECT_NEAR(row.T_cM, p.clutchCapacity(row.n_c), 1e-12);
    }
    EXPECT_GE(minNc, 0.0) << what;
    EXPECT_GE(minX2, -1e-9) << what;
    // nc·xc2 ≈ 0: against the scale fc0·(1 mm).
    EXPECT_LT(maxCompl, 1e-6 * c.fc0 * 1e-3) << what;
    // One lift-off, one landing: the slow sweep lands below the capture speed.
    EXPECT_EQ(r.plateEvents, 2) << what;
    // At the top hold the piston rests within the seal-friction band of Acp·p = fcb.
    for (const auto& row : r.rows)
        if (std::abs(row.p_cp - 4e6) < 1 && !row.plateClosed)
            EXPECT_LE(std::abs(p.clutchSpringForce(row.x_c1) - c.Acp * row.p_cp), c.bc1_coulomb + 1.0) << what;
    const double res = r.energyResidual();
    std::printf(
        "%s: lift-off %.6g Pa at x_c1 = %.6g m (x* = %.6g m), landing %.6g Pa; events %d; "
        "min x_c2 %.3g m; max|nc*xc2| %.3g; energy residual %.3g J of %.3g J\n",
        what, r.liftOffPressure, r.liftOffPiston, xStar, r.landingPressure, r.plateEvents, minX2, maxCompl, res,
        r.energyScale());
    // Integration error of the loss integrals at accuracy 1e-8: 8e-5 of the
    // throughput without seal friction (3.2e-5 J at 1e-7, 4.5e-6 J at 1e-8,
    // 5e-7 J at 1e-9, examples/clutch_characteristic); the convergence itself
    // is tested in ClutchActuatorEnergy.BalanceClosesOverStepsWithImpactsAndFriction.
    EXPECT_LT(std::abs(res), 2e-4 * r.energyScale() + 1e-6) << what;
}
}  // namespace

TEST(ClutchCharacteristic, PlateLiftsWhereLeverTimesSpringEqualsPreload) {
    const Parameters p = Parameters::defaults();
    ClutchCharacteristicOptions o;  // 0 -> 4 MPa -> 0, 40 s ramps
    const ClutchCharacteristicResult r = runClutchCharacteristic(p, o);
    checkCharacteristic(p, r, "default");
    const double p0 = clutchLiftOffPressure(p), pdot = o.pMax / o.rampTime;
    EXPECT_NEAR(p0, 2.73e6, 0.005e6);               // MODEL.md §3: "≈ 2.7 MPa"
    EXPECT_NEAR(r.liftOffPressure, p0, 0.01 * p0);  // within 1 % of cr·fcb = fc0
    // The remaining shift is the piston seal friction (a hysteresis band):
    const double pUp = clutchLiftOffPressure(p, pdot), pDown = clutchLiftOffPressure(p, -pdot);
    EXPECT_GT(pUp, p0 + 0.2 * p.clutch.bc1_coulomb / p.clutch.Acp);
    EXPECT_LT(pDown, p0 - 0.2 * p.clutch.bc1_coulomb / p.clutch.Acp);
    EXPECT_NEAR(r.liftOffPressure, pUp, 1e-3 * pUp);
    EXPECT_NEAR(r.landingPressure, pDown, 1e-3 * pDown);
}

TEST(ClutchCharacteristic, WithoutSealFrictionLiftOffIsTheStaticValue) {
    Parameters p = Parameters::defaults();
    p.clutch.bc1_coulomb = 0;
    ClutchCharacteristicOptions o;
    const ClutchCharacteristicResult r = runClutchCharacteristic(p, o);
    checkCharacteristic(p, r, "no seal friction");
    const double p0 = clutchLiftOffPressure(p);
    EXPECT_NEAR(r.liftOffPressure, p0, 1e-3 * p0);
    EXPECT_NEAR(r.landingPressure, p0, 1e-3 * p0);
}

// ---------------------------------------------------------------------------
// Pressure steps: events against the dense reference
// ---------------------------------------------------------------------------

namespace {
struct Comparison {
    double maxEventError = 0, maxX1 = 0, maxX2 = 0;
};

Comparison compareWithReference(const Parameters& p, double pHigh, const char* what, SimRun* out = nullptr) {
    const Table1D pcp = stepTable(pHigh);
    std::vector<RefEvent> ref;
    std::vector<RefSample> refS;
    Reference(p, pcp).run(0.12, 1e-6, 1e-4, ref, refS);
    const SimRun sim = runActuator(p, pcp, 0.12, 1e-7, 1e-4);
    Comparison c;
    // The capture rule is a threshold: a test whose impacts graze it would
    // compare rounding, not physics.
    for (const RefEvent& e : ref)
        if (e.speed > 0)
            EXPECT_GT(std::abs(e.speed / p.clutch.capture_speed - 1), 0.05)
                << what << ": an impact at " << e.speed << " m/s grazes the capture speed; retune the test";
    EXPECT_EQ(sim.events.size(), ref.size()) << what;
    for (std::size_t i = 0; i < std::min(ref.size(), sim.events.size()); ++i) {
        const LoggedEvent& e = sim.events[i];
        EXPECT_EQ(e.subsystem, ref[i].name) << what << " event " << i;
        EXPECT_EQ(e.from, ref[i].from) << what << " event " << i;
        if (!ref[i].zeroForce) EXPECT_EQ(e.to, ref[i].to) << what << " event " << i;
        c.maxEventError = std::max(c.maxEventError, std::abs(e.time - ref[i].t));
        EXPECT_NEAR(e.time, ref[i].t, 1e-5) << what << " event " << i << " " << e.subsystem;
    }
    EXPECT_EQ(sim.samples.size(), refS.size()) << what;
    for (std::size_t i = 0; i < std::min(refS.size(), sim.samples.size()); ++i) {
        EXPECT_NEAR(sim.samples[i].t, refS[i].t, 1e-12);
        c.maxX1 = std::max(c.maxX1, std::abs(sim.samples[i].x1 - refS[i].x1));
        c.maxX2 = std::max(c.maxX2, std::abs(sim.samples[i].x2 - refS[i].x2));
    }
    std::printf(
        "%s: %zu events (ref %zu), max |dt_event| = %.3g s, max |dx_c1| = %.3g m, max |dx_c2| = %.3g m, "
        "%ld steps, %.3f s wall\n",
        what, sim.events.size(), ref.size(), c.maxEventError, c.maxX1, c.maxX2, sim.stats.steps, sim.stats.wallSeconds);
    for (std::size_t i = 0; i < sim.events.size(); ++i)
        std::printf("  %.9f %-20s %s -> %s   (ref %.9f, impact speed %.4g m/s)\n", sim.events[i].time,
                    sim.events[i].subsystem.c_str(), sim.events[i].from.c_str(), sim.events[i].to.c_str(),
                    i < ref.size() ? ref[i].t : NAN, i < ref.size() ? ref[i].speed : NAN);
    if (out) *out = sim;
    return c;
}

int count(const std::vector<LoggedEvent>& ev, const std::string& sub, const std::string& from, const std::string& to) {
    int n = 0;
    for (const auto& e : ev) n += e.subsystem == sub && e.from == from && e.to == to;
    return n;
}
}  // namespace

TEST(ClutchActuatorEvents, PressureStepLiftOffAndLandingMatchDenseReference) {
    // MODEL.md's capture speed (1 mm/s) lies within 1 % of this step's sixth
    // plate impact (0.99 mm/s), where the capture decision would flip on
    // rounding: 2 mm/s keeps the comparison about physics.
    Parameters p = Parameters::defaults();
    p.clutch.capture_speed = 2e-3;
    SimRun sim;
    const Comparison c = compareWithReference(p, 4e6, "step 0 -> 4 MPa -> 0", &sim);
    EXPECT_LT(c.maxX1, 1e-6);
    EXPECT_LT(c.maxX2, 1e-6);
    // One lift-off; the landing bounces (e = 0.2) a bounded number of times,
    // then is captured below capture_speed and stays down without penetrating.
    EXPECT_EQ(count(sim.events, "contact:plate", "closed", "open"), 1);
    EXPECT_EQ(count(sim.events, "contact:plate", "open", "closed"), 1);
    const int bounces = count(sim.events, "contact:plate", "open", "impact");
    // v_n = e^n·v_0 falls below the capture speed after log(v_c/v_0)/log(e) bounces.
    const double nMax = std::log(p.clutch.capture_speed / sim.peakImpact) / std::log(p.clutch.restitution);
    EXPECT_GE(bounces, 1);
    EXPECT_LE(bounces, int(std::ceil(nMax)) + 1);
    EXPECT_EQ(sim.plateImpacts, bounces + 1);
    double minX2 = 1;
    for (const auto& smp : sim.samples) {
        minX2 = std::min(minX2, smp.x2);
        if (smp.plateClosed) EXPECT_NEAR(smp.nc, smp.ncMult, 1e-9 * p.clutch.fc0) << smp.t;
        EXPECT_GE(smp.nc, 0.0) << smp.t;
    }
    EXPECT_GE(minX2, -1e-9);
    EXPECT_TRUE(sim.samples.back().plateClosed);
    // Clamped again (the piston still creeps home against its seal friction).
    EXPECT_GT(sim.samples.back().nc, 0.99 * p.clutch.fc0);
}

TEST(ClutchActuatorEvents, PistonEndStopImpactAndReleaseMatchDenseReference) {
    // 5 MPa pushes the piston onto its end of stroke (Acp·p > fcb(xc1_max)).
    // (Capture speed 2 mm/s as above.)
    Parameters p = Parameters::defaults();
    p.clutch.capture_speed = 2e-3;
    SimRun sim;
    compareWithReference(p, 5e6, "step 0 -> 5 MPa -> 0", &sim);
    EXPECT_GE(count(sim.events, "contact:piston_end", "open", "closed"), 1);
    EXPECT_GE(count(sim.events, "contact:piston_end", "closed", "open"), 1);
    for (const auto& smp : sim.samples) {
        EXPECT_LE(smp.x1, p.clutch.xc1_max + 1e-9);
        EXPECT_GE(smp.x1, -1e-9);
    }
}

TEST(ClutchActuatorEvents, RestitutionAndCaptureSpeedLaws) {
    Parameters p = Parameters::defaults();
    {  // e = 0: the plate lands once and stays.
        p.clutch.restitution = 0;
        SimRun sim;
        compareWithReference(p, 4e6, "e = 0", &sim);
        EXPECT_EQ(count(sim.events, "contact:plate", "open", "impact"), 0);
        EXPECT_EQ(count(sim.events, "contact:plate", "open", "closed"), 1);
    }
    {  // Capture speed above the impact speed: captured at first touch.
        p = Parameters::defaults();
        p.clutch.capture_speed = 50;
        SimRun sim;
        compareWithReference(p, 4e6, "capture 50 m/s", &sim);
        EXPECT_EQ(count(sim.events, "contact:plate", "open", "impact"), 0);
        EXPECT_EQ(count(sim.events, "contact:plate", "open", "closed"), 1);
    }
    {  // e = 0.4: more bounces, still finitely many and matching the reference.
        p = Parameters::defaults();
        p.clutch.restitution = 0.4;
        SimRun sim;
        compareWithReference(p, 4e6, "e = 0.4", &sim);
        EXPECT_GT(count(sim.events, "contact:plate", "open", "impact"), 3);
        EXPECT_LT(sim.events.size(), 40u);
    }
}

TEST(ClutchActuatorEnergy, BalanceClosesOverStepsWithImpactsAndFriction) {
    // Input work (pressure and the diaphragm's lever) = stored change +
    // damping + seal friction + impact losses; the residual is integration
    // error only: it falls with the accuracy.
    const Parameters p = Parameters::defaults();
    // The scale: the plate springs' energy at full lift, all of it delivered
    // by the diaphragm's lever (registered as its power).
    const double x2max = (p.clutchLeverRatio(0.0109) * p.clutchSpringForce(0.0109) - p.clutch.fc0) / p.clutch.kc;
    const double scale = 0.5 * p.clutch.kc * x2max * x2max + p.clutch.fc0 * x2max;
    for (double pHigh : {4e6, 5e6}) {
        double res[2];
        int k = 0;
        for (double acc : {1e-6, 1e-9}) {
            const SimRun sim = runActuator(p, stepTable(pHigh), 0.12, acc, 1e-4);
            res[k++] = residual(sim.e0, sim.e1);
            std::printf(
                "p = %.3g Pa, accuracy %.0e: input %.6g J, stored change %.3g J, damping %.6g J, friction "
                "%.6g J, impulses %.6g J, residual %.3g J (scale %.3g J)\n",
                pHigh, acc, sim.e1.inputWork, sim.e1.stored() - sim.e0.stored(), sim.e1.dampingLoss,
                sim.e1.frictionLoss, sim.e1.impulseLoss, res[k - 1], scale);
            EXPECT_GT(sim.e1.impulseLoss, 0);
            EXPECT_GT(sim.e1.frictionLoss, 0);
        }
        EXPECT_LT(std::abs(res[0]), 2e-5 * scale);
        EXPECT_LT(std::abs(res[1]), 1e-7 * scale);
        EXPECT_LT(std::abs(res[1]), 0.05 * std::abs(res[0]));
    }
}

TEST(ClutchActuatorEnergy, CvodeBalanceClosesAtTightAccuracyWithTheReferenceEvents) {
    // The same balance on the project's CVODE driver at accuracy 1e-9, whose
    // contact events must be CPodes' (a plate that lifts off is a new mode
    // whose Jacobian pattern the constrained plate never showed: with the
    // clamped mode's pattern the free plate drifted into its seat, re-impacted
    // and the balance missed by 89 J).
    const Parameters p = Parameters::defaults();
    const double x2max = (p.clutchLeverRatio(0.0109) * p.clutchSpringForce(0.0109) - p.clutch.fc0) / p.clutch.kc;
    const double scale = 0.5 * p.clutch.kc * x2max * x2max + p.clutch.fc0 * x2max;
    for (double pHigh : {4e6, 5e6}) {
        const SimRun cv = runActuator(p, stepTable(pHigh), 0.12, 1e-9, 1e-4, "cvode");
        const SimRun ref = runActuator(p, stepTable(pHigh), 0.12, 1e-9, 1e-4, "cpodes");
        const double res = residual(cv.e0, cv.e1);
        std::printf("p = %.3g Pa, cvode at 1e-9: residual %.3g J (scale %.3g J), %zu events (CPodes %zu)\n", pHigh, res,
                    scale, cv.events.size(), ref.events.size());
        EXPECT_LT(std::abs(res), 1e-7 * scale);
        ASSERT_EQ(cv.events.size(), ref.events.size());
        for (std::size_t i = 0; i < ref.events.size(); ++i) {
            EXPECT_EQ(cv.events[i].subsystem + cv.events[i].to, ref.events[i].subsystem + ref.events[i].to) << i;
            EXPECT_NEAR(cv.events[i].time, ref.events[i].time, 1e-6) << i;
        }
    }
}

// ---------------------------------------------------------------------------
// Validation of the actuator's parameter keys and its pressure input
// ---------------------------------------------------------------------------

namespace {
void expectRejected(const std::string& yaml, const std::string& key, const std::string& words) {
    Parameters p = Parameters::defaults();
    const Parameters before = p;
    try {
        loadParameterString(p, yaml, "clutch.yaml");
        ADD_FAILURE() << "accepted: " << yaml;
    } catch (const InputError& e) {
        const std::string w = e.what();
        EXPECT_EQ(e.file(), "clutch.yaml") << w;
        EXPECT_EQ(e.key(), key) << w;
        EXPECT_NE(w.find(words), std::string::npos) << "message lacks '" << words << "': " << w;
        EXPECT_EQ(w.find('\n'), std::string::npos) << w;
        EXPECT_GT(e.line(), 0) << w;
        std::cout << "  rejected: " << w << "\n";
    }
    EXPECT_EQ(parametersToYaml(p), parametersToYaml(before));  // transactional
}
}  // namespace

TEST(ClutchActuatorParameters, BadKeysAreRejectedWithOneLineMessages) {
    expectRejected("clutch:\n  fcb_table: [[0, 0], [0.006, 2000], [0.012, 1900]]\n", "clutch.fcb_table",
                   "strictly increasing");
    expectRejected("clutch:\n  fcb_coeffs: [6.0e5, -1.0e8]\n", "clutch.fcb_coeffs",
                   "strictly increasing on [0, xc1_max]");
    expectRejected("clutch:\n  fcb_table: [[0, 0], [0.008, 2000]]\n", "clutch.fcb_table", "span the piston stroke");
    expectRejected("clutch:\n  fcb_table: [[0, -100], [0.012, 2800]]\n", "clutch.fcb_table", "fcb(0) must be >= 0");
    expectRejected("clutch:\n  cr0: 0\n", "clutch.cr0", "must be > 0");
    expectRejected("clutch:\n  cr0: -4\n", "clutch.cr0", "must be > 0");
    expectRejected("clutch:\n  cr1: -100\n", "clutch.cr1", "lever ratio cr(x) = cr0*(1 + cr1*x) must stay > 0");
    expectRejected("clutch:\n  Acp: -6.65e-4\n", "clutch.Acp", "must be > 0");
    expectRejected("clutch:\n  Acp: 0\n", "clutch.Acp", "must be > 0");
    expectRejected("clutch:\n  mc2: 0\n", "clutch.mc2", "must be > 0");
    expectRejected("clutch:\n  kc: -4.0e5\n", "clutch.kc", "must be > 0");
    expectRejected("clutch:\n  fc0: 0\n", "clutch.fc0", "must be > 0");
    expectRejected("clutch:\n  bc1_coulomb: -30\n", "clutch.bc1_coulomb", "must be >= 0");
    expectRejected("clutch:\n  bc1_vsmooth: 0\n", "clutch.bc1_vsmooth", "must be > 0");
    expectRejected("clutch:\n  restitution: 1.5\n", "clutch.restitution", "must be in [0, 1]");
    expectRejected("clutch:\n  capture_speed: -1\n", "clutch.capture_speed", "must be > 0");
    expectRejected("clutch:\n  xc1_max: 0\n", "clutch.xc1_max", "must be > 0");
    // A valid table spanning the stroke is accepted and used.
    Parameters p = Parameters::defaults();
    loadParameterString(p, "clutch:\n  fcb_table: [[0, 0], [0.004, 2000], [0.012, 3000]]\n", "ok.yaml");
    EXPECT_DOUBLE_EQ(p.clutchSpringForce(0.008), 2500);
}

TEST(ClutchActuatorParameters, PressureInputMustBeAboveVacuum) {
    const std::string head = "duration: 0.1\ninitial: {engine_speed_rpm: 3000, gear: 1, clutch: locked}\ninputs:\n";
    for (const std::string& in : {std::string("  p_cp: -2.0e5\n"), std::string("  p_cp: [[0, 0], [0.05, -1.5e5]]\n")}) {
        try {
            Scenario::loadString(head + in, "p.yaml");
            ADD_FAILURE() << "accepted " << in;
        } catch (const InputError& e) {
            EXPECT_EQ(e.key(), "inputs.p_cp") << e.what();
            EXPECT_NE(std::string(e.what()).find("above vacuum"), std::string::npos) << e.what();
            EXPECT_EQ(e.line(), 4) << e.what();
        }
    }
    EXPECT_NO_THROW(Scenario::loadString(head + "  p_cp: [[0, -5.0e4], [0.05, 4.0e6]]\n", "ok.yaml"));
}
