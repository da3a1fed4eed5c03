"""A Python callback in the loop is sampled like the C++ controllers: its commands change
only at the sample instants k*T and are held in between; runs are deterministic; a
controller with states keeps them in the plant's state."""

import numpy as np

import amtsim

T = 0.004  # sample period [s]: four output intervals, so most rows lie between samples


def torque(t):
    return 200.0 - 400.0 * t  # a command that differs at every sample


def test_commands_change_only_at_samples(short_scenario):
    calls, sent = [], []

    def step(t, y):
        calls.append(t)
        sent.append(torque(t))
        return {"T_e": sent[-1]}

    r = amtsim.simulate(scenario=short_scenario,
                        controller=amtsim.Controller(step, inputs=["omega_e"], outputs=["T_e"], period=T))
    t = r.trace["time"]
    k = np.round(np.array(calls) / T)
    assert np.allclose(np.array(calls), k * T, rtol=0, atol=1e-12)  # sampled at k*T only ...
    assert np.array_equal(k, np.arange(len(calls)))  # ... each once, from t = 0
    held = r.trace["cmd_T_e"]
    # Zero-order hold: between samples the held command is the last sample's.
    last = np.floor(t / T + 1e-9).astype(int)
    inside = np.abs(t / T - np.round(t / T)) > 1e-6
    assert inside.sum() > 100
    assert np.array_equal(held[inside], np.array(sent)[last[inside]])
    assert len(np.unique(held)) > 10


def test_deterministic_and_stateful(short_scenario):
    # A PI loop on the engine speed; its integrator is the controller's state x, kept in the
    # plant's state, or (the same law) a closure's variable.
    ref, kp, ki = 420.0, 10.0, 100.0

    def law(e, integral):
        return {"T_e": 90.0 + kp * e + ki * integral}

    def step(t, y, x):
        e = ref - y["omega_e"]
        x = [x[0] + T * e]
        return law(e, x[0]), x

    acc = [0.0]

    def closure(t, y):
        e = ref - y["omega_e"]
        acc[0] += T * e
        return law(e, acc[0])

    ctl = amtsim.Controller(step, inputs=["omega_e"], outputs=["T_e"], period=T, initial={"T_e": 90.0},
                            states=[0.0])
    a = amtsim.simulate(scenario=short_scenario, controller=ctl)
    b = amtsim.simulate(scenario=short_scenario, controller=ctl)
    c = amtsim.simulate(scenario=short_scenario,
                        controller=amtsim.Controller(closure, ["omega_e"], ["T_e"], period=T, initial=[90.0]))
    for k in a.trace:
        assert np.array_equal(a.trace[k], b.trace[k]), k
        assert np.array_equal(a.trace[k], c.trace[k]), k
    assert a.events == b.events == c.events
    assert a.summary["python"]["controller"] == {"type": "python", "period_s": T}
    # The loop closes: with the clutch open (0.12 to 0.2 s) the engine holds the reference,
    # where the open-loop 90 N·m lets it flare.
    open_loop = amtsim.simulate(scenario=short_scenario)
    free = (a.trace["time"] > 0.12) & (a.trace["time"] < 0.2)
    err = lambda r: np.max(np.abs(r.trace["omega_e"][free] - ref))  # noqa: E731
    assert err(a) < 0.2 * err(open_loop)
