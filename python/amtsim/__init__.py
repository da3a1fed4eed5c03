"""amtsim: the car driveline / AMT gear-shift simulator from Python (docs/python.md).

    import amtsim
    r = amtsim.simulate(set={"drivetrain.kcg": 2000.0})
    r.trace["omega_e"], r.units["omega_e"], r.events, r.summary["shift_metrics"]

simulate() runs what `amtsim simulate` runs (the same library calls, the same numbers);
params(), synth(), identify(), diagnose() and sweep() return what the commands write as
JSON, as Python objects. Bad input raises InputError (a ValueError) whose str() is the
command's one-line message; a solver failure raises SimulationError. The GIL is released
while the C++ code runs, so threads run cases in parallel.
"""

from ._amtsim import InputError, SimulationError, diagnose, identify, params, sweep, synth
from . import _amtsim

__all__ = ["simulate", "Result", "Controller", "params", "synth", "identify", "diagnose", "sweep",
           "InputError", "SimulationError"]


class Controller:
    """A Python callback in the plant's loop, sampled like the C++ controllers
    (control/ControlLoop.h): every `period` seconds from t = 0, its commands held in
    between (zero-order hold).

    step(t, y) -> u, or with `states` step(t, y, x) -> (u, x):
      y: dict {channel: value} of `inputs` (MODEL.md §9 signal names, "time", or
         "table:<input>" for the scenario's table of an input), SI units;
      u: dict {command: value} (a command left out keeps its value) or a sequence in
         `outputs` order; commands are T_e [N*m], p_cp [Pa], i_1, i_2 [A], rank [-];
      x: the controller's state as a list (kept in the plant's state, so a run is
         deterministic even when the callback is not a pure function).
    initial: the commands before the first sample (dict or sequence; default 0).
    """

    def __init__(self, step, inputs, outputs, period=1e-3, initial=None, states=None):
        self.step = step
        self.inputs = list(inputs)
        self.outputs = list(outputs)
        self.period = float(period)
        self.initial = initial
        self.states = None if states is None else [float(v) for v in states]


class Result:
    """One run: trace (dict of numpy arrays, "time" and every signal; gear_state and
    clutch_state as their state names), units (dict signal -> unit), events (list of
    dicts time, subsystem, from, to), summary (summary.json's content), params (the
    effective parameters) and timing (timing.json's content)."""

    def __init__(self, d):
        self.trace = d["trace"]
        self.units = d["units"]
        self.events = d["events"]
        self.summary = d["summary"]
        self.params = d["params"]
        self.timing = d["timing"]

    def to_dataframe(self):
        """The trace as a pandas DataFrame indexed by time (needs pandas)."""
        try:
            import pandas
        except ImportError as e:  # pandas is optional
            raise ImportError("Result.to_dataframe() needs pandas (apt-get install python3-pandas)") from e
        df = pandas.DataFrame({k: v for k, v in self.trace.items() if k != "time"}, index=self.trace["time"])
        df.index.name = "time"
        df.attrs["units"] = dict(self.units)
        return df

    def __repr__(self):
        return "<amtsim.Result {}: {} samples, {} events>".format(
            self.summary.get("scenario"), len(self.trace["time"]), len(self.events))


def simulate(scenario=None, params=None, set=None, inputs=None, controller=None, integrator=None, accuracy=None):
    """Run a scenario as `amtsim simulate` does and return a Result.

    scenario: a scenario file (default: the embedded upshift_1_2); params: a parameter file;
    set: {key: value} (or ["key=value", ...]) applied after the file and the scenario's
    parameters, as --set; inputs: {name: (t, values) | number | callable of t} replacing the
    scenario's tables (a callable is tabulated at the output interval); controller: an
    amtsim.Controller replacing the scenario's controller; integrator: cpodes, cvode or
    rkmerson; accuracy: the integrator's relative accuracy.
    """
    return Result(_amtsim._simulate(scenario, params, set, inputs, controller, integrator, accuracy))
