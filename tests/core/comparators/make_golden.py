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
  kalman_cv_*.txt          the constant-velocity Kalman filter in matrix form, its steady-state gain
                           from scipy.linalg.solve_discrete_are (not from Kalata's closed form, which
                           the C++ uses; the script asserts the two agree)
  kalman_cv_bounds.txt     the largest sums of |impulse response| of the alpha-beta closed loop over
                           a grid of the gain domain kalman_cv.hpp allows (its overflow argument)

Run with Debian's python3 (numpy, scipy):  /usr/bin/python3 make_golden.py [outdir]
Every file is plain text: lines starting with '#' are comments, the first non-comment line holds
the case's parameters, then one line per sample. Numbers use %.17g (round-trip exact).
"""
import math
import os
import sys

import numpy as np
from scipy import linalg, signal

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


# ---------------------------------------------------------------- Kalman filter, constant velocity
def cv_steady_gain(ratio, T):
    """The steady-state Kalman gain (alpha, beta = K[1] T) of the discrete white-noise-acceleration
    CV model: x' = A x + G w, G = (T^2/2, T), w ~ N(0, sigma_a^2); u = H x + n, n ~ N(0, sigma_n^2),
    sigma_a / sigma_n = ratio (sigma_n = 1). P is the prediction covariance of the DARE."""
    A = np.array([[1.0, T], [0.0, 1.0]])
    G = np.array([[T * T / 2.0], [T]])
    Q = (ratio ** 2) * (G @ G.T)
    H = np.array([[1.0, 0.0]])
    P = linalg.solve_discrete_are(A.T, H.T, Q, np.array([[1.0]]))
    K = (P @ H.T) / (H @ P @ H.T + 1.0)
    alpha, beta = K[0, 0], K[1, 0] * T
    # Kalata's tracking index: beta^2 / (1 - alpha) = Lambda^2 and the closed form agree.
    lam = ratio * T * T
    r = (4.0 + lam - math.sqrt(lam * lam + 8.0 * lam)) / 4.0
    assert abs(alpha - (1.0 - r * r)) <= 1e-9 * alpha, (ratio, T, alpha, 1.0 - r * r)
    assert abs(beta - (2.0 * (2.0 - alpha) - 4.0 * math.sqrt(1.0 - alpha))) <= 1e-7 * beta, (ratio, T)
    return alpha, beta


def kalman_run(u, dts, T, gain_of):
    """The Kalman filter in matrix form: predict x = A(dt) x, update with the gain of dt."""
    x = np.zeros(2)
    rows = []
    for uk, dt in zip(u, dts):
        A = np.array([[1.0, dt], [0.0, 1.0]])
        alpha, beta = gain_of(dt)
        K = np.array([alpha, beta / dt])
        xp = A @ x
        x = xp + K * (uk - xp[0])
        rows.append([g(uk), g(dt), g(x[0]), g(x[1])])
    return rows


# (ratio [1/s^2], T, dt pattern): ratio mode, at the period or over a mix of dts (the gains of
# each dt then are the DARE's at that dt); then gains given directly (Benedict-Bordner,
# beta = alpha^2 / (2 - alpha); critically damped, alpha = 1 - th^2, beta = (1 - th)^2; the corner
# of the domain).
KALMAN_RATIO_CASES = [(1e3, 1e-3, None), (1e5, 1e-3, None), (10.0, 1e-2, None), (3e7, 1e-3, None),
                      (1e3, 1e-3, [1.0, 1.0, 2.0, 1.0, 0.5, 3.0])]
KALMAN_GAIN_CASES = [(0.3, 0.09 / 1.7, 1e-3), (0.19, 0.01, 1e-2), (1.0, 2.0 - 2.0 ** -10, 1e-3)]


def kalman_cv():
    i = 0
    for ratio, T, pattern in KALMAN_RATIO_CASES:
        u = test_signal(2000, T, 800 + i)
        dts = [T] * len(u) if pattern is None else [T * pattern[k % len(pattern)] for k in range(len(u))]
        alpha, beta = cv_steady_gain(ratio, T)
        cache = {}

        def gain_of(dt):
            if dt not in cache:
                cache[dt] = cv_steady_gain(ratio, dt)
            return cache[dt]

        write("kalman_cv_%d.txt" % i,
              "ratio alpha beta T | per sample: u dt x1 x2  (CV Kalman, DARE steady-state gains, from rest at 0)",
              [g(ratio), g(alpha), g(beta), g(T)], kalman_run(u, dts, T, gain_of))
        i += 1
    for alpha, beta, T in KALMAN_GAIN_CASES:
        u = test_signal(2000, T, 800 + i)
        write("kalman_cv_%d.txt" % i,
              "ratio alpha beta T | per sample: u dt x1 x2  (alpha-beta tracker, gains given, from rest at 0)",
              [g(0.0), g(alpha), g(beta), g(T)], kalman_run(u, [T] * len(u), T, lambda dt: (alpha, beta)))
        i += 1


def kalman_cv_bounds():
    """sum_k |h_x1(k)| and sum_k |h_v(k)| of x(k) = M x(k-1) + K u(k), M = [[1-a, 1-a], [-b, 1-b]],
    K = (a, b), over a grid of 1e-4 <= a <= 1, 0 < b <= min(4 (1 - sqrt(1 - a))^2, 2 - 2^-10), every
    grid point at once, for 10^6 steps (50 time constants of the slowest, a = 1e-4). Below a = 1e-4
    the loop approaches its continuous-time limit, a second-order system of fixed damping."""
    a_grid = np.concatenate([10.0 ** np.arange(-4, -1, 0.25), np.linspace(0.1, 1.0, 19)])
    fr = np.array([1e-6, 1e-3, 0.01, 0.1, 0.25, 0.5, 0.7, 0.9, 0.99, 1.0])
    a, f = np.meshgrid(a_grid, fr)
    a = a.ravel()
    b = np.minimum(f.ravel() * 4.0 * (1.0 - np.sqrt(1.0 - a)) ** 2, 2.0 - 2.0 ** -10)
    x1, v = a.copy(), b.copy()
    s1, sv = np.abs(x1), np.abs(v)
    for _ in range(1000000):
        x1, v = (1 - a) * (x1 + v), -b * x1 + (1 - b) * v
        s1 += np.abs(x1)
        sv += np.abs(v)
    k1, kv = int(np.argmax(s1)), int(np.argmax(sv))
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "kalman_cv_bounds.txt"), "w") as out:
        out.write("# grid points, steps | then: worst sum |h_x1|, its alpha beta; worst sum |h_v|, its alpha beta\n")
        out.write("%d 1000000\n" % a.size)
        out.write(" ".join(g(x) for x in [s1[k1], a[k1], b[k1], sv[kv], a[kv], b[kv]]) + "\n")


if __name__ == "__main__":
    butterworth()
    butterworth_fixed()
    median()
    one_euro()
    esds_euler()
    esds_rk4()
    kalman_cv()
    kalman_cv_bounds()
