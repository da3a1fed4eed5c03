#!/usr/bin/python3
"""Vehicle records made by the independent generator (amt_reference.py), in the
measured-data format of `amtsim diagnose` (CSV + .meta.yaml sidecar, io/MeasuredData.h).

    make_records.py --scenario S.yaml --out REC.csv [--noise SEED] [--perturb SEED]
                    [--perturb-spread 0.05] [--effect NAME=VALUE ...] [--dt 0.001]
                    [--events-out EV.csv] [--truth-out T.json]

Effects (NAME=VALUE): engine_delay [s], valve_deadtime [s], clutch_mu_slip_slope [s/rad],
seal_friction_force [N], sync_mu_factor [-]. Exit 2 on bad input, nothing written.
"""

import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import amt_reference as ref  # noqa: E402


def parse_effects(items):
    out = {}
    for it in items or []:
        name, sep, value = it.partition("=")
        if not sep or name not in ref.EFFECTS_OFF:
            raise ValueError("--effect %s: expected NAME=VALUE with NAME one of %s" % (it, ", ".join(ref.EFFECTS_OFF)))
        out[name] = float(value)
        if name in ("engine_delay", "valve_deadtime") and out[name] < 0:
            raise ValueError("--effect %s: a delay must be >= 0" % it)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--out", required=True, help="record CSV (its .meta.yaml is written beside it)")
    ap.add_argument("--noise", type=int, help="seed of the sensor noise (none without it)")
    ap.add_argument("--perturb", type=int, help="seed of a +-spread draw of every parameter")
    ap.add_argument("--perturb-spread", type=float, default=0.05)
    ap.add_argument("--effect", action="append", help="NAME=VALUE (repeatable)")
    ap.add_argument("--dt", type=float, default=1e-3, help="sample interval [s]")
    ap.add_argument("--events-out", help="events CSV: time,subsystem,from,to")
    ap.add_argument("--truth-out", help="JSON with the truth: parameters, effects, seeds")
    a = ap.parse_args(argv)
    try:
        effects = parse_effects(a.effect)
        if not (0 < a.dt <= 0.1):
            raise ValueError("--dt %g: must be in (0, 0.1] s" % a.dt)
        if not (0 <= a.perturb_spread < 0.5):
            raise ValueError("--perturb-spread %g: must be in [0, 0.5)" % a.perturb_spread)
        sc = ref.Scenario(a.scenario)
    except (ValueError, OSError, KeyError) as e:
        print("make_records.py: %s" % e, file=sys.stderr)
        return 2
    params = ref.perturbed(a.perturb, a.perturb_spread) if a.perturb is not None else dict(ref.NOMINAL)
    run = ref.Run(ref.Model(sc, params, effects), dt=a.dt).run()
    source = "independent generator, %s%s" % (sc.name, "".join(", %s=%g" % kv for kv in effects.items()))
    ref.write_record(run, a.out, a.noise, source)
    if a.events_out:
        with open(a.events_out + ".tmp", "w") as f:
            f.write("time,subsystem,from,to\n")
            for t, s, fr, to in run.events:
                f.write("%.10g,%s,%s,%s\n" % (t, s, fr, to))
        os.replace(a.events_out + ".tmp", a.events_out)
    if a.truth_out:
        truth = {"scenario": a.scenario, "effects": effects, "noise_seed": a.noise, "perturb_seed": a.perturb,
                 "perturb_spread": a.perturb_spread, "parameters": params,
                 "events": [list(e) for e in run.events]}
        with open(a.truth_out + ".tmp", "w") as f:
            json.dump(truth, f, indent=1)
        os.replace(a.truth_out + ".tmp", a.truth_out)
    print("%s: %d samples every %g s; wrote %s" % (sc.name, len(run.grid), a.dt, a.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
