# upshift_1_2.yaml closed loop: the same vehicle and manoeuvre (1st -> 2nd at
# 4020 rpm, 200 N·m, 20 N·m load) with no hand-tuned actuator tables. The
# built-in shift controller (README "Controllers in the loop") samples the
# plant every millisecond and writes the engine torque request, the clutch
# actuator pressure, both valve currents and the rank; T_e below is only the
# driver's demand, which it reduces and recovers.
name: upshift_1_2_closed_loop
description: "1st -> 2nd upshift, 4020 rpm, 200 N·m demand, amt_shift controller in the loop"
duration: 0.6
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 4020
  gear: 1
  clutch: locked
  steady: true
inputs:
  T_e: 200                  # driver's demand, N·m
  T_w: 20                   # road load, N·m at the secondary shaft
controller:
  type: amt_shift
  period: 1.0e-3            # s, zero-order hold
  shifts: [[0.01, 2]]       # [[t (s), target gear]]
checks:
  - name: first gear out
    event: {subsystem: gearbox, from: Disengagement1, to: Neutral}
    window: [0.02, 0.2]
  - name: second gear synchronised
    event: {subsystem: gearbox, from: Neutral, to: Synchro2}
    window: [0.02, 0.3]
  - name: second gear in
    event: {subsystem: gearbox, from: Synchro2, to: Engaged2}
    window: [0.02, 0.35]
  - name: one clean shift (4 automaton transitions)
    count: {subsystem: gearbox}
    range: [4, 4]
  - name: clutch locked again
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [0.1, 0.6]
  - name: engine synchronous with second gear at 0.6 s
    difference: {a: omega_e, b: omega_w, factor: gearbox.r2}
    at: 0.6
    below: 1.0               # rad/s
  - name: piston within its stroke (left end)
    min: x_p
    window: [0, 0.6]
    above: -0.012201         # m
  - name: piston within its stroke (right end)
    max: x_p
    window: [0, 0.6]
    below: 0.012201          # m
  - name: ends in second gear
    final: gear_state
    equals: Engaged2
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
