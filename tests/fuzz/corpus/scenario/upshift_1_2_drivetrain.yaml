# The paper's validation run (MODEL.md §7, Fig. 8): 1st -> 2nd upshift from
# 4020 rpm with 200 N·m of engine torque and a 20 N·m load, clutch locked.
#
# Drivetrain-level version: the clutch capacity T_cM and the gear changes are
# imposed directly, without the clutch actuator and the gearbox hydraulics
# (upshift_1_2.yaml, the default run, has them). Ten times cheaper; use it to
# study the shafts alone. Every time table is piecewise linear,
# [[t (s), value], ...]; the solver stops at every breakpoint.
name: upshift_1_2_drivetrain
description: "Paper Fig. 8: 1st -> 2nd upshift, 4020 rpm, 200 N·m, drivetrain level"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 4020    # paper: "starts at about 4020 rpm"
  gear: 1
  clutch: locked
  steady: true              # start without a torsional transient
inputs:
  # Shift request at 0.01 s: engine torque to 90 N·m, ramped over 40 ms
  # (a step excites the 11 Hz first-gear shuffle); back to 200 N·m while
  # the clutch closes (0.3 -> 0.5 s).
  T_e: [[0, 200], [0.01, 200], [0.05, 90], [0.30, 90], [0.50, 200]]
  T_w: 20                   # constant road load referred to the secondary shaft
  # Clutch opened gradually from the full clamp TcM(fc0) = 576 N·m to zero by
  # 0.09 s, so the box is unloaded before first gear comes out at 0.10 s; held
  # open through neutral and synchronisation, then smoothly closed by 0.5 s.
  T_cM: [[0, 576], [0.02, 576], [0.09, 0], [0.25, 0], [0.50, 576]]
# Gear out at 0.10 s (paper), second gear in at 0.20 s (end of synchronisation
# in the paper). Without the synchroniser the engagement is an impulse.
gear_schedule: [[0.10, 0], [0.20, 2]]
# What this variant is for: the imposed timeline is followed exactly and the
# clutch unloads the box before the gear comes out. (Without the fuel cut of
# upshift_1_2.yaml the open engine flares to ≈ 5000 rpm, and the lock at the
# full 576 N·m capacity rings the shafts past 0.6 s: |ωe − r2·ωw| ≈ 4 rad/s
# at the end, so no synchronism check here.)
checks:
  - name: clutch slips before first gear comes out
    event: {subsystem: clutch, from: locked, to: slipping}
    window: [0.02, 0.10]
  - name: neutral at the scheduled 0.10 s
    event: {subsystem: gearbox, from: Engaged1, to: Neutral}
    window: [0.1, 0.1]
  - name: second gear at the scheduled 0.20 s
    event: {subsystem: gearbox, from: Neutral, to: Engaged2}
    window: [0.2, 0.2]
  - name: clutch locked again as its capacity returns
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.45, 0.55]
  - name: ends in second gear
    final: gear_state
    equals: Engaged2
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
