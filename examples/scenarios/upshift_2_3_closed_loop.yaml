# upshift_2_3.yaml closed loop: 2nd -> 3rd at 4020 rpm with a rank change in
# neutral, by the built-in shift controller (README "Controllers in the
# loop") instead of hand-tuned tables. T_e is the driver's demand.
name: upshift_2_3_closed_loop
description: "2nd -> 3rd upshift, 4020 rpm, 200 N·m demand, rank change in neutral, amt_shift in the loop"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 4020
  gear: 2
  clutch: locked
  steady: true
inputs:
  T_e: 200                  # driver's demand, N·m
  T_w: 30                   # road load, N·m at the secondary shaft
controller:
  type: amt_shift
  period: 1.0e-3            # s
  shifts: [[0.01, 3]]       # [[t (s), target gear]]
checks:
  - name: second gear out
    event: {subsystem: gearbox, from: Disengagement2, to: Neutral}
    window: [0.02, 0.2]
  - name: rank 2 selected in neutral, third gear synchronised (left)
    event: {subsystem: gearbox, from: Neutral, to: Synchro3}
    window: [0.02, 0.3]
  - name: third gear in
    event: {subsystem: gearbox, from: Synchro3, to: Engaged3}
    window: [0.02, 0.35]
  - name: never synchronises first gear
    count: {subsystem: gearbox, to: Synchro1}
    range: [0, 0]
  - name: one clean shift (4 automaton transitions)
    count: {subsystem: gearbox}
    range: [4, 4]
  - name: clutch locked again
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.1, 0.6]
  - name: engine synchronous with third gear at 0.6 s
    difference: {a: omega_e, b: omega_w, factor: gearbox.r3}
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
  - name: ends in third gear
    final: gear_state
    equals: Engaged3
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
