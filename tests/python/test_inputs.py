"""inputs= replaces the scenario's tables with arrays, numbers or callables of time."""

import numpy as np

import amtsim

T_E = ([0, 0.01, 0.05], [200, 200, 90])  # the short scenario's own T_e table


def same(a, b):
    for k in a.trace:
        assert np.array_equal(a.trace[k], b.trace[k]), k
    assert a.events == b.events


def test_arrays_equal_to_the_table_give_the_same_run(short_scenario):
    base = amtsim.simulate(scenario=short_scenario)
    r = amtsim.simulate(scenario=short_scenario, inputs={"T_e": (np.array(T_E[0]), np.array(T_E[1]))})
    same(base, r)
    assert r.summary["python"]["inputs"] == {"T_e": "arrays"}


def test_arrays_change_the_run(short_scenario):
    base = amtsim.simulate(scenario=short_scenario)
    r = amtsim.simulate(scenario=short_scenario, inputs={"T_e": ([0, 0.01, 0.05], [200, 200, 150])})
    assert r.trace["omega_e"][-1] > base.trace["omega_e"][-1]  # more torque through neutral: a faster engine


def test_a_callable_is_its_table_at_the_output_interval(short_scenario):
    tt = np.arange(0, 0.2505, 0.001)
    vv = 200.0 + 30.0 * np.sin(60.0 * tt)
    r_call = amtsim.simulate(scenario=short_scenario, inputs={"T_e": lambda t: float(np.interp(t, tt, vv))})
    r_arr = amtsim.simulate(scenario=short_scenario, inputs={"T_e": (tt, vv)})
    same(r_call, r_arr)
    assert r_call.summary["python"]["inputs"]["T_e"].startswith("a callable of time")


def test_a_number_is_a_constant(short_scenario):
    a = amtsim.simulate(scenario=short_scenario, inputs={"T_w": 40})
    b = amtsim.simulate(scenario=short_scenario, inputs={"T_w": ([0.0], [40.0])})
    same(a, b)
