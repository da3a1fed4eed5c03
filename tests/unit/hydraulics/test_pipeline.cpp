// Pipeline fundamental mode (paper eqs. 9, 10; MODEL.md §4.2) against the
// exact distributed line with linear friction, computed here with
// std::complex: Γ(s) = (lp/c)·√(s(s + 8ν/r²)), Zc(s) = Z0·√((s + 8ν/r²)/s),
// pu = Zc tanh(Γ) qu + sech(Γ) pk. With pk held, the input impedance
// pu/qu = Zc tanh Γ: first resonance within 2 %, DC drop R·q within 1 %.
// The first mode's damping ratio lies between the exact line's with linear
// friction, ζ = (8/π)·Dn, and the exact line's with unsteady laminar friction
// (Brown's Bessel-function model, its root found here); the line is passive
// (loss ≥ 0 for every sign of q and qu).
#include "core/Plant.h"
#include "core/SimTKUsing.h"
#include "core/Simulation.h"
#include "hydraulics/Pipeline.h"
#include "model/Parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <vector>

using namespace amt;
using cplx = std::complex<double>;

namespace {
const Parameters P;

/** Exact line input impedance pu/qu with pk held (MODEL.md §4.2). */
cplx exactImpedance(double w) {
    const double rho = P.oil.rho, nu = P.oil.nu, A = P.pipeline.Ap, r = P.pipeline.rp, lp = P.pipeline.lp;
    const double c = std::sqrt(P.pipeline.beta_p / rho), Z0 = rho * c / A, a = 8 * nu / (r * r);
    const cplx s(0, w);
    const cplx G = (lp / c) * std::sqrt(s * (s + a));
    const cplx Zc = Z0 * std::sqrt((s + a) / s);
    return Zc * std::tanh(G);
}

/** Modal model linearised analytically: x = [pu, q], ẋ = A x + B qu (pk = 0),
y = pu; H(s) = Cᵀ(sI − A)⁻¹B + 0 (2x2 inverse in closed form); the branch
carries Rm + ΔR. */
cplx modalImpedance(const Pipeline& l, double w) {
    const double Ch = l.getHalfCapacitance(), Lm = l.getModalInductance(), Rb = l.getBranchResistance();
    const double a11 = 0, a12 = -1 / Ch, a21 = 1 / Lm, a22 = -Rb / Lm, b1 = 1 / Ch, b2 = 0;
    const cplx s(0, w);
    const cplx m11 = s - a11, m12 = -a12, m21 = -a21, m22 = s - a22;  // sI − A
    const cplx det = m11 * m22 - m12 * m21;
    return (m22 * b1 - m12 * b2) / det;  // pu
}

/** Frequency of the first maximum of |H| [rad/s], by a scan and a golden refinement. */
double firstPeak(const std::function<cplx(double)>& H, double w0, double w1) {
    double best = w0, bm = 0;
    const int n = 4000;
    for (int k = 0; k <= n; ++k) {
        const double w = w0 + (w1 - w0) * k / n, m = std::abs(H(w));
        if (m > bm) {
            bm = m;
            best = w;
        }
    }
    double a = best - (w1 - w0) / n, b = best + (w1 - w0) / n;
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    for (int it = 0; it < 100; ++it) {
        const double c = b - g * (b - a), d = a + g * (b - a);
        if (std::abs(H(c)) > std::abs(H(d)))
            b = d;
        else
            a = c;
    }
    return 0.5 * (a + b);
}

/** J_n(z), n = 0 or 1, by its power series (|z| ≈ 10 here: double is ample). */
cplx besselJ(int n, cplx z) {
    cplx term = n == 0 ? cplx(1) : z / 2.0, sum = 0;
    for (int k = 0; k < 200; ++k) {
        sum += term;
        term *= -(z / 2.0) * (z / 2.0) / double((k + 1) * (k + 1 + n));
        if (std::abs(term) < 1e-17 * std::abs(sum)) break;
    }
    return sum;
}

/** Damping ratio and damped frequency of a root s of the characteristic equation. */
struct Mode1 {
    double zeta, wd;
};
Mode1 modeOf(cplx s) { return {-s.real() / std::abs(s), s.imag()}; }

/** First mode of the exact line with pk held and qu = 0 (cosh Γ = 0,
Γ = jπ/2) and linear friction: s(s + 8ν/r²) = −(πc/(2lp))². */
cplx exactLinearRoot() {
    const double nu = P.oil.nu, r = P.pipeline.rp, c = std::sqrt(P.pipeline.beta_p / P.oil.rho);
    const double w1 = M_PI * c / (2 * P.pipeline.lp), a = 8 * nu / (r * r);
    return {-a / 2, std::sqrt(w1 * w1 - a * a / 4)};
}

/** The same mode with unsteady laminar friction (Brown 1962; D'Souza &
Oldenburger 1964): Γ(s) = (lp/c)·s/√N(s), N = 1 − 2J1(κ)/(κJ0(κ)),
κ = j·r·√(s/ν); the root of s²/N(s) + (πc/(2lp))² = 0 by Newton's method
from the linear-friction root (N → r²s/(8ν) as s → 0: linear friction). */
cplx exactLaminarRoot() {
    const double nu = P.oil.nu, r = P.pipeline.rp, c = std::sqrt(P.pipeline.beta_p / P.oil.rho);
    const double w1 = M_PI * c / (2 * P.pipeline.lp);
    auto f = [&](cplx s) {
        const cplx k = cplx(0, 1) * r * std::sqrt(s / nu);
        const cplx N = 1.0 - 2.0 * besselJ(1, k) / (k * besselJ(0, k));
        return s * s / N + w1 * w1;
    };
    cplx s = exactLinearRoot();
    for (int it = 0; it < 50; ++it) {
        const cplx h = 1e-6 * std::abs(s), d = (f(s + h) - f(s - h)) / (2.0 * h), ds = f(s) / d;
        s -= ds;
        if (std::abs(ds) < 1e-12 * std::abs(s)) break;
    }
    EXPECT_LT(std::abs(f(s)), 1e-8 * w1 * w1);
    return s;
}

struct LineRig {
    Plant plant;
    OilModel oil{P.oil};
    Pipeline line;
    double qu = 0, pk = 0;
    explicit LineRig(const PipelineOptions& o = {}) : line("line1", plant, P.pipeline, oil, o) {
        line.setUpstreamFlow([this](const State&) { return qu; });
        line.setDownstreamPressure([this](const State&) { return pk; });
    }
};
}  // namespace

TEST(Pipeline, LineConstantsOfEq10) {
    LineRig rig;
    const Pipeline& l = rig.line;
    EXPECT_NEAR(l.getWaveSpeed(), 247.9, 0.1);  // MODEL.md §4.2
    EXPECT_NEAR(l.getDn(), 0.0143, 0.0002);
    EXPECT_NEAR(l.getResistance(), 8 * l.getZ0() * l.getDn(), 1e-9 * l.getResistance());  // R = 8 Z0 Dn
    EXPECT_NEAR(l.getModeFrequency(), M_PI * l.getWaveSpeed() / (2 * P.pipeline.lp), 1e-9 * l.getModeFrequency());
    EXPECT_NEAR(l.getModeFrequency(), 556, 1.0);  // 88.5 Hz
    EXPECT_NEAR(l.getHalfCapacitance(), 0.5 * P.pipelineCapacitance(), 1e-25);
    EXPECT_NEAR(l.getHalfCapacitance(0.0), l.getHalfCapacitance(), 1e-12 * l.getHalfCapacitance());
    EXPECT_NEAR(l.getModalResistance() + l.getCorrectionResistance(), l.getResistance(), 1e-6 * l.getResistance());
}

TEST(Pipeline, ModalResonanceAndDcDropMatchExactLine) {
    LineRig rig;
    const Pipeline& l = rig.line;
    const double w1 = l.getModeFrequency();
    const double wExact = firstPeak(exactImpedance, 0.3 * w1, 1.7 * w1);
    const double wModal = firstPeak([&](double w) { return modalImpedance(l, w); }, 0.3 * w1, 1.7 * w1);
    std::printf("first resonance: exact %.3f rad/s (%.3f Hz), modal %.3f rad/s (%.3f Hz), %+.3f %%\n", wExact,
                wExact / (2 * M_PI), wModal, wModal / (2 * M_PI), 100 * (wModal / wExact - 1));
    EXPECT_NEAR(wModal, wExact, 0.02 * wExact);
    // DC drop: exact limit of Zc tanh Γ as ω → 0 is R (Hagen–Poiseuille)
    const double zExact0 = exactImpedance(1e-4).real(), zModal0 = modalImpedance(l, 0.0).real();
    std::printf("DC drop per flow: exact %.6g, modal %.6g, R %.6g Pa s/m^3 (%+.4f %%)\n", zExact0, zModal0,
                l.getResistance(), 100 * (zModal0 / zExact0 - 1));
    EXPECT_NEAR(zExact0, l.getResistance(), 1e-3 * l.getResistance());
    EXPECT_NEAR(zModal0, zExact0, 0.01 * zExact0);
    // the bare modal model (no static correction) is 8αpf/π² short
    LineRig bare(PipelineOptions{false});
    EXPECT_NEAR(modalImpedance(bare.line, 0.0).real() / zExact0, P.pipeline.alpha_pf * 8 / (M_PI * M_PI), 1e-3);
    EXPECT_NEAR(firstPeak([&](double w) { return modalImpedance(bare.line, w); }, 0.3 * w1, 1.7 * w1), wModal,
                0.002 * wModal);
}

TEST(Pipeline, SimulatedRingingAndSteadyDrop) {
    LineRig rig;
    const Pipeline& l = rig.line;
    rig.qu = 1e-5;  // flow step at t = 0 into a line at rest, pk held at 0
    State s = rig.plant.finalize();
    rig.plant.updAux().applyZWeights(s);
    SolverOptions so;
    so.accuracy = 1e-8;
    so.outputDt = 2e-5;
    so.maxStep = 1e-4;
    Simulation sim(rig.plant.getSystem(), so);
    std::vector<double> t, q, pin;
    sim.run(s, 0.4, [&](const State& st) {
        t.push_back(st.getTime());
        q.push_back(l.getQ(st));
        pin.push_back(l.getPu(st));
    });
    // ringing of q about qu: upward zero crossings over the first 50 ms
    std::vector<double> up;
    for (std::size_t k = 1; k < t.size() && t[k] < 0.05; ++k) {
        const double a = q[k - 1] - rig.qu, b = q[k] - rig.qu;
        if (a < 0 && b >= 0) up.push_back(t[k - 1] + (t[k] - t[k - 1]) * (-a) / (b - a));
    }
    ASSERT_GE(up.size(), 3u);
    const double period = (up.back() - up.front()) / double(up.size() - 1);
    const double wSim = 2 * M_PI / period;
    const double wExact = firstPeak(exactImpedance, 0.3 * l.getModeFrequency(), 1.7 * l.getModeFrequency());
    std::printf("simulated ringing %.3f rad/s (%.3f Hz) vs exact resonance %.3f rad/s: %+.3f %%\n", wSim,
                wSim / (2 * M_PI), wExact, 100 * (wSim / wExact - 1));
    EXPECT_NEAR(wSim, wExact, 0.02 * wExact);
    // after the decay (σ = R/(2Lm) ≈ 25 s⁻¹, 0.4 s ≈ 10 time constants): pu = R·qu
    const double dc = pin.back() / rig.qu;
    std::printf("simulated steady drop %.6g Pa s/m^3 vs R %.6g (%+.4f %%)\n", dc, l.getResistance(),
                100 * (dc / l.getResistance() - 1));
    EXPECT_NEAR(dc, l.getResistance(), 0.01 * l.getResistance());
    EXPECT_NEAR(q.back(), rig.qu, 1e-3 * rig.qu);
}

// The first mode's damping, simulated: the line closed at its inlet (qu = 0),
// pk held, released from pu − pk = 0.1 MPa in the liquid range; the ratio from
// the logarithmic decrement of 10 periods of pu − pk. Checked against the exact
// distributed line: no less damped than with linear friction, no more than
// with unsteady laminar friction; and with the static correction (R in the
// branch) it is the value R/(2·Lm·ω1) = (π²/8)·ζ_linear that puts there.
TEST(Pipeline, FirstModeDampingBetweenExactLinearAndLaminarLine) {
    auto simulatedMode = [](const PipelineOptions& o) {
        LineRig rig(o);
        rig.qu = 0;
        rig.pk = 1e6;
        State s = rig.plant.finalize();
        rig.plant.updAux().applyZWeights(s);
        rig.line.setState(s, rig.pk + 1e5, 0.0);
        SolverOptions so;
        so.accuracy = 1e-9;
        so.outputDt = 5e-6;
        so.maxStep = 5e-5;
        Simulation sim(rig.plant.getSystem(), so);
        std::vector<double> t, x;
        sim.run(s, 0.15, [&](const State& st) {
            t.push_back(st.getTime());
            x.push_back(rig.line.getPu(st) - rig.pk);
        });
        std::vector<double> tp, xp;  // maxima by a parabola through three samples
        for (std::size_t k = 1; k + 1 < x.size(); ++k)
            if (x[k] > x[k - 1] && x[k] >= x[k + 1] && x[k] > 0) {
                const double a = 0.5 * (x[k - 1] + x[k + 1]) - x[k], b = 0.5 * (x[k + 1] - x[k - 1]);
                const double u = -b / (2 * a);
                tp.push_back(t[k] + u * (t[k + 1] - t[k]));
                xp.push_back(x[k] + b * u + a * u * u);
            }
        EXPECT_GE(tp.size(), 11u);
        const int n = 10;
        const double delta = std::log(xp[0] / xp[n]) / n, wd = 2 * M_PI * n / (tp[n] - tp[0]);
        return Mode1{delta / std::sqrt(4 * M_PI * M_PI + delta * delta), wd};
    };
    const Mode1 lin = modeOf(exactLinearRoot()), lam = modeOf(exactLaminarRoot());
    const Mode1 modal = simulatedMode(PipelineOptions{}), bare = simulatedMode(PipelineOptions{false});
    LineRig rig;
    const double w1 = rig.line.getModeFrequency();
    std::printf(
        "first-mode damping ratio: exact line, linear friction %.4f (wd %.1f rad/s, (8/pi)Dn = %.4f);\n"
        "  exact line, unsteady laminar friction %.4f (wd %.1f rad/s);\n"
        "  modal, R in the branch (default) %.4f (wd %.1f); bare modal (Rm) %.4f (wd %.1f)\n",
        lin.zeta, lin.wd, 8 / M_PI * rig.line.getDn(), lam.zeta, lam.wd, modal.zeta, modal.wd, bare.zeta, bare.wd);
    EXPECT_NEAR(lin.zeta, 8 / M_PI * rig.line.getDn(), 1e-9);
    EXPECT_GT(lam.zeta, lin.zeta);  // unsteady friction damps more than the steady law
    EXPECT_GE(modal.zeta, lin.zeta);
    EXPECT_LE(modal.zeta, lam.zeta);
    EXPECT_NEAR(modal.zeta, rig.line.getResistance() / (2 * rig.line.getModalInductance() * w1), 0.01 * modal.zeta);
    EXPECT_NEAR(modal.zeta, M_PI * M_PI / 8 * lin.zeta, 0.01 * modal.zeta);
    EXPECT_NEAR(bare.zeta, P.pipeline.alpha_pf * lin.zeta, 0.01 * bare.zeta);
    EXPECT_NEAR(modal.wd, lin.wd, 0.02 * lin.wd);
}

// Passivity: at any state and inlet flow, the power the line takes in at its
// ports, pu·qu − pk·q, less the rate of its stored energy (from the state
// derivative the integrator sees), is ≥ 0 and is what the line books as its
// loss, also when q and qu have opposite signs (valve dumping while the column
// still flows into the chamber, and the reverse).
TEST(Pipeline, PortPowerLessStoredRateIsTheBookedLossAndNeverNegative) {
    for (const bool corrected : {true, false}) {
        LineRig rig(PipelineOptions{corrected});
        State s = rig.plant.finalize();
        const Pipeline& l = rig.line;
        const int sub = int(rig.plant.getAux().getMySubsystemIndex()), first = l.getZBlock().first();
        for (const double q : {-2e-5, -1e-6, 0.0, 1e-6, 2e-5})
            for (const double qu : {-3e-5, -1e-5, 0.0, 1e-5, 3e-5})
                for (const double pu : {2e5, 3e6}) {
                    rig.qu = qu;
                    rig.pk = 1e6;
                    l.setState(s, pu, q);
                    rig.plant.getSystem().realize(s, Stage::Acceleration);
                    const double pudot = s.getZDot(SimTK::SubsystemIndex(sub))[first],
                                 qdot = s.getZDot(SimTK::SubsystemIndex(sub))[first + 1];
                    const double stored = pu * l.getHalfCapacitance(pu) * pudot + l.getModalInductance() * q * qdot;
                    const double loss = l.getInletPower(s) - l.getOutletPower(s) - stored;
                    const double scale = 1e-9 * (std::abs(l.getInletPower(s)) + std::abs(l.getOutletPower(s)) + 1e-9);
                    EXPECT_GE(loss, -scale) << "q " << q << " qu " << qu << " pu " << pu << " corrected " << corrected;
                    EXPECT_NEAR(l.getDissipatedPower(s), loss, scale) << "q " << q << " qu " << qu;
                    EXPECT_GE(l.getDissipatedPower(s), 0.0);
                }
    }
}
