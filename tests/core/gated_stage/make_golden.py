#!/usr/bin/python3
"""Golden vectors for qsmf::GatedStage (core/include/qsmf/gated_stage.hpp), from references that
share no code with the C++: qsmf's step as the paper's algorithm (21) is written
(tests/core/reference/qsmf_reference.py, step21), and the constant-velocity Kalman filter in
matrix form with its steady-state gain from scipy.linalg.solve_discrete_are
(tests/core/comparators/make_golden.py, cv_steady_gain), fed u where |u - x1| <= gate and
predicting only elsewhere.

Each case starts both filters at the first sample, at rest (GatedStage::reset(u0)), then steps
every further sample. The script asserts that no sample lies within 1e-6 of the gate's edge, so
that rounding cannot flip a decision between the C++ and this reference.

Run with Debian's python3 (numpy, scipy):  /usr/bin/python3 make_golden.py [outdir]
Plain text: '#' lines are comments, the first other line holds F alpha T ratio gate, then one
line per sample: u x1 v_kalman accepted (v in input units per second; accepted 1 or 0).
The gated_stage_dt_*.txt cases step over a dt per sample (GatedStage::step(u, dt)): qsmf's (21)
with dt in place of T, the matrix Kalman filter predicting over dt and, within the gate, with the
DARE's gain at dt; one line per sample: u dt x1 v_kalman accepted.
"""
import importlib.util
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "reference"))
from qsmf_reference import step21  # noqa: E402

# The comparators' script has this one's file name: loaded by path, under a name of its own.
_spec = importlib.util.spec_from_file_location(
    "comparators_golden", os.path.join(HERE, "..", "comparators", "make_golden.py"))
_comparators = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_comparators)
cv_steady_gain, g, test_signal = _comparators.cv_steady_gain, _comparators.g, _comparators.test_signal

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "golden")

# (F, alpha, T, ratio, gate, seed): the comparators' test signal (a step, a sine, noise 0.02,
# 3 % impulses of 0.5-2); gates that refuse the impulses, one that refuses the step too (the
# Kalman filter coasts until qsmf's x1 has come within it), and one that takes every sample.
CASES = [(200.0, 4.0, 1e-3, 3e4, 0.15, 900), (50.0, 2.0, 1e-3, 1e5, 0.3, 901),
         (2000.0, 1.5, 1e-3, 1e3, 0.08, 902), (5.0, 8.0, 1e-2, 30.0, 0.2, 904),
         (200.0, 4.0, 1e-3, 3e4, 1e9, 904)]


# (F, alpha, T, ratio, gate, seed, dt pattern in periods): T itself (the step(u) path) mixed with
# others, lost frames (a burst of 4 T and one of 20 T, coasting where outside the gate), and
# jittered time stamps (T +- 15 %, no dt equal to T).
DT_CASES = [(200.0, 4.0, 1e-3, 3e4, 0.15, 910, [1.0, 1.0, 2.0, 1.0, 0.5, 3.0]),
            (50.0, 2.0, 1e-3, 1e5, 0.3, 911, [1.0] * 97 + [4.0, 1.0, 20.0]),
            (5.0, 8.0, 1e-2, 30.0, 0.2, 912, None)]


def run(u, F, alpha, T, ratio, gate, dts=None):
    dts = [T] * len(u) if dts is None else dts
    gains = {}
    x1, x2 = u[0], 0.0
    x = np.array([u[0], 0.0])
    rows = [[g(u[0]), g(x1), g(0.0), "1"]]
    margin = np.inf
    for uk, dt in zip(u[1:], dts[1:]):
        if dt not in gains:
            gains[dt] = cv_steady_gain(ratio, dt)
        a, b = gains[dt]
        K = np.array([a, b / dt])
        A = np.array([[1.0, dt], [0.0, 1.0]])
        x1, x2 = step21(x1, x2, uk, F, alpha, dt)
        xp = A @ x
        d = abs(uk - x1)
        margin = min(margin, abs(d - gate))
        ok = d <= gate
        x = xp + K * (uk - xp[0]) if ok else xp
        rows.append([g(uk), g(x1), g(x[1]), "1" if ok else "0"])
    assert margin > 1e-6, margin
    return rows


def main():
    os.makedirs(OUT, exist_ok=True)
    for i, (F, alpha, T, ratio, gate, seed) in enumerate(CASES):
        u = test_signal(2000, T, seed)
        rows = run(u, F, alpha, T, ratio, gate)
        with open(os.path.join(OUT, "gated_stage_%d.txt" % i), "w") as f:
            f.write("# F alpha T ratio gate | per sample: u x1 v_kalman accepted (from u[0], at rest)\n")
            f.write(" ".join(g(x) for x in (F, alpha, T, ratio, gate)) + "\n")
            for r in rows:
                f.write(" ".join(r) + "\n")
    for i, (F, alpha, T, ratio, gate, seed, pattern) in enumerate(DT_CASES):
        u = test_signal(2000, T, seed)
        if pattern is None:
            rng = np.random.RandomState(seed)
            dts = [float(T * (1.0 + 0.3 * (z - 0.5))) for z in rng.random_sample(len(u))]
        else:
            dts = [T * pattern[k % len(pattern)] for k in range(len(u))]
        assert max(ratio * dt * dt for dt in dts) < 1000.0  # below the index GatedStage clamps to
        rows = run(u, F, alpha, T, ratio, gate, dts)
        with open(os.path.join(OUT, "gated_stage_dt_%d.txt" % i), "w") as f:
            f.write("# F alpha T ratio gate | per sample: u dt x1 v_kalman accepted (from u[0], at rest;"
                    " its dt unused)\n")
            f.write(" ".join(g(x) for x in (F, alpha, T, ratio, gate)) + "\n")
            for r, dt in zip(rows, dts):
                f.write(" ".join([r[0], g(dt)] + r[1:]) + "\n")


if __name__ == "__main__":
    main()
