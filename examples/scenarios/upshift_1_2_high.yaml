# 1st -> 2nd upshift at high load: the paper's manoeuvre (upshift_1_2.yaml)
# from the same 4020 rpm with 260 N·m instead of 200 N·m of engine torque,
# every actuator in the loop (clutch actuator, gearbox hydraulics, the Fig. 5
# automaton). More torque in the box holds the dog teeth longer against the
# fork (kgD·|Tg|), and the clutch must close onto a larger engine torque.
# Every table is piecewise linear, [[t (s), value], ...].
name: upshift_1_2_high
description: "1st -> 2nd upshift at high load: 4020 rpm, 260 N·m, full actuators"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 4020    # the paper's shift speed, so only the torque differs
  gear: 1                   # piston and tappet 1 at the left end (x1_min)
  clutch: locked
  steady: true              # start without a torsional transient
inputs:
  # Shift request at 0.01 s: the torque is reduced to 110 N·m over 40 ms (a
  # ramp, not a step: the 11 Hz first-gear shuffle would pop the gear early);
  # cut to -20 N·m (fuel cut, engine friction) from 0.10 s, as the clutch
  # opens, so the free engine does not race in neutral; back to 260 N·m from
  # the end of the synchronisation (0.20 s) to 0.40 s.
  T_e: [[0, 260], [0.01, 260], [0.05, 110], [0.10, 110], [0.12, -20], [0.20, -20], [0.40, 260]]
  T_w: 20                   # the same road load as the paper's run, N·m at the secondary shaft
  # Clutch opened as in the paper's run (MODEL.md §3: 2.0 MPa ≈ 170 N·m,
  # 2.45 MPa ≈ 70 N·m, 3.2 MPa open): near 0.095 s the capacity falls below
  # the 110 N·m and the clutch slips for 3 ms while the gear comes out.
  # Closed from 0.20 s to a firmer level than at 200 N·m, 1.2-1.5 MPa
  # (≈ 340-280 N·m, above the returning 260 N·m), so the engine is pulled
  # down to r2·ωw and the clutch locks by ≈ 0.42 s; full clamp by 0.55 s.
  p_cp: [[0, 0], [0.02, 0], [0.06, 2.0e6], [0.10, 2.45e6], [0.12, 3.2e6], [0.20, 3.2e6], [0.24, 2.0e6], [0.28, 1.2e6], [0.34, 1.3e6], [0.40, 1.5e6], [0.55, 0]]
  # Gearbox as in the paper's run: i_1 1.2 A (p_1 ≈ 1.9 MPa) brings the
  # piston to the detent xD1 near 0.1 s; from 0.085 s 2.1 A (p_1 ≈ 5 MPa)
  # pulls the gear out against kgD·|Tg|, crosses neutral and gives the
  # synchroniser ≈ 150 N·m.
  i_1: [[0, 0], [0.01, 0], [0.02, 1.2], [0.085, 1.2], [0.10, 2.1]]
  i_2: 0                    # nothing opposes the travel to the right
checks:
  - name: first gear out at 0.100 +- 0.015 s
    event: {subsystem: gearbox, from: Disengagement1, to: Neutral}
    window: [0.085, 0.115]
  - name: synchronisation starts in [0.125, 0.175] s
    event: {subsystem: gearbox, from: Neutral, to: Synchro2}
    window: [0.125, 0.175]
  - name: second gear in at 0.210 +- 0.015 s
    event: {subsystem: gearbox, from: Synchro2, to: Engaged2}
    window: [0.195, 0.225]
  - name: one clean shift (4 automaton transitions)
    count: {subsystem: gearbox}
    range: [4, 4]
  - name: clutch locked again before 0.5 s
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.3, 0.5]
  # Between gear out (0.096 s) and the clutch opening the 110 N·m accelerate
  # the engine and main shaft alone: a small flare.
  - name: engine flare in neutral under 3 % of the 4020 rpm start
    max: omega_e
    window: [0.1, 0.6]
    below: 433.6              # rad/s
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
