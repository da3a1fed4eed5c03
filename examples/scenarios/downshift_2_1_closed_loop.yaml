# downshift_2_1.yaml closed loop: 2nd -> 1st at 2500 rpm, light load, by the
# built-in shift controller: in neutral its engine speed loop blips the engine
# to r1·ωw (plus the blip margin) so the clutch closes on a matched engine.
name: downshift_2_1_closed_loop
description: "2nd -> 1st downshift, 2500 rpm, 50 N·m demand, rev-matching blip, amt_shift in the loop"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 2500
  gear: 2
  clutch: locked
  steady: true
inputs:
  T_e: 50                   # driver's demand, N·m
  T_w: 20                   # road load, N·m at the secondary shaft
controller:
  type: amt_shift
  period: 1.0e-3            # s
  shifts: [[0.01, 1]]       # [[t (s), target gear]]
checks:
  - name: second gear out
    event: {subsystem: gearbox, from: Disengagement2, to: Neutral}
    window: [0.02, 0.2]
  - name: first gear synchronised from the right
    event: {subsystem: gearbox, from: Neutral, to: Synchro1}
    window: [0.02, 0.3]
  - name: first gear in
    event: {subsystem: gearbox, from: Synchro1, to: Engaged1}
    window: [0.02, 0.35]
  - name: one clean shift (4 automaton transitions)
    count: {subsystem: gearbox}
    range: [4, 4]
  - name: clutch locks
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.1, 0.6]
  - name: no clunk at the lock (clutch torque peak)
    max: T_c
    window: [0.3, 0.6]
    below: 120.0              # N·m
  - name: engine synchronous with first gear at 0.6 s
    difference: {a: omega_e, b: omega_w, factor: gearbox.r1}
    at: 0.6
    below: 1.0                # rad/s
  - name: piston within its stroke (left end)
    min: x_p
    window: [0, 0.6]
    above: -0.012201          # m
  - name: piston within its stroke (right end)
    max: x_p
    window: [0, 0.6]
    below: 0.012201           # m
  - name: ends in first gear
    final: gear_state
    equals: Engaged1
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
