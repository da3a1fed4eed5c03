/** @file
drive_cycle: writes the soak scenario examples/scenarios/drive_cycle_120s.yaml,
a 120 s drive with twelve shifts through all six gears
(1→2→3→4→5→6→5→4→3→2→1→2→3), every actuator in the loop.

Each shift is one of the library's validated templates, moved to its start
time t_k: upshift_1_2 (odd → even, i_1 pushes the piston right),
upshift_2_3 (even → odd, i_2 pulls it left; its gentler clutch closing is
also used for 3→4 and 5→6, whose speed steps are smaller) and downshift_2_1
(throttle blip with the clutch open; mirrored with i_1 for 5→4 and 3→2).
The templates see the inputs they were tuned for: before each shift the
engine torque is ramped to the template's starting value (200 N·m up,
50 N·m down) and the road load T_w to 20 N·m; after it both go back to the
cruise values. Between shifts the clutch is locked (p_cp = 0), both valve
currents are off (the piston rests at its end stop) and the `rank` input
already holds the next target gear's rank (read when the piston leaves
neutral). The blip of each downshift is sized from a rigid-driveline
prediction of the secondary-shaft speed so that the free engine reaches
r_{k-1}·ωw when the clutch bites.

Units: time s, torque N·m (T_w at the secondary shaft), pressure Pa,
current A, speed rad/s (rpm where labelled).

    drive_cycle [--out FILE]     (default: standard output; predictions on stderr)
*/
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

// Default parameters (model/Parameters.h) the prediction and blip sizing use.
const std::array<double, 7> kR{0, 3.286, 2.158, 1.609, 1.269, 1.034, 0.848};  // gear ratios
constexpr double kJfree = 0.159 + 0.0159;          // engine + primary disk, free when the clutch is open [kg·m²]
constexpr double kJeng = kJfree + 0.0159 + 0.039;  // everything before the gear pair [kg·m²]
constexpr double kJw = 193 + 0.039;                // vehicle + secondary cogwheel [kg·m²]
constexpr double kRpm = 60.0 / (2.0 * M_PI);       // rad/s -> rpm

/** A piecewise-linear table built in time order. */
class Table {
public:
    void add(double t, double v) {
        t = std::round(t * 1e6) / 1e6;  // keep the printed times exact
        if (!rows_.empty() && t <= rows_.back().first)
            throw std::logic_error(fmt::format("table time {} after {} not increasing", t, rows_.back().first));
        rows_.emplace_back(t, v);
    }
    /** Rows of a template with times relative to `t0`. */
    void add(double t0, const std::vector<std::pair<double, double>>& rows) {
        for (const auto& [t, v] : rows) add(t0 + t, v);
    }
    double at(double t) const {
        if (t <= rows_.front().first) return rows_.front().second;
        for (std::size_t i = 1; i < rows_.size(); ++i)
            if (t <= rows_[i].first) {
                const auto& [t0, v0] = rows_[i - 1];
                const auto& [t1, v1] = rows_[i];
                return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
            }
        return rows_.back().second;
    }
    std::string yaml(int perLine = 6) const {
        std::string s = "[";
        for (std::size_t i = 0; i < rows_.size(); ++i) {
            if (i) s += (i % perLine == 0) ? ",\n      " : ", ";
            s += fmt::format("[{}, {}]", rows_[i].first, rows_[i].second);
        }
        return s + "]";
    }
    std::size_t size() const { return rows_.size(); }

private:
    std::vector<std::pair<double, double>> rows_;
};

struct Shift {
    double t;  ///< template time 0 [s] (the shift request is at t + 0.01)
    int to;    ///< target gear; the source gear is the previous one
};

/** Cruise after a shift (and before the first): engine torque, road load. */
struct Cruise {
    double Te, Tw;
};

using Rows = std::vector<std::pair<double, double>>;

// --- templates (times from the template's 0, values as in the library files) ---
const Rows kUpTe{{0, 200}, {0.01, 200}, {0.05, 90}, {0.105, 90}, {0.125, -20}, {0.20, -20}, {0.40, 200}};
const Rows kUpPcp12{{0, 0},        {0.02, 0},     {0.06, 2.0e6}, {0.10, 2.45e6}, {0.12, 3.2e6}, {0.20, 3.2e6},
                    {0.24, 2.0e6}, {0.28, 1.4e6}, {0.34, 1.5e6}, {0.40, 1.75e6}, {0.55, 0}};
const Rows kUpPcp23{{0, 0},        {0.02, 0},     {0.06, 2.0e6}, {0.10, 2.45e6}, {0.12, 3.2e6},
                    {0.20, 3.2e6}, {0.24, 2.0e6}, {0.30, 1.5e6}, {0.55, 0}};
const Rows kUpI{{0, 0}, {0.01, 0}, {0.02, 1.2}, {0.085, 1.2}, {0.10, 2.1}};
const Rows kDownPcp{{0, 0}, {0.01, 0}, {0.05, 2.4e6}, {0.08, 3.2e6}, {0.26, 3.2e6}, {0.32, 1.8e6}, {0.45, 0}};
const Rows kDownI{{0, 0}, {0.01, 0}, {0.02, 1.5}, {0.06, 1.5}, {0.07, 2.1}};
Rows downTe(double blip) {
    return {{0, 50}, {0.01, 50}, {0.04, 0}, {0.10, 0}, {0.12, blip}, {0.23, blip}, {0.27, 20}, {0.30, 20}, {0.40, 60}};
}
/** Blip level B [N·m] whose torque area from 0.10 s to the bite (0.28 s),
0.14·B + 0.6 N·m·s, raises the free engine by dw [rad/s]. */
double blipFor(double dw) { return (kJfree * dw - 0.6) / 0.14; }

constexpr double kHoldOff = 1.2;  // holding current released after the shift [s] (piston at its stop, clutch locked)
constexpr double kPrep = 1.5;     // torque/load ramp to the template values starts this long before a shift [s]
constexpr double kPrepEnd = 0.5;  // ... and ends this long before it [s]
constexpr double kBack0 = 0.6, kBack1 = 1.6;  // ramp back to cruise after the shift [s]

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"drive_cycle: writes the 120 s soak scenario (twelve shifts through all six gears)"};
    std::string out;
    app.add_option("--out", out, "Scenario file to write (default: standard output)");
    CLI11_PARSE(app, argc, argv);

    constexpr double kDuration = 120.0;
    constexpr double kRpm0 = 3000;  // first gear at the start
    // Shift times and cruise levels, chosen with the rigid prediction printed on
    // stderr so the engine stays within about 1500-4500 rpm: full-ish torque
    // while shifting up, a braking road load (T_w) while shifting down.
    const std::vector<Shift> shifts{{8, 2},  {16, 3}, {25, 4}, {34, 5}, {43, 6}, {52, 5},
                                    {61, 4}, {70, 3}, {79, 2}, {88, 1}, {92, 2}, {102, 3}};
    const std::vector<Cruise> cruise{{250, 20}, {300, 20}, {300, 20}, {300, 20}, {300, 20}, {100, 200}, {50, 650},
                                     {50, 650}, {50, 650}, {50, 650}, {150, 20}, {250, 20}, {150, 20}};

    Table Te, Tw, pcp, i1, i2, rank;
    const double w0 = kRpm0 / kRpm / kR[1];
    Te.add(0, cruise[0].Te);
    Tw.add(0, cruise[0].Tw);
    pcp.add(0, 0);
    i1.add(0, 0);
    i2.add(0, 0);
    rank.add(0, 1);

    // Rigid-driveline prediction of the secondary-shaft speed ωw [rad/s]; the
    // gear changes at each shift's synchronisation (+0.2 s), and while the
    // clutch is open (+0.1 to +0.3 s) the vehicle only feels T_w.
    int gear = 1;
    double ww = w0, t = 0;
    auto advance = [&](double tEnd) {
        constexpr double h = 1e-3;
        for (; t < tEnd - 1e-12; t += h) {
            bool open = false;
            for (const Shift& s : shifts) {
                if (t >= s.t + 0.2 && t < s.t + 0.2 + h) gear = s.to;
                open = open || (t >= s.t + 0.1 && t < s.t + 0.3);
            }
            const double drive = open ? 0 : kR[gear] * Te.at(t);
            ww += h * (drive - Tw.at(t)) / (kJw + (open ? 0 : kR[gear] * kR[gear] * kJeng));
        }
    };

    std::ostringstream checks;
    std::string plan;  // the rigid prediction, one line per shift
    int from = 1;
    for (std::size_t k = 0; k < shifts.size(); ++k) {
        const Shift& s = shifts[k];
        const bool up = s.to > from;
        const bool rightward = from % 2 == 1;  // odd gears are at the left end
        const Cruise& before = cruise[k];
        const Cruise& after = cruise[k + 1];
        // The next target's rank, well before this shift (after the previous one).
        rank.add(s.t - kPrep - 0.001, rank.at(s.t - kPrep - 0.001));
        rank.add(s.t - kPrep, (s.to + 1) / 2);
        // Ramp to the template's starting values.
        const double te0 = up ? 200 : 50;
        Te.add(s.t - kPrep, before.Te);
        Te.add(s.t - kPrepEnd, te0);
        Tw.add(s.t - kPrep, before.Tw);
        Tw.add(s.t - kPrepEnd, 20);
        // Fill the tables up to here so the prediction can read them.
        Table& drive = rightward ? i1 : i2;
        double blip = 0;
        advance(s.t);
        const double wwShift = ww;
        if (up) {
            Te.add(s.t, kUpTe);
            pcp.add(s.t, from == 1 ? kUpPcp12 : kUpPcp23);
            drive.add(s.t, kUpI);
        } else {
            blip = std::round(blipFor(wwShift * (kR[s.to] - kR[from])));  // whole N·m
            Te.add(s.t, downTe(blip));
            pcp.add(s.t, kDownPcp);
            drive.add(s.t, kDownI);
        }
        // Release the holding current once the gear is in and the clutch locked.
        drive.add(s.t + kHoldOff, 2.1);
        drive.add(s.t + kHoldOff + 0.1, 0);
        // Back to cruise.
        const double teEnd = up ? 200 : 60;
        Te.add(s.t + kBack0, teEnd);
        Te.add(s.t + kBack1, after.Te);
        Tw.add(s.t + kBack0, 20);
        Tw.add(s.t + kBack1, after.Tw);
        plan +=
            fmt::format("shift {:2} at {:6.2f} s: {} -> {}  {:<4} ww {:5.1f} rad/s, engine {:4.0f} -> {:4.0f} rpm{}\n",
                        k + 1, s.t, from, s.to, up ? "up" : "down", wwShift, kR[from] * wwShift * kRpm,
                        kR[s.to] * wwShift * kRpm, up ? "" : fmt::format(", blip {:.0f} N·m", blip));
        checks << fmt::format(
            "  - name: shift {} ({} -> {}) gear in\n"
            "    event: {{subsystem: gearbox, from: Synchro{}, to: Engaged{}}}\n"
            "    window: [{}, {}]\n",
            k + 1, from, s.to, s.to, s.to, s.t + 0.1, s.t + 0.3);
        checks << fmt::format(
            "  - name: shift {} clutch locked again\n"
            "    event: {{subsystem: clutch, from: slipping, to: locked}}\n"
            "    window: [{}, {}]\n",
            k + 1, s.t + 0.2, s.t + 0.6);
        from = s.to;
    }
    advance(kDuration);
    plan += fmt::format("end at {:.1f} s: gear {}, ww {:.1f} rad/s, engine {:.0f} rpm\n", kDuration, gear, ww,
                        kR[gear] * ww * kRpm);
    std::cerr << plan;

    std::ostringstream y;
    y << "# Soak drive cycle (robustness issue): 120 s, twelve shifts through all six\n"
         "# gears, 1-2-3-4-5-6-5-4-3-2-1-2-3, every actuator in the loop (drivetrain,\n"
         "# clutch actuator, gearbox hydraulics, Fig. 5 automaton).\n"
         "# GENERATED by examples/drive_cycle.cpp (`drive_cycle --out FILE`): edit the\n"
         "# generator, not this file. Each shift is a library template at its own\n"
         "# start time: upshift_1_2 (odd -> even, i_1; 3->4 and 5->6 with the clutch\n"
         "# closing of upshift_2_3), upshift_2_3 (even -> odd, i_2, rank change) and\n"
         "# downshift_2_1 (blip sized per shift; mirrored with i_1 for 5->4 and 3->2).\n"
         "# Between shifts: clutch locked, currents off, cruise T_e and T_w ramped to\n"
         "# the template's values around each shift. Every table is piecewise linear,\n"
         "# [[t (s), value], ...]; T_e, T_w in N·m, p_cp in Pa, i_1, i_2 in A.\n"
         "# Rigid-driveline prediction the generator used (ww: secondary shaft):\n";
    for (std::size_t a = 0, b; a < plan.size(); a = b + 1) {
        b = plan.find('\n', a);
        y << "#   " << plan.substr(a, b - a) << "\n";
    }
    y << "name: drive_cycle_120s\n"
         "description: \"Soak: 120 s, 12 shifts 1-2-3-4-5-6-5-4-3-2-1-2-3, full actuators\"\n";
    y << fmt::format("duration: {}\n", kDuration);
    y << "output_dt: 0.01            # s: keeps the 120 s trace small\n"
         "initial:\n";
    y << fmt::format("  engine_speed_rpm: {}\n", kRpm0);
    y << "  gear: 1\n"
         "  clutch: locked\n"
         "  steady: true\n"
         "inputs:\n";
    y << "  T_e: " << Te.yaml() << "\n";
    y << "  # Road load at the secondary shaft; 650 N·m brakes the car while shifting down.\n";
    y << "  T_w: " << Tw.yaml() << "\n";
    y << "  p_cp: " << pcp.yaml() << "\n";
    y << "  i_1: " << i1.yaml() << "\n";
    y << "  i_2: " << i2.yaml() << "\n";
    y << "  # Rank of the next target gear (1 = gears 1-2, 2 = 3-4, 3 = 5-6), set 1.5 s\n"
         "  # before each shift; the automaton reads it when the piston leaves neutral.\n";
    y << "  rank: " << rank.yaml() << "\n";
    y << "checks:\n" << checks.str();
    y << "  - name: twelve clean shifts (4 automaton transitions each)\n"
         "    count: {subsystem: gearbox}\n"
         "    range: [48, 48]\n"
         "  # Engine speed within 1450-4500 rpm over the whole cycle (the plan keeps it\n"
         "  # in about 1500-4500 rpm; measured 1540 rpm after 5->6, 4083 rpm at 1->2).\n"
         "  - name: engine never below 1450 rpm\n"
         "    min: omega_e\n"
         "    window: [0, 120]\n"
         "    above: 151.8            # rad/s\n"
         "  - name: engine never above 4500 rpm\n"
         "    max: omega_e\n"
         "    window: [0, 120]\n"
         "    below: 471.2            # rad/s\n"
         "  - name: piston within its stroke (left end)\n"
         "    min: x_p\n"
         "    window: [0, 120]\n"
         "    above: -0.012201        # m\n"
         "  - name: piston within its stroke (right end)\n"
         "    max: x_p\n"
         "    window: [0, 120]\n"
         "    below: 0.012201         # m\n"
         "  - name: ends in third gear\n"
         "    final: gear_state\n"
         "    equals: Engaged3\n"
         "  - name: ends with the clutch locked\n"
         "    final: clutch_state\n"
         "    equals: locked\n";

    if (out.empty()) {
        std::cout << y.str();
    } else {
        std::ofstream f(out);
        f << y.str();
        if (!f) {
            std::cerr << "drive_cycle: cannot write " << out << "\n";
            return 1;
        }
    }
    return 0;
}
