# The paper's validation run (MODEL.md §7, Fig. 8) with every actuator in the
# loop: 1st -> 2nd upshift from 4020 rpm, 200 N·m, 20 N·m load, clutch locked.
# Inputs are what the paper imposes — engine torque T_e, clutch actuator
# pressure p_cp and the two gearbox valve currents i_1, i_2 — and the gear
# engagement automaton (MODEL.md §5, paper Fig. 5) decides when first gear
# comes out, when the synchroniser acts and when second gear goes in.
# (upshift_1_2.yaml is the drivetrain-level version with an imposed T_cM and
# gear schedule.) Every table is piecewise linear, [[t (s), value], ...].
name: upshift_1_2_full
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
  # step excites the 11 Hz first-gear shuffle and can pop the gear early);
  # back to its starting value from the end of the synchronisation (0.20 s)
  # to 0.40 s, while the clutch closes (paper: "during the synchronisation
  # engine torque is increased up to the starting value").
  T_e: [[0, 200], [0.01, 200], [0.05, 90], [0.20, 90], [0.40, 200]]
  T_w: 20                   # constant road load referred to the secondary shaft
  # Clutch (quasi-static TcM(p_cp) of MODEL.md §3 in brackets): full clamp
  # until 0.02 s (576 N·m); opened gradually — 2.0 MPa at 0.06 s (170 N·m,
  # still locked under the 90 N·m), 2.45 MPa at 0.10 s (68 N·m) — so the box
  # torque falls while first gear comes out; fully open (3.2 MPa, plate
  # lifted) through neutral and synchronisation; from 0.20 s closed again:
  # fast to 0.9 MPa (≈ 400 N·m) by 0.30 s so the slipping clutch pulls the
  # engine down toward r2·ωw, eased to 1.4 MPa (≈ 300 N·m, just above the
  # 200 N·m engine torque) at 0.42 s so the lock near 0.45 s is gentle (a
  # hard lock rings the main shaft at ~14 Hz past 0.6 s), then to the full
  # clamp by 0.55 s.
  p_cp: [[0, 0], [0.02, 0], [0.06, 2.0e6], [0.10, 2.45e6], [0.12, 3.2e6], [0.20, 3.2e6], [0.24, 2.0e6], [0.30, 0.9e6], [0.36, 0.9e6], [0.42, 1.4e6], [0.55, 0]]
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
