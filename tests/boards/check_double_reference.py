#!/usr/bin/env python3
"""The firmware's outputs against algorithm (21) of the paper, evaluated as written (x2 in units
per second, F and T separate, no rescaling) in double precision: an independent reference, not
the core's code. Reads the samples from boards/common/gen_scenarios.py (imported, so both see
the same data) and the firmware's qsmf-out.bin (value, derivative per step).

  float policy: the samples are the float32 values the firmware got; samples the float filter
                refuses (NaN, Inf, |u| > FLT_MAX/4) hold the state here too.
  q16_16 policy: the samples are the raw Q16.16 values / 2^16.
The error bound is relative to the scenario's scale (the reference's largest |x1|, at least 1):
  |x1_fw - x1_ref| <= tol_value * scale, |x2_fw - x2_ref| <= tol_derivative * (scale / T)
usage: check_double_reference.py --gen GEN.py --out qsmf-out.bin --policy float|q16_16
"""
import argparse
import importlib.util
import math
import struct
import sys

FLT_MAX = struct.unpack("<f", struct.pack("<I", 0x7F7FFFFF))[0]

# Stated bounds (the README quotes them), about 20x what was seen: float single precision
# against double over 2000 steps (seen 4.7e-7, 3e-8); q16_16: c quantised to 2^-S and the
# output rounded to 2^-16 (seen 2e-6, 5e-8).
BOUNDS = {"float": (1e-5, 1e-6), "q16_16": (5e-5, 1e-6)}


def gsat(a, z, b):
    return b if z > b else (a if z < a else z)


def sgn(x):
    return (x > 0) - (x < 0)


def qsmf21(samples, F, alpha, T, x0, accept):
    x1, x2 = x0, 0.0
    out = []
    for u in samples:
        if accept(u):
            d = x1 - u
            x2s = sgn(d) * (F * T - math.sqrt(F * F * T * T + 2.0 * F * abs(d)))  # (21a)
            x2 = x2 - gsat(gsat(-alpha * T * F, x2, -T * F), x2 - x2s,
                           gsat(T * F, x2, alpha * T * F))                          # (21b)
            x1 = T * x2 + x1                                                       # (21c)
        out.append((x1, x2))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--gen", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--policy", choices=["float", "q16_16"], required=True)
    a = ap.parse_args()
    spec = importlib.util.spec_from_file_location("gen_scenarios", a.gen)
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)

    if a.policy == "float":
        scen = [gen.ultrasonic(), gen.encoder(), gen.extreme_float()]
        fmt = "<f"
        def samples(s):
            return [gen.f32(x) for x in s["samples"]]
        def accept(u):
            return math.isfinite(u) and abs(u) <= FLT_MAX / 4.0
        def x0(s):
            return gen.f32(s.get("x0", 0.0))
    else:
        scen = [gen.ultrasonic(), gen.encoder(), gen.extreme_fixed()]
        fmt = "<i"
        def samples(s):
            raw = s["raw"] if "raw" in s else [gen.q16_raw(x) for x in s["samples"]]
            return [r / 65536.0 for r in raw]
        def accept(u):
            return True
        def x0(s):
            return gen.q16_raw(s.get("x0", 0.0)) / 65536.0

    data = open(a.out, "rb").read()
    words = [struct.unpack(fmt, data[i:i + 4])[0] for i in range(0, len(data), 4)]
    if a.policy == "q16_16":
        words = [w / 65536.0 for w in words]
    tol_v, tol_d = BOUNDS[a.policy]
    at, ok = 0, True
    for s in scen:
        if a.policy == "q16_16" and s["name"] == "extreme_fixed":
            at += 2 * len(s["raw"])  # saturates by design: the double filter does not
            continue
        u = samples(s)
        ref = qsmf21(u, s["F"], s["alpha"], s["T"], x0(s), accept)
        scale = max([1.0] + [abs(x1) for x1, _ in ref])
        worst_v = worst_d = 0.0
        for k, (r1, r2) in enumerate(ref):
            if at + 1 >= len(words):
                print(f"FAIL: {a.out} ends inside scenario {s['name']}")
                return 1
            worst_v = max(worst_v, abs(words[at] - r1) / scale)
            worst_d = max(worst_d, abs(words[at + 1] - r2) / (scale / s["T"]))
            at += 2
        good = worst_v <= tol_v and worst_d <= tol_d
        ok &= good
        print(f"{'ok  ' if good else 'FAIL'} {a.policy} {s['name']}: max |x1 - ref| = "
              f"{worst_v:.3g} x scale (bound {tol_v:g}), max |x2 - ref| = {worst_d:.3g} x "
              f"scale/T (bound {tol_d:g}); scale {scale:g}")
    if at != len(words):
        print(f"FAIL: {a.out} has {len(words) - at} words beyond the scenarios")
        return 1
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
