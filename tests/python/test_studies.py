"""params, synth, sweep and identify return the content of the commands' JSON; their bad
input raises the command's line."""

import csv
import json

import numpy as np
import pytest

import amtsim
from conftest import cli_error, read_json, run_cli


def test_synth_equals_the_cli(tmp_path, short_scenario):
    out = tmp_path / "rec.csv"
    truth = tmp_path / "truth.json"
    run_cli("synth", "--scenario", short_scenario, "--effect", "clutch_mu_slip", "--noise", "3", "--out", str(out),
            "--truth-out", str(truth), "--quiet")
    r = amtsim.synth(scenario=short_scenario, effects=["clutch_mu_slip"], noise=3)
    assert r["truth"] == read_json(truth)
    with open(out) as f:
        rows = [row for row in csv.reader(f) if row and not row[0].startswith("#")]
    header, body = rows[0], rows[1:]
    assert header[0] == "time" and header[1:] == list(r["channels"])
    assert ["{:.10g}".format(v) for v in r["time"]] == [row[0] for row in body]
    for j, name in enumerate(header[1:], start=1):  # the CSV's 10 significant digits
        col = r["channels"][name]
        text = list(col) if col.dtype.kind == "U" else ["{:.10g}".format(v) for v in col]
        assert text == [row[j] for row in body], name
    assert set(r["units"]) == set(r["channels"])


def test_sweep_summary_equals_the_cli(tmp_path, short_scenario):
    grid = tmp_path / "grid.yaml"
    grid.write_text("grid:\n  drivetrain.kcg: [2000, 3000]\n")
    run_cli("sweep", "--scenario", short_scenario, "--grid", str(grid), "--out", str(tmp_path / "cli"),
            "--threads", "2", "--no-plots", "--quiet")
    r = amtsim.sweep(grid, tmp_path / "py", scenario=short_scenario, threads=2)
    cli = read_json(tmp_path / "cli" / "summary.json")
    assert r["cases"] == cli["cases"] == 2
    assert r == cli
    with open(tmp_path / "cli" / "cases.csv") as a, open(tmp_path / "py" / "cases.csv") as b:
        assert a.read() == b.read()


def test_identify_equals_the_cli(tmp_path, short_scenario):
    rec = tmp_path / "rec.csv"
    run_cli("synth", "--scenario", short_scenario, "--set", "drivetrain.kcg=2600", "--noise", "1", "--out", str(rec),
            "--quiet")
    args = dict(scenario=short_scenario, max_evals=3, tolerance=0.0, threads=2)
    run_cli("identify", "--data", str(rec), "--fit", "drivetrain.kcg", "--scenario", short_scenario, "--max-evals",
            "3", "--tolerance", "0", "--threads", "2", "--no-plot", "--quiet", "--out", str(tmp_path / "cli"))
    r = amtsim.identify([rec], ["drivetrain.kcg"], **args)
    assert r == read_json(tmp_path / "cli" / "identify.json")
    assert r["channels"] and r["channels"][0]["file"] == str(rec)


def test_identify_checks_keys_as_the_cli(tmp_path):
    cli = cli_error("identify", "--data", str(tmp_path / "none.csv"), "--fit", "drivetrain.nokey", "--out",
                    str(tmp_path / "o"))
    with pytest.raises(amtsim.InputError) as e:
        amtsim.identify([str(tmp_path / "none.csv")], fit=["drivetrain.nokey"])
    assert str(e.value) == cli


def test_diagnose_bad_file_as_the_cli(tmp_path):
    missing = str(tmp_path / "none.csv")
    cli = cli_error("diagnose", "--train", missing, "--out", str(tmp_path / "o"), "--no-plot")
    with pytest.raises(amtsim.InputError) as e:
        amtsim.diagnose([missing])
    assert str(e.value) == cli
    with pytest.raises(TypeError):
        amtsim.diagnose([missing], no_such_option=1)


def test_synth_bad_effect_as_the_cli(tmp_path, short_scenario):
    cli = cli_error("synth", "--scenario", short_scenario, "--effect", "no_such_effect", "--out",
                    str(tmp_path / "x.csv"))
    with pytest.raises(amtsim.InputError) as e:
        amtsim.synth(scenario=short_scenario, effects=["no_such_effect"])
    assert str(e.value) == cli
    assert json.dumps(amtsim.params())  # plain Python objects all through
