// Paper eqs. 5 and 11 as oracles of the lock and gear constraint multipliers,
// energy closure and accuracy convergence of the drivetrain.
#include "core/Simulation.h"
#include "model/Driveline.h"
#include "studies/DrivelineSetup.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace amt;
using SimTK::State;

namespace {

const char* kShiftScenario = R"(
name: drivetrain_shift
duration: 0.6
initial: {engine_speed_rpm: 4020, gear: 1, clutch: locked}
inputs:
  T_e: [[0, 200], [0.01, 200], [0.05, 90], [0.3, 90], [0.5, 200]]
  T_w: 20
  T_cM: [[0, 576], [0.02, 576], [0.09, 0], [0.25, 0], [0.5, 576]]
gear_schedule: [[0.1, 0], [0.2, 2]]
)";

}  // namespace

TEST(DrivelineOracles, LockAndGearMultipliersMatchPaperEq5AndEq11) {
    const Parameters p = Parameters::defaults();
    const DrivetrainParams& d = p.drivetrain;
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int gear : {1, 2, 3, 6}) {
        Scenario sc = Scenario::loadString(kShiftScenario, "oracle");
        sc.gear0 = gear;
        sc.steady = false;
        Driveline dl(p, drivelineConfig(sc));
        for (int trial = 0; trial < 20; ++trial) {
            State s = dl.makeInitialState();
            const ShaftNetwork& net = dl.getNetwork();
            // Random twists and speeds consistent with both constraints.
            const double we = 300 + 200 * U(rng), r = dl.getGearbox().getRatio(gear);
            for (int b = 0; b < 6; ++b) net.getBody(b).setOneQ(s, 0, 0.02 * U(rng));
            net.setSpeed(s, Driveline::E, we + 5 * U(rng));
            net.setSpeed(s, Driveline::C1, we);
            net.setSpeed(s, Driveline::C2, we);
            net.setSpeed(s, Driveline::G1, we + 3 * U(rng));
            net.setSpeed(s, Driveline::G2, net.getSpeed(s, Driveline::G1) / r);
            net.setSpeed(s, Driveline::W, net.getSpeed(s, Driveline::G2) + 2 * U(rng));
            s.setTime(0.3 * (1 + U(rng)));
            net.getSystem().realize(s, SimTK::Stage::Acceleration);
            const double Tec = dl.getSignals()[8].value(s), Tcg = dl.getSignals()[11].value(s),
                         Tgw = dl.getSignals()[14].value(s);
            const double wg1 = net.getSpeed(s, Driveline::G1);
            // paper eq. 5
            const double That = d.Jc1 * d.Jc2 / (d.Jc1 + d.Jc2) * (Tec / d.Jc1 + Tcg / d.Jc2);
            // paper eq. 11
            const double Tg = d.Jg1 * d.Jg2 / (r * r * d.Jg1 + d.Jg2) * ((Tcg - d.bg * wg1) / d.Jg1 + r * Tgw / d.Jg2);
            ASSERT_TRUE(dl.getClutch().isLocked(s));
            EXPECT_NEAR(dl.getClutch().getTorque(s), That, 1e-6 * std::abs(That) + 1e-9);
            EXPECT_NEAR(dl.getGearbox().getTorque(s), Tg, 1e-6 * std::abs(Tg) + 1e-9);
            EXPECT_NEAR(dl.getGearbox().getSecondaryTorque(s), r * Tg, 1e-6 * std::abs(r * Tg) + 1e-9);
        }
    }
}

TEST(DrivelineOracles, SteadyStartHasNoTorsionalTransient) {
    const Parameters p = Parameters::defaults();
    Scenario sc = Scenario::loadString(kShiftScenario, "steady");
    Driveline dl(p, drivelineConfig(sc));
    State s = dl.makeInitialState();
    const ShaftNetwork& net = dl.getNetwork();
    // All bodies accelerate together (gear ratio applied), so shaft torques are constant.
    const double a0 = net.getAcceleration(s, Driveline::E);
    const double r1 = p.gearbox.r1;
    EXPECT_NEAR(net.getAcceleration(s, Driveline::C2), a0, 1e-9);
    EXPECT_NEAR(net.getAcceleration(s, Driveline::G1), a0, 1e-9);
    EXPECT_NEAR(net.getAcceleration(s, Driveline::W) * r1, a0, 1e-9);
    // Engine torque 200 N·m: the crankshaft carries 200 minus Je·a.
    EXPECT_NEAR(dl.getSignals()[8].value(s), 200 - p.drivetrain.Je * a0, 1e-6);
}

namespace {

struct ShiftRun {
    State final;
    EnergyAccount e0, e1;
    std::vector<LoggedEvent> events;
};

ShiftRun runShift(const std::string& integrator, double accuracy) {
    Parameters p = Parameters::defaults();
    Scenario sc = Scenario::loadString(kShiftScenario, "shift");
    Driveline dl(p, drivelineConfig(sc));
    State s = dl.makeInitialState();
    ShiftRun r;
    r.e0 = dl.getNetwork().getEnergy(s);
    SolverOptions o;
    o.integrator = integrator;
    o.accuracy = accuracy;
    Simulation sim(dl.getNetwork().getSystem(), o);
    sim.run(s, sc.duration, [](const State&) {});
    r.e1 = dl.getNetwork().getEnergy(s);
    r.final = s;
    r.events = dl.getNetwork().getEventLog().getEvents();
    return r;
}

}  // namespace

TEST(DrivelineOracles, EnergyBalanceOverSlipLockAndShift) {
    for (const char* integ : {"cpodes", "rkmerson"}) {
        const ShiftRun r = runShift(integ, 1e-7);
        const double lhs = r.e1.inputWork;
        const double rhs = (r.e1.stored() - r.e0.stored()) + r.e1.dissipated();
        std::cout << integ << ": input work " << lhs << " J, stored change " << r.e1.stored() - r.e0.stored()
                  << " J, damping " << r.e1.dampingLoss << " J, clutch slip " << r.e1.clutchLoss << " J, impulses "
                  << r.e1.impulseLoss << " J, residual " << lhs - rhs << " J\n";
        EXPECT_GT(r.e1.clutchLoss, 0);
        EXPECT_GT(r.e1.impulseLoss, 0);
        EXPECT_LT(std::abs(lhs - rhs), 1e-4 * std::abs(lhs)) << integ;
        // The run must have slipped and locked again.
        int locks = 0, unlocks = 0;
        for (const auto& e : r.events) {
            locks += (e.subsystem == "clutch" && e.to == "locked");
            unlocks += (e.subsystem == "clutch" && e.from == "locked");
        }
        EXPECT_GE(locks, 1);
        EXPECT_GE(unlocks, 1);
    }
}

TEST(DrivelineOracles, TighterAccuracyConverges) {
    for (const char* integ : {"cpodes", "rkmerson"}) {
        const double acc = 1e-5;
        const ShiftRun a = runShift(integ, acc), b = runShift(integ, acc / 10);
        // Speeds are compared relative to their magnitude (~400 rad/s).
        const SimTK::Vector ua = a.final.getU(), ub = b.final.getU();
        double worst = 0;
        for (int i = 0; i < ua.size(); ++i)
            worst = std::max(worst, std::abs(ua[i] - ub[i]) / std::max(1.0, std::abs(ub[i])));
        std::cout << integ << ": max relative speed change at 10x tighter accuracy " << worst << "\n";
        EXPECT_LT(worst, acc) << integ;
        ASSERT_EQ(a.events.size(), b.events.size());
        for (std::size_t i = 0; i < a.events.size(); ++i) EXPECT_NEAR(a.events[i].time, b.events[i].time, 1e-4);
    }
}
