#!/usr/bin/python3
"""Golden vectors for the comparison filters (qsmf/butterworth*.hpp, median.hpp, one_euro.hpp,
esds_euler.hpp), computed by references that share no code with the C++:

  butterworth_*.txt        scipy.signal.butter(2, fc, fs=1/T) + scipy.signal.lfilter (at rest)
  butterworth_fixed_*.txt  a Python integer model of the documented Q3.29 error-feedback biquad,
                           its coefficients quantized from scipy's design
  median_*.txt             numpy.median over the causal window, pre-filled with the first sample
  one_euro_*.txt           the 1-euro filter written from the pseudocode of Casiez, Roussel and
                           Vogel (CHI 2012): LowPassFilter with hatxprev, alpha = 1/(1 + tau/Te)
  esds_euler_*.txt         forward-Euler integration of ESDS (1)-(2), written out plainly
  esds_rk4_*.txt           classical RK4 integration of ESDS (1)-(2), the sample held over the step

Run with Debian's python3 (numpy, scipy):  /usr/bin/python3 make_golden.py [outdir]
Every file is plain text: lines starting with '#' are comments, the first non-comment line holds
the case's parameters, then one line per sample. Numbers use %.17g (round-trip exact).
"""
import math
import os
import sys

import numpy as np
from scipy import signal

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "golden")


def g(x):
    return "%.17g" % x


def write(name, header, params, rows):
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, name), "w") as f:
        f.write("# " + header + "\n")
        f.write(" ".join(params) + "\n")
        for r in rows:
            f.write(" ".join(r) + "\n")


def test_signal(n, T, seed):
    """A step, a slow sine, white noise and sparse impulses: what the filters are compared on."""
    rng = np.random.RandomState(seed)
    t = np.arange(n) * T
    u = np.where(t >= 0.1 * n * T, 1.0, 0.0) + 0.5 * np.sin(2 * math.pi * 2.0 * t)
    u = u + 0.02 * rng.standard_normal(n)
    hits = rng.random_sample(n) < 0.03
    u = u + hits * rng.choice([-1.0, 1.0], n) * rng.uniform(0.5, 2.0, n)
    return u


# ---------------------------------------------------------------- Butterworth, float/double
BUTTER_CASES = [(10.0, 1e-3), (1.0, 1e-3), (100.0, 1e-3), (450.0, 1e-3), (5.0, 1e-2), (0.2, 1e-3)]


def butterworth():
    for i, (fc, T) in enumerate(BUTTER_CASES):
        b, a = signal.butter(2, fc, btype="low", fs=1.0 / T)
        u = test_signal(2000, T, 100 + i)
        y = signal.lfilter(b, a, u)
        # The filter Butterworth<float> actually stores (documented in butterworth.hpp): H = 1 +
        # (1 - z^-1)(g0 + g1 z^-1)/A with g0 = -(1 + sqrt2 K)/D, g1 = (1 - sqrt2 K)/D and a1, a2,
        # each rounded to float, run exactly enough (in double) by lfilter, so that the float test
        # measures the float arithmetic, not the coefficient rounding.
        K = np.tan(np.pi * fc * T)
        D = 1.0 + math.sqrt(2.0) * K + K * K
        f32 = lambda v: float(np.float32(v))
        g0f, g1f = f32(-(1.0 + math.sqrt(2.0) * K) / D), f32((1.0 - math.sqrt(2.0) * K) / D)
        a1f, a2f = f32(a[1]), f32(a[2])
        yf = signal.lfilter([1.0 + g0f, a1f + g1f - g0f, a2f - g1f], [1.0, a1f, a2f], u)
        write("butterworth_%d.txt" % i,
              "fc_hz T b0 b1 b2 a1 a2 | per sample: u y y_float_coeffs  (scipy.signal.butter(2, fc, "
              "fs=1/T), lfilter; last column with the float-rounded coefficients)",
              [g(fc), g(T), g(b[0]), g(b[1]), g(b[2]), g(a[1]), g(a[2])],
              [[g(x), g(z), g(zf)] for x, z, zf in zip(u, y, yf)])


# ---------------------------------------------------------------- Butterworth, fixed point
C = 29  # coefficient fraction bits (Q3.29)


def q29(c):
    s = c * 2.0**C
    return int(s - 0.5) if s < 0 else int(s + 0.5)  # round half away from zero


def fixed_biquad(b, a, x_raw, raw_min, raw_max):
    """Integer model of the documented step: TDF-II states kept exactly, y = round(acc / 2^29)
    (ties up), the remainders e of the last two outputs fed back as floor(-(a1 e1 + a2 e2) / 2^29);
    y saturates to [raw_min, raw_max] (then e = 0). Python ints never overflow, so the model also
    checks that the C++ bounds hold (asserts below)."""
    b0 = q29(b[0]); a1 = q29(a[1]); a2 = q29(a[2])
    b1 = 2**C + a1 + a2 - 2 * b0
    b2 = b0
    s1 = s2 = e1 = e2 = 0
    ys, sat = [], 0
    for x in x_raw:
        f = (-(a1 * e1 + a2 * e2)) >> C
        acc = b0 * x + s1 + f
        assert abs(acc) < 2**63 and abs(f) < 2**31
        y = (acc + 2**(C - 1)) >> C
        e = acc - (y << C)
        if y > raw_max or y < raw_min:
            y = min(max(y, raw_min), raw_max)
            e = 0
            sat += 1
        assert abs(e) <= 2**28
        s1 = b1 * x - a1 * y + s2
        s2 = b2 * x - a2 * y
        assert abs(s1) < 2**63 and abs(s2) < 2**63
        e1, e2 = e, e1
        ys.append(y)
    return (b0, b1, b2, a1, a2), ys, sat


# (fc, T, frac bits, int bits, signal): q16_16 and Q<int16_t, 12> samples, and full-scale square waves
# that drive the output into saturation.
FIXED_CASES = [(10.0, 1e-3, 16, 32, "signal"), (1.0, 1e-3, 16, 32, "signal"),
               (100.0, 1e-3, 16, 32, "signal"), (450.0, 1e-3, 16, 32, "signal"),
               (10.0, 1e-3, 12, 16, "signal_small"), (450.0, 1e-3, 16, 32, "square_full"),
               (5.0, 1e-3, 12, 16, "square_full")]


def butterworth_fixed():
    for i, (fc, T, frac, bits, kind) in enumerate(FIXED_CASES):
        b, a = signal.butter(2, fc, btype="low", fs=1.0 / T)
        raw_max = 2**(bits - 1) - 1
        raw_min = -2**(bits - 1)
        n = 3000
        if kind == "square_full":
            x = [raw_max if (k // 7) % 2 == 0 else raw_min for k in range(n)]
        else:
            u = test_signal(n, T, 200 + i)
            if kind == "signal_small":
                u = 0.4 * u
            x = [int(v) for v in np.clip(np.round(u * 2.0**frac), raw_min, raw_max)]
        coeffs, y, sat = fixed_biquad(b, a, x, raw_min, raw_max)
        # The same Q3.29 coefficients without output quantization (double, in raw units): what the
        # error-feedback bound in the test is measured against.
        cq = [c / 2.0**C for c in coeffs]
        yq = signal.lfilter(cq[0:3], [1.0, cq[3], cq[4]], np.array(x, dtype=float))
        write("butterworth_fixed_%d.txt" % i,
              "fc_hz T frac bits saturations b0 b1 b2 a1 a2 (Q3.29) | per sample: u_raw y_raw "
              "y_unquantized_raw",
              [g(fc), g(T), str(frac), str(bits), str(sat)] + [str(c) for c in coeffs],
              [[str(p), str(q), g(r)] for p, q, r in zip(x, y, yq)])


# ---------------------------------------------------------------- Median
def median():
    T = 1e-3
    for N in (1, 3, 5, 9, 21):
        u = test_signal(1500, T, 300 + N)
        window = np.concatenate([np.full(N - 1, u[0]), u])
        y = [np.median(window[k:k + N]) for k in range(len(u))]
        write("median_%d.txt" % N, "N T | per sample: u y  (numpy.median, window pre-filled with u[0])",
              [str(N), g(T)], [[g(p), g(q)] for p, q in zip(u, y)])
    # Integer samples (q16_16 raw values): numpy's median of an odd window is one of them.
    for N in (9, 21):
        u = np.round(test_signal(1500, T, 400 + N) * 65536.0).astype(np.int64)
        window = np.concatenate([np.full(N - 1, u[0]), u])
        y = [int(np.median(window[k:k + N])) for k in range(len(u))]
        write("median_q16_%d.txt" % N, "N T | per sample: u_raw y_raw (q16_16)",
              [str(N), g(T)], [[str(p), str(q)] for p, q in zip(u, y)])


# ---------------------------------------------------------------- 1-euro (from the paper)
class LowPassFilter:
    def __init__(self):
        self.first_time = True
        self.hatxprev = 0.0

    def filter(self, x, alpha):
        if self.first_time:
            self.first_time = False
            self.hatxprev = x
        hatx = alpha * x + (1.0 - alpha) * self.hatxprev
        self.hatxprev = hatx
        return hatx


def alpha(rate, cutoff):
    tau = 1.0 / (2.0 * math.pi * cutoff)
    te = 1.0 / rate
    return 1.0 / (1.0 + tau / te)


class OneEuroFilter:
    def __init__(self, rate, mincutoff, beta, dcutoff):
        self.first_time = True
        self.rate, self.mincutoff, self.beta, self.dcutoff = rate, mincutoff, beta, dcutoff
        self.xfilt, self.dxfilt = LowPassFilter(), LowPassFilter()

    def filter(self, x):
        if self.first_time:
            self.first_time = False
            dx = 0.0
        else:
            dx = (x - self.xfilt.hatxprev) * self.rate
        edx = self.dxfilt.filter(dx, alpha(self.rate, self.dcutoff))
        cutoff = self.mincutoff + self.beta * abs(edx)
        return self.xfilt.filter(x, alpha(self.rate, cutoff)), edx


ONE_EURO_CASES = [(1.0, 0.007, 1.0, 1e-3), (0.5, 0.5, 2.0, 1e-2), (10.0, 0.0, 1.0, 1e-3), (3.0, 2.0, 5.0, 1e-3)]


def one_euro():
    for i, (mc, beta, dc, T) in enumerate(ONE_EURO_CASES):
        u = test_signal(2000, T, 500 + i)
        f = OneEuroFilter(1.0 / T, mc, beta, dc)
        rows = []
        for x in u:
            y, edx = f.filter(x)
            rows.append([g(x), g(y), g(edx)])
        write("one_euro_%d.txt" % i, "min_cutoff beta d_cutoff T | per sample: u x dx_hat",
              [g(mc), g(beta), g(dc), g(T)], rows)


# ---------------------------------------------------------------- ESDS, forward Euler
ESDS_CASES = [(200.0, 1e-3, 0.0), (50.0, 1e-2, 0.0), (200.0, 1e-3, 0.02)]


def esds_euler():
    for i, (F, T, noise) in enumerate(ESDS_CASES):
        n = 1500
        t = np.arange(n) * T
        u = np.where(t >= 0.05, 1.0, 0.0)
        if noise:
            u = u + noise * np.random.RandomState(600 + i).standard_normal(n)
        x1 = x2 = 0.0
        rows = []
        for uk in u:
            sigma = 2.0 * F * (x1 - uk) + abs(x2) * x2
            s = 1.0 if sigma > 0 else (-1.0 if sigma < 0 else 0.0)
            x1, x2 = x1 + T * x2, x2 - T * F * s
            rows.append([g(uk), g(x1), g(x2)])
        write("esds_euler_%d.txt" % i, "F T | per sample: u x1 x2  (forward Euler of (1), from rest at 0)",
              [g(F), g(T)], rows)


def esds_rk4():
    for i, (F, T, noise) in enumerate(ESDS_CASES):
        n = 1500
        t = np.arange(n) * T
        u = np.where(t >= 0.05, 1.0, 0.0)
        if noise:
            u = u + noise * np.random.RandomState(700 + i).standard_normal(n)

        def accel(x1, x2, uk):
            sigma = 2.0 * F * (x1 - uk) + abs(x2) * x2
            return -F if sigma > 0 else (F if sigma < 0 else 0.0)

        h2, h6 = T / 2.0, T / 6.0
        x1 = x2 = 0.0
        rows = []
        for uk in u:
            v1 = x2
            a1 = accel(x1, v1, uk)
            v2 = x2 + h2 * a1
            a2 = accel(x1 + h2 * v1, v2, uk)
            v3 = x2 + h2 * a2
            a3 = accel(x1 + h2 * v2, v3, uk)
            v4 = x2 + T * a3
            a4 = accel(x1 + T * v3, v4, uk)
            x1, x2 = x1 + h6 * (v1 + 2.0 * v2 + 2.0 * v3 + v4), x2 + h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
            rows.append([g(uk), g(x1), g(x2)])
        write("esds_rk4_%d.txt" % i, "F T | per sample: u x1 x2  (RK4 of (1), from rest at 0)",
              [g(F), g(T)], rows)


if __name__ == "__main__":
    butterworth()
    butterworth_fixed()
    median()
    one_euro()
    esds_euler()
    esds_rk4()
