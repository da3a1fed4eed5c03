# 2nd -> 3rd upshift at part load: the rank-change upshift (upshift_2_3.yaml)
# from the same 4020 rpm with 120 N·m instead of 200 N·m of engine torque,
# every actuator in the loop. The counterpart of upshift_1_2_low on the
# other valve (i_2 drives the piston left) and across the rank change, so a
# training set and a held-out set can each hold a 1->2, a 2->3 and a
# downshift. With less torque in the box second gear lets go as soon as the
# piston reaches the detent xD2, and the clutch has less to hold when it
# closes again. Every table is piecewise linear, [[t (s), value], ...].
name: upshift_2_3_low
description: "2nd -> 3rd upshift at part load with a rank change: 4020 rpm, 120 N·m, full actuators"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 4020    # the paper's shift speed, now in second gear
  gear: 2                   # piston and tappet 2 at the right end (x2_max)
  clutch: locked
  steady: true              # start without a torsional transient
inputs:
  # As upshift_1_2_low: the torque halves to 60 N·m over 40 ms from the
  # shift request at 0.01 s, cut to -20 N·m (fuel cut) once the clutch is
  # open, back to 120 N·m from the end of the synchronisation to 0.40 s.
  T_e: [[0, 120], [0.01, 120], [0.05, 60], [0.105, 60], [0.125, -20], [0.20, -20], [0.40, 120]]
  T_w: 30                   # road load a little higher at the higher speed, N·m at the secondary shaft
  # Clutch (MODEL.md §3: 2.0 MPa ≈ 170 N·m, 2.45 MPa ≈ 70 N·m, 3.2 MPa
  # open) opened as in the paper's run; closed from 0.20 s to 1.5 MPa
  # (≈ 280 N·m) by 0.30 s: the engine has only 1 − r3/r2 = 25 % of its speed
  # to lose (34 % for 1 -> 2), so one gentle level is enough; the
  # lock comes near 0.35 s, full clamp by 0.55 s.
  p_cp: [[0, 0], [0.02, 0], [0.06, 2.0e6], [0.10, 2.45e6], [0.12, 3.2e6], [0.20, 3.2e6], [0.24, 2.0e6], [0.30, 1.5e6], [0.55, 0]]
  # Gearbox: the mirror of upshift_1_2_low's currents. i_2 1.0 A (p_2 ≈
  # 1.2 MPa) brings the piston to the detent xD2 near 0.1 s (the lower box
  # torque holds the dog teeth less, kgD·|Tg|); from 0.085 s 2.1 A
  # (p_2 ≈ 5 MPa) pulls second gear out, crosses neutral and gives the
  # synchroniser ≈ 150 N·m; i_1 stays off so nothing opposes the travel left.
  i_1: 0
  i_2: [[0, 0], [0.01, 0], [0.02, 1.0], [0.085, 1.0], [0.10, 2.1]]
  # Rank 1 (gears 1-2) until the piston is in neutral (second gear is out at
  # ≈ 0.096 s, the piston reaches xS1 at ≈ 0.16 s), then rank 2 (gears 3-4).
  # The automaton reads the rank when the piston leaves neutral; the 1 ms
  # ramp rounds to 2 from 0.1205 s.
  rank: [[0, 1], [0.12, 1], [0.121, 2]]
checks:
  - name: second gear out at 0.100 +- 0.015 s
    event: {subsystem: gearbox, from: Disengagement2, to: Neutral}
    window: [0.085, 0.115]
  - name: rank 2 selected in neutral, third gear synchronised (left)
    event: {subsystem: gearbox, from: Neutral, to: Synchro3}
    window: [0.125, 0.175]
  - name: third gear in
    event: {subsystem: gearbox, from: Synchro3, to: Engaged3}
    window: [0.175, 0.215]
  - name: never synchronises first gear
    count: {subsystem: gearbox, to: Synchro1}
    range: [0, 0]
  - name: one clean shift (4 automaton transitions)
    count: {subsystem: gearbox}
    range: [4, 4]
  - name: clutch locked again before 0.5 s
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.25, 0.5]
  - name: engine synchronous with third gear at 0.6 s
    difference: {a: omega_e, b: omega_w, factor: gearbox.r3}
    at: 0.6
    below: 1.0                # rad/s
  - name: piston at the third-gear end at 0.6 s
    value: x_p
    at: 0.6
    range: [-0.012201, -0.012199]   # m, x1_min = -12.2 mm
  - name: piston within its stroke (right end)
    max: x_p
    window: [0, 0.6]
    below: 0.012201           # m, x2_max = +12.2 mm
  - name: ends in third gear
    final: gear_state
    equals: Engaged3
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
