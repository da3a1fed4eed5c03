# The second record of the valve bench (valve_reversals.yaml), held out in the
# diagnosis harness: a slower ramp up to 1.3 A and reversals at other levels
# (1.3 -> 1.2 -> 1.3 A, 0.8 -> 0.95 A), so a fitted play or delay is judged on
# currents and slopes it was not fitted on.
model: valve_bench
name: valve_reversals_b
description: "valve 1 + line 1 + blocked chamber: a slow ramp, reversals at 1.2-1.3 A and 0.8-0.95 A"
duration: 1.2
output_dt: 1.0e-3
inputs:
  i_1: [[0, 0], [0.05, 0], [0.35, 1.3], [0.45, 1.3], [0.455, 1.2], [0.55, 1.2], [0.555, 1.3], [0.65, 1.3],
        [0.85, 0.8], [0.9, 0.8], [0.905, 0.95], [1.0, 0.95], [1.1, 0]]   # A
