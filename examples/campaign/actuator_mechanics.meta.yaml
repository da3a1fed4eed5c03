source: test rig record, actuator_mechanics
sample_time: 0.002
channels:
  p_1: {unit: Pa, sigma: 5049.4262419732659}
  p_2: {unit: Pa, sigma: 5049.4262419732659}
  x_p: {unit: m, sigma: 1.0221073738025488e-05}
