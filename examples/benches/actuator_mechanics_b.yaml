# The held-out companion of actuator_mechanics.yaml: from second gear's stop
# circuit 2 pushes the piston left at 0.6 MPa, then circuit 1 back right at
# 0.2 MPa (other speeds, the other direction first); idle chambers at 30 kPa.
model: gear_actuator_mechanics
name: actuator_mechanics_b
description: "actuator mechanics from supply pressures: a stroke left at 0.6 MPa, right at 0.2 MPa"
duration: 2.4
output_dt: 1.0e-3
initial: {gear: 2}
inputs:
  p_1: [[0, 1.0e5], [0.05, 1.0e5], [0.1, 3.0e4], [1.0, 3.0e4], [1.05, 2.0e5], [2.4, 2.0e5]]   # Pa
  p_2: [[0, 3.0e4], [0.05, 3.0e4], [0.3, 6.0e5], [0.9, 6.0e5], [0.95, 3.0e4]]               # Pa
parameters: {solver: {accuracy: 1.0e-5}}
