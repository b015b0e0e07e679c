#!/usr/bin/env python3
"""Tests of the qsmf-filter command line: runs the built binary on inputs and checks its output
against the independent references in cli_reference.py (bit for bit where the arithmetic is
IEEE or integer), and its exit status and messages on bad input.

Usage: test_qsmf_filter.py --binary PATH --example PATH [unittest args, e.g. a TestCase name]
"""
import argparse
from fractions import Fraction
import math
import os
import random
import re
import subprocess
import tempfile
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_reference as ref  # noqa: E402

BINARY = None
EXAMPLE = None
GATED_STAGE_STEP = None  # qsmf::GatedStage stepped directly (tests/tools/gated_stage_step.cpp)
QSMF = ["--F", "200", "--alpha", "4", "--T", "0.001"]


def run(args, text):
    p = subprocess.run([BINARY, *args], input=text, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def lines_of(stdout, sep=" "):
    return [tuple(line.split(sep)) for line in stdout.splitlines()]


def noisy_impulsive(n, seed):
    """A step and a ramp with Gaussian noise and 3 % outliers, printed with 17 digits."""
    rng = random.Random(seed)
    us = []
    for k in range(n):
        truth = 0.0 if k < n // 5 else (1.5 if k < n // 2 else 1.5 - 2.0 * (k - n // 2) / n)
        u = truth + rng.gauss(0.0, 0.02)
        if rng.random() < 0.03:
            u = truth + rng.choice((-1, 1)) * rng.uniform(0.3, 3.0)
        us.append(u)
    return us


def read_example():
    with open(EXAMPLE) as f:
        return f.read()


def check_round_trip_double(test, line):
    """Each field is exactly '%.17g' of the double it reads back as."""
    for f in line.split():
        test.assertEqual(f, "%.17g" % float(f), line)


class DoubleTest(unittest.TestCase):
    # Double output against (21) as written: the core's rearranged step agrees within rounding
    # (x1 to ~1e-15 for unit signals; x2 = dx1/T carries 1/T = 1000 times that).
    X1_TOL, X2_TOL = 1e-12, 1e-9

    def check_output(self, args, us, x1, x2, text=None):
        text = text if text is not None else "".join(f"{u!r}\n" for u in us)
        rc, out, err = run(args, text)
        self.assertEqual(rc, 0, err)
        F = float(args[args.index("--F") + 1])
        alpha = float(args[args.index("--alpha") + 1]) if "--alpha" in args else 1.0
        T = float(args[args.index("--T") + 1])
        got = out.splitlines()
        self.assertEqual(len(got), len(us))
        for line in got:
            check_round_trip_double(self, line)
        values = [tuple(float(f) for f in line.split()) for line in got]
        for k, ((g1, g2), (e1, e2)) in enumerate(zip(values, ref.qsmf_paper(us, F, alpha, T, x1, x2))):
            self.assertLessEqual(abs(g1 - e1), self.X1_TOL, f"x1 at sample {k + 1}: {g1!r} vs {e1!r}")
            self.assertLessEqual(abs(g2 - e2), self.X2_TOL, f"x2 at sample {k + 1}: {g2!r} vs {e2!r}")
        return values

    def test_example_from_first_sample(self):
        # Without --x0 the state starts at the first sample with zero derivative: the first output
        # is that sample itself, exactly.
        us = [float(line) for line in read_example().split()]
        out = self.check_output(QSMF, us, us[0], 0.0, text=read_example())
        self.assertEqual(out[0], (us[0], 0.0))

    def test_at_rest_at_zero_like_the_paper(self):
        us = noisy_impulsive(3000, seed=1)
        self.check_output(QSMF + ["--x0", "0", "--v0", "0"], us, 0.0, 0.0)

    def test_x0_v0_set_the_state(self):
        us = noisy_impulsive(500, seed=2)
        self.check_output(QSMF + ["--x0", "0.5", "--v0", "-2"], us, 0.5, -2.0)
        self.check_output(QSMF + ["--x0", "0.25"], us, 0.25, 0.0)  # --v0 defaults to 0
        # The first output already differs between the two starts: the state was really set.
        a = run(QSMF + ["--x0", "0.5", "--v0", "-2"], "0.5\n")[1]
        b = run(QSMF + ["--x0", "0.5"], "0.5\n")[1]
        self.assertNotEqual(a, b)
        self.assertEqual(b, "0.5 0\n")

    def test_step_from_rest_reaches_u_and_stays(self):
        rc, out, _ = run(QSMF + ["--x0", "0", "--v0", "0"], "1\n" * 400)
        self.assertEqual(rc, 0)
        got = [tuple(map(float, l.split())) for l in out.splitlines()]
        settle = 2 * math.sqrt(1 / 200) / 0.001  # continuous-time settling, in samples
        for x1, x2 in got[int(settle) + 10:]:
            self.assertEqual((x1, x2), (1.0, 0.0))
        self.assertLessEqual(max(x1 for x1, _ in got), 1.0)  # no overshoot

    def test_esds_be_is_alpha_one(self):
        us = noisy_impulsive(1000, seed=4)
        text = "".join(f"{u!r}\n" for u in us)
        rc, be, err = run(["--filter", "esds-be", "--F", "200", "--T", "0.001"], text)
        self.assertEqual(rc, 0, err)
        rc, one, err = run(["--F", "200", "--alpha", "1", "--T", "0.001"], text)
        self.assertEqual(rc, 0, err)
        self.assertEqual(be, one)
        self.check_output(["--F", "200", "--alpha", "1", "--T", "0.001"], us, us[0], 0.0)
        rc, four, _ = run(QSMF, text)
        self.assertNotEqual(be, four)

    def test_blank_lines_and_spaces(self):
        us = noisy_impulsive(50, seed=5)
        clean = "".join(f"{u!r}\n" for u in us)
        messy = "\n  \n" + "".join(f" \t{u!r}  \r\n" + ("\n" if k % 7 == 0 else "") for k, u in enumerate(us)) + "\n\n"
        self.assertEqual(run(QSMF, messy)[:2], run(QSMF, clean)[:2])
        self.assertEqual(len(run(QSMF, messy)[1].splitlines()), 50)
        # no newline after the last line
        self.assertEqual(run(QSMF, clean.rstrip("\n"))[:2], run(QSMF, clean)[:2])

    def test_nan_and_inf_are_rejected_and_held(self):
        us = [1, 2, math.nan, -math.inf, math.inf, math.nan, 3]
        rc, out, err = run(QSMF, "1\n2\nnan\n-inf\ninfinity\nNAN\n3\n")
        self.assertEqual(rc, 0, err)
        got = out.splitlines()
        self.assertEqual(len(got), 7)
        self.assertTrue(all(g == got[1] for g in got[2:6]), got)  # held while rejected
        self.assertNotEqual(got[6], got[1])
        for (g1, g2), (e1, e2) in zip([tuple(map(float, l.split())) for l in got],
                                      ref.qsmf_paper(us, 200.0, 4.0, 0.001, 1.0, 0.0)):
            self.assertLessEqual(abs(g1 - e1), self.X1_TOL)
            self.assertLessEqual(abs(g2 - e2), self.X2_TOL)
        self.assertIn("4 samples rejected", err)
        # Huge values (beyond max/4, and strtod's overflow to inf) are refused the same way.
        rc, out, err = run(QSMF, "1\n1e308\n1e999\n1\n")
        self.assertEqual(rc, 0)
        self.assertEqual(out, "1 0\n" * 4)
        self.assertIn("2 samples rejected", err)
        rc, out, err = run(QSMF, "1\n2\n")
        self.assertEqual(err, "")  # nothing to report

    def test_rejected_first_samples_start_at_the_first_good_one(self):
        rc, out, err = run(QSMF, "nan\ninf\n5\n5\n")
        self.assertEqual(rc, 0)
        self.assertEqual(out.splitlines(), ["0 0", "0 0", "5 0", "5 0"])
        self.assertIn("2 samples rejected", err)

    def test_round_trip_of_awkward_values(self):
        # Values whose shortest form needs all 17 digits, subnormals, huge values: the first
        # output is the first sample itself (reset(u0)), so it must read back bit for bit.
        us = [0.1, 1 / 3, -2.0 ** -1074, 5e-324, 2.2250738585072009e-308, 1e300, 123456789.123456789,
              0.30000000000000004, -1.7976931348623157e308 / 8]
        for u in us:
            rc, out, _ = run(QSMF, f"{u!r}\n")
            self.assertEqual(rc, 0)
            self.assertEqual(float(out.split()[0]).hex(), float(u).hex())
            check_round_trip_double(self, out)


class FloatTest(unittest.TestCase):
    def test_float_output(self):
        texts = [f"{u:.9g}" for u in noisy_impulsive(2000, seed=6)]
        rc, out, err = run(QSMF + ["--type", "float", "--x0", "0"], "\n".join(texts) + "\n")
        self.assertEqual(rc, 0, err)
        us = [float(ref.nearest_float32(t)) for t in texts]
        # The reference runs in double with the parameters the float filter really has.
        F, alpha, T = (float(ref.nearest_float32(t)) for t in ("200", "4", "0.001"))
        expected = ref.qsmf_paper(us, F, alpha, T, 0.0, 0.0)
        got = out.splitlines()
        self.assertEqual(len(got), len(expected))
        for k, ((e1, e2), line) in enumerate(zip(expected, got)):
            a, b = (np.float32(x) for x in line.split())
            # %.9g: the text is the shortest-enough form of a float and reads back to it.
            self.assertEqual(line, "%.9g %.9g" % (float(a), float(b)), f"sample {k + 1}")
            # float arithmetic (eps 6e-8) against double: each step's rounding feeds back through
            # the sliding mode (seen here: up to ~2e-5 over 2000 impulsive samples), so x1 within
            # 1e-4 of signals of size ~2; x2 = dx1/T within 2/T times that.
            self.assertLessEqual(abs(float(a) - e1), 1e-4, f"x1 at sample {k + 1}")
            self.assertLessEqual(abs(float(b) - e2), 2e-1, f"x2 at sample {k + 1}")
        rc, out, _ = run(QSMF + ["--type", "float", "--x0", "0"], "1\n" * 400)
        self.assertEqual(out.splitlines()[-1], "1 0")  # settles exactly in float too

    def test_float_parses_samples_with_single_rounding(self):
        # 1 + 2^-24 is a tie between two floats; a little above it strtof rounds up, while
        # strtod-then-cast would round to the double 1 + 2^-24 and then to the even float 1.
        text = "1.000000059604644775390625000000000001"
        rc, out, _ = run(QSMF + ["--type", "float"], text + "\n")
        self.assertEqual(rc, 0)
        self.assertEqual(np.float32(out.split()[0]), ref.nearest_float32(text))
        self.assertNotEqual(ref.nearest_float32(text), np.float32(1.0))


class FixedTest(unittest.TestCase):
    def check_fixed(self, type_name, q, us, extra=(), x0=None, v0=None, F=200.0, alpha=4.0, T=0.001,
                    x1_tol=1e-3, x2_tol=0.1):
        # The derivative is a sample of the same format, so it saturates at the format's range.
        x2_lo, x2_hi = q.raw_min / float(1 << q.frac), q.raw_max / float(1 << q.frac)
        """Output: exact decimals of Q values; within tolerance of the double paper reference run
        on the samples rounded to Q (c = F T^2 is rounded to 2^-24 in the fixed filter, about
        1e-4 relative for F = 200, T = 1 ms, and the output to one LSB)."""
        text = "".join(f"{u!r}\n" for u in us)
        args = ["--F", repr(F), "--alpha", repr(alpha), "--T", repr(T), "--type", type_name, *extra]
        rc, out, err = run(args, text)
        self.assertEqual(rc, 0, err)
        got = out.splitlines()
        self.assertEqual(len(got), len(us))
        lsb = Fraction(1, 1 << q.frac)
        qus = [q.from_double(u) / float(1 << q.frac) if math.isfinite(u) else u for u in us]
        first = next(u for u in qus if math.isfinite(u))
        expected = ref.qsmf_paper(qus, F, alpha, T, first if x0 is None else x0, v0 or 0.0)
        held = ("0", "0")
        for k, (e, line, u) in enumerate(zip(expected, got, us)):
            f = tuple(line.split())
            if not math.isfinite(u):
                self.assertEqual(f, held, f"rejected sample {k + 1} must hold")
                continue
            held = f
            for x in f:  # the exact decimal of raw / 2^frac: a multiple of the LSB, no more digits
                self.assertEqual((Fraction(x) / lsb).denominator, 1, line)
            if "." in f[0]:
                self.assertNotEqual(f[0][-1], "0", line)  # no trailing zeros
            self.assertLessEqual(abs(float(f[0]) - e[0]), x1_tol, f"x1 at sample {k + 1}: {line} vs {e}")
            e2 = min(max(e[1], x2_lo), x2_hi)
            self.assertLessEqual(abs(float(f[1]) - e2), x2_tol, f"x2 at sample {k + 1}: {line} vs {e}")
        return got, err

    def test_q16_16(self):
        self.check_fixed("q16_16", ref.QFormat(32, 16), noisy_impulsive(3000, seed=7))
        rc, out, _ = run(QSMF + ["--type", "q16_16", "--x0", "0"], "1\n" * 400)
        self.assertEqual(out.splitlines()[-1], "1 0")  # settles exactly in fixed point

    def test_q8_24_and_q24_8(self):
        us = noisy_impulsive(1500, seed=8)
        self.check_fixed("q8_24", ref.QFormat(32, 24), us, x0=0.0, v0=0.0, extra=("--x0", "0"))
        self.check_fixed("q24_8", ref.QFormat(32, 8), [u * 1000 for u in us], F=2e5, T=0.001,
                         x1_tol=1.0, x2_tol=100.0)  # the same signal in thousandths

    def test_q1_15(self):
        # 16-bit samples in [-1, 1): the signal scaled to fit; x2 saturates at +-1 per second.
        us = [0.4 * u for u in noisy_impulsive(2000, seed=11)]
        us = [min(max(u, -1.0), 0.99) for u in us]
        self.check_fixed("q1_15", ref.QFormat(16, 15), us, x1_tol=2e-3, x2_tol=0.1)

    def test_exact_decimal_of_raw_values(self):
        # One LSB and its negative, and the extremes of Q16.16, echoed by reset(u0).
        for text, expected in (("0.0000152587890625", "0.0000152587890625"),
                               ("-0.0000152587890625", "-0.0000152587890625"),
                               ("32767.9999847412109375", "32767.9999847412109375"),
                               ("-32768", "-32768"), ("2.5", "2.5")):
            rc, out, _ = run(QSMF + ["--type", "q16_16"], text + "\n")
            self.assertEqual(out, expected + " 0\n")

    def test_fixed_x0_v0_and_rejection(self):
        us = [1.0, math.nan, 2.0, math.inf, 2.0]
        got, err = self.check_fixed("q16_16", ref.QFormat(32, 16), us, x0=0.5, v0=-2.0,
                                    extra=("--x0", "0.5", "--v0", "-2"))
        self.assertIn("2 samples rejected", err)

    def test_fixed_clamps_out_of_range_samples(self):
        rc, out, err = run(QSMF + ["--type", "q8_24"], "0\n500\n-1e6\n0\n")
        self.assertEqual(rc, 0)
        self.assertIn("2 samples clamped", err)


class ComparatorTest(unittest.TestCase):
    def setUp(self):
        self.us = noisy_impulsive(2000, seed=10)
        self.text = "".join(f"{u!r}\n" for u in self.us)

    def output(self, args, text=None, sep=" "):
        rc, out, err = run(args, self.text if text is None else text)
        self.assertEqual(rc, 0, err)
        got = [tuple(map(float, l.split(sep))) for l in out.splitlines()]
        self.assertEqual(len(got), len(self.us))
        return got

    def assert_close(self, got, expected, rtol, atol, atol2=None):
        """x1 within atol + rtol |x1|; x2 within atol2 (default atol) + rtol |x2|."""
        atol2 = atol if atol2 is None else atol2
        for k, (g, e) in enumerate(zip(got, expected)):
            for name, gv, ev, a in (("x1", g[0], e[0], atol), ("x2", g[1], e[1], atol2)):
                self.assertLessEqual(abs(gv - ev), a + rtol * abs(ev), f"{name} at sample {k + 1}: {gv!r} vs {ev!r}")

    def test_esds_euler_bit_exact_and_chatters(self):
        got = self.output(["--filter", "esds-euler", "--F", "200", "--T", "0.001", "--x0", "0"])
        self.assertEqual(got, ref.esds_euler(self.us, 200.0, 0.001, 0.0, 0.0))
        # On a clean constant input forward Euler never settles: x2 keeps changing sign.
        rc, out, _ = run(["--filter", "esds-euler", "--F", "200", "--T", "0.001", "--x0", "0"], "1\n" * 2000)
        x2 = [float(l.split()[1]) for l in out.splitlines()[1000:]]
        flips = sum(1 for a, b in zip(x2, x2[1:]) if a * b < 0)
        self.assertGreater(flips, 100)

    def test_esds_rk4_bit_exact_and_chatters(self):
        got = self.output(["--filter", "esds-rk4", "--F", "200", "--T", "0.001", "--x0", "0"])
        self.assertEqual(got, ref.esds_rk4(self.us, 200.0, 0.001, 0.0, 0.0))
        rc, out, _ = run(["--filter", "esds-rk4", "--F", "200", "--T", "0.001", "--x0", "0"], "1\n" * 2000)
        x2 = [float(l.split()[1]) for l in out.splitlines()[1000:]]
        self.assertGreater(sum(1 for a, b in zip(x2, x2[1:]) if a * b < 0), 100)

    def test_butterworth_against_scipy(self):
        for fc in (2.0, 10.0, 100.0):
            got = self.output(["--filter", "butterworth", "--cutoff", repr(fc), "--T", "0.001"])
            self.assert_close(got, ref.butterworth(self.us, fc, 0.001, self.us[0]), rtol=1e-9, atol=1e-9)
        got = self.output(["--filter", "butterworth", "--cutoff", "10", "--T", "0.001", "--type", "float"])
        # float: each step rounds the state s1 (about 2 for unit signals) by 2^-24 relative, and the
        # recursion's gain at low frequencies is 1 / (1 + a1 + a2) ~ 270 at 10 Hz, 1 kHz: 1e-4 bounds
        # x1; x2 = (x1(k) - x1(k-1)) / T doubles it and multiplies it by 1/T.
        self.assert_close(got, ref.butterworth(self.us, 10.0, 0.001, self.us[0]), rtol=0.0, atol=1e-4,
                          atol2=2 * 1e-4 / 0.001)

    def test_butterworth_fixed_near_scipy(self):
        # Q16.16: coefficients Q3.29, output rounded with error feedback; a few LSB of 2^-16.
        got = self.output(["--filter", "butterworth", "--cutoff", "10", "--T", "0.001", "--type", "q16_16"])
        u0 = ref.QFormat(32, 16).from_double(self.us[0]) / 65536.0
        expected = ref.butterworth([ref.QFormat(32, 16).from_double(u) / 65536.0 for u in self.us], 10.0, 0.001, u0)
        for k, (g, e) in enumerate(zip(got, expected)):
            self.assertLessEqual(abs(g[0] - e[0]), 8 / 65536, f"x1 at sample {k + 1}")

    def test_median_against_numpy(self):
        for n in (1, 5, 21):
            got = self.output(["--filter", "median", "--window", str(n), "--T", "0.001"])
            self.assertEqual(got, ref.running_median(self.us, n, 0.001, self.us[0]), f"N = {n}")

    def test_median_fixed_exact(self):
        q = ref.QFormat(32, 16)
        got = self.output(["--filter", "median", "--window", "9", "--T", "0.001", "--type", "q16_16"])
        qs = [q.from_double(u) / 65536.0 for u in self.us]
        for k, (g, e) in enumerate(zip(got, ref.running_median(qs, 9, 0.001, qs[0]))):
            self.assertEqual(g[0], e[0], f"x1 at sample {k + 1}")
            self.assertLessEqual(abs(g[1] - e[1]), 1.0 / 65536 + 1e-9 * abs(e[1]), f"x2 at sample {k + 1}")

    def test_one_euro_against_the_paper(self):
        for args, p in ((["--beta", "0.05"], (1.0, 0.05, 1.0)),
                        (["--min-cutoff", "3", "--beta", "0.5", "--d-cutoff", "2"], (3.0, 0.5, 2.0))):
            got = self.output(["--filter", "one-euro", "--T", "0.001", *args])
            # x2 is a difference of outputs over T: rounding of x (~1e-16) times 1/T.
            self.assert_close(got, ref.one_euro(self.us, *p, 0.001), rtol=1e-9, atol=1e-9, atol2=1e-9)

    def test_kalman_against_the_riccati_solution(self):
        for ratio in (1e3, 3e4, 1e6):
            got = self.output(["--filter", "kalman", "--ratio", repr(ratio), "--T", "0.001"])
            # x2 sums beta r / T over the run: rounding (~1e-16 of the signal) times 1/T and a few.
            self.assert_close(got, ref.kalman_cv(self.us, ratio, 0.001, self.us[0]), rtol=1e-9,
                              atol=1e-12, atol2=1e-9)
        got = self.output(["--filter", "kalman", "--ratio", "3e4", "--T", "0.001", "--type", "float"])
        self.assert_close(got, ref.kalman_cv(self.us, 3e4, 0.001, self.us[0]), rtol=0.0, atol=1e-5,
                          atol2=1e-2)

    def test_velocity_stage_is_qsmf_then_the_kalman_filter(self):
        plain = self.output(QSMF)
        got = self.output([*QSMF, "--velocity-stage", "3e4"])
        self.assertEqual(got, self.output(["--filter", "velocity-stage", "--F", "200", "--alpha", "4",
                                           "--ratio", "3e4", "--T", "0.001"]))
        self.assertEqual([g[0] for g in got], [p[0] for p in plain])  # x1 is qsmf's, bit for bit
        x1 = [p[0] for p in plain]
        self.assert_close(got, [(a, k[1]) for a, k in zip(x1, ref.kalman_cv(x1, 3e4, 0.001, x1[0]))],
                          rtol=1e-9, atol=0.0, atol2=1e-9)
        for args, needle in (([*QSMF, "--velocity-stage", "0"], "--velocity-stage 0 with --T 0.001"),
                             ([*QSMF, "--velocity-stage", "1", "--ratio", "1"], "same parameter"),
                             (["--filter", "esds-be", "--F", "1", "--T", "1", "--velocity-stage", "1"],
                              "--velocity-stage needs --filter qsmf")):
            rc, out, err = run(args, "1\n")
            self.assertEqual((rc, out), (2, ""), args)
            self.assertIn(needle, err)

    def test_gated_stage_is_qsmf_and_the_kalman_filter_on_the_samples_near_x1(self):
        plain = self.output(QSMF)
        got = self.output([*QSMF, "--gated-stage", "3e4", "--gate", "0.1"])
        self.assertEqual(got, self.output(["--filter", "gated-stage", "--F", "200", "--alpha", "4",
                                           "--ratio", "3e4", "--gate", "0.1", "--T", "0.001"]))
        # qsmf::GatedStage stepped directly: the same bits.
        p = subprocess.run([GATED_STAGE_STEP, "200", "4", "0.001", "3e4", "0.1"], input=self.text,
                           capture_output=True, text=True, timeout=60, check=True)
        self.assertEqual(got, [tuple(map(float, l.split())) for l in p.stdout.splitlines()])
        self.assertEqual([g[0] for g in got], [q[0] for q in plain])  # x1 is qsmf's, bit for bit
        # Against the DARE's Kalman filter fed the samples within 0.1 of qsmf's x1, coasting
        # through the rest: the outliers (0.3 to 3 off) and the step's transient are left out.
        x1 = [q[0] for q in plain]
        want, coasted = ref.gated_kalman_cv(self.us, x1, 3e4, 0.001, 0.1)
        self.assertGreater(coasted, 60)
        self.assert_close(got, [(a, k[1]) for a, k in zip(x1, want)], rtol=1e-9, atol=0.0,
                          atol2=1e-9)
        # The gate matters: the ungated Kalman filter on the input is far from it.
        ungated = ref.kalman_cv(self.us, 3e4, 0.001, self.us[0])
        self.assertGreater(max(abs(g[1] - k[1]) for g, k in zip(got, ungated)), 10.0)
        for args, needle in (
                ([*QSMF, "--gated-stage", "0", "--gate", "1"], "--gated-stage 0 with --T 0.001"),
                ([*QSMF, "--gated-stage", "1e3", "--gate", "0"], "--gate 0"),
                ([*QSMF, "--gated-stage", "1e3", "--gate", "-1"], "--gate -1"),
                ([*QSMF, "--gated-stage", "1e3", "--gate", "nan"], "--gate nan"),
                ([*QSMF, "--gated-stage", "1e3"], "--gate"),
                ([*QSMF, "--gated-stage", "1", "--ratio", "1", "--gate", "1"], "same parameter"),
                ([*QSMF, "--gated-stage", "1", "--velocity-stage", "1", "--gate", "1"],
                 "give one"),
                ([*QSMF, "--gate", "1"], "--gate"),
                ([*QSMF, "--gated-stage", "1e3", "--gate", "1", "--type", "q16_16"], "q16_16"),
                (["--csv", "--time-column", "1", "--column", "2", "--F", "200", "--alpha", "4",
                  "--T", "from-timestamps", "--gated-stage", "1e3", "--gate", "1"],
                 "has a fixed period"),
                (["--filter", "esds-be", "--F", "1", "--T", "1", "--gated-stage", "1", "--gate",
                  "1"], "--gated-stage needs --filter qsmf")):
            rc, out, err = run(args, "1\n")
            self.assertEqual((rc, out), (2, ""), args)
            self.assertIn(needle, err, args)

    def test_comparator_errors(self):
        bad = [
            (["--filter", "median", "--window", "4", "--T", "0.001"], "--window 4", "odd"),
            (["--filter", "median", "--window", "0", "--T", "0.001"], "--window 0"),
            (["--filter", "median", "--window", "99999", "--T", "0.001"], "--window 99999"),
            (["--filter", "butterworth", "--cutoff", "500", "--T", "0.001"], "--cutoff 500", "Nyquist"),
            (["--filter", "butterworth", "--cutoff", "-1", "--T", "0.001"], "--cutoff -1"),
            (["--filter", "butterworth", "--cutoff", "nan", "--T", "0.001"], "--cutoff nan"),
            (["--filter", "butterworth", "--cutoff", "1e-9", "--T", "0.001", "--type", "float"], "--cutoff 1e-9", "stable"),
            (["--filter", "one-euro", "--T", "0.001", "--beta", "-1"], "--beta -1"),
            (["--filter", "one-euro", "--T", "0.001", "--d-cutoff", "0"], "--d-cutoff 0"),
            (["--filter", "one-euro", "--T", "0.001", "--min-cutoff", "600"], "--min-cutoff 600"),
            (["--filter", "one-euro", "--T", "0.001", "--type", "q16_16"], "one-euro", "q16_16"),
            (["--filter", "kalman", "--ratio", "0", "--T", "0.001"], "--ratio 0 --T 0.001"),
            (["--filter", "kalman", "--ratio", "2e9", "--T", "0.001"], "--ratio 2e9 --T 0.001"),
            (["--filter", "kalman", "--ratio", "1e3", "--T", "0"], "--T 0"),
            (["--filter", "kalman", "--ratio", "1e3", "--T", "0.001", "--type", "q16_16"], "kalman", "q16_16"),
            (["--filter", "kalman", "--T", "0.001"], "--ratio"),
            (["--filter", "esds-euler", "--F", "200", "--T", "0.001", "--type", "q16_16"], "esds-euler"),
            (["--filter", "esds-rk4", "--F", "200", "--T", "0.001", "--type", "q16_16"], "esds-rk4"),
            (["--filter", "esds-rk4", "--F", "200", "--alpha", "4", "--T", "0.001"], "--alpha"),
            (["--filter", "esds-rk4", "--F", "0", "--T", "0.001"], "--F 0"),
            (["--filter", "median", "--T", "0.001"], "--window"),
            (["--filter", "butterworth", "--T", "0.001"], "--cutoff"),
            (["--filter", "butterworth", "--cutoff", "10", "--T", "0.001", "--F", "200"], "--F"),
        ]
        for args, *needles in bad:
            rc, out, err = run(args, "1\n")
            self.assertEqual((rc, out), (2, ""), args)
            for n in needles:
                self.assertIn(n, err, args)


class ErrorTest(unittest.TestCase):
    def assert_usage_error(self, args, text, *needles):
        rc, out, err = run(args, text)
        self.assertEqual(rc, 2, f"{args}: {err}")
        self.assertTrue(err.startswith("qsmf-filter: "), err)
        for n in needles:
            self.assertIn(n, err, args)
        return out, err

    def test_unparsable_line_names_its_number(self):
        for bad in ["abc", "1.2.3", "5abc", "1 2", "0x", "--1", "1e", ".", "+", "1,5", "nan2", "١"]:
            out, err = self.assert_usage_error(QSMF, f"1\n2\n\n{bad}\n4\n", "line 4", f"'{bad}'")
            self.assertEqual(len(out.splitlines()), 2, bad)  # the lines before it were written

    def test_unknown_option_and_arguments(self):
        self.assert_usage_error(QSMF + ["--bogus"], "", "--bogus")
        self.assert_usage_error(QSMF + ["file.txt"], "", "file.txt")
        self.assert_usage_error(QSMF + ["-F"], "", "-F")
        self.assert_usage_error(QSMF + ["--csv=1"], "", "--csv")

    def test_missing_value(self):
        self.assert_usage_error(["--alpha", "4", "--T", "0.001", "--F"], "", "--F", "needs a value")
        self.assert_usage_error(["--F", "200", "--alpha", "4"], "", "--T")
        self.assert_usage_error(["--F", "200", "--T", "0.001"], "", "--alpha")
        self.assert_usage_error(["--alpha", "4", "--T", "0.001"], "", "--F")

    def test_every_missing_parameter_is_named_at_once(self):
        # Issue 15: one message names all that the chosen filter still needs, in the usage order.
        F = "--F (the acceleration bound, input units per s^2)"
        A = "--alpha (>= 1)"
        T = "--T (the sampling period in s)"
        cases = [
            ([], f"--filter qsmf needs {F}, {A} and {T}"),
            (["--T", "0.001"], f"--filter qsmf needs {F} and {A}"),
            (["--alpha", "4"], f"--filter qsmf needs {F} and {T}"),
            (["--F", "200"], f"--filter qsmf needs {A} and {T}"),
            (["--F", "200", "--alpha", "4"], f"--filter qsmf needs {T}"),
            (["--filter", "esds-be"], f"--filter esds-be needs {F} and {T}"),
            (["--filter", "esds-euler"], f"--filter esds-euler needs {F} and {T}"),
            (["--filter", "esds-rk4", "--type", "float"], f"--filter esds-rk4 needs {F} and {T}"),
            (["--filter", "butterworth"], f"--filter butterworth needs --cutoff (Hz) and {T}"),
            (["--filter", "median"], f"--filter median needs --window (an odd number of samples) and {T}"),
            (["--filter", "one-euro", "--beta", "1"], f"--filter one-euro needs {T}"),
        ]
        for args, message in cases:
            rc, out, err = run(args, "1\n")
            self.assertEqual((rc, out, err), (2, "", f"qsmf-filter: {message}\n"), args)

    def assert_no_raw_control_byte(self, err):
        self.assertFalse([c for c in err.rstrip("\n") if ord(c) < 0x20 and c != "\t" or ord(c) == 0x7F], repr(err))

    def test_control_bytes_are_refused_and_shown_escaped(self):
        # Issue 15: a NUL or other control byte inside a value stops the program naming the line
        # and the character; the message shows the byte as \xhh (it used to end at a NUL).
        cases = [
            ("2\x003", "line 3, character 2: control character \\x00 in '2\\x003'"),
            ("\x00", "line 3, character 1: control character \\x00 in '\\x00'"),
            ("  7\x01", "line 3, character 4: control character \\x01 in '7\\x01'"),
            ("1\x1b[31m", "line 3, character 2: control character \\x1b in '1\\x1b[31m'"),
            ("1\x7f", "line 3, character 2: control character \\x7f in '1\\x7f'"),
            ("1\r2", "line 3, character 2: control character \\x0d in '1\\x0d2'"),
            ("\x0c1", "line 3, character 1: control character \\x0c in '\\x0c1'"),  # not a blank
            (" \x0b ", "line 3, character 2: control character \\x0b in '\\x0b'"),
        ]
        for bad, message in cases:
            out, err = self.assert_usage_error(QSMF, f"1\n2\n{bad}\n4\n")
            self.assertEqual(err, f"qsmf-filter: {message}\n", repr(bad))
            self.assertEqual(len(out.splitlines()), 2, repr(bad))  # the lines before it were written
            self.assert_no_raw_control_byte(err)
        # A backslash in a value is shown doubled, so that "\x00" typed as text is told apart.
        out, err = self.assert_usage_error(QSMF, "1\\x00\n")
        self.assertEqual(err, "qsmf-filter: line 1: '1\\\\x00' is not a number\n")
        # Control bytes in options are shown escaped too.
        out, err = self.assert_usage_error(QSMF + ["--type", "q\x1b16"], "")
        self.assertIn("'q\\x1b16'", err)
        self.assert_no_raw_control_byte(err)
        # A CRLF file is fine: the '\r' of the line end is not part of the line.
        p = subprocess.run([BINARY, *QSMF], input=b"1\r\n2\r\n\r\n3\r\n", capture_output=True, timeout=60)
        self.assertEqual((p.returncode, p.stderr), (0, b""))
        self.assertEqual(p.stdout, run(QSMF, "1\n2\n3\n")[1].encode())

    def test_bad_numbers_in_options(self):
        self.assert_usage_error(["--F", "abc", "--alpha", "4", "--T", "0.001"], "", "--F", "'abc'")
        self.assert_usage_error(["--F", "200", "--alpha", "4", "--T", "1ms"], "", "--T", "'1ms'")

    def test_invalid_parameters(self):
        cases = [
            (["--F", "0", "--alpha", "4", "--T", "0.001"], "--F 0", "F must be"),
            (["--F", "-1", "--alpha", "4", "--T", "0.001"], "--F -1", "F must be"),
            (["--F", "nan", "--alpha", "4", "--T", "0.001"], "--F nan", "F must be"),
            (["--F", "inf", "--alpha", "4", "--T", "0.001"], "--F inf", "F must be"),
            (["--F", "200", "--alpha", "0.5", "--T", "0.001"], "--alpha 0.5", "alpha must be"),
            (["--F", "200", "--alpha", "nan", "--T", "0.001"], "--alpha nan", "alpha must be"),
            (["--F", "200", "--alpha", "4", "--T", "0"], "--T 0", "T must be"),
            (["--F", "200", "--alpha", "4", "--T", "-0.001"], "--T -0.001", "T must be"),
            (["--F", "200", "--alpha", "4", "--T", "NaN"], "--T NaN", "T must be"),
            (["--F", "200", "--alpha", "4", "--T", "1e-200"], "--T 1e-200", "F*T^2"),
            (["--F", "200", "--alpha", "4", "--T", "1e-30", "--type", "float"], "--T 1e-30", "(as float)"),
            (["--F", "1e-9", "--alpha", "4", "--T", "0.001", "--type", "q16_16"], "--type q16_16", "LSB"),
        ]
        for args, *needles in cases:
            self.assert_usage_error(args, "1\n", "invalid parameter", *needles)

    def test_option_combinations(self):
        self.assert_usage_error(QSMF + ["--F", "3"], "", "--F", "twice")
        self.assert_usage_error(QSMF + ["--v0", "1"], "", "--v0", "--x0")
        self.assert_usage_error(QSMF + ["--x0", "nan"], "", "--x0 nan", "finite")
        self.assert_usage_error(QSMF + ["--x0", "0", "--v0", "-inf"], "", "--v0 -inf", "finite")
        self.assert_usage_error(QSMF + ["--column", "2"], "", "--column", "--csv")
        self.assert_usage_error(QSMF + ["--type", "int"], "", "--type", "'int'")
        self.assert_usage_error(QSMF + ["--filter", "no-such-filter"], "", "--filter", "'no-such-filter'")
        self.assert_usage_error(["--filter", "esds-be", *QSMF], "", "--alpha", "esds-be")
        self.assert_usage_error(QSMF + ["--cutoff", "5"], "", "--cutoff", "butterworth")
        self.assert_usage_error(QSMF + ["--window", "5"], "", "--window", "median")
        self.assert_usage_error(QSMF + ["--beta", "5"], "", "--beta", "one-euro")
        self.assert_usage_error(QSMF + ["--window", "x"], "", "--window", "'x'")

    def test_help_documents_every_option(self):
        rc, out, err = run(["--help"], "")
        self.assertEqual((rc, err), (0, ""))
        for opt in ["--filter", "--F", "--alpha", "--T", "--type", "--x0", "--v0", "--cutoff", "--window",
                    "--min-cutoff", "--beta", "--d-cutoff", "--ratio", "--velocity-stage", "--csv", "--column", "--header",
                    "--help", "qsmf", "esds-be", "esds-euler", "esds-rk4", "butterworth", "median",
                    "one-euro", "kalman", "auto", "--F-min", "--F-max", "--F-start", "--ladder",
                    "--memory-s", "--margin", "--objective", "--adapt-alpha", "--trace-params",
                    "double", "float", "q16_16", "q8_24", "q24_8", "q1_15", "Exit status", "example.txt"]:
            self.assertIn(opt, out)
        self.assertEqual(run(["-h"], "")[:2], (0, out))


class CsvTest(unittest.TestCase):
    def setUp(self):
        self.us = noisy_impulsive(200, seed=9)
        rc, self.plain, _ = run(QSMF, "".join(f"{u!r}\n" for u in self.us))
        self.assertEqual(rc, 0)
        self.expected = self.plain.replace(" ", ",")

    def test_column_by_number(self):
        text = "".join(f"{k * 0.001!r},{u!r},7\n" for k, u in enumerate(self.us))
        self.assertEqual(run(QSMF + ["--csv", "--column", "2"], text)[:2], (0, self.expected))
        text1 = "".join(f"{u!r}\n" for u in self.us)
        self.assertEqual(run(QSMF + ["--csv"], text1)[:2], (0, self.expected))  # column 1 by default

    def test_column_by_header_name(self):
        text = "t, \"pos\" ,vel\n" + "".join(f"{k * 0.001!r}, {u!r} ,0\n" for k, u in enumerate(self.us))
        self.assertEqual(run(QSMF + ["--csv", "--column", "pos"], text)[:2], (0, "x1,x2\n" + self.expected))
        self.assertEqual(run(QSMF + ["--csv", "--column", "2", "--header"], text)[:2], (0, "x1,x2\n" + self.expected))

    def test_csv_errors(self):
        rc, out, err = run(QSMF + ["--csv", "--column", "pos"], "t,vel\n0,1\n")
        self.assertEqual(rc, 2)
        self.assertIn("no column 'pos'", err)
        self.assertIn("t, vel", err)
        rc, out, err = run(QSMF + ["--csv", "--column", "2"], "0,1\n0,2\n3\n")
        self.assertEqual(rc, 2)
        self.assertIn("line 3", err)
        self.assertEqual(len(out.splitlines()), 2)
        rc, out, err = run(QSMF + ["--csv", "--column", "2"], "0,1\n0,x\n")
        self.assertEqual(rc, 2)
        self.assertIn("line 2, column 2: 'x'", err)
        rc, out, err = run(QSMF + ["--csv", "--column", "2"], "t,pos\n0,1\n")
        self.assertEqual(rc, 2)
        self.assertIn("--header", err)
        rc, out, err = run(QSMF + ["--csv", "--column", "0"], "1\n")
        self.assertEqual(rc, 2)
        self.assertIn("--column", err)
        rc, out, err = run(QSMF + ["--csv", "--column", "2"], "1,,3\n")
        self.assertEqual(rc, 2)
        self.assertIn("line 1, column 2", err)
        rc, out, err = run(QSMF + ["--csv", "--header"], "")
        self.assertEqual((rc, err), (2, "qsmf-filter: the input is empty: no header line\n"))

    def test_control_bytes_in_csv(self):
        # Issue 15: refused wherever they are (the column read, another one, the header), naming
        # the line, the CSV column that holds the byte, and its character in the line.
        cases = [
            (["--column", "2"], "0,1\n0,2\x003\n", 1,
             "line 2, column 2, character 4: control character \\x00 in '2\\x003'"),
            (["--column", "2"], "0,1\n\"0\x00\",2\n", 1,
             "line 2, column 1, character 3: control character \\x00 in '0\\x00'"),
            (["--column", "pos"], "t,p\x01os\n0,1\n", 0,
             "line 1, column 2, character 4: control character \\x01 in 'p\\x01os'"),
            (["--column", "pos"], "t,pos\n0,1\n0,1,\x7f\n", 2,
             "line 3, column 3, character 5: control character \\x7f in '\\x7f'"),
        ]
        for args, text, lines_out, message in cases:
            rc, out, err = run(QSMF + ["--csv", *args], text)
            self.assertEqual((rc, err), (2, f"qsmf-filter: {message}\n"), repr(text))
            self.assertEqual(len(out.splitlines()), lines_out, repr(text))
        p = subprocess.run([BINARY, *QSMF, "--csv", "--column", "2"], input=b"0,1\r\n0,2\r\n",
                           capture_output=True, timeout=60)
        self.assertEqual((p.returncode, p.stderr), (0, b""))
        self.assertEqual(p.stdout, run(QSMF, "1\n2\n")[1].replace(" ", ",").encode())


def qsmf_variable_period(us, F, alpha, Ts):
    """(21) as the paper writes it, sample k at its own period Ts[k] (x2 the state, in units/s):
    what step(u, dt) computes, to rounding. Starts at the first sample, at rest."""
    out, x1, x2 = [], None, 0.0
    for u, T in zip(us, Ts):
        if x1 is None:
            x1 = u
            out.append((x1, 0.0))
            continue
        d = x1 - u
        x2s = ref.sgn(d) * (F * T - math.sqrt(F * F * T * T + 2 * F * abs(d)))
        x2 = x2 - ref.gsat(ref.gsat(-alpha * T * F, x2, -T * F), x2 - x2s, ref.gsat(T * F, x2, alpha * T * F))
        x1 = T * x2 + x1
        out.append((x1, x2))
    return out


class TimeTest(unittest.TestCase):
    """--csv --time-column (issue 20): the filter steps over each line's measured interval."""

    def setUp(self):
        self.us = noisy_impulsive(300, seed=4)

    def test_regular_stamps_give_the_plain_output(self):
        T = 0.0078125  # 2^-7 s: every stamp and interval exact, so dt == T bit for bit
        text = "".join(f"{k * T!r},{u!r}\n" for k, u in enumerate(self.us))
        rc, out, err = run(["--F", "200", "--alpha", "4", "--T", repr(T), "--csv", "--column", "2",
                            "--time-column", "1"], text)
        self.assertEqual((rc, err), (0, ""))
        rc, plain, _ = run(["--F", "200", "--alpha", "4", "--T", repr(T)], "".join(f"{u!r}\n" for u in self.us))
        self.assertEqual(out, plain.replace(" ", ","))

    def test_jittered_stamps_step_over_the_measured_interval(self):
        rng = random.Random(3)
        ms = [0]
        for _ in self.us[1:]:
            ms.append(ms[-1] + rng.choice((4, 5, 5, 6, 7)))
        text = "ms,u\n" + "".join(f"{m},{u!r}\n" for m, u in zip(ms, self.us))
        rc, out, err = run(["--F", "200", "--alpha", "4", "--T", "0.005", "--csv", "--column", "u",
                            "--time-column", "ms", "--time-unit", "ms"], text)
        self.assertEqual(rc, 0, err)
        got = [tuple(map(float, line.split(","))) for line in out.splitlines()[1:]]
        Ts = [0.005] + [(b - a) / 1000 for a, b in zip(ms, ms[1:])]
        want = qsmf_variable_period(self.us, 200.0, 4.0, Ts)
        self.assertEqual(len(got), len(want))
        for (a1, a2), (b1, b2) in zip(got, want):
            self.assertAlmostEqual(a1, b1, delta=1e-9 * (1 + abs(b1)))
            self.assertAlmostEqual(a2, b2, delta=1e-6 * (1 + abs(b2)))
        # Without --T the nominal period is the median interval.
        rc, out2, err = run(["--F", "200", "--alpha", "4", "--csv", "--column", "u", "--time-column", "ms",
                             "--time-unit", "ms"], text)
        self.assertEqual(rc, 0, err)
        self.assertIn("--time-column: nominal T 0.005 s (the median interval)", err)
        self.assertEqual(out2, out)

    def test_a_refused_sample_is_not_a_step(self):
        # dt is measured from the last sample the filter took: a NaN line between holds.
        text = "0,1\n0.01,2\n0.02,nan\n0.03,3\n"
        rc, out, err = run(["--F", "500", "--alpha", "2", "--T", "0.01", "--csv", "--column", "2",
                            "--time-column", "1"], text)
        self.assertEqual(rc, 0, err)
        got = [tuple(map(float, line.split(","))) for line in out.splitlines()]
        want = qsmf_variable_period([1.0, 2.0, 3.0], 500.0, 2.0, [0.01, 0.01, 0.02])
        self.assertEqual(got[2], got[1])  # held
        for a, b in zip([got[0], got[1], got[3]], want):
            self.assertAlmostEqual(a[0], b[0], delta=1e-9)
            self.assertAlmostEqual(a[1], b[1], delta=1e-6)

    def test_clock_times_and_midnight(self):
        clock = "23:59:59.990,1\n23:59:59.995,2\n00:00:00.002,3\n00:00:00.010,2.5\n"
        secs = "0,1\n0.005,2\n0.012,3\n0.02,2.5\n"
        args = ["--F", "500", "--alpha", "2", "--T", "0.005", "--csv", "--column", "2", "--time-column", "1"]
        rc, a, err = run(args, clock)
        self.assertEqual(rc, 0, err)
        rc, b, err = run(args, secs)
        self.assertEqual(rc, 0, err)
        for la, lb in zip(a.splitlines(), b.splitlines()):
            for x, y in zip(la.split(","), lb.split(",")):
                self.assertAlmostEqual(float(x), float(y), delta=1e-6 * (1 + abs(float(y))))

    def test_bad_times_exit_2_naming_the_line(self):
        args = ["--F", "500", "--alpha", "2", "--T", "0.01", "--csv", "--column", "2", "--time-column", "1"]
        for text, lines_out, needle in [
                ("0,1\n0.01,2\n0.01,3\n", 2, "line 3, column 1: time '0.01' is not after the previous sample's (line 2)"),
                ("0,1\n0.02,2\n0.01,3\n", 2, "line 3, column 1: time '0.01' is not after"),
                ("0,1\n1e,2\n", 1, "line 2, column 1: '1e' is not a time"),
                ("0,1\n12:61:00,2\n", 1, "line 2, column 1: '12:61:00' is not a time"),
                ("0,1\nnan,2\n", 1, "line 2, column 1: 'nan' is not a time"),
                ("t,u\n0,1\n", 0, "(a header line? use --header, or --time-column NAME)"),
                ("0,1\n0.01\n", 1, "line 2: has 1 columns, --column asks for column 2")]:
            rc, out, err = run(args, text)
            self.assertEqual(rc, 2, text)
            self.assertIn(needle, err, text)
            self.assertEqual(len(out.splitlines()), lines_out, text)
        for extra, needle in [(["--time-column", "1"], "--time-column needs --csv"),
                              (["--csv", "--time-unit", "ms"], "--time-unit needs --time-column"),
                              (["--csv", "--time-column", "1", "--time-unit", "us"], "--time-unit: 'us' is not s or ms"),
                              (["--csv", "--time-column", "1", "--time-column", "2"], "--time-column is given twice"),
                              (["--csv", "--time-column", "0"], "--time-column: columns are counted from 1")]:
            rc, out, err = run(["--F", "500", "--alpha", "2", "--T", "0.01", *extra], "0,1\n")
            self.assertEqual(rc, 2, extra)
            self.assertIn(needle, err, extra)
        rc, out, err = run(["--filter", "butterworth", "--cutoff", "5", "--T", "0.01", "--csv", "--time-column", "1"], "0,1\n")
        self.assertEqual(rc, 2)
        self.assertIn("--time-column needs --filter qsmf, esds-be, kalman, velocity-stage or auto", err)


def qsmf_switching(us, F_at, alpha, T):
    """(21) as written, started at the first sample at rest, with F changed after sample k to
    F_at[k] where F_at has k (a switch: the state x1, x2 carries over, as AutoFilter's bumpless
    switch does); F_at[-1] is the first F."""
    F = F_at[-1]
    out, x1, x2 = [], us[0], 0.0
    for k, u in enumerate(us):
        if k > 0:
            d = x1 - u
            x2s = ref.sgn(d) * (F * T - math.sqrt(F * F * T * T + 2 * F * abs(d)))
            x2 = x2 - ref.gsat(ref.gsat(-alpha * T * F, x2, -T * F), x2 - x2s,
                               ref.gsat(T * F, x2, alpha * T * F))
            x1 = T * x2 + x1
        out.append((x1, x2))
        F = F_at.get(k, F)
    return out


def noisy_sine(n, T, sigma, seed, hz=0.5):
    rng = random.Random(seed)
    return [10 * math.sin(2 * math.pi * hz * k * T) + rng.gauss(0.0, sigma) for k in range(n)]


class AutoTest(unittest.TestCase):
    """--F auto (issue 21): qsmf::AutoFilter through the registry's kind auto. Between switches
    its output is (21) at the F --trace-params reports, so the two are checked together against
    (21) as written; the range without --F-min/--F-max is qsmf-tune's (tests/sim/tune checks
    searched_F_range against tune()'s own), the first F 7/8 of the way up it on a log scale."""

    T = 0.001

    def run_auto(self, us, extra, trace=True):
        path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"qsmf-trace-{os.getpid()}.txt")
        args = ["--F", "auto", "--T", repr(self.T), *extra] + (["--trace-params", path] if trace else [])
        rc, out, err = run(args, "".join(f"{u!r}\n" for u in us))
        self.assertEqual(rc, 0, err)
        rows = []
        if trace:
            with open(path) as f:
                rows = [tuple(float(x) for x in line.split()) for line in f]
            os.unlink(path)
        return [tuple(float(x) for x in line.split()) for line in out.splitlines()], rows, err

    def test_output_is_21_at_the_traced_F(self):
        # Started about 100 times too high on a slow sine (fixed filters: RMSE 0.049 at F = 4e6,
        # 0.037 to 0.039 at 4e4 to 1e5): it must switch down, and every output must be (21) at the
        # F the trace says, switching after the traced sample.
        us = noisy_sine(8000, self.T, 0.05, seed=11)
        got, rows, _ = self.run_auto(us, ["--F-min", "1", "--F-max", "1e7", "--F-start", "4e6",
                                          "--memory-s", "0.5"])
        self.assertEqual(len(got), len(us))
        self.assertEqual(rows[0], (0.0, 4e6, 4.0))  # the start: t, F, alpha
        self.assertGreaterEqual(len(rows), 2, "no switch on a start 100x too high")
        self.assertLess(rows[-1][1], 4e6 / 10)
        F_at = {-1: rows[0][1]}
        for t, F, alpha in rows[1:]:
            self.assertEqual(alpha, 4.0)
            k = round(t / self.T)
            self.assertAlmostEqual(k * self.T, t, delta=1e-9)
            F_at[k] = F
        want = qsmf_switching(us, F_at, 4.0, self.T)
        for k, ((g1, g2), (e1, e2)) in enumerate(zip(got, want)):
            self.assertLessEqual(abs(g1 - e1), 1e-9, f"x1 at sample {k}")
            self.assertLessEqual(abs(g2 - e2), 1e-6, f"x2 at sample {k}")
        self.assertEqual(got[0], (us[0], 0.0))

    def test_objective_derivative(self):
        # x2's error chosen: on the slow sine started 100 times above x2's best fixed F (about
        # 560 here, x1's about 4e4; tests/core/test_auto_filter_derivative.cpp), it must end far
        # below where the objective value ends, x2 closer to the truth's slope than value's, and
        # still be (21) at the traced F.
        n = 60000
        us = noisy_sine(n, self.T, 0.2, seed=14)
        common = ["--F-min", "1", "--F-max", "1e7", "--F-start", "5.6e4"]
        got, rows, _ = self.run_auto(us, common + ["--objective", "derivative"])
        val, vrows, _ = self.run_auto(us, common)
        self.assertGreaterEqual(len(rows), 2, "no switch on a start 100x too high")
        self.assertLess(rows[-1][1], 2000)
        self.assertGreater(vrows[-1][1] / rows[-1][1], 10)
        slope = [10 * 2 * math.pi * 0.5 * math.cos(2 * math.pi * 0.5 * k * self.T) for k in range(n)]
        def x2_rmse(out):
            return math.sqrt(sum((out[k][1] - slope[k]) ** 2 for k in range(40000, n)) / (n - 40000))
        self.assertLess(x2_rmse(got), 0.5 * x2_rmse(val))
        F_at = {-1: rows[0][1]}
        for t, F, alpha in rows[1:]:
            F_at[round(t / self.T)] = F
        want = qsmf_switching(us, F_at, 4.0, self.T)
        for k, ((g1, _), (e1, _)) in enumerate(zip(got, want)):
            self.assertLessEqual(abs(g1 - e1), 1e-9, f"x1 at sample {k}")

    def test_range_from_the_input_and_its_middle(self):
        us = noisy_sine(3000, self.T, 0.05, seed=12)
        _, rows, err = self.run_auto(us, [])
        m = re.search(r"--F auto: F in \[(\S+), (\S+)\] \(the range qsmf-tune searches", err)
        self.assertIsNotNone(m, err)
        lo, hi = float(m.group(1)), float(m.group(2))
        self.assertLess(lo, hi)
        self.assertAlmostEqual(rows[0][1], lo ** 0.125 * hi ** 0.875, delta=1e-12 * rows[0][1])

    def test_the_readme_command(self):
        rc, out, err = run(["--F", "auto", "--T", "0.01"], read_example())
        self.assertEqual(rc, 0, err)
        self.assertEqual(len(out.splitlines()), len(read_example().split()))

    def test_float_type_and_time_stamps(self):
        us = noisy_sine(500, self.T, 0.05, seed=13)
        for extra in (["--type", "float"], ["--csv", "--time-column", "1", "--column", "2"]):
            text = "".join(f"{k * self.T!r},{u!r}\n" if "--csv" in extra else f"{u!r}\n"
                           for k, u in enumerate(us))
            rc, out, err = run(["--F", "auto", "--T", repr(self.T), "--F-min", "10", "--F-max", "1e5",
                                *extra], text)
            self.assertEqual(rc, 0, err)
            self.assertEqual(len(out.splitlines()), len(us))

    def test_alpha_auto_chooses_alpha_too(self):
        # --alpha auto: alpha chosen beside F, from 4 by factors of 2 within [1, 8]; the trace's
        # third column is the live alpha at each switch
        us = [10.0 * math.sin(2 * math.pi * 0.5 * 0.001 * k) + 0.2 * ((k * 7919) % 13 - 6) / 6
              for k in range(20000)]
        with tempfile.TemporaryDirectory() as d:
            trace = os.path.join(d, "trace.txt")
            rc, out, err = run(["--F", "auto", "--alpha", "auto", "--T", "0.001", "--F-min", "1",
                                "--F-max", "1e7", "--memory-s", "2", "--trace-params", trace],
                               "".join(f"{u}\n" for u in us))
            self.assertEqual(rc, 0, err)
            self.assertEqual(len(out.splitlines()), len(us))
            with open(trace) as f:
                alphas = [float(line.split()[2]) for line in f]
        self.assertEqual(alphas[0], 4.0)
        self.assertTrue(set(alphas) <= {1.0, 2.0, 4.0, 8.0}, alphas)

    def test_not_yet_and_errors(self):
        ok = ["--F-min", "1", "--F-max", "1e4"]
        for extra, needles in [
                (ok + ["--objective", "speed"], ["--objective", "'speed' is not value or derivative"]),
                (["--F-min", "10"], ["--F-max"]),
                (["--F-min", "100", "--F-max", "10"], ["--F-min 100", "--F-max 10", "F must be"]),
                (["--F-min", "1", "--F-max", "10", "--ladder", "1"], ["--ladder 1"]),
                (ok + ["--filter", "butterworth"], ["--F auto is --filter auto"]),
                (ok + ["--F", "3"], ["--F is given twice"])]:
            rc, out, err = run(["--F", "auto", "--T", "0.01", *extra], "1\n")
            self.assertEqual((rc, out), (2, ""), extra)
            for n in needles:
                self.assertIn(n, err, extra)
        rc, _, err = run(["--filter", "auto", "--F", "200", "--T", "0.01"], "1\n")
        self.assertEqual(rc, 2)
        self.assertIn("its first F is --F-start", err)
        rc, _, err = run(QSMF + ["--trace-params", "/dev/null"], "1\n")
        self.assertEqual(rc, 2)
        self.assertIn("--trace-params needs --F auto", err)
        rc, _, err = run(["--F", "200", "--alpha", "auto", "--T", "0.01"], "1\n")
        self.assertEqual(rc, 2)
        self.assertIn("--alpha auto needs --F auto", err)
        rc, _, err = run(["--F", "auto", "--T", "0.01"], "1\n2\n")
        self.assertEqual(rc, 2)
        self.assertIn("give --F-min and --F-max", err)


def main():
    global BINARY, EXAMPLE, GATED_STAGE_STEP
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--example", required=True)
    parser.add_argument("--gated-stage-step", required=True)
    args, rest = parser.parse_known_args()
    BINARY, EXAMPLE, GATED_STAGE_STEP = args.binary, args.example, args.gated_stage_step
    unittest.main(argv=[sys.argv[0], "-v", *rest])


if __name__ == "__main__":
    main()
