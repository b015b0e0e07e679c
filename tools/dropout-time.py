#!/usr/bin/python3
"""Time that keeps running through missing samples (issue 23): hold, coast or step over the
elapsed time, measured for the value and the derivative on the sim's recordings with dropouts.

Where a sample is known to be missing (here: the sensor's "no reading" value, as qsmf-sim's
tuned rows are told), a filter can
  hold     refuse it (fed as NaN): the state holds, time stops (the documented behaviour today);
  coast    predict through it: x1 += T x2, x2 unchanged (for the velocity stage both of its
           filters are set to the stage's (x1 + T x2, x2));
  elapsed  skip it and step the next good sample over the time since the last one, step(u, dt).
Each policy runs the same filters with the same parameters (qsmf-sim's truth-free rows: qsmf-tuned's
F and alpha for qsmf and the stage, the kalman row's ratio for the Kalman filter and the stage),
and also qsmf at the sim's F rule. RMSE against the truth over the sim's scored window, value and
derivative, each recording at three seeds.

Run from a build tree (Debian's python3 with numpy; the qsmf module and qsmf-sim built):
  PYTHONPATH=build/ci/tools/python /usr/bin/python3 tools/dropout-time.py build/ci/bin/qsmf-sim
It prints the markdown table of docs/velocity.md.
"""
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

import qsmf

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIOS = os.path.join(HERE, "..", "sim", "scenarios")
# Recording, its "no reading" value (what qsmf-sim's tuned rows are given).
RECORDINGS = [("dropouts", 0.0), ("ultrasonic-0cm", 0.0), ("ultrasonic-80cm", 80.0)]
SEEDS = [0, 1, 2]


def sim_run(sim, ini_text, name, out):
    path = os.path.join(out, name + ".ini")
    with open(path, "w") as f:
        f.write(ini_text)
    subprocess.run([sim, "--scenario", path, "--out", out, "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    rows = list(csv.DictReader(open(os.path.join(out, name + ".trace.csv"))))
    trace = {k: np.array([float(r[k]) for r in rows]) for k in ("t", "u", "truth", "truth_d")}
    table = {r["filter"]: r for r in csv.DictReader(open(os.path.join(out, "table.csv")))}
    meta = list(csv.DictReader(open(os.path.join(out, "meta.csv"))))[0]
    return trace, table, meta


def number(tuning, key):
    return float(re.search(key + r"=([^ ]+)", tuning).group(1))


def run(make, u, missing, T, policy):
    """(x1, x2) per sample of a filter from make() under the missing-sample policy."""
    f = make()
    x1 = np.empty(len(u))
    x2 = np.empty(len(u))
    gap = 0.0
    for k, uk in enumerate(u):
        if not missing[k]:
            if policy == "elapsed" and gap > 0.0:
                f.step(uk, gap + T)
            else:
                f.step(uk)
            gap = 0.0
        elif policy == "hold":
            f.step(math.nan)
        elif policy == "coast" and f.started:
            f.reset(f.value + T * f.derivative, f.derivative)
        elif policy == "elapsed" and f.started:
            gap += T
        x1[k] = f.value
        x2[k] = f.derivative
    return x1, x2


def main():
    sim = sys.argv[1] if len(sys.argv) > 1 else "build/ci/bin/qsmf-sim"
    results = {}  # (recording, filter, policy) -> list of (value rmse, derivative rmse)
    with tempfile.TemporaryDirectory() as out:
        for name, sentinel in RECORDINGS:
            text = open(os.path.join(SCENARIOS, name + ".ini")).read()
            for seed in SEEDS:
                ini = re.sub(r"(?m)^seed = .*$", "seed = %d" % (seed + 100), text)
                tr, table, meta = sim_run(sim, ini, name, out)
                T = float(meta["T"])
                F, alpha = float(meta["F"]), float(meta["alpha"])
                tuned = table["qsmf-tuned"]["tuning"]
                Ft, at = number(tuned, "F"), number(tuned, "alpha")
                ratio = number(table["kalman"]["tuning"], "ratio")
                settle = re.search(r"(?m)^settle = (.*)$", text)
                w = tr["t"] >= (float(settle.group(1)) if settle else 0.0)
                u = tr["u"]
                missing = u == sentinel
                filters = {
                    "qsmf (F rule)": lambda: qsmf.Filter(F, alpha, T),
                    "qsmf-tuned": lambda: qsmf.Filter(Ft, at, T),
                    "kalman": lambda: qsmf.Kalman(ratio, T),
                    "qsmf+kalman": lambda: qsmf.VelocityStage(Ft, at, T, ratio),
                }
                for fname, make in filters.items():
                    for policy in ("hold", "coast", "elapsed"):
                        x1, x2 = run(make, u, missing, T, policy)
                        ev = math.sqrt(np.mean((x1[w] - tr["truth"][w]) ** 2))
                        ed = math.sqrt(np.mean((x2[w] - tr["truth_d"][w]) ** 2))
                        results.setdefault((name, fname, policy), []).append((ev, ed))
    print("| recording | filter | value: hold | coast | elapsed | derivative: hold | coast | elapsed |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for name, _ in RECORDINGS:
        for fname in ("qsmf (F rule)", "qsmf-tuned", "kalman", "qsmf+kalman"):
            med = {p: np.median(np.array(results[(name, fname, p)]), axis=0)
                   for p in ("hold", "coast", "elapsed")}
            best_v = min(med[p][0] for p in med)
            best_d = min(med[p][1] for p in med)

            def cell(x, best):
                return ("**%.4g**" if x <= best * 1.0000001 else "%.4g") % x

            print("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                name, fname, *(cell(med[p][0], best_v) for p in med),
                *(cell(med[p][1], best_d) for p in med)))


if __name__ == "__main__":
    main()
