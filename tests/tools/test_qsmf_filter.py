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
import subprocess
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_reference as ref  # noqa: E402

BINARY = None
EXAMPLE = None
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


class DoubleTest(unittest.TestCase):
    def check_bits(self, args, us, x1, x2, text=None):
        """Output must be exactly '%.17g %.17g' of the identity reference, line for line."""
        text = text if text is not None else "".join(f"{u!r}\n" for u in us)
        rc, out, err = run(args, text)
        self.assertEqual(rc, 0, err)
        F = float(args[args.index("--F") + 1])
        alpha = float(args[args.index("--alpha") + 1]) if "--alpha" in args else 1.0
        T = float(args[args.index("--T") + 1])
        expected, _ = ref.qsmf_identity(us, F, alpha, T, x1, x2)
        got = out.splitlines()
        self.assertEqual(len(got), len(us))
        for k, ((e1, e2), line) in enumerate(zip(expected, got)):
            self.assertEqual(line, "%.17g %.17g" % (e1, e2), f"sample {k + 1}")
        # %.17g round-trips: the text reads back as the reference's bits
        back = [tuple(float(f) for f in line.split()) for line in got]
        self.assertEqual(back, [tuple(e) for e in expected])
        return back

    def test_example_from_first_sample(self):
        # Without --x0 the state starts at the first sample with zero derivative.
        us = [float(line) for line in read_example().split()]
        out = self.check_bits(QSMF, us, us[0], 0.0, text=read_example())
        self.assertEqual(out[0], (us[0], 0.0))

    def test_at_rest_at_zero_like_the_paper(self):
        us = noisy_impulsive(3000, seed=1)
        self.check_bits(QSMF + ["--x0", "0", "--v0", "0"], us, 0.0, 0.0)

    def test_x0_v0_set_the_state(self):
        us = noisy_impulsive(500, seed=2)
        self.check_bits(QSMF + ["--x0", "0.5", "--v0", "-2"], us, 0.5, -2.0)
        self.check_bits(QSMF + ["--x0", "0.25"], us, 0.25, 0.0)  # --v0 defaults to 0

    def test_matches_the_paper_as_written(self):
        # (21) as the paper writes it differs from the identity form only by rounding.
        us = noisy_impulsive(2000, seed=3)
        rc, out, err = run(QSMF + ["--x0", "0", "--v0", "0"], "".join(f"{u!r}\n" for u in us))
        self.assertEqual(rc, 0, err)
        got = [tuple(map(float, l.split())) for l in out.splitlines()]
        for k, ((g1, g2), (p1, p2)) in enumerate(zip(got, ref.qsmf_paper(us, 200.0, 4.0, 0.001, 0.0, 0.0))):
            self.assertAlmostEqual(g1, p1, delta=1e-9, msg=f"x1 at sample {k + 1}")
            self.assertAlmostEqual(g2, p2, delta=1e-6, msg=f"x2 at sample {k + 1}")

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
        self.check_bits(["--F", "200", "--alpha", "1", "--T", "0.001"], us, us[0], 0.0)

    def test_blank_lines_and_spaces(self):
        us = noisy_impulsive(50, seed=5)
        clean = "".join(f"{u!r}\n" for u in us)
        messy = "\n  \n" + "".join(f" \t{u!r}  \r\n" + ("\n" if k % 7 == 0 else "") for k, u in enumerate(us)) + "\n\n"
        self.assertEqual(run(QSMF, messy)[:2], run(QSMF, clean)[:2])
        # no newline after the last line
        self.assertEqual(run(QSMF, clean.rstrip("\n"))[:2], run(QSMF, clean)[:2])

    def test_nan_and_inf_are_rejected_and_held(self):
        rc, out, err = run(QSMF, "1\n2\nnan\n-inf\ninfinity\nNAN\n3\n")
        self.assertEqual(rc, 0, err)
        got = out.splitlines()
        self.assertEqual(len(got), 7)
        self.assertTrue(all(g == got[1] for g in got[2:6]), got)  # held while rejected
        expected, rejected = ref.qsmf_identity([1, 2, math.nan, -math.inf, math.inf, math.nan, 3],
                                               200.0, 4.0, 0.001, 1.0, 0.0)
        self.assertEqual(rejected, 4)
        self.assertEqual(got, ["%.17g %.17g" % e for e in expected])
        self.assertIn("4 samples rejected", err)
        # Huge values (beyond max/4, and strtod's overflow to inf) are refused the same way.
        rc, out, err = run(QSMF, "1\n1e308\n1e999\n1\n")
        self.assertEqual(rc, 0)
        self.assertIn("2 samples rejected", err)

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


class FloatTest(unittest.TestCase):
    def test_float_bit_exact(self):
        texts = [f"{u:.9g}" for u in noisy_impulsive(2000, seed=6)]
        rc, out, err = run(QSMF + ["--type", "float", "--x0", "0"], "\n".join(texts) + "\n")
        self.assertEqual(rc, 0, err)
        f32 = np.float32
        params = [ref.nearest_float32(t) for t in ("200", "4", "0.001")]
        us = [ref.nearest_float32(t) for t in texts]
        expected, _ = ref.qsmf_identity(us, *params, f32(0), f32(0), R=f32)
        got = out.splitlines()
        self.assertEqual(len(got), len(expected))
        for k, ((e1, e2), line) in enumerate(zip(expected, got)):
            self.assertEqual(line, "%.9g %.9g" % (float(e1), float(e2)), f"sample {k + 1}")
            a, b = (np.float32(x) for x in line.split())  # %.9g reads back to the same float
            self.assertEqual((a.view(np.uint32), b.view(np.uint32)), (e1.view(np.uint32), e2.view(np.uint32)))

    def test_float_parses_samples_with_single_rounding(self):
        # 1.00000005960464477539062500000000001 is just above a tie between two floats: strtof
        # rounds up, strtod-then-cast rounds to the even float below.
        text = "1.000000059604644775390625000000000001"
        rc, out, _ = run(QSMF + ["--type", "float"], text + "\n")
        self.assertEqual(rc, 0)
        self.assertEqual(np.float32(out.split()[0]), ref.nearest_float32(text))
        self.assertNotEqual(ref.nearest_float32(text), np.float32(1.0))


class FixedTest(unittest.TestCase):
    def check_fixed(self, type_name, q, us, extra=(), x0=None, v0=None, F=200.0, alpha=4.0, T=0.001):
        text = "".join(f"{u!r}\n" for u in us)
        args = ["--F", repr(F), "--alpha", repr(alpha), "--T", repr(T), "--type", type_name, *extra]
        rc, out, err = run(args, text)
        self.assertEqual(rc, 0, err)
        expected = ref.qsmf_fixed(us, F, alpha, T, q, x0, v0)
        got = out.splitlines()
        self.assertEqual(len(got), len(us))
        held = ("0", "0")
        for k, (e, line) in enumerate(zip(expected, got)):
            f = line.split()
            if e is None:
                self.assertEqual(tuple(f), held, f"rejected sample {k + 1} must hold")
                continue
            held = tuple(f)
            # The text is the exact decimal of raw / 2^frac.
            raws = tuple(Fraction(x) * (1 << q.frac) for x in f)
            self.assertTrue(all(r.denominator == 1 for r in raws), line)
            self.assertEqual(tuple(int(r) for r in raws), e, f"sample {k + 1}: {line}")
        return got, err

    def test_q16_16_exact(self):
        self.check_fixed("q16_16", ref.QFormat(32, 16), noisy_impulsive(3000, seed=7))

    def test_q8_24_and_q24_8_exact(self):
        us = noisy_impulsive(1500, seed=8)
        self.check_fixed("q8_24", ref.QFormat(32, 24), us, x0=0.0, v0=0.0, extra=("--x0", "0"))
        self.check_fixed("q24_8", ref.QFormat(32, 8), [u * 1000 for u in us], F=2e5, T=0.001)

    def test_fixed_x0_v0_and_rejection(self):
        us = [1.0, math.nan, 2.0, math.inf, 2.0]
        got, err = self.check_fixed("q16_16", ref.QFormat(32, 16), us, x0=0.5, v0=-2.0,
                                    extra=("--x0", "0.5", "--v0", "-2"))
        self.assertIn("2 samples rejected", err)

    def test_fixed_clamps_out_of_range_samples(self):
        got, err = self.check_fixed("q8_24", ref.QFormat(32, 24), [0.0, 500.0, -1e6, 0.0])
        self.assertIn("2 samples clamped", err)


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
        self.assert_usage_error(QSMF + ["--column", "2"], "", "--column", "--csv")
        self.assert_usage_error(QSMF + ["--type", "int"], "", "--type", "'int'")
        self.assert_usage_error(QSMF + ["--filter", "kalman"], "", "--filter", "'kalman'")
        self.assert_usage_error(["--filter", "esds-be", *QSMF], "", "--alpha", "esds-be")
        self.assert_usage_error(QSMF + ["--cutoff", "5"], "", "--cutoff", "butterworth")
        self.assert_usage_error(QSMF + ["--window", "5"], "", "--window", "median")
        self.assert_usage_error(QSMF + ["--beta", "5"], "", "--beta", "one-euro")
        self.assert_usage_error(QSMF + ["--window", "x"], "", "--window", "'x'")

    def test_help_documents_every_option(self):
        rc, out, err = run(["--help"], "")
        self.assertEqual((rc, err), (0, ""))
        for opt in ["--filter", "--F", "--alpha", "--T", "--type", "--x0", "--v0", "--cutoff", "--window",
                    "--min-cutoff", "--beta", "--d-cutoff", "--csv", "--column", "--header", "--help",
                    "qsmf", "esds-be", "esds-euler", "butterworth", "median", "one-euro",
                    "double", "float", "q16_16", "q8_24", "q24_8", "Exit status", "example.txt"]:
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


def main():
    global BINARY, EXAMPLE
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--example", required=True)
    args, rest = parser.parse_known_args()
    BINARY, EXAMPLE = args.binary, args.example
    unittest.main(argv=[sys.argv[0], "-v", *rest])


if __name__ == "__main__":
    main()
