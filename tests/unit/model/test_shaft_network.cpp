// Physics oracles of the general shaft network: free torsional decay, the
// stick-slip instants of a ramped clutch, energy closure.
#include "core/Simulation.h"
#include "model/ShaftNetwork.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace amt;
using SimTK::State;

namespace {

struct Trace {
    std::vector<double> t, x;
};

// Two inertias on a spring-damper, released from a twist.
Trace freeDecay(double J1, double J2, double k, double c, double tEnd, double dt, const std::string& integrator,
                double accuracy) {
    ShaftNetwork net;
    const int a = net.addInertia("a", J1), b = net.addInertia("b", J2);
    const ShaftSpringDamper& sh = net.addShaft("s", a, b, {k, c});
    State s = net.finalize();
    net.getBody(a).setOneQ(s, 0, 0.01);  // 10 mrad initial twist
    net.updAux().applyZWeights(s);
    SolverOptions o;
    o.integrator = integrator;
    o.accuracy = accuracy;
    o.outputDt = dt;
    o.maxStep = dt;
    Simulation sim(net.getSystem(), o);
    Trace tr;
    sim.run(s, tEnd, [&](const State& st) {
        tr.t.push_back(st.getTime());
        tr.x.push_back(sh.getTwist(st));
    });
    return tr;
}

}  // namespace

TEST(ShaftNetwork, FreeDecayFrequencyAndDamping) {
    const double J1 = 0.1, J2 = 0.3, k = 1000, c = 0.8;
    const double Jr = J1 * J2 / (J1 + J2);
    const double wn = std::sqrt(k / Jr), zeta = c / (2 * std::sqrt(k * Jr));
    for (const char* integ : {"cpodes", "rkmerson"}) {
        const Trace tr = freeDecay(J1, J2, k, c, 0.5, 5e-5, integ, 1e-8);
        // Upward zero crossings (linear interpolation) give the damped period.
        std::vector<double> up;
        for (std::size_t i = 1; i < tr.x.size(); ++i)
            if (tr.x[i - 1] < 0 && tr.x[i] >= 0)
                up.push_back(tr.t[i - 1] + (tr.t[i] - tr.t[i - 1]) * (-tr.x[i - 1]) / (tr.x[i] - tr.x[i - 1]));
        ASSERT_GE(up.size(), 5u);
        const double Td = (up.back() - up.front()) / double(up.size() - 1);
        // Peaks (parabolic refinement) give the logarithmic decrement.
        std::vector<double> peaks;
        for (std::size_t i = 1; i + 1 < tr.x.size(); ++i)
            if (tr.x[i] > tr.x[i - 1] && tr.x[i] >= tr.x[i + 1] && tr.x[i] > 0) {
                const double y0 = tr.x[i - 1], y1 = tr.x[i], y2 = tr.x[i + 1];
                peaks.push_back(y1 - 0.125 * (y2 - y0) * (y2 - y0) / (y2 - 2 * y1 + y0));
            }
        ASSERT_GE(peaks.size(), 5u);
        const double delta = std::log(peaks.front() / peaks.back()) / double(peaks.size() - 1);
        const double zetaMeas = delta / std::sqrt(4 * M_PI * M_PI + delta * delta);
        const double wnMeas = 2 * M_PI / Td / std::sqrt(1 - zetaMeas * zetaMeas);
        std::cout.precision(8);
        std::cout << integ << ": wn " << wnMeas << " (analytic " << wn << "), zeta " << zetaMeas << " (analytic "
                  << zeta << ")\n";
        EXPECT_NEAR(wnMeas / wn, 1.0, 0.005) << integ;
        EXPECT_NEAR(zetaMeas / zeta, 1.0, 0.005) << integ;
    }
}

namespace {

// Ja = Jb = 1 kg·m², T = 10 N·m on a, b free: a lock needs T̂c = 5 N·m.
// TcM = 8 − 10t on [0, 0.5], then 10t − 2: breakaway when TcM = 5 (t = 0.3);
// the slip s(t) returns to zero at t = (14 + √32)/20 (see the derivation in
// the test below), where TcM = 7.83 > 5 so it locks.
double rampCapacity(double t) { return t <= 0.5 ? 8 - 10 * t : 10 * t - 2; }

struct StickSlipRun {
    std::vector<LoggedEvent> events;
    double energyResidual = 0, energyScale = 0;
};

StickSlipRun runStickSlip(const std::string& integrator, double accuracy) {
    ShaftNetwork net;
    const int a = net.addInertia("a", 1.0), b = net.addInertia("b", 1.0);
    net.addTorque("T", a, [](double) { return 10.0; });
    net.addClutch("clutch", a, b, [](const State& s) { return rampCapacity(s.getTime()); });
    net.addBreakpoints({0.5});
    State s = net.finalize();
    net.setSpeed(s, a, 5.0);
    net.setSpeed(s, b, 5.0);
    net.initializeClutches(s);
    net.updAux().applyZWeights(s);
    const EnergyAccount e0 = net.getEnergy(s);
    SolverOptions o;
    o.integrator = integrator;
    o.accuracy = accuracy;
    o.outputDt = 0.01;
    Simulation sim(net.getSystem(), o);
    sim.run(s, 1.5, [](const State&) {});
    const EnergyAccount e1 = net.getEnergy(s);
    StickSlipRun r;
    r.events = net.getEventLog().getEvents();
    r.energyResidual = e1.inputWork - (e1.stored() - e0.stored()) - e1.dissipated();
    r.energyScale = std::abs(e1.inputWork);
    return r;
}

}  // namespace

TEST(ShaftNetwork, StickSlipAtAnalyticInstants) {
    // Slip after breakaway: ṡ = T/Ja − TcM(1/Ja + 1/Jb) = 10 − 2·TcM, so
    // s = 10t² − 6t + 0.9 on [0.3, 0.5] (s(0.5) = 0.4) and
    // s = 14t − 10t² − 4.1 after: zero at t = (14 + √32)/20.
    const double tUnlock = 0.3, tLock = (14 + std::sqrt(32.0)) / 20;
    for (const char* integ : {"cpodes", "rkmerson"}) {
        const StickSlipRun r = runStickSlip(integ, 1e-7);
        ASSERT_EQ(r.events.size(), 2u) << integ;  // bounded: exactly one unlock and one lock
        EXPECT_EQ(r.events[0].from, "locked");
        EXPECT_EQ(r.events[0].to, "slipping");
        EXPECT_EQ(r.events[1].to, "locked");
        std::cout.precision(12);
        std::cout << integ << ": unlock at " << r.events[0].time << " (analytic " << tUnlock << "), lock at "
                  << r.events[1].time << " (analytic " << tLock << ")\n";
        EXPECT_NEAR(r.events[0].time, tUnlock, 1e-6) << integ;
        EXPECT_NEAR(r.events[1].time, tLock, 1e-6) << integ;
        EXPECT_LT(std::abs(r.energyResidual), 1e-4 * r.energyScale) << integ;
    }
}

TEST(ShaftNetwork, ChatteringIsReportedNotIntegrated) {
    // A clutch whose capacity equals the torque a lock needs would lock and
    // break away at once; the lock margin prevents the cascade: it stays
    // slipping with a bounded number of reversals.
    ShaftNetwork net;
    const int a = net.addInertia("a", 1.0), b = net.addInertia("b", 1.0);
    net.addTorque("T", a, [](double t) { return 10.0 * std::sin(40 * t); });
    net.addClutch("clutch", a, b, [](const State&) { return 5.0; });
    State s = net.finalize();
    net.initializeClutches(s);
    net.updAux().applyZWeights(s);
    SolverOptions o;
    Simulation sim(net.getSystem(), o);
    sim.run(s, 1.0, [](const State&) {});
    // |T̂c| = 5·|sin| reaches the capacity only at the sine's peaks.
    EXPECT_LE(net.getEventLog().getEvents().size(), 40u);
}

namespace {

// Ja = Jb = 1 kg·m², T = 10 N·m on a, b free: at zero slip a lock needs
// T̂c = 5 N·m. The capacity is the constant 5/ratio, so |T̂c| = ratio·TcM.
struct LockBandRun {
    std::vector<LoggedEvent> events;
    bool locked = false;
    double finalSlip = 0;
    double minSlipPower = 0;  // min over the samples of Tc·ω_slip [W]
    double energyResidual = 0, energyScale = 0;
};

LockBandRun runLockBand(double ratio, double slip0) {
    ShaftNetwork net;
    const int a = net.addInertia("a", 1.0), b = net.addInertia("b", 1.0);
    net.addTorque("T", a, [](double) { return 10.0; });
    const double TcM = 5.0 / ratio;
    const FrictionClutch& clutch = net.addClutch("clutch", a, b, [TcM](const State&) { return TcM; });
    State s = net.finalize();
    net.setSpeed(s, a, 5.0 + slip0);
    net.setSpeed(s, b, 5.0);
    net.initializeClutches(s);
    net.updAux().applyZWeights(s);
    const EnergyAccount e0 = net.getEnergy(s);
    SolverOptions o;
    o.outputDt = 1e-3;
    Simulation sim(net.getSystem(), o);
    LockBandRun r;
    sim.run(s, 0.2, [&](const State& st) { r.minSlipPower = std::min(r.minSlipPower, clutch.getSlipPower(st)); });
    const EnergyAccount e1 = net.getEnergy(s);
    r.events = net.getEventLog().getEvents();
    r.locked = clutch.isLocked(s);
    r.finalSlip = clutch.getSlip(s);
    r.energyResidual = e1.residual(e0);
    r.energyScale = std::abs(e1.inputWork);
    return r;
}

}  // namespace

TEST(ShaftNetwork, LockDecisionNeverLetsFrictionDriveTheSlip) {
    // The slip −1 rad/s closes at ṡ = T + 2·TcM, where |T̂c| = ratio·TcM. Below
    // TcM (also inside the lock margin, 0.999·TcM < |T̂c| < TcM) no slipping
    // direction is consistent: the clutch locks. Above TcM it slips on in the
    // direction of T̂c, friction opposing the slip (Tc·ω_slip ≥ 0). The same
    // holds for a start at zero slip (initializeMode).
    for (double slip0 : {-1.0, 0.0})
        for (double ratio : {0.99, 0.9995, 1.01}) {
            const LockBandRun r = runLockBand(ratio, slip0);
            const std::string what = "ratio " + std::to_string(ratio) + ", slip0 " + std::to_string(slip0);
            EXPECT_GE(r.minSlipPower, -1e-9) << what << ": friction drove the slip";
            EXPECT_LT(std::abs(r.energyResidual), 1e-6 * r.energyScale) << what;
            if (ratio < 1) {
                EXPECT_TRUE(r.locked) << what;
                EXPECT_LT(std::abs(r.finalSlip), 1e-9) << what;
                ASSERT_EQ(r.events.size(), slip0 != 0 ? 1u : 0u) << what;
                if (slip0 != 0) EXPECT_NEAR(r.events[0].time, 1 / (10 + 2 * 5.0 / ratio), 1e-6) << what;
            } else {
                EXPECT_FALSE(r.locked) << what;
                EXPECT_GT(r.finalSlip, 0) << what;  // ṡ = T − 2·TcM > 0 after the crossing
            }
        }
}
