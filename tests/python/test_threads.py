"""The GIL is released during a run: two runs in threads give the results of two
sequential runs, and they run at the same time."""

import threading

import numpy as np

import amtsim

SETS = [{"drivetrain.kcg": 2000.0}, {"drivetrain.kcg": 3000.0}]


def same(a, b):
    assert list(a.trace) == list(b.trace)
    for k in a.trace:
        assert np.array_equal(a.trace[k], b.trace[k]), k
    assert a.events == b.events and a.summary == b.summary


def test_threads_give_the_sequential_results(short_scenario):
    sequential = [amtsim.simulate(scenario=short_scenario, set=s) for s in SETS]
    threaded = [None, None]

    def run(i):
        threaded[i] = amtsim.simulate(scenario=short_scenario, set=SETS[i])

    ts = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for a, b in zip(sequential, threaded):
        same(a, b)
    assert not np.array_equal(sequential[0].trace["omega_e"], sequential[1].trace["omega_e"])


def test_runs_overlap_in_time(short_scenario):
    # Each run's controller waits at its first sample until the other run has reached its
    # own: possible only if both runs are inside simulate() at once (a run that held the
    # GIL throughout would keep the other thread from starting, and the barrier times out).
    barrier = threading.Barrier(2, timeout=60)
    met = []

    def step(t, y):
        if t == 0.0:
            met.append(barrier.wait())
        return {"T_e": y["table:T_e"]}

    ctl = amtsim.Controller(step, inputs=["table:T_e"], outputs=["T_e"], period=0.01)
    results = [None, None]

    def run(i):
        results[i] = amtsim.simulate(scenario=short_scenario, controller=ctl)

    ts = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert sorted(met) == [0, 1] and not barrier.broken
    same(results[0], results[1])


def test_main_thread_runs_during_a_run(short_scenario):
    done = threading.Event()
    ticks = 0
    t = threading.Thread(target=lambda: (amtsim.simulate(scenario=short_scenario), done.set()))
    t.start()
    while not done.is_set():
        ticks += 1
        done.wait(0.001)
    t.join()
    assert ticks > 10  # Python ran here while the run was inside C++
