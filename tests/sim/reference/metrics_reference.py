#!/usr/bin/python3
"""Independent reference for the sim's metrics with numpy: RMSE, max error and the best lag.

It builds a truth x and an output y from closed-form expressions (the same ones the C++ test
builds), then computes with numpy:
  rmse, max_err over k >= FROM;
  the lag by least squares over integer lags L in [-MAXLAG, MAXLAG]:
    mse(L) = mean over valid k >= FROM of (y[k] - x[k-L])^2, expanded as
    (sum y^2 + sum x^2 - 2 sum y x) with the cross term from np.correlate on the slices,
  refined by the vertex of the parabola through the minimum and its neighbours.
Writes tests/sim/golden/metrics.csv: case,rmse,max_err,lag_samples."""
import os
import sys

import numpy as np

N, FROM, MAXLAG = 4000, 500, 60


def cases():
    k = np.arange(N, dtype=float)
    x = np.sin(2 * np.pi * k / 400.0) + 0.3 * np.sin(2 * np.pi * k / 97.0)
    # y: x delayed by 7.4 samples (exact, by evaluating the closed form), plus a deterministic ripple
    def xs(t):
        return np.sin(2 * np.pi * t / 400.0) + 0.3 * np.sin(2 * np.pi * t / 97.0)
    yield "delay7.4", x, xs(k - 7.4) + 0.01 * np.cos(2 * np.pi * k / 13.0)
    yield "delay0", x, x + 0.05 * np.sin(2 * np.pi * k / 7.0)
    yield "advance3", x, xs(k + 3.0)
    yield "delay25", x, 0.8 * xs(k - 25.0) + 0.1


def lag(y, x):
    n = len(y)
    mse = {}
    for L in range(-MAXLAG, MAXLAG + 1):
        ks = np.arange(max(FROM, L), min(n, n + L))
        ks = ks[(ks - L >= 0) & (ks - L < n)]
        yy, xx = y[ks], x[ks - L]
        cross = np.correlate(yy, xx, mode="valid")[0]
        mse[L] = (np.dot(yy, yy) + np.dot(xx, xx) - 2 * cross) / len(ks)
    best = min(mse, key=lambda L: mse[L])
    frac = 0.0
    if -MAXLAG < best < MAXLAG:
        em, e0, ep = mse[best - 1], mse[best], mse[best + 1]
        den = em - 2 * e0 + ep
        if den > 0:
            frac = 0.5 * (em - ep) / den
    return best + frac


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "golden", "metrics.csv")
    with open(out, "w") as f:
        f.write("case,rmse,max_err,lag_samples\n")
        for name, x, y in cases():
            e = y[FROM:] - x[FROM:]
            f.write(f"{name},{np.sqrt(np.mean(e * e))!r},{np.max(np.abs(e))!r},{lag(y, x)!r}\n")


if __name__ == "__main__":
    main()
