# Standing start in first gear (clutch launch). The car is at rest with first
# gear engaged and the clutch open, the engine revved to 1500 rpm; the driver
# opens the throttle and closes the clutch with p_cp, the clutch slips
# while the car gathers speed and locks when the falling engine meets the
# rising r1·ωw. With the paper's Jw = 193 kg·m² at the secondary shaft
# (MODEL.md §1) the car is heavy for its 451 N·m engine: even at full
# clutch the slip lasts about 3 s and the lock comes near 650 rpm. Every
# actuator in the loop (the gearbox actuator just holds first gear).
# Every table is piecewise linear, [[t (s), value], ...].
name: launch_1
description: "Standing start in first: 1500 rpm, clutch launch to lock, full actuators"
duration: 3.4
output_dt: 1.0e-3
initial:
  engine_speed_rpm: 1500    # the driver revs the engine before letting the clutch in
  gear: 1                   # piston and tappet 1 at the left end (x1_min)
  clutch: open              # plate lifted by p_cp(0) = 3.2 MPa: TcM = 0
  omega_w: 0                # car at rest (main shaft at rest through first gear)
  steady: true              # shaft twists of the inputs at t = 0 (none: no torque yet)
inputs:
  # Throttle from 0.05 s to 440 N·m by 0.35 s (near the 451 N·m peak),
  # slightly ahead of the clutch so the engine first rises (≈ 2100 rpm),
  # then held: the clutch capacity 10 N·m above it brings the engine down
  # slowly (≈ 60 rad/s²) while r1·ωw rises (≈ 25 rad/s²).
  T_e: [[0, 0], [0.05, 0], [0.35, 440]]
  # Road load: none at rest (no brake is modelled, and a load with the clutch
  # open would roll the car back), 20 N·m once it rolls.
  T_w: [[0, 0], [0.3, 0], [1.0, 20]]
  # Clutch (quasi-static TcM(p_cp) of MODEL.md §3 for a falling pressure):
  # open at 3.2 MPa; bite point 2.75 MPa at 0.10 s; 0.645 MPa (≈ 450 N·m)
  # by 0.35 s and held through the slip; after the lock (≈ 3.0 s) released
  # to the full clamp (576 N·m) by 3.3 s.
  p_cp: [[0, 3.2e6], [0.05, 3.2e6], [0.10, 2.75e6], [0.35, 0.645e6], [3.05, 0.645e6], [3.3, 0]]
  i_1: 0                    # no gearbox pressure: the piston rests at the first-gear end
  i_2: 0
checks:
  - name: clutch locks after the slip
    event: {subsystem: clutch, from: slipping, to: locked}
    window: [2.7, 3.2]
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
  - name: piston stays at the first-gear end
    max: x_p
    window: [0, 3.4]
    below: -0.0121            # m, x1_min = -12.2 mm
  - name: ends in first gear
    final: gear_state
    equals: Engaged1
  - name: ends with the clutch locked
    final: clutch_state
    equals: locked
