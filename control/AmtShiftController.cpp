#include "control/AmtShiftController.h"

#include "core/InputError.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace amt {

double AmtShiftParams::ratio(int gear) const {
    const double r[6] = {r1, r2, r3, r4, r5, r6};
    if (gear < 1 || gear > 6) throw std::out_of_range("gear " + std::to_string(gear));
    return r[gear - 1];
}

namespace {

// Measured channels, in this order.
enum In { WE = 0, WC2, WW, XP, GEAR, CLUTCH, DEMAND, NIN };
// State x.
enum X { PHASE = 0, NEXT, TARGET, FROM, T0, TE, PCP, S0, DUR, RANK, STARTED, TLAST, LAUNCH, SINT, NX };
// Outputs u.
enum U { UTE = 0, UPCP, UI1, UI2, URANK, NU };

/** +1: the gear lies right of neutral (even gears), −1: left (odd). */
int sideOf(int gear) { return gear % 2 == 0 ? 1 : -1; }
int rankOf(int gear) { return (gear + 1) / 2; }
/** Moves v toward target by at most step. */
double toward(double v, double target, double step) {
    return v < target ? std::min(target, v + step) : std::max(target, v - step);
}

class AmtShift : public Controller {
public:
    AmtShift(const AmtShiftParams& p, std::vector<ShiftRequest> shifts) : p_(p), shifts_(std::move(shifts)) {}
    std::string name() const override { return "amt_shift"; }
    const std::vector<std::string>& inputs() const override {
        static const std::vector<std::string> in{"omega_e",    "omega_c2",     "omega_w",  "x_p",
                                                 "gear_state", "clutch_state", "table:T_e"};
        return in;
    }
    const std::vector<Command>& outputs() const override {
        static const std::vector<Command> out{Command::EngineTorque, Command::ClutchPressure, Command::Current1,
                                              Command::Current2, Command::Rank};
        return out;
    }
    int numStates() const override { return NX; }
    void initialize(double* x, double* u) const override {
        std::fill(x, x + NX, 0.0);
        x[RANK] = 1;
        u[UTE] = 0;
        u[UPCP] = 0;
        u[UI1] = u[UI2] = 0;
        u[URANK] = 1;
    }
    int mode(const double* x) const override { return int(x[PHASE]); }
    std::string modeName(int m) const override {
        static const char* names[] = {"drive", "unload", "gear_out", "sync", "gear_in", "engage", "recover"};
        return m >= 0 && m < 7 ? names[m] : "?";
    }

    void step(double t, const double* y, double* x, double* u) const override {
        const double we = y[WE], wc2 = y[WC2], ww = y[WW], xp = y[XP], demand = y[DEMAND];
        const int gearPhase = int(std::lround(y[GEAR])) / 10, gear = int(std::lround(y[GEAR])) % 10;
        const bool locked = std::lround(y[CLUTCH]) == 0;
        const double dt = x[STARTED] ? std::max(0.0, t - x[TLAST]) : 0.0;
        x[TLAST] = t;
        auto enter = [&](ShiftPhase ph) {
            x[PHASE] = double(ph);
            x[T0] = t;
        };
        auto startEngage = [&](double duration) {
            enter(ShiftPhase::Engage);
            x[S0] = we - wc2;
            x[DUR] = duration;
            x[SINT] = 0;
        };
        if (!x[STARTED]) {
            x[STARTED] = 1;
            x[FROM] = gearPhase == 1 ? gear : 0;
            x[RANK] = gear > 0 ? rankOf(gear) : 1;
            x[TE] = demand;
            x[PCP] = 0;
            // A start in gear with the clutch open is a launch from rest.
            if (gearPhase == 1 && !locked) {
                startEngage(p_.launch_time);
                x[LAUNCH] = 1;
            }
        }
        const ShiftPhase phase = ShiftPhase(int(x[PHASE]));
        const int target = int(x[TARGET]);
        double i1 = 0, i2 = 0;
        // Position loop on x_p toward xref, the valve current limited to iLim.
        auto position = [&](double xref, double iLim) {
            const double e = xref - xp;
            const double i = std::min(iLim, p_.i_deadzone + p_.kp_x * std::abs(e));
            (e > 0 ? i1 : i2) = i;  // i_1 pushes right, i_2 left
        };
        const double xref = target > 0 ? sideOf(target) * p_.x_engaged : 0.0;
        const double iSync = p_.i_deadzone + p_.sync_force_max / (p_.force_gain * p_.valve_gain);
        // Engine speed loop in neutral: to r_target·ω_w, above it by the blip in a downshift.
        auto engineSpeed = [&]() {
            const double wt = p_.ratio(target) * ww + (target < x[FROM] ? p_.blip : 0.0);
            return std::clamp(p_.kw * (wt - we), p_.torque_min, p_.torque_max);
        };
        switch (phase) {
            case ShiftPhase::Drive: {
                x[TE] = demand;
                x[PCP] = toward(x[PCP], 0.0, p_.p_close_rate * dt);
                const std::size_t k = std::size_t(x[NEXT]);
                if (k < shifts_.size() && shifts_[k].t <= t + 1e-12) {
                    x[NEXT] = double(k + 1);
                    const int g = shifts_[k].gear;
                    // A request for the engaged gear, or within one side of neutral, is skipped.
                    if (g != int(x[FROM]) && (x[FROM] == 0 || sideOf(g) != sideOf(int(x[FROM])))) {
                        x[TARGET] = g;
                        enter(ShiftPhase::Unload);
                    }
                }
                break;
            }
            case ShiftPhase::Unload:
                x[TE] = toward(x[TE], std::min(demand, p_.torque_reduced), p_.torque_ramp * dt);
                x[PCP] = toward(x[PCP], p_.p_open, p_.p_open_rate * dt);
                (sideOf(target) > 0 ? i1 : i2) = p_.i_preload;
                if (x[PCP] >= p_.p_open) enter(ShiftPhase::GearOut);
                break;
            case ShiftPhase::GearOut:
                x[PCP] = p_.p_open;
                x[TE] = engineSpeed();
                if (gearPhase == 0) x[RANK] = rankOf(target);  // the selector moves in neutral
                position(xref, p_.i_max);
                if (gearPhase == 3 || (gearPhase == 1 && gear == target)) enter(ShiftPhase::Sync);
                break;
            case ShiftPhase::Sync:
                x[PCP] = p_.p_open;
                x[TE] = engineSpeed();
                position(xref, iSync);
                if (gearPhase == 1 && gear == target) enter(ShiftPhase::GearIn);
                break;
            case ShiftPhase::GearIn:
                x[PCP] = p_.p_open;
                x[TE] = engineSpeed();
                position(xref, p_.i_max);
                if (std::abs(xref - xp) < p_.x_tol) startEngage(p_.engage_time);
                break;
            case ShiftPhase::Engage: {
                x[TE] = toward(x[TE], demand, p_.torque_ramp * dt);
                // Slip trajectory s0·(1 − τ)²: its slope falls to zero at the lock (no lurch).
                const double tau = std::clamp((t - x[T0]) / x[DUR], 0.0, 1.0);
                const double s = we - wc2, s0 = x[S0];
                const double sRef = s0 * (1 - tau) * (1 - tau);       // (eq. E1)
                const double sDotRef = -2 * s0 * (1 - tau) / x[DUR];  // (eq. E2)
                const double ki = x[LAUNCH] ? p_.ki_launch : 0.0;
                const double Tc = x[TE] - p_.inertia * (sDotRef + p_.ks * (sRef - s) + ki * x[SINT]);  // (eq. E3, E4)
                // The clutch only brakes the slip: its capacity carries Tc of the
                // slip's sign; within slip_hold of zero the pressure is held (the
                // lock is near: the sign of a vanishing slip says nothing).
                if (std::abs(s) > p_.slip_hold) {
                    const double TcM = std::max(0.0, s > 0 ? Tc : -Tc);
                    const double pMap = (p_.clutch_t0 - TcM) / p_.clutch_gain;
                    const double p = std::clamp(pMap, 0.0, p_.p_open);
                    if (pMap == p) x[SINT] += (sRef - s) * dt;  // no wind-up at a pressure limit
                    // Past the trajectory's end a capacity-map error would leave a
                    // steady slip: the clutch then closes at least at finish_rate.
                    x[PCP] = tau < 1 ? p : std::max(0.0, std::min(p, x[PCP] - p_.finish_rate * dt));
                } else if (tau >= 1) {
                    x[PCP] = std::max(0.0, x[PCP] - p_.finish_rate * dt);
                }
                if (target > 0) position(xref, p_.i_max);
                if (locked) {
                    enter(ShiftPhase::Recover);
                    x[LAUNCH] = 0;
                }
                break;
            }
            case ShiftPhase::Recover:
                x[TE] = toward(x[TE], demand, p_.torque_ramp * dt);
                x[PCP] = toward(x[PCP], 0.0, p_.p_close_rate * dt);
                if (x[PCP] <= 0 && x[TE] == demand) {
                    if (target > 0) x[FROM] = target;
                    enter(ShiftPhase::Drive);
                }
                break;
        }
        u[UTE] = x[TE];
        u[UPCP] = x[PCP];
        u[UI1] = i1;
        u[UI2] = i2;
        u[URANK] = x[RANK];
    }

private:
    AmtShiftParams p_;
    std::vector<ShiftRequest> shifts_;
};

struct Key {
    const char* key;
    double AmtShiftParams::*field;
    ParamRule rule;
    const char* unit;
};
#define AMT_SHIFT_KEY(type, symbol, def, unit, source, rule, doc) \
    {#symbol, &AmtShiftParams::symbol, ParamRule::rule, unit},
const Key kKeys[] = {AMT_SHIFT_PARAMS(AMT_SHIFT_KEY)};
#undef AMT_SHIFT_KEY

bool obeys(ParamRule r, double v) {
    switch (r) {
        case ParamRule::Positive: return v > 0;
        case ParamRule::NonNegative: return v >= 0;
        default: return std::isfinite(v);
    }
}

}  // namespace

std::unique_ptr<Controller> makeAmtShift(const ControllerSpec& spec) {
    AmtShiftParams p;
    for (const ControllerSetting& s : spec.parameters) {
        const std::string key = "controller.parameters." + s.key;
        const Key* k = nullptr;
        for (const Key& c : kKeys)
            if (s.key == c.key) k = &c;
        if (!k) {
            std::string list;
            for (const Key& c : kKeys) list += (list.empty() ? "" : ", ") + std::string(c.key);
            throw InputError(spec.origin, s.line, key, "unknown amt_shift parameter; known: " + list);
        }
        if (!std::isfinite(s.value) || !obeys(k->rule, s.value))
            throw InputError(spec.origin, s.line, key,
                             fmt::format("{} ({}), got {}", paramRuleText(k->rule), k->unit, s.value));
        p.*(k->field) = s.value;
    }
    if (!(p.torque_min < p.torque_max))
        throw InputError(spec.origin, spec.line, "controller.parameters.torque_min", "must be < torque_max");
    if (spec.shifts.empty())
        throw InputError(spec.origin, spec.line, "controller.shifts",
                         "missing: amt_shift needs its shift requests [[t (s), target gear], ...]");
    for (std::size_t i = 0; i < spec.shifts.size(); ++i) {
        const ShiftRequest& r = spec.shifts[i];
        const std::string pre = fmt::format("row {}: ", i + 1);
        if (r.gear < 1) throw InputError(spec.origin, r.line, "controller.shifts", pre + "target gear must be 1..6");
        if (i > 0 && !(r.t > spec.shifts[i - 1].t))
            throw InputError(spec.origin, r.line, "controller.shifts", pre + "times must increase");
        if (i > 0 && sideOf(r.gear) == sideOf(spec.shifts[i - 1].gear))
            throw InputError(spec.origin, r.line, "controller.shifts",
                             fmt::format("{}gear {} -> {} stays on one side of neutral (the actuator crosses "
                                         "neutral in a shift: odd gears left, even right)",
                                         pre, spec.shifts[i - 1].gear, r.gear));
    }
    return std::make_unique<AmtShift>(p, spec.shifts);
}

}  // namespace amt
