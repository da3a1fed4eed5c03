// Pipeline fundamental mode (paper eqs. 9, 10; MODEL.md §4.2) against the
// exact distributed line with linear friction, computed here with
// std::complex: Γ(s) = (lp/c)·√(s(s + 8ν/r²)), Zc(s) = Z0·√((s + 8ν/r²)/s),
// pu = Zc tanh(Γ) qu + sech(Γ) pk. With pk held, the input impedance
// pu/qu = Zc tanh Γ: first resonance within 2 %, DC drop R·q within 1 %.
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
y = p_in = pu + ΔR q; H(s) = Cᵀ(sI − A)⁻¹B + 0 (2x2 inverse in closed form). */
cplx modalImpedance(const Pipeline& l, double w) {
    const double Ch = l.getHalfCapacitance(), Lm = l.getModalInductance(), Rm = l.getModalResistance(),
                 dR = l.getCorrectionResistance();
    const double a11 = 0, a12 = -1 / Ch, a21 = 1 / Lm, a22 = -Rm / Lm, b1 = 1 / Ch, b2 = 0;
    const cplx s(0, w);
    const cplx m11 = s - a11, m12 = -a12, m21 = -a21, m22 = s - a22;  // sI − A
    const cplx det = m11 * m22 - m12 * m21;
    const cplx x1 = (m22 * b1 - m12 * b2) / det, x2 = (-m21 * b1 + m11 * b2) / det;
    return x1 + dR * x2;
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
    // after the decay (σ = Rm/(2Lm) ≈ 22 s⁻¹, 0.4 s ≈ 9 time constants): p_in = R·qu
    const double dc = pin.back() / rig.qu;
    std::printf("simulated steady drop %.6g Pa s/m^3 vs R %.6g (%+.4f %%)\n", dc, l.getResistance(),
                100 * (dc / l.getResistance() - 1));
    EXPECT_NEAR(dc, l.getResistance(), 0.01 * l.getResistance());
    EXPECT_NEAR(q.back(), rig.qu, 1e-3 * rig.qu);
}
