#!/usr/bin/env python3
"""Writes scenarios.hpp: the sensor recordings the firmware replays, as const arrays.

The same script runs in the host build (the tests' reference side) and in each cross build (the
firmware side), so both filter exactly the same samples. Pure Python and a hand-written
splitmix64 generator: no numpy, and the noise does not depend on a library's random stream.

Scenarios (T is the sensor's sampling period):
  ultrasonic  distance in m at 50 Hz: a target moving 1.2..1.8 m, 2 mm noise, 1 mm echo-timer
              quantization, and dropouts: no echo (reads the 4 m maximum range) or a near echo.
  encoder     shaft angle in rad at 1 kHz from a 4096-count encoder: a velocity ramp up, hold, and
              down, with an impulse (a 3-sample glitch of +60 counts) the derivative must not follow.
  extreme     per policy: q16_16 steps between the format's raw_min and raw_max from a start
              near the top (v and x1 saturate); float steps to +-FLT_MAX/4 plus samples the filter must refuse (NaN,
              +-Inf, beyond FLT_MAX/4).
Each scenario also names the gate of the float firmware's gated stage (gated_channel.hpp), in
its input units, chosen so that its samples take both of the stage's branches.
usage: gen_scenarios.py OUT.hpp
"""
import math
import struct
import sys

MASK64 = (1 << 64) - 1


class SplitMix64:
    def __init__(self, seed):
        self.s = seed & MASK64

    def next(self):
        self.s = (self.s + 0x9E3779B97F4A7C15) & MASK64
        z = self.s
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def uniform(self):  # [0, 1) with 53 bits
        return (self.next() >> 11) / float(1 << 53)

    def gauss(self):  # Irwin-Hall(12) - 6: unit variance, no transcendental functions needed
        return sum(self.uniform() for _ in range(12)) - 6.0


def tri(x):  # triangle wave of period 1, range [-1, 1]: motion without libm's sin
    x -= math.floor(x)
    return 4.0 * x - 1.0 if x < 0.5 else 3.0 - 4.0 * x


def ultrasonic(n=2000):
    rng = SplitMix64(0x5EED0001)
    T = 0.02
    out = []
    for k in range(n):
        truth = 1.5 + 0.3 * tri(k * T / 8.0)
        x = round((truth + 0.002 * rng.gauss()) * 1000.0) / 1000.0  # 1 mm timer resolution
        r = rng.uniform()
        if r < 0.04:
            x = 4.0  # no echo: the sensor reports its maximum range
        elif r < 0.06:
            x = 0.25 + 0.1 * rng.uniform()  # spurious near echo
        out.append(x)
    # gate 5 cm: 25 noise sigmas; a dropout (4 m) or a near echo lies over 1 m from x1.
    return dict(name="ultrasonic", F=2.0, alpha=4.0, T=T, gate=0.05, samples=out)


def encoder(n=2000):
    T = 0.001
    counts_per_rad = 4096.0 / (2.0 * math.pi)
    theta = 0.0
    out = []
    for k in range(n):
        t = k * T
        w = 40.0 * min(t / 0.5, 1.0) if t < 1.2 else max(40.0 - 80.0 * (t - 1.2), -8.0)
        theta += w * T
        counts = math.floor(theta * counts_per_rad)
        if 900 <= k < 903:
            counts += 60  # electrical glitch: an impulse in the position
        out.append(counts / counts_per_rad)
    # gate 0.5 rad: qsmf's x1 lags the ramp by up to v^2 / 2F = 2 rad at 40 rad/s (this F is not
    # the tuner's), so the fast part of the run and the glitch lie outside the gate, the slow
    # start and end within it.
    return dict(name="encoder", F=400.0, alpha=4.0, T=T, gate=0.5, samples=out)


Q16_MAX = 0x7FFFFFFF
Q16_MIN = -0x80000000
FLT_MAX = struct.unpack("<f", struct.pack("<I", 0x7F7FFFFF))[0]


def extreme_fixed(n=1200):
    # Starts near the top (x0 = 32000 units) so that x1 reaches raw_max and saturates within the
    # run; c = F T^2 = 1 unit per sample^2 makes the velocity saturate on every big step. c and
    # alpha c + c = 3 units fit every internal scale up to 28 fraction bits.
    levels = [Q16_MAX, Q16_MIN, 0, Q16_MIN, Q16_MAX, Q16_MAX - 1]
    raw = [levels[(k // 200) % len(levels)] for k in range(n)]
    return dict(name="extreme_fixed", F=1.0e6, alpha=2.0, T=0.001, raw=raw, x0=32000.0)


def extreme_float(n=1200):
    big = FLT_MAX / 4.0  # the largest sample the float filter accepts
    levels = [big, -big, 0.0, -big, big, 1.0]
    out = []
    for k in range(n):
        x = levels[(k // 200) % len(levels)]
        j = k % 97
        if j == 13:
            x = float("nan")
        elif j == 41:
            x = float("inf")
        elif j == 67:
            x = -float("inf")
        elif j == 83:
            x = 1.0e38  # beyond FLT_MAX/4: refused
        out.append(x)
    # gate 0.25: the stage refuses every sample beyond max/2^32 (it takes the levels 0 and 1
    # only), and the step 0 -> 1 lies outside the gate for the one sample x1 needs to reach it.
    return dict(name="extreme_float", F=1.0e6, alpha=2.0, T=0.001, gate=0.25, samples=out)


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def float_literal(x):
    x = f32(x)
    if math.isnan(x):
        return "__builtin_nanf(\"\")"
    if math.isinf(x):
        return "__builtin_inff()" if x > 0 else "-__builtin_inff()"
    return x.hex() + "f"


def q16_raw(x):  # round half away from zero, saturate: what Q::from_double does
    s = x * 65536.0
    if s >= Q16_MAX:
        return Q16_MAX
    if s <= Q16_MIN:
        return Q16_MIN
    return int(s + 0.5) if s >= 0 else -int(-s + 0.5)


def array(ctype, name, items, per_line=8):
    lines = [f"inline constexpr {ctype} {name}[] = {{"]
    for i in range(0, len(items), per_line):
        lines.append("  " + ", ".join(items[i:i + per_line]) + ",")
    lines.append("};")
    return "\n".join(lines)


def main():
    out_path = sys.argv[1]
    common = [ultrasonic(), encoder()]
    fixed = common + [extreme_fixed()]
    flt = common + [extreme_float()]
    parts = ["// Generated by boards/common/gen_scenarios.py: do not edit.",
             "#pragma once", "#include <stdint.h>", "", "namespace qsmf_scenarios {", "",
             "template <class S> struct Scenario {", "  const char* name;",
             "  double F, alpha, T;", "  S x0;  // the filter starts at rest at x0 (reset(x0))",
             "  uint32_t n;", "  const S* samples;",
             "  double gate;  // the gated stage's (firmware_main.cpp), in input units", "};", ""]
    for s in flt:
        parts.append(array("float", s["name"] + "_f32", [float_literal(x) for x in s["samples"]]))
    for s in fixed:
        raw = s["raw"] if "raw" in s else [q16_raw(x) for x in s["samples"]]
        # INT32_MIN has no literal of type int32_t: write it as an expression.
        items = ["(-0x7FFFFFFF - 1)" if r == Q16_MIN else str(r) for r in raw]
        parts.append(array("int32_t", s["name"] + "_q16", items))
    def x0(s, suffix):
        v = s.get("x0", 0.0)
        return float_literal(v) if suffix == "_f32" else str(q16_raw(v))

    def table(ctype, suffix, lst):
        rows = [f'  {{"{s["name"]}", {s["F"]!r}, {s["alpha"]!r}, {s["T"]!r}, {x0(s, suffix)}, '
                f'{len(s.get("samples", s.get("raw")))}u, {s["name"]}{suffix}, '
                f'{s.get("gate", 0.0)!r}}},' for s in lst]
        return "\n".join([f"inline constexpr Scenario<{ctype}> {suffix[1:]}_scenarios[] = {{"]
                         + rows + ["};"])
    parts.append(table("float", "_f32", flt))
    parts.append(table("int32_t", "_q16", fixed))
    parts += ["", "}  // namespace qsmf_scenarios", ""]
    text = "\n".join(parts)
    try:
        with open(out_path) as f:
            if f.read() == text:
                return  # unchanged: keep the timestamp so nothing rebuilds
    except OSError:
        pass
    with open(out_path, "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
