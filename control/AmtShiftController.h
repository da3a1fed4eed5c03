/** @file
AmtShiftController: the built-in gear-shift controller (`controller: {type:
amt_shift}`), a state machine on the measured speeds, the piston position x_p
and the automaton's and clutch's states (MODEL.md §5, §2), writing every
actuator command and the rank:

  drive    T_e = the driver's demand (the T_e table), clutch closed, valves off;
  unload   T_e ramped down to torque_reduced, the clutch opened at
           p_open_rate, the pushing valve preloaded (i_preload);
  gear_out the clutch open; the position loop on x_p pushes toward the target
           gear's side; the engine speed loop brings ω_e to r_target·ω_w
           (+ blip for a downshift: the rev-matching blip);
  sync     the same push with the valve current limited so the fork force
           stays below sync_force_max (the synchroniser force limit);
  gear_in  the position loop to x_engaged on the target's side;
  engage   the clutch tracks the slip trajectory
           s_ref(τ) = s0·(1 − τ)², τ = (t − t0)/engage_time (eq. E1), whose
           slope falls to zero at the lock (no lurch), by the capacity
           T_c = T_e − J·(ṡ_ref + ks·(s_ref − s)) (eq. E3), J = Je + Jc1, p_cp from the
           linear capacity map TcM ≈ clutch_t0 − clutch_gain·p_cp, past the
           trajectory's end closing at least at finish_rate (a map error would
           leave a steady slip); T_e ramps back to the demand (torque recovery);
  recover  the clutch ramped to its full clamp, T_e to the demand.

Launch from rest: a start in gear with the clutch open enters `engage` with
launch_time. Its slip loop has integral action, T_c = T_e − J·(ṡ_ref +
ks·(s_ref − s) + ki_launch·∫(s_ref − s)dt) (eq. E4; ki_launch = ks²/4: the
loop's error dynamics critically damped), frozen while the pressure is at a
limit: over the launch's seconds a capacity-map error (a unit's clutch 8 %
weaker than the map) would otherwise leave the slip behind its trajectory,
and the finishing ramp then pulled the engine down onto the gearbox speed. Position loop: i = i_deadzone + kp_x·|x_ref − x_p| on the valve
that pushes toward x_ref (i_1 to the right, even gears; i_2 to the left), the
other off; with the piston's speed ẋ ≈ Kx·(i − i_deadzone), Kx =
force_gain·valve_gain/bvp (0.42 m/s/A for the paper's actuator), it is first
order with τ = 1/(Kx·kp_x) once the valve has built pressure. */
#pragma once

#include "control/ControllerSpec.h"
#include "core/ParamSpec.h"

#include <memory>

namespace amt {

// X(type, symbol, default, unit, source, rule, doc): the controller's design
// values and gains, keys of controller.parameters.
#define AMT_SHIFT_PARAMS(X)                                                                                      \
    X(double, torque_ramp, 2750, "N*m/s", Chosen, Positive, "rate of torque reduction and recovery")             \
    X(double, torque_reduced, 60, "N*m", Chosen, Finite, "engine torque before the clutch opens")                \
    X(double, torque_min, -20, "N*m", Chosen, Finite, "least engine torque (fuel cut, engine drag)")             \
    X(double, torque_max, 300, "N*m", Chosen, Finite, "largest engine torque the controller asks for")           \
    X(double, p_open, 3.2e6, "Pa", Chosen, Positive, "clutch actuator pressure that lifts the plate")            \
    X(double, p_open_rate, 5e7, "Pa/s", Chosen, Positive, "clutch opening rate")                                 \
    X(double, p_close_rate, 2e7, "Pa/s", Chosen, Positive, "clutch closing rate after the lock")                 \
    X(double, clutch_t0, 600, "N*m", Chosen, Positive, "capacity map TcM = clutch_t0 - clutch_gain*p_cp")        \
    X(double, clutch_gain, 2.17e-4, "N*m/Pa", Chosen, Positive, "slope of the capacity map")                     \
    X(double, inertia, 0.1749, "kg*m^2", Chosen, Positive, "engine side inertia Je + Jc1 of the slip loop")      \
    X(double, ks, 40, "1/s", Chosen, NonNegative, "slip loop gain")                                              \
    X(double, ki_launch, 400, "1/s^2", Chosen, NonNegative, "slip loop integral gain in a launch (ks^2/4)")      \
    X(double, slip_hold, 1.0, "rad/s", Chosen, NonNegative, "slip below which the clutch pressure is held")      \
    X(double, finish_rate, 5e6, "Pa/s", Chosen, Positive, "least clutch closing rate past the trajectory's end") \
    X(double, engage_time, 0.15, "s", Chosen, Positive, "duration of the slip trajectory of a shift")            \
    X(double, launch_time, 2.8, "s", Chosen, Positive, "duration of the slip trajectory of a launch")            \
    X(double, kw, 5, "N*m*s/rad", Chosen, NonNegative, "engine speed loop gain in neutral")                      \
    X(double, blip, 10, "rad/s", Chosen, NonNegative, "engine speed above r*omega_w in a downshift")             \
    X(double, kp_x, 400, "A/m", Chosen, Positive, "position loop gain on x_p")                                   \
    X(double, i_deadzone, 0.64, "A", Chosen, NonNegative, "valve current below which no pressure builds")        \
    X(double, i_preload, 1.2, "A", Chosen, NonNegative, "pushing valve current while the clutch opens")          \
    X(double, i_max, 2.1, "A", Chosen, Positive, "largest valve current")                                        \
    X(double, x_engaged, 0.0105, "m", Chosen, Positive, "|x_p| the position loop holds a gear at")               \
    X(double, x_tol, 5e-4, "m", Chosen, Positive, "position error that ends the gear-in")                        \
    X(double, sync_force_max, 1500, "N", Chosen, Positive, "synchroniser fork force limit")                      \
    X(double, force_gain, 5.54e-4, "m^2", Chosen, Positive, "fork force per chamber pressure (At - Ati + Ap)")   \
    X(double, valve_gain, 3.42e6, "Pa/A", Chosen, Positive, "valve pressure per current above the dead zone")    \
    X(double, r1, 3.286, "-", Chosen, Positive, "gear ratio 1")                                                  \
    X(double, r2, 2.158, "-", Chosen, Positive, "gear ratio 2")                                                  \
    X(double, r3, 1.609, "-", Chosen, Positive, "gear ratio 3")                                                  \
    X(double, r4, 1.269, "-", Chosen, Positive, "gear ratio 4")                                                  \
    X(double, r5, 1.034, "-", Chosen, Positive, "gear ratio 5")                                                  \
    X(double, r6, 0.848, "-", Chosen, Positive, "gear ratio 6")

struct AmtShiftParams {
    AMT_SHIFT_PARAMS(AMT_PARAM_FIELD)
    double ratio(int gear) const;
};

/** The amt_shift phases, recorded as ctrl_mode. */
enum class ShiftPhase { Drive = 0, Unload, GearOut, Sync, GearIn, Engage, Recover };

/** The controller of a spec of type amt_shift. @throws InputError
(FILE:LINE: controller.parameters.KEY: RULE) for an unknown key or a value
outside its rule; (controller.shifts) for a shift within one side of neutral */
std::unique_ptr<Controller> makeAmtShift(const ControllerSpec& spec);

}  // namespace amt
