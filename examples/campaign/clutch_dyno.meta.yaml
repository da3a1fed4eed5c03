source: test rig record, clutch_dyno
sample_time: 0.002
channels:
  omega_e: {unit: rad/s, sigma: 0.30138568866708543}
  omega_c2: {unit: rad/s, sigma: 0.30138568866708543}
  x_c2: {unit: m, sigma: 5.0494262419732664e-06}
  p_cp: {unit: Pa, sigma: 0}
