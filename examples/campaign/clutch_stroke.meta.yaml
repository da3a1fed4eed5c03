source: test rig record, clutch_stroke
sample_time: 0.001
channels:
  x_c2: {unit: m, sigma: 5.0494262419732664e-06}
  p_cp: {unit: Pa, sigma: 0}
