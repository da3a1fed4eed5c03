// Paper Fig. 7 on the real gearbox circuit (studies/ActuatorPressureResponse.h):
// valve 1 → pipeline 1 → the four actuator chambers, piston and tappets held
// at the stop closed by circuit 1's own pressure. The chamber pressure must
// settle on the Fig. 6 steady value within 1 %, nothing may move, and the
// response must stay close to the blocked-chamber bench (the only added
// volume is inner chamber 1i).
#include "model/GearActuator.h"
#include "studies/ActuatorPressureResponse.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

using namespace amt;

TEST(ActuatorPressureResponse, Fig7AtTheStopSettlesOnFig6Value) {
    const Parameters P = Parameters::defaults();
    const auto w0 = std::chrono::steady_clock::now();
    const PressureResponseResult r = runActuatorPressureResponse(P);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    std::printf(
        "actuator at stop: settled %.4f MPa vs Fig. 6 %.4f MPa (%+.3f %%), rise %.2f ms, overshoot %.2f %%,"
        " ripple %.2f kPa, fall %.2f ms, %zu events, %ld steps, %.2f s wall\n",
        r.settled / 1e6, r.steadyFig6 / 1e6, 100 * (r.settled / r.steadyFig6 - 1), 1e3 * r.riseTime, 100 * r.overshoot,
        r.ripple / 1e3, 1e3 * r.fallTime, r.events.size(), r.stats.steps, wall);
    ASSERT_TRUE(r.withActuator);
    EXPECT_NEAR(r.settled, r.steadyFig6, 0.01 * r.steadyFig6);
    EXPECT_GT(r.riseTime, 5e-3);
    EXPECT_LT(r.riseTime, 40e-3);
    EXPECT_LT(r.overshoot, 0.10);
    EXPECT_LT(std::abs(r.trace.back().pk), 0.02 * r.steadyFig6) << "dumped after the step down";
    EXPECT_GT(r.minPressure, P.oil.p_vapour);
    // held at the stop: the piston never leaves x̄2; inner chamber follows the outer one
    double lo = 1e300, hi = -1e300, dpi = 0;
    for (const ResponseSample& x : r.trace) {
        lo = std::min(lo, x.xp), hi = std::max(hi, x.xp);
        if (x.t > 0.25 && x.t < 0.35) dpi = std::max(dpi, std::abs(x.pki - x.pk));
    }
    EXPECT_NEAR(lo, P.actuator.x2_max, 1e-7);
    EXPECT_NEAR(hi, P.actuator.x2_max, 1e-7);
    EXPECT_LT(dpi, 1e3) << "p_1i equals p_1 in the hold";
    for (const LoggedEvent& e : r.events) EXPECT_TRUE(e.subsystem.rfind("contact:", 0) == 0) << e.subsystem;
    // and close to the blocked-chamber bench
    const PressureResponseResult b = runPressureResponse(P);
    std::printf("bench: settled %.4f MPa, rise %.2f ms, overshoot %.2f %%\n", b.settled / 1e6, 1e3 * b.riseTime,
                100 * b.overshoot);
    EXPECT_NEAR(r.settled, b.settled, 0.005 * b.settled);
    EXPECT_NEAR(r.riseTime, b.riseTime, 0.25 * b.riseTime);
}
