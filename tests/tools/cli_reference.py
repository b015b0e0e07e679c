"""Independent references for the qsmf-filter CLI tests (written from the paper and the core's
documented scaling, not from the CLI's output).

- qsmf_paper:      algorithm (21) evaluated exactly as the paper writes it, in double.
- qsmf_identity:   the same step rewritten with v = T*x2 and c = F*T^2 (design.md's identity),
                   with the C++ core's order of operations, so that IEEE arithmetic gives the same
                   bits in double (Python float) and float (numpy.float32).
- qsmf_fixed:      the Q-format step in exact integers (Python ints, math.isqrt), following the
                   "Scaling and overflow" comment of core/include/qsmf/fixed_filter.hpp.
- nearest_float32: correct rounding of a decimal string to float, as strtof does.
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
    out = []
    for u in us:
        d = x1 - u
        x2s = sgn(d) * (F * T - math.sqrt(F * F * T * T + 2 * F * abs(d)))
        x2 = x2 - gsat(gsat(-alpha * T * F, x2, -T * F), x2 - x2s, gsat(T * F, x2, alpha * T * F))
        x1 = T * x2 + x1
        out.append((x1, x2))
    return out


def qsmf_identity(us, F, alpha, T, x1, x2, R=float):
    """The core's step, operation for operation, in number type R (float or numpy.float32).
    Samples beyond max/4 or not finite are refused: the state holds (the documented behaviour)."""
    F, alpha, T, x1, x2 = R(F), R(alpha), R(T), R(x1), R(x2)
    two = R(2)
    zero = R(0)
    c = F * T * T
    two_c = two * c
    c2 = c * c
    ac = alpha * c
    inv_T = R(1) / T
    limit = (np.finfo(np.float32).max if R is np.float32 else np.finfo(np.float64).max) / 4
    sqrt = np.sqrt if R is np.float32 else math.sqrt
    out = []
    rejected = 0
    for u in us:
        u = R(u)
        if not abs(u) <= limit:
            rejected += 1
            out.append((x1, x2))
            continue
        d = x1 - u
        ad = -d if d < zero else d
        m = c - sqrt(c2 + two_c * ad)
        vstar = -m if d < zero else (m if d > zero else zero)
        v = x2 * T
        lo = gsat(-ac, v, -c)
        hi = gsat(c, v, ac)
        vn = v - gsat(lo, v - vstar, hi)
        x1 = x1 + vn
        x2 = vn * inv_T
        out.append((x1, x2))
    return out, rejected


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


def round_shift(x, n):
    return x if n == 0 else (x + (1 << (n - 1))) >> n


def qsmf_fixed(us, F, alpha, T, q, x0=None, v0=None):
    """Returns [(x1_raw, x2_raw)] per sample; us are doubles (converted with from_double). With x0
    None the state starts at the first sample with zero derivative (reset(u0))."""
    guard = 0 if q.frac >= 24 else 24 - q.frac
    scale = q.frac + guard
    cr = F * T * T * float(1 << scale)
    acr = alpha * cr
    assert cr + acr < float(1 << 30) and cr >= 15.5, "parameters outside the fixed format"
    c = int(cr + 0.5)
    ac = int(acr + 0.5)
    c2 = c * c
    two_c = 2 * c
    w = 0x7FFFFFFF + ac + c
    dmax = (w * w - c2 + two_c - 1) // two_c
    k, inv = 0, 1.0 / T
    while k < 62 and inv * 2.0 < 2147483647.0:
        inv *= 2.0
        k += 1
    while k > -62 and inv >= 2147483647.0:
        inv *= 0.5
        k -= 1
    inv_T = int(inv + 0.5)
    kt, t = 0, T
    while kt < 62 and t * 2.0 < 2147483647.0:
        t *= 2.0
        kt += 1
    T_raw = int(t + 0.5)
    x1_max, x1_min, v_max = q.raw_max << guard, q.raw_min << guard, 0x7FFFFFFF

    def sat(x, lo, hi):
        return lo if x < lo else (hi if x > hi else x)

    started = x0 is not None
    x1 = (q.from_double(x0) << guard) if started else 0
    v = sat(round_shift(q.from_double(v0 or 0.0) * T_raw, kt - guard), -v_max, v_max) if started else 0
    out = []
    for u in us:
        if not math.isfinite(u):
            out.append(None)  # the CLI refuses it; the caller expects the held output
            continue
        ur = q.from_double(u)
        if not started:
            x1, v, started = ur << guard, 0, True
        d = x1 - (ur << guard)
        a = c2 + two_c * min(abs(d), dmax)
        m = c - math.isqrt(a)
        vstar = -m if d < 0 else (m if d > 0 else 0)
        lo = gsat(-ac, v, -c)
        hi = gsat(c, v, ac)
        vn = sat(v - gsat(lo, v - vstar, hi), -v_max, v_max)
        x1 = sat(x1 + vn, x1_min, x1_max)
        v = vn
        x2 = sat(round_shift(v * inv_T, guard + k), q.raw_min, q.raw_max)
        out.append((round_shift(x1, guard), x2))
    return out
