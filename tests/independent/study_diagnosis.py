#!/usr/bin/python3
"""Diagnoses records of the independent generator with `amtsim diagnose` (a study).

The design is the vehicle design of tests/studies/study_diagnosis.cpp (upshifts12):
training upshift_1_2, upshift_1_2_low, upshift_1_2_high; held out upshift_2_3 and
downshift_2_1; vehicle channels, 1 ms, sensor noise. Each case makes the five records
with the generator (make_records.py) and runs one diagnosis (nice, one at a time).

    study_diagnosis.py --out DIR [--cases nominal,engine_delay_30ms,...] [--perturb SEED]
                       [--threads 2] [--list]

Writes DIR/<case>/ (records, report.json) and DIR/results.md (the table, a row per case
as it finishes) and DIR/results.json. Exit 0 when every case ran (a verdict is a
finding, not a failure); non-zero when a record or a diagnosis could not be made.
"""

import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.environ.get("AMT_SOURCE_DIR", os.path.join(HERE, "..", ".."))
SCEN = os.path.join(SRC, "examples", "scenarios")
TRAIN = ["upshift_1_2", "upshift_1_2_low", "upshift_1_2_high"]
HOLD = ["upshift_2_3", "downshift_2_1"]

# (case, generator effects, catalogue effect, catalogue key, truth); typical sizes of
# `amtsim effects`: engine_delay 15 ms, valve_deadtime 8 ms, clutch_mu_slip 2e-3 s/rad
# (range +-3e-3: twice typical is out of range, the other sign is run instead),
# seal_friction 20 N, sync_mu factor 0.7 (twice typical: 0.4).
CASES = [
    ("nominal", {}, "none", None, None),
    ("engine_delay_30ms", {"engine_delay": 0.03}, "engine_delay", "effects.engine_delay", 0.03),
    ("engine_delay_15ms", {"engine_delay": 0.015}, "engine_delay", "effects.engine_delay", 0.015),
    ("valve_deadtime_8ms", {"valve_deadtime": 0.008}, "valve_deadtime", "effects.valve_deadtime", 0.008),
    ("clutch_mu_slip_2e-3", {"clutch_mu_slip_slope": 2e-3}, "clutch_mu_slip", "effects.clutch_mu_slip_slope", 2e-3),
    ("seal_friction_20N", {"seal_friction_force": 20.0}, "seal_friction", "effects.seal_friction_force", 20.0),
    ("sync_mu_0.7", {"sync_mu_factor": 0.7}, "sync_mu", "effects.sync_mu_factor", 0.7),
    ("valve_deadtime_16ms", {"valve_deadtime": 0.016}, "valve_deadtime", "effects.valve_deadtime", 0.016),
    ("clutch_mu_slip_-2e-3", {"clutch_mu_slip_slope": -2e-3}, "clutch_mu_slip", "effects.clutch_mu_slip_slope",
     -2e-3),
    ("seal_friction_40N", {"seal_friction_force": 40.0}, "seal_friction", "effects.seal_friction_force", 40.0),
    ("sync_mu_0.4", {"sync_mu_factor": 0.4}, "sync_mu", "effects.sync_mu_factor", 0.4),
]


def make_records(case_dir, effects, perturb, noise_base):
    files = []
    for k, name in enumerate(TRAIN + HOLD):
        scen = os.path.join(SCEN, name + ".yaml")
        out = os.path.join(case_dir, name + ".csv")
        cmd = [sys.executable, os.path.join(HERE, "make_records.py"), "--scenario", scen, "--out", out,
               "--noise", str(noise_base + k), "--events-out", os.path.join(case_dir, name + "_events.csv")]
        if perturb is not None:
            cmd += ["--perturb", str(perturb)]
        for e, v in effects.items():
            cmd += ["--effect", "%s=%r" % (e, v)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        files.append("%s@%s" % (out, scen))
    return files[: len(TRAIN)], files[len(TRAIN):]


def row_of(case, truth_effect, key, truth, report, wall):
    v = report.get("verdict", {})
    ranking = report.get("ranking", [])
    top = ranking[0]["effect"] if ranking else "-"
    fit = "-"
    within = "-"
    for r in ranking:
        if r.get("effect") != truth_effect or not r.get("fitted"):
            continue
        for p in r.get("params", {}).values():
            if p.get("key") == key:
                val, se = p.get("value"), p.get("std_error")
                fit = "%.4g ± %.2g" % (val, se) if se is not None else "%.4g" % val
                if se:
                    within = "yes" if abs(val - truth) <= 3 * se else "no (%.0f SE)" % (abs(val - truth) / se)
    head = ranking[0] if ranking else {}
    gaps = "train %.2f, held-out %.2f" % (head.get("training_gap_before", float("nan")),
                                          head.get("holdout_gap_before", float("nan")))
    wt = report.get("where", {}).get("top", {})
    largest = "%s/%s %.1f" % (wt.get("signal"), wt.get("phase"), wt.get("gap", float("nan"))) if wt else "-"
    flags = len(report.get("where", {}).get("event_flags", []))
    return {"case": case, "truth": truth_effect if truth is None else "%s %g" % (truth_effect, truth),
            "verdict": v.get("effect", "-"), "top": top, "fit": fit, "within": within, "gaps": gaps,
            "largest": largest, "event_flags": flags, "wall": wall, "reason": v.get("reason", "")}


HEADER = ("| case | truth | verdict | top-ranked | fitted size ± SE | truth within 3 SE | nominal gaps "
          "| largest cell | event flags | wall s |\n|---|---|---|---|---|---|---|---|---|---|\n")


def md_row(r):
    return "| %s | %s | %s | %s | %s | %s | %s | %s | %d | %.0f |\n" % (
        r["case"], r["truth"], r["verdict"], r["top"], r["fit"], r["within"], r["gaps"], r["largest"],
        r["event_flags"], r["wall"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--cases", help="comma-separated case names (default: all, in order)")
    ap.add_argument("--perturb", type=int, help="seed of a +-5 %% unit (default: the nominal unit)")
    ap.add_argument("--noise", type=int, default=11, help="first noise seed (one per record)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args(argv)
    if a.list:
        for c in CASES:
            print(c[0])
        return 0
    exe = os.environ.get("AMTSIM", os.path.join(SRC, "build", "amtsim"))
    names = a.cases.split(",") if a.cases else [c[0] for c in CASES]
    unknown = [n for n in names if n not in [c[0] for c in CASES]]
    if unknown:
        print("study_diagnosis.py: unknown case %s (--list)" % ", ".join(unknown), file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    results = []
    md = os.path.join(a.out, "results.md")
    with open(md, "w") as f:
        f.write(HEADER)
    for case, effects, truth_effect, key, truth in CASES:
        if case not in names:
            continue
        d = os.path.join(a.out, case)
        os.makedirs(d, exist_ok=True)
        train, hold = make_records(d, effects, a.perturb, a.noise)
        t0 = time.time()
        cmd = ["nice", "-n", "10", exe, "diagnose", "--train"] + train + ["--holdout"] + hold + [
            "--threads", str(a.threads), "--no-plot", "--out", os.path.join(d, "diagnosis")]
        with open(os.path.join(d, "diagnose.log"), "w") as log:
            rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
        wall = time.time() - t0
        if rc != 0:
            print("%s: amtsim diagnose exited %d (%s)" % (case, rc, os.path.join(d, "diagnose.log")), file=sys.stderr)
            return 1
        with open(os.path.join(d, "diagnosis", "report.json")) as f:
            report = json.load(f)
        r = row_of(case, truth_effect, key, truth, report, wall)
        results.append(r)
        with open(md, "a") as f:
            f.write(md_row(r))
        with open(os.path.join(a.out, "results.json"), "w") as f:
            json.dump(results, f, indent=1)
        print(md_row(r), end="", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
