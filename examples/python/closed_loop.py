"""A closed-loop controller written in Python: on the drivetrain-level upshift, the
engine-torque request is taken over while the clutch is open (0.09 to 0.5 s, the
scenario's T_cM table) by a PI loop that brings the engine to second gear's synchronous
speed r2·ω_w, so the clutch closes without slip; before and after, the driver's demand
passes through. The plant samples it every 2 ms and holds its output (zero-order hold),
exactly as it does the built-in and plugin controllers; the integrator is the
controller's state, kept in the plant's state.

    PYTHONPATH=build/python python3 examples/python/closed_loop.py
"""

import math
import os

import amtsim

here = os.path.dirname(os.path.abspath(__file__))
scenario = os.path.join(here, "..", "scenarios", "upshift_1_2_drivetrain.yaml")
T = 2e-3  # sample period [s]
r2 = amtsim.params()["gearbox"]["r2"]
kp, ki = 10.0, 100.0  # [N·m·s/rad], [N·m/rad]


def step(t, y, x):
    if not 0.09 <= t < 0.5:  # the clutch carries the engine: the driver's demand
        return {"T_e": y["table:T_e"]}, [0.0]
    e = r2 * y["omega_w"] - y["omega_e"]
    integral = x[0] + T * e
    return {"T_e": min(max(kp * e + ki * integral, -80.0), 250.0)}, [integral]


ctl = amtsim.Controller(step, inputs=["omega_e", "omega_w", "table:T_e"], outputs=["T_e"], period=T,
                        initial={"T_e": 200.0}, states=[0.0])
closed = amtsim.simulate(scenario=scenario, controller=ctl)
open_loop = amtsim.simulate(scenario=scenario)
for name, r in (("open loop (T_e table)", open_loop), ("PI speed match", closed)):
    tr = r.trace
    i = int(0.45 / 1e-3)  # just before the clutch has its full capacity back
    slip = (tr["omega_e"][i] - r2 * tr["omega_w"][i]) * 60 / (2 * math.pi)
    m = r.summary["shift_metrics"]
    print("{:>22}: slip at 0.45 s {:5.0f} rpm, lurch {:.4g} rad/s^2, clutch energy {:.4g} J".format(
        name, slip, m["lurch"], m["clutch_energy"]))
