source: test rig record, valve_step
sample_time: 0.001
channels:
  p_u1: {unit: Pa, sigma: 5049.4262419732659}
  p_1: {unit: Pa, sigma: 5049.4262419732659}
  i_1: {unit: A, sigma: 0}
