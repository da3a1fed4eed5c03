"""Bad input raises amtsim.InputError (a ValueError) with the one line the CLI prints;
the callback's own exception comes through as itself."""

import pytest

import amtsim
from conftest import cli_error


def raised(fn, *args, **kw):
    with pytest.raises(amtsim.InputError) as e:
        fn(*args, **kw)
    assert isinstance(e.value, ValueError)
    return e.value


def test_unknown_key_as_the_cli(short_scenario):
    cli = cli_error("simulate", "--scenario", short_scenario, "--set", "drivetrain.no_such_key=1", "--check")
    e = raised(amtsim.simulate, scenario=short_scenario, set={"drivetrain.no_such_key": 1})
    assert str(e) == cli and e.lines[0] == cli and "no_such_key" in e.key


def test_value_outside_its_rule_as_the_cli(short_scenario):
    cli = cli_error("simulate", "--scenario", short_scenario, "--set", "drivetrain.kcg=-5", "--check")
    assert str(raised(amtsim.simulate, scenario=short_scenario, set={"drivetrain.kcg": -5.0})) == cli
    assert str(raised(amtsim.params, set={"drivetrain.kcg": -5.0})) == cli_error("params", "--set",
                                                                                 "drivetrain.kcg=-5")


def test_bad_scenario_file_as_the_cli(tmp_path, short_scenario):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(short_scenario).read().replace("duration: 0.25", "duration: -1"))
    cli = cli_error("simulate", "--scenario", str(bad), "--check")
    e = raised(amtsim.simulate, scenario=bad)  # a pathlib.Path is a path too
    assert str(e) == cli and cli.startswith(str(bad) + ":")
    missing = str(tmp_path / "missing.yaml")
    assert str(raised(amtsim.simulate, scenario=missing)) == cli_error("simulate", "--scenario", missing, "--check")


def test_bad_inputs_and_controller_name_the_argument(short_scenario):
    e = raised(amtsim.simulate, scenario=short_scenario, inputs={"T_x": 1.0})
    assert str(e).startswith("inputs: T_x: not an input")
    e = raised(amtsim.simulate, scenario=short_scenario, inputs={"T_e": ([0.0, 0.1, 0.05], [1, 2, 3])})
    assert str(e).startswith("inputs: T_e: ")
    ctl = amtsim.Controller(lambda t, y: {}, inputs=[], outputs=["T_x"])
    assert "not a command" in str(raised(amtsim.simulate, scenario=short_scenario, controller=ctl))
    ctl = amtsim.Controller(lambda t, y: {}, inputs=["no_such_signal"], outputs=["T_e"])
    assert "no_such_signal" in str(raised(amtsim.simulate, scenario=short_scenario, controller=ctl))


def test_callback_exception_propagates(short_scenario):
    calls = []

    def step(t, y):
        calls.append(t)
        if t > 0.02:
            raise ZeroDivisionError("from the callback")
        return {"T_e": 200.0}

    with pytest.raises(ZeroDivisionError, match="from the callback"):
        amtsim.simulate(scenario=short_scenario, controller=amtsim.Controller(step, [], ["T_e"], period=0.005))
    assert calls


def test_solver_failure_is_a_simulation_error(short_scenario):
    # A command the plant cannot integrate: the run stops as the command's exit status 3 does.
    nan_late = amtsim.Controller(lambda t, y: {"T_e": float("nan") if t > 0.05 else 200.0}, [], ["T_e"],
                                 period=0.005)
    with pytest.raises(amtsim.SimulationError, match="non-finite output T_e") as e:
        amtsim.simulate(scenario=short_scenario, controller=nan_late)
    assert isinstance(e.value, RuntimeError) and str(e.value).startswith("simulation failed at t = ")
