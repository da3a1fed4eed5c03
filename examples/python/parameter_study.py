"""A parameter study in a plain Python loop: the shift's figures of merit against the
first gear's shaft stiffness, on the drivetrain-level upshift, the cases run in threads
(the module releases the GIL while a run is in C++).

    PYTHONPATH=build/python python3 examples/python/parameter_study.py
"""

import os
from concurrent.futures import ThreadPoolExecutor

import amtsim

here = os.path.dirname(os.path.abspath(__file__))
scenario = os.path.join(here, "..", "scenarios", "upshift_1_2_drivetrain.yaml")
values = [1500.0, 2000.0, 2500.0, 3000.0, 3500.0]


def case(kcg):
    r = amtsim.simulate(scenario=scenario, set={"drivetrain.kcg": kcg})
    m = r.summary["shift_metrics"]
    return kcg, m, abs(r.trace["omega_e"][-1] - r.trace["omega_w"][-1] * r.params["gearbox"]["r2"])


with ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
    rows = list(pool.map(case, values))
keys = ["shift_time", "torque_interruption", "lurch", "peak_jerk"]  # summary.json's shift_metrics, SI
cell = lambda v: "{:>20}".format("-" if v is None else "{:.6g}".format(v))  # noqa: E731
print("{:>8} ".format("kcg") + " ".join("{:>20}".format(k) for k in keys) + "  {:>16}".format("|we-r2*ww| end"))
for kcg, m, slip in rows:
    print("{:>8g} ".format(kcg) + " ".join(cell(m[k]) for k in keys) + "  {:>16.4g}".format(slip))
