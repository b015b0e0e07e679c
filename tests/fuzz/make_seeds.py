#!/usr/bin/python3
"""Writes the seed corpora under tests/fuzz/corpus/<target>/ (committed; rerun after editing).

Seeds are the inputs a fuzzer should start from: valid cases the code under test handles in
full, and the known boundaries. libFuzzer mutates them; the ctest replay runs them as they are.
Each target's layout is documented at the top of its fuzz_<target>.cpp.
"""
import math
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data, where="corpus"):
    d = os.path.join(HERE, where, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def filter_seeds():
    t = "filter"
    d = lambda *xs: b"".join(struct.pack("<d", x) for x in xs)
    f = lambda *xs: b"".join(struct.pack("<f", x) for x in xs)
    step = [0.0] * 5 + [1.0] * 40
    impulses = [0.0, 0.0, 5.0, 0.0, -5.0, 0.0, 0.0, 1e6, 0.0]
    noisy = [math.sin(0.01 * k) + (0.3 if k % 7 == 0 else 0.0) for k in range(120)]
    bad = [math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, -0.0, 1.0]
    paper = (200.0, 4.0, 0.001)
    # double and float, at rest and with reset
    write(t, "double_step", bytes([0]) + d(*paper) + d(*step))
    write(t, "double_impulses", bytes([0]) + d(*paper) + d(*impulses))
    write(t, "double_noisy", bytes([0]) + d(200.0, 1.0, 0.001) + d(*noisy))
    write(t, "double_bad_samples", bytes([0]) + d(*paper) + d(*bad))
    write(t, "double_reset", bytes([8]) + d(*paper) + d(3.0, -100.0) + d(*step))
    write(t, "double_huge_c", bytes([0]) + d(1e300, 1.0, 1e4) + d(1e300, -4e307, 4e307, 0.0))
    write(t, "double_tiny_T", bytes([0]) + d(1.7e308, 1.0, 1e-154) + d(4e307, -4e307, 4e307))
    write(t, "float_step", bytes([1]) + f(*paper) + f(*step))
    write(t, "float_bad_samples", bytes([1]) + f(*paper) + f(*[x if abs(x) < 3e38 or math.isinf(x) or math.isnan(x) else 3e38 for x in bad]))
    write(t, "float_reset", bytes([9]) + f(*paper) + f(1.0, 50.0) + f(*noisy))
    # fixed point: params as double, samples as raw integers of the type
    q = lambda fmt, frac, xs: b"".join(struct.pack(fmt, max(min(round(x * (1 << frac)), (1 << (8 * struct.calcsize(fmt) - 1)) - 1), -(1 << (8 * struct.calcsize(fmt) - 1)))) for x in xs)
    ext32 = struct.pack("<iiiiii", 2**31 - 1, -2**31, 2**31 - 1, -2**31, 0, 2**31 - 1)
    ext16 = struct.pack("<hhhhhh", 2**15 - 1, -2**15, 2**15 - 1, -2**15, 0, 2**15 - 1)
    for mode, name, fmt, frac in ((2, "q16_16", "<i", 16), (3, "q8_24", "<i", 24), (4, "q24_8", "<i", 8), (5, "q1_15", "<h", 15)):
        ext = ext16 if fmt == "<h" else ext32
        write(t, f"{name}_step", bytes([mode]) + d(*paper) + q(fmt, frac, [0.0] * 5 + [0.5] * 40))
        write(t, f"{name}_noisy", bytes([mode]) + d(*paper) + q(fmt, frac, [0.5 * x for x in noisy]))
        write(t, f"{name}_extremes", bytes([mode]) + d(*paper) + ext * 20)
        write(t, f"{name}_reset_extremes", bytes([mode | 8]) + d(2000.0, 8.0, 0.01) + ext[: 2 * struct.calcsize(fmt)] + ext * 10)
    # variable period (free step with dt)
    dts = [0.001, 0.001, 0.002, 0.0005, 0.0, -0.001, math.nan, math.inf, 3600.0, 5e-324, 0.001]
    write(t, "double_dt", bytes([6]) + d(*paper) + b"".join(d(1.0, x) for x in dts))
    write(t, "double_dt_equal_T", bytes([6]) + d(*paper) + b"".join(d(u, 0.001) for u in step))
    write(t, "float_dt", bytes([7]) + f(*paper) + b"".join(f(1.0, x) for x in dts))


def filter_known_bugs():
    """Inputs that break an invariant of the current core (found by the fuzzer, minimised by
    hand): kept out of the replayed corpus until fixed, then moved into corpus/filter/."""
    t = "filter"
    d = lambda *xs: b"".join(struct.pack("<d", x) for x in xs)
    f = lambda *xs: b"".join(struct.pack("<f", x) for x in xs)
    kb = lambda name, data: write(t, name, data, "known-bugs")
    # step(u, dt): a denormal dt passes the dt > 0 and F*dt*dt > 0 checks but 1/dt is +Inf.
    kb("dt_denormal_inv_dt_inf", bytes([6]) + d(1e308, 1.0, 1.0) + d(1.0, 4e-309, 2.0, 4e-309))
    # validate() accepts c = F*T^2 = 1e308; x1 + v' then overflows to +-Inf.
    kb("c_near_max_x1_inf", bytes([0]) + d(1e300, 1.0, 1e4) + d(*[4e307, -4e307] * 4))
    # reset(x1, x2) accepts any finite x2; x2*T = -1.5e36 per sample, decelerating by alpha*c =
    # 8e9 per sample, runs x1 past FLT_MAX.
    kb("reset_huge_velocity_x1_inf", bytes([9]) + f(200.0, 4.0, 3156.0) + f(0.0, -4.69e32) + f(*[0.0] * 300))
    # FixedCoeffs: T >= 2^31 s with Guard = 0 (q8_24) reaches T_raw = uint32_t(T * 2^0 + 0.5):
    # float-to-integer overflow, undefined behaviour (UBSan: float-cast-overflow).
    kb("q8_24_huge_T_cast_ub", bytes([3]) + d(4.20928e-318, 4.0, 8.786947356069198e158) + struct.pack("<i", 0))


TARGETS = {"filter": filter_seeds, "filter-known-bugs": filter_known_bugs}

if __name__ == "__main__":
    for name in sys.argv[1:] or TARGETS:
        TARGETS[name]()
