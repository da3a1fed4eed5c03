"""examples/python/ run and produce what they say: the Fig. 8 PNG, and the closed-loop
speed match that closes the clutch with less slip than the open-loop tables."""

import os
import re
import subprocess
import sys

from conftest import SOURCE

EXAMPLES = os.path.join(SOURCE, "examples", "python")


def run(script, *args):
    r = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args], capture_output=True, text=True,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_fig8_writes_a_png(tmp_path):
    png = tmp_path / "fig8.png"
    assert "wrote" in run("fig8.py", str(png))
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_closed_loop_matches_the_speed():
    out = run("closed_loop.py")
    slips = [abs(float(s)) for s in re.findall(r"slip at 0.45 s +(-?\d+) rpm", out)]
    assert len(slips) == 2 and slips[1] < 0.1 * slips[0], out
