# Gear actuator on the bench with the fork free (no synchroniser, no detent;
# model/GearboxHydraulics.h): both valves, lines, the four chambers, the
# piston and the two tappets. From first gear's stop (left, -12.2 mm) circuit 1
# pushes the piston towards the right (chamber 1 drives +x; it reaches about
# +3 mm by 0.16 s), then circuit 2 drives it back to the left: the strokes
# are set by the piston and tappet friction (actuator.bvp, bvk) against the
# chamber pressures. Record it with
# `amtsim synth --scenario examples/benches/gear_actuator_stroke.yaml
# --channels bench --sample-time 0.001`.
model: gear_actuator
name: gear_actuator_stroke
description: "free gear actuator: left -> right -> left strokes, 1.5 A steps"
duration: 0.3
output_dt: 1.0e-3
initial: {gear: 1}
inputs:
  i_1: [[0, 0], [0.01, 0], [0.015, 1.5], [0.14, 1.5], [0.145, 0]]   # A
  i_2: [[0, 0], [0.15, 0], [0.155, 1.5]]                           # A
