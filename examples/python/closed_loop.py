"""A closed-loop controller written in Python: the engine-torque request of the
drivetrain-level upshift replaced by a PI speed controller that holds the engine at
4000 rpm while the clutch is open, then hands back to the driver's demand once the
clutch has locked again. The plant samples it every 2 ms and holds its output (zero-order
hold), exactly as it does the built-in and plugin controllers; its integrator is the
controller's state, kept in the plant's state.

    PYTHONPATH=build/python python3 examples/python/closed_loop.py
"""

import math
import os

import amtsim

here = os.path.dirname(os.path.abspath(__file__))
scenario = os.path.join(here, "..", "scenarios", "upshift_1_2_drivetrain.yaml")
T = 2e-3  # sample period [s]
ref = 4000 * 2 * math.pi / 60  # [rad/s]
kp, ki = 2.0, 40.0  # [N·m·s/rad], [N·m/rad]


def step(t, y, x):
    if y["table:T_cM"] > 100.0:  # the clutch carries the engine: the driver's demand
        return {"T_e": y["table:T_e"]}, [0.0]
    e = ref - y["omega_e"]
    integral = x[0] + T * e
    torque = min(max(kp * e + ki * integral, -50.0), 250.0)
    return {"T_e": torque}, [integral]


ctl = amtsim.Controller(step, inputs=["omega_e", "table:T_e", "table:T_cM"], outputs=["T_e"], period=T,
                        initial={"T_e": 200.0}, states=[0.0])
closed = amtsim.simulate(scenario=scenario, controller=ctl)
open_loop = amtsim.simulate(scenario=scenario)
rpm = 60 / (2 * math.pi)
peak = lambda r: max(r.trace["omega_e"]) * rpm  # noqa: E731
print("engine speed peak: open loop {:.0f} rpm, PI in the loop {:.0f} rpm (reference {:.0f})".format(
    peak(open_loop), peak(closed), ref * rpm))
print("events:", ", ".join("{:.4f} s {} {}->{}".format(e["time"], e["subsystem"], e["from"], e["to"])
                           for e in closed.events))
