"""The independent generator against `amtsim simulate`, and each of its effects.

Run by ctest as independent_generator (tests/CMakeLists.txt), with AMTSIM (the program)
and AMT_SOURCE_DIR in the environment.
"""

import csv
import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import amt_reference as ref  # noqa: E402

SRC = os.environ.get("AMT_SOURCE_DIR", os.path.join(HERE, "..", ".."))
SCEN = os.path.join(SRC, "examples", "scenarios")
UP12 = os.path.join(SCEN, "upshift_1_2.yaml")

# Tolerances of the comparison with the project. A unit within its documented +-5 %
# moves these events by (standard deviation over 20 draws of every parameter, this
# generator; README.md beside this file): gear-out 2.8 ms, synchro start 4.2 ms, gear-in
# 8.6 ms, clutch lock 48 ms. Two right implementations of one specification must agree
# well inside that band: the tolerances are about half a standard deviation (a fifth for
# the lock, which ends a slow slip and moves most).
EVENT_TOL = {"gear_out": 1.5e-3, "synchro_start": 2e-3, "gear_in": 4e-3, "clutch_lock": 10e-3}
# Speeds: the RMS over the run of the difference, against the draws' RMS spread about
# nominal (omega_e 12, omega_g1 11, omega_w 4 rad/s): a tenth of it; omega_w, which the
# shift hardly moves, to its sensor sigma (0.1 rad/s).
SPEED_TOL = {"omega_e": 1.2, "omega_g1": 1.1, "omega_w": 0.1}
POS_TOL = {"x_p": 1e-4, "x_c2": 1e-4}  # m RMS: 1 % of the strokes, a fifth of the spread (0.5, 0.7 mm)


def events_of_csv(path):
    with open(path) as f:
        return [(float(r["time"]), r["subsystem"], r["from"], r["to"]) for r in csv.DictReader(f)]


def shift_events(events, out_gear, in_gear):
    """gear-out, synchro start, gear-in, the last clutch lock."""

    def first(sub, fr, to):
        ts = [t for t, s, a, b in events if s == sub and a == fr and b == to]
        return ts[0] if ts else None

    locks = [t for t, s, a, b in events if s == "clutch" and b == "locked"]
    return {"gear_out": first("gearbox", "Disengagement%d" % out_gear, "Neutral"),
            "synchro_start": first("gearbox", "Neutral", "Synchro%d" % in_gear),
            "gear_in": first("gearbox", "Synchro%d" % in_gear, "Engaged%d" % in_gear),
            "clutch_lock": locks[-1] if locks else None}


@pytest.fixture(scope="module")
def nominal():
    return ref.simulate(UP12)


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    exe = os.environ.get("AMTSIM")
    if not exe:
        pytest.skip("AMTSIM not set")
    out = tmp_path_factory.mktemp("amtsim_up12")
    subprocess.run([exe, "simulate", "--scenario", UP12, "--out", str(out)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    trace = np.genfromtxt(out / "trace.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    return trace, events_of_csv(out / "events.csv")


def test_nominal_upshift_events_agree_with_amtsim(nominal, project):
    _, ev = project
    mine, theirs = shift_events(nominal.events, 1, 2), shift_events(ev, 1, 2)
    for key, tol in EVENT_TOL.items():
        assert mine[key] is not None and theirs[key] is not None, key
        assert abs(mine[key] - theirs[key]) <= tol, "%s: generator %.4f s, amtsim %.4f s" % (key, mine[key], theirs[key])


def test_nominal_upshift_signals_agree_with_amtsim(nominal, project):
    trace, _ = project
    idx = np.searchsorted(trace["time"], nominal.grid - 1e-9)
    for name, tol in list(SPEED_TOL.items()) + list(POS_TOL.items()):
        d = nominal.signal(name) - trace[name][idx]
        rms = float(np.sqrt(np.mean(d**2)))
        assert rms <= tol, "%s: RMS difference %.3g above %.3g" % (name, rms, tol)


def test_record_format_and_noise(nominal, tmp_path):
    csv_path, meta = ref.write_record(nominal, str(tmp_path / "r.csv"), noise_seed=3)
    data = np.genfromtxt(csv_path, delimiter=",", names=True)
    assert list(data.dtype.names) == ["time", "omega_e", "omega_g1", "omega_w", "x_c2", "x_p", "i_1", "i_2",
                                      "p_cp", "T_e"]
    assert np.allclose(np.diff(data["time"]), 1e-3)
    for name, unit, sigma, quantum in ref.SENSORS:
        assert np.allclose(data[name] / quantum, np.round(data[name] / quantum), atol=1e-4), name
        e = data[name] - nominal.signal(name)
        total = np.sqrt(sigma**2 + quantum**2 / 12)
        assert 0.85 * total < np.std(e) < 1.15 * total, name
    assert "omega_e: {unit: rad/s, sigma: 0.3013" in open(meta).read()
    assert data["T_e"][0] == 200 and data["p_cp"][300] == pytest.approx(ref.Table([[0.28, 1.4e6], [0.34, 1.5e6]])(0.3))


def _run(effects, scenario=UP12):
    return ref.simulate(scenario, effects=effects)


def test_engine_delay_shifts_the_engine_speed_response(nominal):
    d = 0.02
    late = _run({"engine_delay": d})
    t = nominal.grid
    # Until the gear comes out (0.09 s) the driveline is linear and driven by T_e only:
    # its departure from the initial steady ramp is the nominal one, d later.
    def departure(run):
        w = run.signal("omega_e")
        slope = (w[5] - w[0]) / (t[5] - t[0])
        return w - (w[0] + slope * t)

    e_nom, e_late = departure(nominal), departure(late)
    sel = (t >= d) & (t <= 0.085)
    shifted = np.interp(t[sel] - d, t, e_nom)
    scale = np.abs(e_nom[t <= 0.085]).max()
    assert scale > 1.0  # the torque cut moves omega_e by more than a rad/s
    assert np.abs(e_late[sel] - shifted).max() < 0.02 * scale
    assert np.abs(e_late[sel] - e_nom[sel]).max() > 0.2 * scale  # undelayed it would not match


def test_valve_deadtime_delays_the_piston(nominal):
    d = 0.01
    late = _run({"valve_deadtime": d})

    def leaves(run):
        x = run.signal("x_p")
        return run.grid[np.argmax(x > x[0] + 1e-3)]

    assert leaves(late) - leaves(nominal) == pytest.approx(d, abs=1.5e-3)


@pytest.mark.parametrize("slope", [2e-3, -2e-3])
def test_clutch_mu_slip_scales_the_slipping_torque(nominal, slope):
    run = _run({"clutch_mu_slip_slope": slope})
    m = run.m
    # While slipping, Tc = Te - J omega_e' (rigid crankshaft); the clamp load is the same
    # (the clutch actuator does not see the driveline), so Tc/Tc_nominal = 1 + slope |slip|.
    t = run.grid
    sel = (t > 0.25) & (t < 0.30)

    def tc(r):
        we = r.signal("omega_e")
        return np.array([r.m.Te(tt) for tt in t]) - m.Jec * np.gradient(we, t)

    slip = np.abs(run.signal("omega_e") - run.states[:, ref.WC2])
    ratio = tc(run)[sel] / tc(nominal)[sel]
    assert np.abs(ratio - (1 + slope * slip[sel])).max() < 0.02
    k = int(np.searchsorted(t, 0.3))  # more friction pulls the slipping engine down faster
    assert (run.signal("omega_e")[k] - nominal.signal("omega_e")[k]) * np.sign(slope) < -1.0


def test_sync_mu_stretches_the_synchronisation(nominal):
    run = _run({"sync_mu_factor": 0.7})
    a, b = shift_events(run.events, 1, 2), shift_events(nominal.events, 1, 2)
    # The cone torque kgS |fg| falls to 0.7: the slip takes 1/0.7 as long to remove.
    ratio = (a["gear_in"] - a["synchro_start"]) / (b["gear_in"] - b["synchro_start"])
    assert ratio == pytest.approx(1 / 0.7, rel=0.1)


def test_seal_friction_slows_the_neutral_crossing(nominal):
    run = _run({"seal_friction_force": 40.0})
    a, b = shift_events(run.events, 1, 2), shift_events(nominal.events, 1, 2)
    cross, cross_nom = a["synchro_start"] - a["gear_out"], b["synchro_start"] - b["gear_out"]
    # 40 N against the ~1 kN of pressure force that drives the piston across neutral.
    assert 0.01 < cross / cross_nom - 1 < 0.15


def test_perturbed_draw_is_seeded_and_within_spread():
    a, b = ref.perturbed(7), ref.perturbed(7)
    assert a == b and a != ref.perturbed(8)
    for k, v in ref.NOMINAL.items():
        assert abs(a[k] - v) <= 0.05 * abs(v) + 1e-15, k
