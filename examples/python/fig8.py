"""The paper's Fig. 8 (the default 1st -> 2nd upshift with every actuator) drawn from
Python with matplotlib: nine panels as `amtsim simulate` draws them with gnuplot.

    PYTHONPATH=build/python python3 examples/python/fig8.py [out/fig8_python.png]
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display: write the PNG
import matplotlib.pyplot as plt  # noqa: E402

import amtsim  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "out/fig8_python.png"
r = amtsim.simulate()  # the embedded default scenario, upshift_1_2
t, tr = r.trace["time"], r.trace
r2 = r.params["gearbox"]["r2"]
rpm = 60 / (2 * 3.141592653589793)

fig, ax = plt.subplots(3, 3, figsize=(15, 10.5), sharex=True)
panels = [
    ((0, 0), "(a) engine torque [N·m]", [("T_e", 1, "T_e")]),
    ((1, 0), "(b) clutch pressure [MPa]", [("p_cp", 1e-6, "p_cp")]),
    ((2, 0), "(c) currents [A]", [("i_1", 1, "i_1"), ("i_2", 1, "i_2")]),
    ((0, 1), "(d) chamber pressures [MPa]", [("p_1", 1e-6, "p_1"), ("p_2", 1e-6, "p_2")]),
    ((1, 1), "(e) piston [mm]", [("x_p", 1e3, "x_p")]),
    ((2, 1), "(f) tappets [mm]", [("x_1", 1e3, "x_1"), ("x_2", 1e3, "x_2")]),
    ((0, 2), "(g) clutch position [mm]", [("x_c2", 1e3, "x_c2")]),
    ((1, 2), "(h) speeds [rpm]", [("omega_e", rpm, "ω_e"), ("omega_g1", rpm, "ω_g1"),
                                  ("omega_g2", r2 * rpm, "r2·ω_g2"), ("omega_w", r2 * rpm, "r2·ω_w")]),
]
for (i, j), title, curves in panels:
    for name, scale, label in curves:
        ax[i, j].plot(t, tr[name] * scale, label=label)
    ax[i, j].set_title(title, fontsize=10)
    if len(curves) > 1:
        ax[i, j].legend(fontsize=8)
# (i) the discrete states as steps of their names in order of first appearance.
for name in ("gear_state", "clutch_state"):
    levels = list(dict.fromkeys(tr[name]))
    ax[2, 2].step(t, [levels.index(s) for s in tr[name]], where="post", label=name)
ax[2, 2].set_title("(i) gear and clutch states", fontsize=10)
ax[2, 2].legend(fontsize=8)
for j in range(3):
    ax[2, j].set_xlabel("time [s]")
fig.suptitle("{}: shift time {:.3f} s".format(r.summary["scenario"], r.summary["shift_metrics"]["shift_time"] or float("nan")))
fig.tight_layout()
os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
fig.savefig(out, dpi=100)
print("wrote", out)
