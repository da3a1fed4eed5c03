source: test rig record, upshift_1_2_drivetrain
sample_time: 0.0050000000000000001
channels:
  omega_e: {unit: rad/s, sigma: 0.30138568866708543}
  omega_g1: {unit: rad/s, sigma: 0.30138568866708543}
  omega_w: {unit: rad/s, sigma: 0.10103629710818451}
  T_e: {unit: N·m, sigma: 0}
