# A unit calibrated bench by bench in the paper's order (amtsim calibrate,
# docs/identify.md "A bench campaign"). The records are synthetic: unit 41,
# every parameter drawn within ±5 % (README.md here says how they were made).
name: unit_41
steps:
  - name: valve and pipeline            # blocked valve bench: valve gain, line bulk modulus
    scenario: ../benches/valve_step.yaml
    data: [valve_step.csv]
    fit: [valve.kf, pipeline.beta_p]
  - name: actuator mechanics            # piston from supply pressures: its viscous friction
    scenario: ../benches/actuator_mechanics.yaml
    data: [actuator_mechanics.csv]
    fit: [actuator.bvp]
  - name: clutch actuator               # plate lift against the clutch pressure: the clamp load
    scenario: ../benches/clutch_stroke.yaml
    data: [clutch_stroke.csv]
    fit: [clutch.fc0]
  - name: clutch dyno                   # slip to lock on the inertia dyno: the friction coefficient
    scenario: ../benches/clutch_dyno.yaml
    data: [clutch_dyno.csv]
    fit: [clutch.mu_c]
  - name: drivetrain                    # shaft speeds of a 1 -> 2 upshift: the main-shaft stiffness
    scenario: ../scenarios/upshift_1_2_drivetrain.yaml
    subsystem: drivetrain
    data: [upshift_1_2_drivetrain.csv]
    fit: [drivetrain.kcg]
