// The clutch on an inertia dynamometer (model: clutch_dyno, studies/SubsystemReplay.h):
// the engagement of two flywheels through a clutch held at a constant clamp
// against its closed form, with and without a friction coefficient that
// changes with the slip; the momentum and energy balances of the engagement;
// the scenario rules of the bench.
#include "core/InputError.h"
#include "io/ParameterFile.h"
#include "io/Scenario.h"
#include "model/Effects.h"
#include "rigs/ClutchDyno.h"
#include "studies/SubsystemReplay.h"

#include "support/PaperScenario.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

using namespace amt;
using amt::testing::paperUpshift;
using amt::testing::paramsOf;

namespace {

/** The dyno at a constant p_cp (the clutch settled closed at t = 0), the input at ω0. */
Scenario dyno(double omega0, double pcp, double duration) {
    return Scenario::loadString(fmt::format("model: clutch_dyno\nname: hold\nduration: {}\noutput_dt: 1.0e-3\n"
                                            "initial: {{omega_e: {}}}\ninputs: {{p_cp: {}}}\n",
                                            duration, omega0, pcp),
                                "test dyno");
}

Parameters withSlope(double slope) {
    Parameters p = paramsOf(paperUpshift());
    if (slope != 0) applyEffectSpec(p, fmt::format("clutch_mu_slip:slope={}", slope));
    return p;
}

double lockTime(const ScenarioRunResult& r) {
    for (const auto& e : r.events.getEvents())
        if (e.subsystem == "clutch" && e.to == "locked") return e.time;
    return NAN;
}

}  // namespace

// Held at a constant clamp the capacity T0 is constant and the slip Δ = ωe − ωc2
// closes at a = T0·(1/Ji + 1/Jo): with μ(slip) = μc·(1 + s·Δ),
// dΔ/dt = −a·(1 + s·Δ), so Δ(t) = ((1 + s·Δ0)·e^(−a·s·t) − 1)/s (s = 0: Δ0 − a·t)
// and the lock comes at ln(1 + s·Δ0)/(a·s) (Δ0/a). The clutch torque is internal:
// Ji·ωe + Jo·ωc2 stays Ji·ω0, and the kinetic energy lost by the lock is
// Ji·Jo·Δ0²/(2·(Ji + Jo)) whatever the friction law.
TEST(ClutchDyno, EngagementAtAConstantClampFollowsItsClosedForm) {
    const double Ji = kDynoInputInertia, Jo = kDynoOutputInertia, w0 = 300.0;
    for (double s : {0.0, 2e-3}) {
        const ScenarioRunResult r = runModelScenario(withSlope(s), dyno(w0, 0.5e6, 1.5), {});
        const auto& t = r.trace.getTime();
        const auto& we = r.trace.getColumn("omega_e");
        const auto& wo = r.trace.getColumn("omega_c2");
        const double T0 = r.trace.getColumn("T_cM").front();
        const double a = T0 * (1 / Ji + 1 / Jo);
        const double tLock = s == 0 ? w0 / a : std::log(1 + s * w0) / (a * s);
        std::printf("slope %g: T0 = %.2f N*m, lock at %.6f s (closed form %.6f s)\n", s, T0, lockTime(r), tLock);
        ASSERT_GT(T0, 100.0);
        EXPECT_NEAR(lockTime(r), tLock, 1e-5);
        double worstSlip = 0, worstMomentum = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            const double slip =
                t[i] < tLock ? (s == 0 ? w0 - a * t[i] : ((1 + s * w0) * std::exp(-a * s * t[i]) - 1) / s) : 0.0;
            worstSlip = std::max(worstSlip, std::abs(we[i] - wo[i] - slip));
            worstMomentum = std::max(worstMomentum, std::abs(Ji * we[i] + Jo * wo[i] - Ji * w0));
        }
        std::printf("  worst |slip - closed form| %.3g rad/s, worst momentum error %.3g N*m*s\n", worstSlip,
                    worstMomentum);
        EXPECT_LT(worstSlip, 1e-6 * w0);  // measured 3e-9 (s = 0), 9e-8 rad/s (s = 2e-3)
        EXPECT_LT(worstMomentum, 1e-6 * Ji * w0);
        const double lost = 0.5 * Ji * w0 * w0 - 0.5 * (Ji * we.back() * we.back() + Jo * wo.back() * wo.back());
        EXPECT_NEAR(lost, Ji * Jo * w0 * w0 / (2 * (Ji + Jo)), 1e-6 * lost);
        EXPECT_NEAR(we.back(), Ji * w0 / (Ji + Jo), 1e-6 * w0);
        EXPECT_NEAR(wo.back(), we.back(), 1e-9 * w0);
    }
}

// The bench's rules: it needs p_cp and the input flywheel's speed (an
// `initial:` block, not left out), takes no
// other initial key (the output starts at rest), and a gearbox input is an error.
TEST(ClutchDyno, ScenarioNeedsItsPressureAndItsInputSpeed) {
    auto message = [](const std::string& yaml) {
        try {
            const Scenario sc = Scenario::loadString(yaml, "dyno.yaml");
            runModelScenario(withSlope(0), sc, {});
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(message("model: clutch_dyno\nduration: 0.1\ninitial: {omega_e: 100}\n").find("inputs.p_cp"),
              std::string::npos);
    EXPECT_NE(
        message("model: clutch_dyno\nduration: 0.1\ninitial: {gear: 1}\ninputs: {p_cp: 0}\n").find("initial.gear"),
        std::string::npos);
    EXPECT_NE(message("model: clutch_dyno\nduration: 0.1\ninitial: {}\ninputs: {p_cp: 0}\n").find("engine_speed_rpm"),
              std::string::npos);
    EXPECT_NE(message("model: clutch_dyno\nduration: 0.1\ninputs: {p_cp: 0}\n").find("initial: missing"),
              std::string::npos);
    EXPECT_NE(message("model: clutch_dyno\nduration: 0.1\ninitial: {omega_e: 100}\ninputs: {p_cp: 0, p_1: 1.0e5}\n")
                  .find("inputs.p_1"),
              std::string::npos);
    EXPECT_EQ(message("model: clutch_dyno\nduration: 0.1\ninitial: {engine_speed_rpm: 1500}\ninputs: {p_cp: 0}\n"), "");
}
