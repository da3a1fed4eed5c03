# Gear actuator mechanics on a pressure-supplied rig (studies/SubsystemReplay.h,
# gear_actuator_mechanics): the piston, both tappets and the four chambers,
# each outer chamber fed by a pressure-controlled supply; no valves, no lines.
# The record holds the chamber pressures p_1, p_2 and the piston position x_p;
# a replay (`amtsim diagnose --train R.csv@actuator_mechanics.yaml`) is driven
# by the measured pressures and judged on x_p alone. Low supply pressures
# give slow strokes, where a Coulomb seal friction is a large share of the
# force (20 N of the 56 N that drive the piston alone at 0.4 MPa; the viscous
# bvp·v is small there) and the valves' tolerance does not enter: the rig
# measures the pressure the bodies see (docs/notebook/diagnosis_designs.md
# "A mechanics bench record (design F)"). The idle chamber is held at 30 kPa, not 0, so that every
# resting tappet is pressed onto its stop by a definite force (10 N) that the
# pressure sensor's noise (5 kPa, 2 N) cannot reverse: a replay driven by a
# noisy zero would lift the tappets off and on at every sample. From first
# gear's stop (chamber 2 at 0.1 MPa holds the piston left) circuit 1 pushes
# the piston right at 0.4 MPa (tappet 1 with it to its internal stop, then the
# piston alone), then circuit 2 back left at 0.25 MPa. The solver accuracy
# 1e-5 moves x_p by 1e-8 m (a thousandth of the sensor's sigma) and halves
# the replay's steps on a measured pressure.
# Record it with `amtsim synth --scenario examples/benches/actuator_mechanics.yaml
# --channels bench` (channels p_1, p_2, x_p).
model: gear_actuator_mechanics
name: actuator_mechanics
description: "actuator mechanics from supply pressures: a stroke right at 0.4 MPa, left at 0.25 MPa"
duration: 2.4
output_dt: 1.0e-3
initial: {gear: 1}
inputs:
  p_1: [[0, 3.0e4], [0.05, 3.0e4], [0.45, 4.0e5], [1.2, 4.0e5], [1.25, 3.0e4]]               # Pa
  p_2: [[0, 1.0e5], [0.05, 1.0e5], [0.1, 3.0e4], [1.25, 3.0e4], [1.3, 2.5e5], [2.4, 2.5e5]]   # Pa
parameters: {solver: {accuracy: 1.0e-5}}
