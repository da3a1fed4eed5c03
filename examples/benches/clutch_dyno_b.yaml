# The clutch dyno's second engagement (held out): 3000 rpm onto the output
# flywheel at rest, p_cp holds of 1.1, 0.8, 0.5, 0.2 MPa, the lock at 1.08 s
# (0.90 s with μ(slip) 2e-3). See clutch_dyno.yaml.
model: clutch_dyno
name: clutch_dyno_b
description: "clutch engagement on an inertia dyno: 3000 rpm onto a flywheel at rest, p_cp holds 1.1-0.2 MPa"
duration: 1.4
output_dt: 1.0e-3
initial: {engine_speed_rpm: 3000}
inputs:
  p_cp: [[0, 3.2e6], [0.05, 3.2e6], [0.15, 1.1e6], [0.4, 1.1e6], [0.43, 0.8e6], [0.65, 0.8e6], [0.68, 0.5e6],
         [0.9, 0.5e6], [0.93, 0.2e6]]   # Pa
