#!/usr/bin/python3
"""Samples per second of qsmf.filter on one array, against the C++ loop over the same array
measured in the same run, and against scipy.signal.lfilter (2nd-order Butterworth) and
scipy.signal.medfilt on the same array. Not a test: run it by hand on a quiet machine.

    PYTHONPATH=build/default/tools/python /usr/bin/python3 tools/python/bench.py [--n 1000000]

Each figure is the best of --repeats runs (the least disturbed one; the machine is shared).

Every call of qsmf.filter returns two new arrays, and glibc gives 8 MB blocks back to the kernel
when they are freed, so each call first faults its output pages in again; where page faults are
slow that dominates (the C++ loop writing into new buffers pays the same). To see the loop alone,
keep freed memory in the process:
    MALLOC_MMAP_THRESHOLD_=1073741824 MALLOC_TRIM_THRESHOLD_=2147483648 PYTHONPATH=... bench.py
The C++ baseline is _qsmf._bench_core_loop: `x1[i] = f.step(u[i]); x2[i] = f.derivative();`
with qsmf::Filter<double>, compiled into the module with the same flags and timed in C++, once
writing into new buffers each pass (as qsmf.filter must: it returns new arrays) and once into
the same warm buffers; its output is checked to be qsmf.filter's, bit for bit.
"""
import argparse
import gc
import os
import platform
import sys
import time

# sys.path[0] is this directory, which holds the package's source (without the compiled module):
# import qsmf from PYTHONPATH instead.
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != os.path.dirname(__file__)]

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.signal  # noqa: E402

import qsmf  # noqa: E402
from qsmf import _qsmf  # noqa: E402


def signal(n, seed=2024):
    """1 kHz: a slow sine, steps of 0.5 every 0.4 s, Gaussian noise and 3 % outliers, so that the
    filters' branches are taken as on a real sensor (the same kind of input as qsmf-bench)."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 1e-3
    u = np.sin(2 * np.pi * 0.5 * t) + 0.5 * (np.floor(t / 0.4) % 2) + rng.normal(0, 0.02, n)
    hits = rng.random(n) < 0.03
    u[hits] += rng.choice((-1.0, 1.0), hits.sum()) * rng.uniform(0.3, 3.0, hits.sum())
    return u


def best_of(fn, repeats):
    gc.collect()
    gc.disable()
    try:
        best = float("inf")
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t0)
        return best
    finally:
        gc.enable()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1_000_000, help="samples (default 10^6)")
    ap.add_argument("--repeats", type=int, default=7, help="runs per figure, best kept")
    args = ap.parse_args()
    n, reps = args.n, args.repeats
    u = signal(n)
    F, alpha, T = 200.0, 4.0, 0.001

    # The C++ loop, and a check that qsmf.filter computes the same bits.
    cpp_s, warm_s, c1, c2 = _qsmf._bench_core_loop(u, F, alpha, T, reps)
    x1, x2 = qsmf.filter(u, F, alpha, T)
    assert np.array_equal(x1, c1) and np.array_equal(x2, c2), "qsmf.filter is not the C++ loop"

    rows = [("C++ loop, qsmf::Filter<double>, into new buffers (baseline)", cpp_s),
            ("C++ loop, the same, into reused (warm) buffers", warm_s)]
    rows.append(("qsmf.filter(u, 200, 4, 0.001)",
                 best_of(lambda: qsmf.filter(u, F, alpha, T), reps)))
    f = qsmf.Filter(F, alpha, T)
    rows.append(("qsmf.Filter(...)(u), continuing (object made once)", best_of(lambda: f(u), reps)))
    u32 = u.astype(np.float32)
    rows.append(("qsmf.filter(u32, ..., dtype='float32')",
                 best_of(lambda: qsmf.filter(u32, F, alpha, T, dtype="float32"), reps)))
    rows.append(("qsmf.filter(u, ..., dtype='q16_16')",
                 best_of(lambda: qsmf.filter(u, F, alpha, T, dtype="q16_16"), reps)))
    rows.append(("qsmf.butterworth(u, 10, 0.001)",
                 best_of(lambda: qsmf.butterworth(u, 10.0, T), reps)))
    rows.append(("qsmf.median(u, 9, 0.001)", best_of(lambda: qsmf.median(u, 9, T), reps)))
    b, a = scipy.signal.butter(2, 10.0, fs=1.0 / T)
    rows.append(("scipy.signal.lfilter(b, a, u), butter(2, 10 Hz)",
                 best_of(lambda: scipy.signal.lfilter(b, a, u), reps)))
    rows.append(("scipy.signal.medfilt(u, 9)", best_of(lambda: scipy.signal.medfilt(u, 9), reps)))
    m = min(n, 100_000)
    g = qsmf.Filter(F, alpha, T)
    step = g.step
    us = u[:m].tolist()
    loop_s = best_of(lambda: [step(x) for x in us], max(1, reps // 2)) * n / m
    rows.append((f"Python loop of f.step(x) (on {m} samples, scaled)", loop_s))

    malloc = " ".join(f"{k}={v}" for k, v in sorted(os.environ.items()) if k.startswith("MALLOC_"))
    print(f"# {n} samples, best of {reps}; {platform.machine()}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}; "
          f"{malloc or 'glibc malloc defaults'}")
    print()
    print("| what | samples/s | ns/sample | time / C++ loop |")
    print("|---|---:|---:|---:|")
    for name, s in rows:
        print(f"| {name} | {n / s:.3g} | {s / n * 1e9:.2f} | {s / cpp_s:.2f} |")


if __name__ == "__main__":
    main()
