"""amtsim.simulate gives what `amtsim simulate` writes: trace.csv to the last digit it
carries, events.csv, summary.json; params() what `amtsim params --format json` prints."""

import csv
import json

import numpy as np

import amtsim
from conftest import read_json, run_cli


def cli_run(tmp_path, *args):
    out = tmp_path / "cli"
    run_cli("simulate", *args, "--out", str(out), "--quiet", "--no-plot")
    with open(out / "trace.csv") as f:
        rows = list(csv.reader(f))
    with open(out / "events.csv") as f:
        events = list(csv.DictReader(f))
    return rows, events, read_json(out / "summary.json")


def assert_trace_as_csv(r, rows):
    header, body = rows[0], rows[1:]
    assert list(r.trace) == header  # the same signals, in the CSV's order
    assert len(r.trace["time"]) == len(body)
    for j, name in enumerate(header):
        col = r.trace[name]
        cells = [row[j] for row in body]
        if col.dtype.kind == "U":  # a discrete signal: its state names
            assert list(col) == cells, name
        else:  # the CSV's fixed format: 10 significant digits
            assert ["{:.10g}".format(v) for v in col] == cells, name


def test_trace_events_summary_equal_the_cli(tmp_path, short_scenario):
    rows, events, summary = cli_run(tmp_path, "--scenario", short_scenario, "--set", "drivetrain.kcg=2500")
    r = amtsim.simulate(scenario=short_scenario, set={"drivetrain.kcg": 2500})
    assert_trace_as_csv(r, rows)
    assert [{"time": "{:.9g}".format(e["time"]), "subsystem": e["subsystem"], "from": e["from"], "to": e["to"]}
            for e in r.events] == events
    assert any(e["subsystem"] == "gearbox" for e in r.events) and any(e["subsystem"] == "clutch" for e in r.events)
    assert r.summary == summary  # every number as summary.json writes it (shortest round trip)
    assert r.params == summary["parameters"]
    assert r.params["drivetrain"]["kcg"] == 2500
    assert r.units["omega_e"] == "rad/s" and r.units["time"] == "s"


def test_integrator_and_accuracy_as_the_cli_options(tmp_path, short_scenario):
    rows, _, summary = cli_run(tmp_path, "--scenario", short_scenario, "--integrator", "cvode", "--accuracy",
                               "1e-5")
    r = amtsim.simulate(scenario=short_scenario, integrator="cvode", accuracy=1e-5)
    assert_trace_as_csv(r, rows)
    assert r.summary["solver"] == summary["solver"] and summary["solver"]["integrator"] == "cvode"


def test_params_equal_the_cli_json(tmp_path):
    cli = json.loads(run_cli("params", "--format", "json", "--set", "clutch.mu_c=0.31").stdout)
    assert amtsim.params(set={"clutch.mu_c": 0.31}) == cli
    assert amtsim.params(set=["clutch.mu_c=0.31"]) == cli
    assert amtsim.params() != cli


def test_result_is_numpy_and_dataframe_optional(short_scenario):
    r = amtsim.simulate(scenario=short_scenario)
    assert isinstance(r.trace["omega_e"], np.ndarray) and r.trace["omega_e"].dtype == np.float64
    assert r.trace["gear_state"][0] == "Engaged1" and r.trace["gear_state"][-1] == "Engaged2"
    try:
        import pandas  # noqa: F401
    except ImportError:  # not required: the conversion says what it needs
        try:
            r.to_dataframe()
        except ImportError as e:
            assert "pandas" in str(e)
        else:
            raise AssertionError("to_dataframe() without pandas did not raise ImportError")
    else:
        df = r.to_dataframe()
        assert list(df["omega_e"]) == list(r.trace["omega_e"])
