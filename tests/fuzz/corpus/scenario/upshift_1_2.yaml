# The paper's validation run (MODEL.md §7, Fig. 8) with every actuator in the
# loop: 1st -> 2nd upshift from 4020 rpm, 200 N·m, 20 N·m load, clutch locked.
# Inputs are what the paper imposes — engine torque T_e, clutch actuator
# pressure p_cp and the two gearbox valve currents i_1, i_2 — and the gear
# engagement automaton (MODEL.md §5, paper Fig. 5) decides when first gear
# comes out, when the synchroniser acts and when second gear goes in.
# (upshift_1_2_drivetrain.yaml is the drivetrain-level version with an imposed T_cM and
# gear schedule.) Every table is piecewise linear, [[t (s), value], ...].
name: upshift_1_2
description: "Paper Fig. 8: 1st -> 2nd upshift, 4020 rpm, 200 N·m, clutch actuator + gearbox hydraulics + automaton"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 4020    # paper: "starts at about 4020 rpm"
  gear: 1                   # piston and tappet 1 at the left end (x1_min)
  clutch: locked
  steady: true              # start without a torsional transient
inputs:
  # Shift request at 0.01 s: engine torque to 90 N·m, ramped over 40 ms (a
  # step excites the 11 Hz first-gear shuffle and can pop the gear early).
  # Once the clutch has opened (0.105–0.125 s) the torque is cut to −20 N·m
  # (fuel cut, engine friction): with 90 N·m on the free engine it would race
  # to ~4700 rpm in neutral, while the paper's Fig. 8(h) stays below 4000 rpm
  # ("engine and main shaft speeds decrease"). Back to the starting value from
  # the end of the synchronisation (0.20 s) to 0.40 s, while the clutch
  # closes (paper: "during the synchronisation engine torque is increased up
  # to the starting value").
  T_e: [[0, 200], [0.01, 200], [0.05, 90], [0.105, 90], [0.125, -20], [0.20, -20], [0.40, 200]]
  T_w: 20                   # constant road load referred to the secondary shaft
  # Clutch (quasi-static TcM(p_cp) of MODEL.md §3 in brackets): full clamp
  # until 0.02 s (576 N·m); opened gradually — 2.0 MPa at 0.06 s (180 N·m,
  # still locked under the 90 N·m), 2.45 MPa at 0.10 s (79 N·m) — so the box
  # torque falls while first gear comes out; fully open (3.2 MPa, plate
  # lifted) through neutral and synchronisation; from 0.20 s closed again:
  # to 1.4 MPa (≈ 307 N·m) by 0.28 s so the slipping clutch pulls the engine
  # down toward r2·ωw, then eased back to 1.5 MPa (≈ 286 N·m) at 0.34 s and
  # 1.75 MPa (≈ 234 N·m) at 0.40 s so that near the lock (≈ 0.41 s) the
  # clutch torque is close to what the locked clutch will carry (the 200 N·m
  # engine torque): a lock at 400 N·m of slip torque rings the main shaft at
  # ~14 Hz (150 N·m peak to peak) past 0.6 s, this one by 40 N·m; then to the
  # full clamp by 0.55 s.
  p_cp: [[0, 0], [0.02, 0], [0.06, 2.0e6], [0.10, 2.45e6], [0.12, 3.2e6], [0.20, 3.2e6], [0.24, 2.0e6], [0.28, 1.4e6], [0.34, 1.5e6], [0.40, 1.75e6], [0.55, 0]]
  # Gearbox currents: i_1 to 1.2 A at 0.02 s (p_1 ≤ 1.9 MPa, Fig. 6: 3.42
  # MPa/A above the 0.64 A dead zone; the valve is flow-limited while the
  # piston moves) prepares the disengagement: the piston reaches the detent
  # xD1 just before 0.10 s and, as p_1 builds on the stopped piston, pushes
  # 554 N/MPa·p_1 until that exceeds kgD·|Tg|; from 0.085 s i_1 rises to
  # 2.1 A (p_1 ≈ ps = 5 MPa) to cross neutral as fast as the paper's bvp
  # allows (MODEL.md §4.3: 50–60 ms) and to give the synchroniser
  # kgS·Ap·p_1 ≈ 150 N·m; kept there to hold the piston at its right end.
  # i_2 stays off (p_2 = 0): nothing opposes the travel to the right.
  i_1: [[0, 0], [0.01, 0], [0.02, 1.2], [0.085, 1.2], [0.10, 2.1]]
  i_2: 0
# Acceptance (issue 5, read from events.csv and trace.csv); `amtsim simulate
# --strict` exits 4 if one fails.
checks:
  - name: first gear out at 0.100 +- 0.015 s
    event: {subsystem: gearbox, from: Disengagement1, to: Neutral}
    window: [0.085, 0.115]
  # The paper says 0.14 s; its own bvp makes neutral last 50-60 ms (MODEL.md §4.3).
  - name: synchronisation starts in [0.125, 0.165] s
    event: {subsystem: gearbox, from: Neutral, to: Synchro2}
    window: [0.125, 0.165]
  - name: second gear in at 0.200 +- 0.015 s
    event: {subsystem: gearbox, from: Synchro2, to: Engaged2}
    window: [0.185, 0.215]
  - name: clutch locked again before 0.6 s
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.2, 0.6]
  - name: engine synchronous with second gear at 0.6 s
    difference: {a: omega_e, b: omega_w, factor: gearbox.r2}
    at: 0.6
    below: 1.0               # rad/s
  # Every unilateral contact complementary (issue 5): the piston never passes
  # its tappets or stops (tests/test_scenario_library.cpp checks every gap).
  - name: piston within its stroke (left end)
    min: x_p
    window: [0, 0.6]
    above: -0.012201         # m, x1_min = -12.2 mm
  - name: piston within its stroke (right end)
    max: x_p
    window: [0, 0.6]
    below: 0.012201          # m, x2_max = +12.2 mm
  - name: ends in second gear
    final: gear_state
    equals: Engaged2
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
