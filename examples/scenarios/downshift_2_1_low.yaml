# 2nd -> 1st downshift at a lower speed: the rev-matching downshift
# (downshift_2_1.yaml) from 2200 rpm instead of 2500 rpm, with a smaller
# blip. A second downshift for the library, so a training set and a held-out
# set can each hold a 1->2, a 2->3 and a downshift: the main shaft is
# slower, so the synchroniser has less speed to make up, and the free engine
# needs ≈ 120 rad/s instead of ≈ 130 rad/s to meet r1·ωw. Every actuator in
# the loop. Every table is piecewise linear, [[t (s), value], ...].
name: downshift_2_1_low
description: "2nd -> 1st downshift with a throttle blip at a lower speed: 2200 rpm, 50 N·m, full actuators"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 2200    # second gear, light load; first gear will need ≈ 3340 rpm
  gear: 2                   # piston and tappet 2 at the right end (x2_max)
  clutch: locked
  steady: true              # start without a torsional transient
inputs:
  # Shift request at 0.01 s: torque off over 30 ms so the box unloads; the
  # blip, 145 N·m from 0.12 s while the clutch is open (160 N·m in
  # downshift_2_1), raises the free engine (Je + Jc1 = 0.175 kg·m²) by
  # ≈ 120 rad/s to r1·ωw ≈ 350 rad/s by 0.28 s; then 20 N·m while the
  # clutch bites and 60 N·m (the light load again, in first) by 0.40 s.
  T_e: [[0, 50], [0.01, 50], [0.04, 0], [0.10, 0], [0.12, 145], [0.23, 145], [0.27, 20], [0.30, 20], [0.40, 60]]
  T_w: 20                   # road load, N·m at the secondary shaft
  # Clutch (MODEL.md §3: 2.4 MPa ≈ 80 N·m, 3.2 MPa open): opened from 0.01 s
  # to fully open by 0.08 s, before second gear comes out; held open through
  # neutral, synchronisation and the blip; closed from 0.26 s (1.8 MPa ≈
  # 210 N·m at 0.32 s) onto the rev-matched engine, full clamp by 0.45 s.
  p_cp: [[0, 0], [0.01, 0], [0.05, 2.4e6], [0.08, 3.2e6], [0.26, 3.2e6], [0.32, 1.8e6], [0.45, 0]]
  i_1: 0                    # nothing opposes the travel to the left
  # i_2 1.5 A (p_2 ≈ 3 MPa, Fig. 6) brings the piston to the detent xD2 at
  # ≈ 0.07 s with the box already unloaded; from 0.06 s 2.1 A (p_2 ≈ 5 MPa)
  # crosses neutral and gives the synchroniser ≈ 150 N·m to speed the main
  # shaft up by r1/r2 − 1 = 52 %.
  i_2: [[0, 0], [0.01, 0], [0.02, 1.5], [0.06, 1.5], [0.07, 2.1]]
checks:
  - name: second gear out by 0.1 s
    event: {subsystem: gearbox, from: Disengagement2, to: Neutral}
    window: [0.06, 0.10]
  - name: first gear synchronised from the right
    event: {subsystem: gearbox, from: Neutral, to: Synchro1}
    window: [0.12, 0.16]
  - name: first gear in
    event: {subsystem: gearbox, from: Synchro1, to: Engaged1}
    window: [0.17, 0.21]
  - name: one clean shift (4 automaton transitions)
    count: {subsystem: gearbox}
    range: [4, 4]
  - name: blip matches the engine to r1·ωw before the clutch bites
    difference: {a: omega_e, b: omega_w, factor: gearbox.r1}
    at: 0.28
    below: 10.0               # rad/s, 2.5 % of r1·ωw
  - name: clutch locks on the matched engine
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.26, 0.40]
  - name: no clunk at the lock (clutch torque peak)
    max: T_c
    window: [0.26, 0.6]
    below: 120.0              # N·m
  - name: no clunk at the lock (clutch torque dip)
    min: T_c
    window: [0.26, 0.6]
    above: -60.0              # N·m
  - name: engine synchronous with first gear at 0.6 s
    difference: {a: omega_e, b: omega_w, factor: gearbox.r1}
    at: 0.6
    below: 1.0                # rad/s
  - name: piston at the first-gear end at 0.6 s
    value: x_p
    at: 0.6
    range: [-0.012201, -0.012199]   # m, x1_min = -12.2 mm
  - name: piston within its stroke (right end)
    max: x_p
    window: [0, 0.6]
    below: 0.012201           # m, x2_max = +12.2 mm
  - name: ends in first gear
    final: gear_state
    equals: Engaged1
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
