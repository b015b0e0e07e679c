#!/usr/bin/python3
"""Would a fixed-point KalmanCV hold its accuracy? (issue 23, item 1's "fixed point if it holds
its accuracy"): the constant-velocity Kalman filter with Kalata's gains (qsmf/comparators/
kalman_cv.hpp) in double against two fixed-point versions on the same Q16.16 samples, at the
tracking index Lambda = ratio T^2 that is best for the double filter (a grid of half decades that
sees the truth), on three signals under Gaussian noise:
  Q16.16     x, v (per sample) and the gains alpha, beta in Q16.16, 32x32 -> 64-bit products
             shifted back by 16 (what the core's Q16.16 filters use);
  Q16.48     x and v with 48 fraction bits in 64 bits, gains in Q0.32 (64x32-bit products).
Prints each one's velocity RMSE against the truth and its RMS deviation from the double filter.

  /usr/bin/python3 tools/kalman-fixed-point.py
"""
import numpy as np


def gains(lam):
    s = 2 * lam / (np.sqrt(lam * lam + 8 * lam) + lam)
    return s * (2 - s), 2 * s * s


def run_double(u, a, b):
    x, v, out = u[0], 0.0, np.empty(len(u))
    for k, y in enumerate(u):
        if k:
            p = x + v
            r = y - p
            x, v = p + a * r, v + b * r
        out[k] = v
    return out


def run_q16(u_raw, a, b):
    A, B = int(round(a * 65536)), int(round(b * 65536))
    x, v, out = int(u_raw[0]), 0, np.empty(len(u_raw))
    for k, y in enumerate(u_raw):
        if k:
            p = x + v
            r = int(y) - p
            x, v = p + ((A * r) >> 16), v + ((B * r) >> 16)
        out[k] = v / 65536.0
    return out


def run_q48(u_raw, a, b):
    A, B = int(round(a * 2**32)), int(round(b * 2**32))
    x, v, out = int(u_raw[0]) << 32, 0, np.empty(len(u_raw))
    for k, y in enumerate(u_raw):
        if k:
            p = x + v
            r = (int(y) << 32) - p
            x, v = p + ((A * (r >> 16)) >> 16), v + ((B * (r >> 16)) >> 16)
        out[k] = v / 2.0**48
    return out


def main():
    rng = np.random.default_rng(1)
    print("| signal | best Lambda | beta | double | Q16.16 | its deviation | Q16.48 | its deviation |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for name, T, n, f, amp, sig in [("ultrasonic, cm at 10 ms", 0.01, 3000, 0.2, 15.0, 0.3),
                                     ("encoder angle, deg at 1 ms", 0.001, 20000, 0.5, 90.0, 0.05),
                                     ("slow encoder angle, deg at 1 ms", 0.001, 20000, 0.05, 20.0, 0.02)]:
        t = np.arange(n) * T
        truth_d = amp * 2 * np.pi * f * np.cos(2 * np.pi * f * t)
        u = 40 + amp * np.sin(2 * np.pi * f * t) + sig * rng.standard_normal(n)
        u_raw = np.round(u * 65536).astype(np.int64)
        uq = u_raw / 65536.0
        skip = n // 10
        err = lambda z: np.sqrt(np.mean((z[skip:] - truth_d[skip:]) ** 2))
        _, l = min((err(run_double(uq, *gains(10**l)) / T), l) for l in np.arange(-9, 1.01, 0.5))
        a, b = gains(10**l)
        d, q16, q48 = (run(x, a, b) / T for run, x in ((run_double, uq), (run_q16, u_raw), (run_q48, u_raw)))
        dev = lambda z: np.sqrt(np.mean((z[skip:] - d[skip:]) ** 2))
        print("| %s | 1e%.1f | %.2e | %.4g | %.4g | %.3g | %.4g | %.3g |"
              % (name, l, b, err(d), err(q16), dev(q16), err(q48), dev(q48)))


if __name__ == "__main__":
    main()
