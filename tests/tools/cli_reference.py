"""Independent references for the qsmf-filter CLI tests (written from the paper and the core's
documented scaling, not from the CLI's output).

- qsmf_paper:      algorithm (21) evaluated exactly as the paper writes it, in double; samples
                   that are not finite or beyond max/4 are refused and the state holds.
- nearest_float32: correct rounding of a decimal string to float, as strtof does.
- QFormat:         Q<bits, frac> rounding and saturation of a double (Q::from_double's rule).
- comparators:     ESDS with forward Euler and with RK4 from (1)-(2), scipy's Butterworth, numpy's median,
                   the 1-euro filter as its paper writes it, and the constant-velocity Kalman
                   filter in matrix form with scipy's steady-state Riccati gain.
The C++ core rearranges (21) for speed and precision, so the CLI's output agrees with these
within rounding (tolerances are in the tests); what the CLI itself must get exactly right (the
digits it prints, the exact decimal of a fixed-point value, starting and holding) is checked
exactly.
"""
from fractions import Fraction
import math

import numpy as np


def gsat(a, z, b):
    return b if z > b else (a if z < a else z)


def sgn(x):
    return (x > 0) - (x < 0)


def qsmf_paper(us, F, alpha, T, x1, x2):
    """(21a)-(21c) as written; returns [(x1, x2)] per sample."""
    limit = np.finfo(np.float64).max / 4
    out = []
    for u in us:
        if not abs(u) <= limit:
            out.append((x1, x2))
            continue
        d = x1 - u
        x2s = sgn(d) * (F * T - math.sqrt(F * F * T * T + 2 * F * abs(d)))
        x2 = x2 - gsat(gsat(-alpha * T * F, x2, -T * F), x2 - x2s, gsat(T * F, x2, alpha * T * F))
        x1 = T * x2 + x1
        out.append((x1, x2))
    return out


def nearest_float32(text):
    """The float nearest to the decimal text (ties to even), i.e. what strtof returns."""
    exact = Fraction(text)
    guess = np.float32(float(exact))
    best = guess
    for cand in (np.nextafter(guess, np.float32(-np.inf)), guess, np.nextafter(guess, np.float32(np.inf))):
        err, best_err = abs(Fraction(float(cand)) - exact), abs(Fraction(float(best)) - exact)
        if err < best_err or (err == best_err and (int(cand.view(np.uint32)) & 1) == 0):
            best = cand
    return best


# ---- fixed point ---------------------------------------------------------------------------------

class QFormat:
    def __init__(self, bits, frac):
        self.bits, self.frac = bits, frac
        self.raw_max = (1 << (bits - 1)) - 1
        self.raw_min = -self.raw_max - 1

    def from_double(self, x):
        scaled = x * float(1 << self.frac)
        if scaled != scaled:
            return 0
        if scaled >= float(self.raw_max):
            return self.raw_max
        if scaled <= float(self.raw_min):
            return self.raw_min
        r = scaled - 0.5 if scaled < 0 else scaled + 0.5
        return int(r)  # truncation toward zero, as the C++ cast


# ---- comparators ---------------------------------------------------------------------------------

def esds_euler(us, F, T, x1, x2):
    """ESDS (1)-(2) with forward Euler: derivatives at the state before the step, u(k) held."""
    two_F, TF = 2.0 * F, T * F
    out = []
    for u in us:
        sigma = two_F * (x1 - u) + abs(x2) * x2
        s = 1.0 if sigma > 0 else (-1.0 if sigma < 0 else 0.0)
        x1, x2 = x1 + T * x2, x2 - TF * s
        out.append((x1, x2))
    return out


def esds_rk4(us, F, T, x1, x2):
    """ESDS (1)-(2) with classical RK4 over each period, u(k) held: k1..k4 of f(x1, x2) =
    (x2, -F sgn(2F (x1 - u) + |x2| x2)), x += T/6 (k1 + 2 k2 + 2 k3 + k4)."""
    two_F, half_T, sixth_T = 2.0 * F, T / 2.0, T / 6.0

    def accel(a, b, u):
        sigma = two_F * (a - u) + abs(b) * b
        return -F if sigma > 0 else (F if sigma < 0 else 0.0)
    out = []
    for u in us:
        v1 = x2
        a1 = accel(x1, v1, u)
        v2 = x2 + half_T * a1
        a2 = accel(x1 + half_T * v1, v2, u)
        v3 = x2 + half_T * a2
        a3 = accel(x1 + half_T * v2, v3, u)
        v4 = x2 + T * a3
        a4 = accel(x1 + T * v3, v4, u)
        x1, x2 = x1 + sixth_T * (v1 + 2.0 * v2 + 2.0 * v3 + v4), x2 + sixth_T * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        out.append((x1, x2))
    return out


def butterworth(us, fc, T, u0):
    """scipy's 2nd-order Butterworth, started in the steady state for u0; x2 = backward difference."""
    from scipy import signal
    b, a = signal.butter(2, fc, fs=1.0 / T)
    y, _ = signal.lfilter(b, a, us, zi=signal.lfilter_zi(b, a) * u0)
    prev = np.concatenate(([u0], y[:-1]))
    return list(zip(y, (y - prev) / T))


def running_median(us, N, T, u0):
    """numpy median of the last N samples, the window filled with u0 before the first one."""
    padded = np.concatenate((np.full(N - 1, u0), np.asarray(us, dtype=float)))
    y = np.array([np.median(padded[k:k + N]) for k in range(len(us))])
    prev = np.concatenate(([u0], y[:-1]))
    return list(zip(y, (y - prev) * (1.0 / T)))


def one_euro(us, min_cutoff, beta, d_cutoff, T):
    """The 1-euro filter as Casiez et al. (CHI 2012) write it: alpha = 1 / (1 + tau/T),
    tau = 1 / (2 pi fc); the first sample initialises x = u, dx = 0. Returns (x, the backward
    difference of x per second), the pair qsmf-filter prints (dx itself only steers the cutoff)."""
    def alpha(fc):
        tau = 1.0 / (2.0 * math.pi * fc)
        return 1.0 / (1.0 + tau / T)
    x, dx = us[0], 0.0
    out = [(x, 0.0)]
    for u in us[1:]:
        d = (u - x) / T
        dx = dx + alpha(d_cutoff) * (d - dx)
        x_prev = x
        x = x + alpha(min_cutoff + beta * abs(dx)) * (u - x)
        out.append((x, (x - x_prev) / T))
    return out


def gated_kalman_cv(us, x1s, ratio, T, gate):
    """kalman_cv's filter, started at (us[0], 0), that takes u only where |u - x1| <= gate (x1
    qsmf's output after that sample) and otherwise predicts alone. Returns ((position, velocity)
    per sample, the number of samples outside the gate)."""
    from scipy import linalg
    A = np.array([[1.0, T], [0.0, 1.0]])
    G = np.array([[T * T / 2.0], [T]])
    H = np.array([[1.0, 0.0]])
    P = linalg.solve_discrete_are(A.T, H.T, ratio ** 2 * (G @ G.T), np.array([[1.0]]))
    K = ((P @ H.T) / (H @ P @ H.T + 1.0)).ravel()
    x = np.array([us[0], 0.0])
    out, coasted = [], 0
    for u, x1 in zip(us, x1s):
        xp = A @ x
        if abs(u - x1) <= gate:
            x = xp + K * (u - xp[0])
        else:
            x = xp
            coasted += 1
        out.append((x[0], x[1]))
    return out, coasted


def kalman_cv(us, ratio, T, u0):
    """The constant-velocity Kalman filter (white acceleration of sigma_a = ratio sigma_n held over
    each period) with its steady-state gain from scipy.linalg.solve_discrete_are, started at
    (u0, 0): the first sample then leaves it there. Returns (position, velocity) per sample."""
    from scipy import linalg
    A = np.array([[1.0, T], [0.0, 1.0]])
    G = np.array([[T * T / 2.0], [T]])
    H = np.array([[1.0, 0.0]])
    P = linalg.solve_discrete_are(A.T, H.T, ratio ** 2 * (G @ G.T), np.array([[1.0]]))
    K = ((P @ H.T) / (H @ P @ H.T + 1.0)).ravel()
    x = np.array([u0, 0.0])
    out = []
    for u in us:
        xp = A @ x
        x = xp + K * (u - xp[0])
        out.append((x[0], x[1]))
    return out
