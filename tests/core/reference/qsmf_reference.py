#!/usr/bin/python3
"""Independent reference for the qsmf filter core: writes the golden vectors in tests/core/golden.

This is algorithm (21) of Jin, Kikuuwe and Yamamoto, "A Realtime Quadratic Sliding Mode Filter for
Removing Noise", evaluated exactly as the paper writes it, in float64 (x2 in units per second,
x2* with F*T and sqrt(F^2 T^2 + 2F|d|), the nested gsat of (19), x1 = T x2 + x1), and the alpha = 1
form (22) as written. It shares no code and no rewrite with the C++ core (which multiplies (21)
through by T); the C++ tests check that the two agree within rounding.

Usage: qsmf_reference.py OUTDIR     (writes OUTDIR/<case>.csv; deterministic, byte for byte)

File format (all numbers %.17g, so they round-trip exactly through strtod):
  # <description>
  params,F,alpha,T,x1_0,x2_0,variable_dt
  <F>,<alpha>,<T>,<x1(0)>,<x2(0)>,<0|1>
  u,dt,x1,x2
  <u(k)>,<dt(k)>,<x1(k)>,<x2(k)>          one line per sample k = 1..N
variable_dt = 0: every dt equals T and the filter is stepped with step(u) (and step(u, T));
variable_dt = 1: the reference is evaluated with T replaced by dt(k) in that step, and the filter
is stepped with step(u, dt).
"""
import math
import os
import sys

import numpy as np


def sgn(z):
    """The signum function; sgn(0) = 0 (in (16) its factor is then 0 whatever sgn(0) is)."""
    return 1.0 if z > 0.0 else (-1.0 if z < 0.0 else 0.0)


def gsat(a, z, b):
    """Generalized saturation (19): b if z > b, z if a <= z <= b, a if z < a."""
    if z > b:
        return b
    if z < a:
        return a
    return z


def step21(x1, x2, u, F, alpha, T):
    """One step of algorithm (21), as written."""
    d = x1 - u
    FT = F * T
    x2s = sgn(d) * (FT - math.sqrt(FT * FT + 2.0 * F * abs(d)))              # (21a)
    x2n = x2 - gsat(gsat(-alpha * T * F, x2, -T * F), x2 - x2s,
                    gsat(T * F, x2, alpha * T * F))                          # (21b)
    x1n = T * x2n + x1                                                       # (21c)
    return x1n, x2n


def step22(x1, x2, u, F, T):
    """One step of algorithm (22) (ESDS-BE, the alpha = 1 case), as written."""
    d = x1 - u
    FT = F * T
    x2s = sgn(d) * (FT - math.sqrt(FT * FT + 2.0 * F * abs(d)))              # (22a)
    x2n = x2 - gsat(-T * F, x2 - x2s, T * F)                                 # (22b)
    x1n = T * x2n + x1                                                       # (22c)
    return x1n, x2n


def run(u, dts, F, alpha, T, x10, x20, form):
    x1, x2 = x10, x20
    out = []
    for uk, dt in zip(u, dts):
        if form == 22:
            x1, x2 = step22(x1, x2, uk, F, dt)
        else:
            x1, x2 = step21(x1, x2, uk, F, alpha, dt)
        out.append((x1, x2))
    return out


def g(x):
    return "%.17g" % float(x)


def write_case(outdir, name, desc, u, F, alpha, T, x10=0.0, x20=0.0, dts=None, form=21):
    u = [float(v) for v in u]
    variable = dts is not None
    dts = [float(v) for v in dts] if variable else [T] * len(u)
    out = run(u, dts, F, alpha, T, x10, x20, form)
    if form == 22:
        # (21) with alpha = 1 must be (22) exactly: gsat(-TF, x2, -TF) is -TF whatever x2 is.
        assert alpha == 1.0
        assert out == run(u, dts, F, 1.0, T, x10, x20, 21), name
    lines = ["# " + desc,
             "params,F,alpha,T,x1_0,x2_0,variable_dt",
             ",".join([g(F), g(alpha), g(T), g(x10), g(x20), "1" if variable else "0"]),
             "u,dt,x1,x2"]
    lines += [",".join([g(uk), g(dt), g(x1), g(x2)]) for uk, dt, (x1, x2) in zip(u, dts, out)]
    with open(os.path.join(outdir, name + ".csv"), "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")


def pulses(base, t, spec):
    """base(t) plus rectangular pulses: spec is a list of (t_start, duration, height)."""
    u = np.array([base(tk) for tk in t], dtype=np.float64)
    for t0, dur, h in spec:
        u[(t >= t0) & (t < t0 + dur)] += h
    return u


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: qsmf_reference.py OUTDIR")
    outdir = sys.argv[1]
    os.makedirs(outdir, exist_ok=True)
    T = 0.001
    k = np.arange(1, 401)

    # Fig. 10: a unit step from rest, F = 200, alpha = 4, T = 1 ms (settles after 2 sqrt(1/200) s).
    write_case(outdir, "step_from_rest", "Fig. 10: unit step from rest, F=200 alpha=4 T=1ms",
               np.ones(400), 200.0, 4.0, T)
    # A large negative step, and a step that starts with a non-zero velocity away from the target.
    write_case(outdir, "step_large_negative", "step to -1234.5 from rest, F=200 alpha=4 T=1ms",
               np.full(5200, -1234.5), 200.0, 4.0, T)
    write_case(outdir, "step_moving_start", "step to 2 from x1=-0.5, x2=-3 (moving away), F=200 alpha=4",
               np.full(600, 2.0), 200.0, 4.0, T, x10=-0.5, x20=-3.0)

    # Fig. 11: sine tracking from u = 0 at t = 0, all states zero at t = 0.
    t = np.arange(1, 4001) * T
    write_case(outdir, "sine_tracking", "Fig. 11: u = sin(2 pi 1Hz t), F=200 alpha=4 T=1ms, 4 s",
               np.sin(2.0 * np.pi * 1.0 * t), 200.0, 4.0, T)

    # Fig. 8 style: a ramp (rightward sliding motion) and a constant, each hit by pulses.
    t = np.arange(1, 1501) * T
    write_case(outdir, "ramp_pulses", "Fig. 8(a-d): ramp 0.5/s with +0.3 and -0.3 pulses of 20 ms",
               pulses(lambda tk: 0.5 * tk, t, [(0.3, 0.02, 0.3), (0.8, 0.02, -0.3), (1.2, 0.05, 1.0)]),
               200.0, 4.0, T, x10=0.0, x20=0.5)
    write_case(outdir, "steady_pulses", "Fig. 8(e-f): constant 1 with pulses of +-0.5, 10..40 ms",
               pulses(lambda tk: 1.0, t, [(0.2, 0.01, 0.5), (0.6, 0.04, -0.5), (1.0, 0.02, 2.0)]),
               200.0, 4.0, T, x10=1.0, x20=0.0)

    # Random noisy signal with impulses (fixed seed: the file is reproducible byte for byte).
    rng = np.random.default_rng(20260212)
    n = 3000
    t = np.arange(1, n + 1) * T
    base = 10.0 + 3.0 * np.sin(2.0 * np.pi * 0.7 * t) + 0.05 * rng.standard_normal(n)
    hits = rng.random(n) < 0.02
    base[hits] += rng.choice([-1.0, 1.0], size=hits.sum()) * rng.uniform(2.0, 20.0, size=hits.sum())
    write_case(outdir, "noisy_impulses", "10 + 3 sin(2 pi 0.7 t) + N(0, 0.05^2), 2% impulses of 2..20",
               base, 200.0, 4.0, T, x10=10.0)

    # Ultrasonic-like (paper Sec. 4.1): T = 10 ms, distance in cm, dropouts to 0 or 80 cm.
    n = 1500
    t = np.arange(1, n + 1) * 0.01
    dist = 56.0 - 20.0 * np.clip((t - 4.0) / 8.0, 0.0, 1.0) + 0.3 * rng.standard_normal(n)
    drop = rng.random(n) < 0.05
    dist[drop] = 0.0
    dist[rng.random(n) < 0.03] = 80.0
    write_case(outdir, "ultrasonic_like", "distance 56 -> 36 cm, T=10ms, dropouts to 0 and 80 cm, F=50 alpha=4",
               dist, 50.0, 4.0, 0.01, x10=56.0)

    # alpha = 1: (22), ESDS-BE, as written (and asserted identical to (21) with alpha = 1).
    write_case(outdir, "alpha1_step", "(22): unit step from rest, F=200 T=1ms",
               np.ones(400), 200.0, 1.0, T, form=22)
    write_case(outdir, "alpha1_noisy", "(22): first 2000 samples of noisy_impulses, F=200",
               base[:2000], 200.0, 1.0, T, x10=10.0, form=22)

    # Other parameter sets.
    n = 2000
    t = np.arange(1, n + 1) * 1e-4
    write_case(outdir, "params_fast", "F=5000 alpha=2 T=0.1ms: square wave +-0.2 at 25 Hz plus noise",
               0.2 * np.sign(np.sin(2.0 * np.pi * 25.0 * t + 0.1)) + 0.01 * rng.standard_normal(n),
               5000.0, 2.0, 1e-4)
    n = 600
    t = np.arange(1, n + 1) * 0.02
    write_case(outdir, "params_slow", "F=5 alpha=10 T=20ms: steps 0 -> 3 -> -1 with noise",
               np.where(t < 4.0, 3.0, -1.0) + 0.02 * rng.standard_normal(n), 5.0, 10.0, 0.02)
    write_case(outdir, "params_alpha_1_5", "F=800 alpha=1.5 T=2ms: encoder-like angle in degrees",
               np.round(80.0 * np.cos(np.pi * np.arange(1, 1201) * 0.002 / 2.4) * 4.0) / 4.0,
               800.0, 1.5, 0.002, x10=80.0)

    # Variable period: dt from jittered timestamps around T = 1 ms; reference uses dt in place of T.
    n = 2000
    dts = T * (1.0 + 0.3 * (rng.random(n) - 0.5))
    dts[500:520] = 3e-3   # a burst of late samples
    t = np.cumsum(dts)
    u = 2.0 * np.sin(2.0 * np.pi * 1.5 * t) + 0.02 * rng.standard_normal(n)
    u[rng.random(n) < 0.01] += 5.0
    write_case(outdir, "variable_dt", "jittered dt (T +- 15%, a 3 ms burst), sine with impulses, F=200 alpha=4",
               u, 200.0, 4.0, T, dts=dts)


if __name__ == "__main__":
    main()
