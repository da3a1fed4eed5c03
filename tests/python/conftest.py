"""Shared fixtures of the Python module's tests (run by CTest: python_*): the amtsim
program to compare with, the source tree, and short scenarios written per test."""

import json
import os
import subprocess
import textwrap

import pytest

import amtsim  # noqa: F401  (the module under test: PYTHONPATH=build/python)

SOURCE = os.environ.get("AMT_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
AMTSIM = os.environ.get("AMTSIM", os.path.join(SOURCE, "build", "amtsim"))

# The paper's upshift at drivetrain level, cut to 0.25 s: the clutch opens, first gear
# comes out and second goes in (events of both subsystems) in a run of a fraction of a second.
SHORT = textwrap.dedent("""\
    name: short_upshift
    description: "drivetrain-level 1st -> 2nd, 0.25 s"
    duration: 0.25
    output_dt: 1.0e-3
    initial: {engine_speed_rpm: 4020, gear: 1, clutch: locked, steady: true}
    inputs:
      T_e: [[0, 200], [0.01, 200], [0.05, 90]]
      T_w: 20
      T_cM: [[0, 576], [0.02, 576], [0.09, 0], [0.2, 0], [0.25, 300]]
    gear_schedule: [[0.10, 0], [0.20, 2]]
    """)


@pytest.fixture
def short_scenario(tmp_path):
    p = tmp_path / "short_upshift.yaml"
    p.write_text(SHORT)
    return str(p)


def run_cli(*args, check=True):
    """The amtsim program with `args`; returns the CompletedProcess (text)."""
    r = subprocess.run([AMTSIM, *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError("amtsim {} failed ({}): {}".format(" ".join(args), r.returncode, r.stderr))
    return r


def cli_error(*args):
    """The one-line message the program prints for bad input (exit 2), without its prefix."""
    r = run_cli(*args, check=False)
    assert r.returncode == 2, r.stderr
    first = r.stderr.strip().splitlines()[0]
    assert first.startswith("amtsim: error: "), first
    return first[len("amtsim: error: "):]


def read_json(path):
    with open(path) as f:
        return json.load(f)
