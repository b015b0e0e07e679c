#!/usr/bin/python3
"""Independent reference for qsmf::tune::score_candidates: writes tests/sim/tune/golden/score_*.txt.

The filter is algorithm (21) as the paper writes it (tests/core/reference/qsmf_reference.py,
step21: x2 in units per second, the nested gsat of (19)); it shares no code with the C++ core or
the tuner. The derivatives the score needs are taken by central finite differences through that
step, not from the closed forms in score.hpp, so the C++ test checks those forms too.

What is summed (score.hpp): for each candidate (F, alpha, hold) the filter is fed u(k), or NaN for
a sentinel sample when hold (refused: the state holds); it starts at the first sample it accepts
(x1 = u, x2 = 0, as qsmf-filter starts) and is at (0, 0) before. Over k in [from, to):
  kept samples:   kept += 1, fit += (x1(k) - u(k))^2, d += dx1(k)/du(k),
                  e += dx1(k)/du(k-1), pred += (u(k) - x1(k-1) - T x2(k-1))^2, dprev += D(k-1)
  other samples:  masked += 1, off += (x1(k) - level(k))^2
where a derivative with respect to u(j) is 0 unless sample j is a kept sample that stepped the
filter (the sample that starts it is reset, not stepped: D = 0 there).

Usage: score_reference.py OUTDIR   (deterministic, byte for byte)

File format: "# comment" lines, then
  T <T>  from <from>  to <to>
  samples <N>            then N lines "u level class" (class: k kept, i impulse, s sentinel, n nonfinite)
  candidates <M>         then M lines "F alpha hold kept masked fit d e pred dprev off"
All numbers %.17g.
"""
import math
import os
import random
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "core", "reference"))
from qsmf_reference import step21  # noqa: E402

MAX_SAMPLE = sys.float_info.max / 4


def accepted(x):
    return math.isfinite(x) and abs(x) <= MAX_SAMPLE


def trajectory(u, cls, F, alpha, T, hold, pre=None):
    """x1, x2 after each sample, and whether each sample stepped the filter (not the start).
    pre, if given, receives the state each sample's one-step prediction starts from: the state
    before the step, or after the reset for the sample that starts the filter."""
    x1, x2 = 0.0, 0.0
    started = False
    out, stepped = [], []
    for uk, c in zip(u, cls):
        x = float("nan") if (hold and c == "s") else uk
        st = False
        if not started:
            if accepted(x):
                x1, x2 = x, 0.0
                started = True
            if pre is not None:
                pre.append((x1, x2))
        else:
            if pre is not None:
                pre.append((x1, x2))
            if accepted(x):
                x1, x2 = step21(x1, x2, x, F, alpha, T)
                st = True
        out.append((x1, x2))
        stepped.append(st)
    return out, stepped


def derivative(traj, u, F, alpha, T, j, k):
    """dx1(k)/du(j), k in {j, j + 1}, by central differences through step21; sample j is a kept
    sample that stepped the filter from traj[j - 1], and sample k = j + 1 (if any) steps too."""
    h = 1e-6 * max(1.0, abs(u[j]))
    ends = []
    for du in (h, -h):
        x1, x2 = step21(traj[j - 1][0], traj[j - 1][1], u[j] + du, F, alpha, T)
        if k == j + 1 and accepted(u[k]):
            x1, x2 = step21(x1, x2, u[k], F, alpha, T)
        ends.append(x1)
    return (ends[0] - ends[1]) / (2 * h)


def sums(u, level, cls, T, lo, hi, F, alpha, hold):
    pre = []
    traj, stepped = trajectory(u, cls, F, alpha, T, hold, pre)
    s = dict(kept=0, masked=0, fit=0.0, d=0.0, e=0.0, pred=0.0, dprev=0.0, off=0.0)

    def D(j, k):
        if not (cls[j] == "k" and stepped[j]):
            return 0.0
        if k == j + 1 and not stepped[k]:  # sample k held: x1(k) = x1(j)
            return derivative(traj, u, F, alpha, T, j, j)
        return derivative(traj, u, F, alpha, T, j, k)

    for k in range(lo, hi):
        x1 = traj[k][0]
        if cls[k] == "k":
            x1p, x2p = pre[k]
            s["kept"] += 1
            s["fit"] += (x1 - u[k]) ** 2
            s["d"] += D(k, k)
            s["e"] += D(k - 1, k) if k >= 1 else 0.0
            s["pred"] += (u[k] - (x1p + T * x2p)) ** 2
            s["dprev"] += D(k - 1, k - 1) if k >= 1 else 0.0
        else:
            s["masked"] += 1
            s["off"] += (x1 - level[k]) ** 2
    return s


def g(x):
    return "%.17g" % float(x)


def write(outdir, name, comment, T, u, level, cls, lo, hi, cands):
    lines = ["# " + comment, "T %s from %d to %d" % (g(T), lo, hi), "samples %d" % len(u)]
    for uk, lk, c in zip(u, level, cls):
        lines.append("%s %s %s" % (g(uk), g(lk), c))
    lines.append("candidates %d" % len(cands))
    for F, alpha, hold in cands:
        s = sums(u, level, cls, T, lo, hi, F, alpha, hold)
        lines.append(" ".join([g(F), g(alpha), "1" if hold else "0", str(s["kept"]), str(s["masked"])] +
                              [g(s[k]) for k in ("fit", "d", "e", "pred", "dprev", "off")]))
    with open(os.path.join(outdir, "score_%s.txt" % name), "w") as f:
        f.write("\n".join(lines) + "\n")


def main():
    outdir = sys.argv[1]
    os.makedirs(outdir, exist_ok=True)
    rng = random.Random(20261216)

    # A noisy sine at 1 kHz with 3 % impulses (masked), scored from sample 20.
    n, T = 200, 0.001
    truth = [math.sin(2 * math.pi * 2.0 * k * T) for k in range(n)]
    u, cls = [], []
    for k in range(n):
        x = truth[k] + rng.gauss(0.0, 0.02)
        c = "k"
        if rng.random() < 0.03:
            x += rng.choice((-1, 1)) * rng.uniform(0.5, 2.0)
            c = "i"
        u.append(x)
        cls.append(c)
    cands = [(F, a, False) for F in (20.0, 200.0, 2000.0, 20000.0) for a in (1.0, 2.0, 4.0)]
    write(outdir, "impulses", "noisy 2 Hz sine, 3 % impulses masked against the truth as level", T, u, truth, cls,
          20, n, cands)

    # Ultrasonic-like: a slow ramp at 100 Hz, missing echoes read 0 (sentinels), held or not;
    # the recording starts on a sentinel (the filter starts at the first value it accepts).
    n, T = 150, 0.01
    truth = [50.0 - 0.05 * k for k in range(n)]
    u, cls = [], []
    k = 0
    while k < n:
        if k == 0 or rng.random() < 0.06:
            for _ in range(rng.randint(1, 4)):
                if k < n:
                    u.append(0.0)
                    cls.append("s")
                    k += 1
            continue
        u.append(truth[k] + rng.gauss(0.0, 0.3))
        cls.append("k")
        k += 1
    cands = [(F, a, h) for F in (5.0, 50.0, 500.0) for a in (1.0, 3.0) for h in (False, True)]
    write(outdir, "sentinels", "ramp at 100 Hz with bursts of 0 cm sentinels, held and filtered", T, u, truth, cls,
          0, n - 5, cands)

    # A non-finite sample (refused by every candidate) and an impulse.
    n, T = 60, 0.001
    u = [0.3 * k * T + rng.gauss(0.0, 0.01) for k in range(n)]
    cls = ["k"] * n
    u[30] = float("nan")
    cls[30] = "n"
    u[40] += 1.0
    cls[40] = "i"
    level = [0.3 * k * T for k in range(n)]
    write(outdir, "nonfinite", "ramp with a NaN sample and an impulse", T, u, level, cls, 5, n,
          [(100.0, 1.5, False), (3000.0, 6.0, False)])


if __name__ == "__main__":
    main()
