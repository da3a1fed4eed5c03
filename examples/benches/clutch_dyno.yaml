# The vehicle's clutch on an inertia dynamometer (studies/SubsystemReplay.h,
# clutch_dyno): the clutch actuator, driven by the measured p_cp, closes the
# friction clutch between the dyno's input flywheel (4 kg·m², spun to 3800 rpm
# and left to run down) and its output flywheel (2 kg·m², at rest). The slip
# falls from 398 rad/s to the lock (1.25 s) through more than the range a shift
# or a launch sweeps, so a friction coefficient that changes with the slip
# (clutch_mu_slip: μ = μc·(1 + slope·|Δω|)) bends the speed traces, where the
# unit's ±5 % μc, clamp load and actuator areas mostly scale them: at 2e-3
# s/rad μ starts 80 % high and the lock comes 0.25 s early. The pressure falls
# from open (3.2 MPa) through the bite point in 0.1 s to a staircase of holds
# near full clamp (1.0, 0.7, 0.4, 0.1 MPa: capacity ≈ 360-490 N·m), where the
# tolerance of the spring and areas is a small part of the clamp load, and
# each hold is a phase of its own (docs/notebook/diagnosis_designs.md
# "A clutch dyno record (design G)"). The record holds omega_e (input), omega_c2 (output), x_c2 and
# p_cp; a replay is driven by the measured p_cp and judged on the rest.
# Record it with `amtsim synth --scenario examples/benches/clutch_dyno.yaml
# --channels bench`.
model: clutch_dyno
name: clutch_dyno
description: "clutch engagement on an inertia dyno: 3800 rpm onto a flywheel at rest, p_cp holds 1.0-0.1 MPa"
duration: 1.5
output_dt: 1.0e-3
initial: {engine_speed_rpm: 3800}
inputs:
  p_cp: [[0, 3.2e6], [0.05, 3.2e6], [0.15, 1.0e6], [0.4, 1.0e6], [0.43, 0.7e6], [0.65, 0.7e6], [0.68, 0.4e6],
         [0.9, 0.4e6], [0.93, 0.1e6]]   # Pa
