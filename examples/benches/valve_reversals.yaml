# Valve + pipeline bench with the actuator blocked (paper Fig. 7 rig,
# rigs/ValveBench.h), the record a hydraulic unit's end-of-line test
# would give the diagnoser (`amtsim diagnose --train R.csv@valve_reversals.yaml`):
# a current step to 1.5 A, a slow ramp down to 0.9 A, then reversals of
# 0.1–0.15 A and a ramp to 0. A ramp alone cannot tell a current play from a
# delay (on a ramp of slope s a play of width w acts as a delay w/(2s)); a
# step, ramps of two slopes and reversals smaller than a typical play can:
# a play swallows a reversal, a dead time only shifts it
# (docs/notebook/diagnosis_designs.md "A bench record (design E)"). Record it
# with `amtsim synth --scenario examples/benches/valve_reversals.yaml
# --channels bench` (channels p_u1, p_1, i_1).
model: valve_bench
name: valve_reversals
description: "valve 1 + line 1 + blocked chamber: a step, a slow ramp, current reversals of 0.1-0.15 A"
duration: 1.2
output_dt: 1.0e-3
inputs:
  i_1: [[0, 0], [0.05, 0], [0.055, 1.5], [0.2, 1.5], [0.6, 0.9], [0.7, 0.9], [0.705, 1.0], [0.8, 1.0],
        [0.805, 0.9], [0.9, 0.9], [0.905, 1.05], [1.0, 1.05], [1.1, 0]]   # A
