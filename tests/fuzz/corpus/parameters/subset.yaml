# a subset, nested by section
drivetrain: {kcg: 3000, bcg: 5}
clutch:
  fcb_coeffs: [1, 2, 3]
  TcM_table: [[0, 0], [8000, 576]]
actuator: {stop_law: compliant, bvp: 4500}
solver: {integrator: cpodes, accuracy: 1.0e-6}
