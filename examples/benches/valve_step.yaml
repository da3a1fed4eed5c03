# Valve + pipeline bench with the actuator blocked (paper Fig. 7 rig,
# rigs/ValveBench.h): servovalve 1 -> pipeline 1 -> outer chamber 1 of
# fixed volume V10. A current staircase 0 -> 1.5 A -> 1.0 A -> 0: the steps
# show the valve's steady gain (kf, Ac, the edges) and the transients the
# sensing orifice, the line (beta_p, the 556 rad/s line mode) and the chamber.
# Record it with `amtsim synth --scenario examples/benches/valve_step.yaml
# --channels bench --sample-time 0.001` (channels p_u1, p_1 and i_1).
model: valve_bench
name: valve_step
description: "valve 1 + line 1 + blocked chamber: current steps 0 -> 1.5 -> 1.0 -> 0 A"
duration: 0.3
output_dt: 1.0e-3
inputs:
  i_1: [[0, 0], [0.02, 0], [0.025, 1.5], [0.12, 1.5], [0.125, 1.0], [0.2, 1.0], [0.205, 0]]   # A
