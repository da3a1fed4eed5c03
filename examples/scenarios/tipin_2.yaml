# Tip-in / tip-out in second gear with the clutch locked: the engine torque
# steps up and, later, down again, and the driveline answers with its first
# torsional mode, the shuffle (engine, clutch and main shaft swinging against
# the car on the main and axle shafts, MODEL.md §1). The engineer reads its
# frequency, damping and the peak speed oscillation from the relative speed
# ωe − r2·ωw, which has no trend while the car accelerates. Every actuator
# in the loop, idle: the clutch clamped (p_cp = 0), second gear held.
# Every table is piecewise linear, [[t (s), value], ...].
name: tipin_2
description: "Tip-in / tip-out in second: 2000 rpm, 50 -> 250 -> 50 N·m, shuffle"
duration: 1.2
output_dt: 1.0e-3           # ≈ 70 samples per shuffle period
initial:
  engine_speed_rpm: 2000    # mid-range cruising in second
  gear: 2                   # piston and tappet 2 at the right end (x2_max)
  clutch: locked
  steady: true              # start on the quasi-steady twists of the 50 N·m
inputs:
  # 50 N·m of cruise; tip-in to 250 N·m in 10 ms at 0.05 s (a throttle stab,
  # fast against the ≈ 70 ms shuffle period); tip-out back to 50 N·m at
  # 0.60 s, when the tip-in oscillation has died out (ζ ≈ 0.16: 1 % left
  # after ≈ 5 periods, 0.35 s).
  T_e: [[0, 50], [0.05, 50], [0.06, 250], [0.60, 250], [0.61, 50]]
  T_w: 20                   # road load, N·m at the secondary shaft
  p_cp: 0                   # clutch clamped: TcM = 576 N·m, far above 250 N·m
  i_1: 0                    # no gearbox pressure: the piston rests at the
  i_2: 0                    #   second-gear end
checks:
  # The analytic shuffle of the parameters (second gear, clutch locked) is
  # 14.3 Hz with ζ = 0.16 (tests/test_scenario_library.cpp computes it from
  # the inertias, stiffnesses and dampings); the ranges are what a
  # calibration engineer accepts.
  - name: tip-in shuffle frequency
    oscillation: {a: omega_e, b: omega_w, factor: gearbox.r2}
    measure: frequency
    window: [0.05, 0.6]
    range: [13.0, 15.5]       # Hz
  - name: tip-in shuffle damping ratio
    oscillation: {a: omega_e, b: omega_w, factor: gearbox.r2}
    measure: damping
    window: [0.05, 0.6]
    range: [0.12, 0.20]
  - name: tip-in peak speed oscillation
    oscillation: {a: omega_e, b: omega_w, factor: gearbox.r2}
    measure: amplitude
    window: [0.05, 0.6]
    below: 8.0                # rad/s (half the largest swing of ωe − r2·ωw)
  - name: tip-in axle torque overshoot
    max: T_gw
    window: [0.05, 0.6]
    below: 900.0              # N·m (1.7 x the new steady ≈ 535 N·m)
  - name: tip-out shuffle frequency
    oscillation: {a: omega_e, b: omega_w, factor: gearbox.r2}
    measure: frequency
    window: [0.6, 1.2]
    range: [13.0, 15.5]       # Hz
  - name: tip-out shuffle damping ratio
    oscillation: {a: omega_e, b: omega_w, factor: gearbox.r2}
    measure: damping
    window: [0.6, 1.2]
    range: [0.12, 0.20]
  - name: tip-in oscillation died out before the tip-out
    difference: {a: omega_e, b: omega_w, factor: gearbox.r2}
    window: [0.5, 0.6]
    below: 0.1                # rad/s
  - name: clutch stays locked
    count: {subsystem: clutch}
    range: [0, 0]
  - name: second gear held
    count: {subsystem: gearbox}
    range: [0, 0]
  - name: ends in second gear
    final: gear_state
    equals: Engaged2
