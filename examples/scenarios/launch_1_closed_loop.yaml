# launch_1.yaml closed loop: a standing start in first at 1500 rpm. The
# built-in shift controller sees the clutch open in gear at its first sample
# and engages it along the launch slip trajectory (launch_time) to a lock
# without lurch; T_e is the driver's demand.
name: launch_1_closed_loop
description: "Standing start in first: 1500 rpm, clutch launch to lock, amt_shift in the loop"
duration: 3.4
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 1500
  gear: 1
  clutch: open
  omega_w: 0                # car at rest
  steady: true
inputs:
  T_e: [[0, 0], [0.05, 0], [0.35, 440]]   # driver's demand, N·m
  T_w: [[0, 0], [0.3, 0], [1.0, 20]]
  p_cp: 3.2e6               # Pa: the clutch held open until the controller's first sample
controller:
  type: amt_shift
  period: 1.0e-3            # s
  shifts: [[3.0, 1]]        # the engaged gear: no shift, only the launch
checks:
  - name: clutch locks after the slip
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [1.0, 3.4]
  - name: one lock, no re-slip
    count: {subsystem: clutch}
    range: [1, 1]
  - name: no stall (engine above 500 rpm)
    min: omega_e
    window: [0, 3.4]
    above: 52.4               # rad/s
  - name: engine flare under 2400 rpm
    max: omega_e
    window: [0, 3.4]
    below: 251.3              # rad/s
  - name: the car moves off
    value: omega_w
    at: 1.0
    above: 3.0                # rad/s at the secondary shaft
  - name: engine synchronous with first gear at the end
    difference: {a: omega_e, b: omega_w, factor: gearbox.r1}
    at: 3.4
    below: 0.5                # rad/s
  - name: first gear held (no automaton transition)
    count: {subsystem: gearbox}
    range: [0, 0]
  - name: ends in first gear
    final: gear_state
    equals: Engaged1
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
