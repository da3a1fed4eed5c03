# 1st -> 2nd upshift at part load: the paper's manoeuvre (upshift_1_2.yaml)
# from the same 4020 rpm with 120 N·m instead of 200 N·m of engine torque,
# every actuator in the loop (clutch actuator, gearbox hydraulics, the Fig. 5
# automaton). With less torque in the box the dog teeth let go as soon as the
# piston reaches the detent xD1, and the clutch has less to hold when it
# closes again. Every table is piecewise linear, [[t (s), value], ...].
name: upshift_1_2_low
description: "1st -> 2nd upshift at part load: 4020 rpm, 120 N·m, full actuators"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 4020    # the paper's shift speed, so only the torque differs
  gear: 1                   # piston and tappet 1 at the left end (x1_min)
  clutch: locked
  steady: true              # start without a torsional transient
inputs:
  # Shift request at 0.01 s: the torque halves to 60 N·m over 40 ms (as in
  # the paper's run, a ramp rather than a step, so the 11 Hz first-gear
  # shuffle is not excited); cut to -20 N·m (fuel cut, engine friction) once
  # the clutch is open, so the free engine does not race in neutral; back to
  # 120 N·m from the end of the synchronisation (0.20 s) to 0.40 s.
  T_e: [[0, 120], [0.01, 120], [0.05, 60], [0.105, 60], [0.125, -20], [0.20, -20], [0.40, 120]]
  T_w: 20                   # the same road load as the paper's run, N·m at the secondary shaft
  # Clutch as in the paper's run (MODEL.md §3: 2.0 MPa ≈ 170 N·m, 2.45 MPa
  # ≈ 70 N·m, 3.2 MPa open): opened while the gear comes out, open through
  # neutral and synchronisation, closed from 0.20 s; 1.4-1.75 MPa (≈ 300-
  # 230 N·m) while slipping pulls the engine down to r2·ωw; the lock comes
  # early (≈ 0.35 s) because the engine has only 60-120 N·m to oppose it.
  p_cp: [[0, 0], [0.02, 0], [0.06, 2.0e6], [0.10, 2.45e6], [0.12, 3.2e6], [0.20, 3.2e6], [0.24, 2.0e6], [0.28, 1.4e6], [0.34, 1.5e6], [0.40, 1.75e6], [0.55, 0]]
  # Gearbox: i_1 1.0 A (p_1 ≈ 1.2 MPa, Fig. 6) brings the piston to the
  # detent xD1 near 0.1 s, as in the paper; the lower box torque needs no
  # more (kgD·|Tg| is below 554 N/MPa·p_1 at once). From 0.085 s 2.1 A
  # (p_1 ≈ 5 MPa) crosses neutral and gives the synchroniser ≈ 150 N·m.
  i_1: [[0, 0], [0.01, 0], [0.02, 1.0], [0.085, 1.0], [0.10, 2.1]]
  i_2: 0                    # nothing opposes the travel to the right
checks:
  - name: first gear out near 0.1 s
    event: {subsystem: gearbox, from: Disengagement1, to: Neutral}
    window: [0.085, 0.125]
  - name: synchronisation starts after the neutral crossing
    event: {subsystem: gearbox, from: Neutral, to: Synchro2}
    window: [0.14, 0.19]
  - name: second gear in
    event: {subsystem: gearbox, from: Synchro2, to: Engaged2}
    window: [0.19, 0.24]
  - name: one clean shift (4 automaton transitions)
    count: {subsystem: gearbox}
    range: [4, 4]
  - name: clutch locked again before 0.5 s
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.25, 0.5]
  - name: engine flare in neutral under 2 % of the 4020 rpm start
    max: omega_e
    window: [0.1, 0.6]
    below: 429.4              # rad/s
  - name: engine synchronous with second gear at 0.6 s
    difference: {a: omega_e, b: omega_w, factor: gearbox.r2}
    at: 0.6
    below: 1.0                # rad/s
  - name: piston within its stroke (left end)
    min: x_p
    window: [0, 0.6]
    above: -0.012201          # m, x1_min = -12.2 mm
  - name: piston within its stroke (right end)
    max: x_p
    window: [0, 0.6]
    below: 0.012201           # m, x2_max = +12.2 mm
  - name: ends in second gear
    final: gear_state
    equals: Engaged2
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
