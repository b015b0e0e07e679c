#!/usr/bin/env python3
"""Tests of the qsmf-tune command line: runs the built binary on recordings made here (Python's own
random numbers, not the sim's generators), checks its three output formats, that its choice run
through the built qsmf-filter is close to the best a grid that sees the truth finds, and its exit
status and messages on bad input.

Usage: test_qsmf_tune.py --binary PATH --filter PATH [--config EXAMPLE.conf --sim PATH --node PATH
                         --workdir DIR] [unittest args, e.g. a TestCase name]
(NodeTest needs the last four: it tunes a channel of the example node configuration from the
candump log qsmf-sim writes for its ultrasonic scenario.)
"""
import argparse
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

BINARY = None
FILTER = None
CONFIG = None
SIM = None
NODE = None
WORKDIR = None


def run(args, text="", binary=None):
    p = subprocess.run([binary or BINARY, *args], input=text, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def dropout_recording(seed, n=4000, T=0.01):
    """A chair moved slowly in front of an ultrasonic sensor (cm), Gaussian noise, bursts of
    missing echoes that read 0."""
    rng = random.Random(seed)
    truth, u = [], []
    k = 0
    while len(u) < n:
        t = len(u) * T
        x = 55.0 if t < 12 else (35.0 if t > 28 else 55.0 - 20.0 * (t - 12) / 16)
        if rng.random() < 0.05:
            for _ in range(rng.randint(1, 4)):
                if len(u) < n:
                    truth.append(x)
                    u.append(0.0)
            continue
        truth.append(x)
        u.append(x + rng.gauss(0.0, 0.3))
        k += 1
    return u, truth


def impulsive_sine(seed, n=5000):
    """A 0.5 Hz sine at 1 kHz with Gaussian noise and 3 % impulse bursts."""
    rng = random.Random(seed)
    truth = [20 + 10 * math.sin(2 * math.pi * 0.5 * k * 0.001) for k in range(n)]
    u = [x + rng.gauss(0.0, 0.05) for x in truth]
    k = 0
    while k < n:
        if rng.random() < 0.02:
            amp = rng.choice((-1, 1)) * rng.uniform(5, 20)
            for _ in range(rng.randint(1, 6)):
                if k < n:
                    u[k] += amp
                    k += 1
        k += 1
    return u, truth


def lines(values):
    return "".join("%r\n" % v for v in values)


def rmse_of_filter(u, truth, F, alpha, T, hold_zero=False):
    """RMSE against the truth of the built qsmf-filter's output, after the first tenth."""
    text = "".join(("nan" if (hold_zero and v == 0.0) else repr(v)) + "\n" for v in u)
    rc, out, err = run(["--F", repr(F), "--alpha", repr(alpha), "--T", repr(T)], text, FILTER)
    assert rc == 0, err
    y = [float(line.split()[0]) for line in out.splitlines()]
    k0 = int(math.ceil(0.1 * len(y)))
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(y[k0:], truth[k0:])) / (len(y) - k0))


class FormatTest(unittest.TestCase):
    def test_json_has_the_numbers_the_hold_choice_and_the_diagnostics(self):
        u, _ = dropout_recording(1)
        rc, out, err = run(["--T", "0.01", "--sentinel", "0", "--format", "json"], lines(u))
        self.assertEqual(rc, 0, err)
        self.assertEqual(out.count("\n"), 1)
        j = json.loads(out)
        for key in ("F", "alpha", "T", "expected_rmse"):
            self.assertIsInstance(j[key], (int, float), key)
        self.assertEqual(j["T"], 0.01)
        self.assertGreater(j["F"], 0)
        self.assertGreaterEqual(j["alpha"], 1)
        self.assertIs(j["hold_sentinels"], True)
        d = j["diagnostics"]
        for key in ("noise_sigma", "impulse_fraction", "sentinel_fraction", "longest_burst", "residual_white",
                    "expected_lag_s", "expected_rmse_raw", "expected_rmse_held"):
            self.assertIn(key, d)
        self.assertEqual(d["samples"], len(u))
        self.assertEqual(d["sentinel"], sum(1 for v in u if v == 0.0))
        self.assertLess(d["expected_rmse_held"], d["expected_rmse_raw"])
        self.assertAlmostEqual(d["noise_sigma"], 0.3, delta=0.03)
        self.assertIsInstance(j["warnings"], list)
        # Without --sentinel there is no hold_sentinels.
        rc, out, err = run(["--T", "0.01", "--format", "json"], lines(u))
        self.assertEqual(rc, 0, err)
        self.assertNotIn("hold_sentinels", json.loads(out))

    def test_ini_and_text_say_the_same_numbers(self):
        u, _ = impulsive_sine(2)
        rc, out, err = run(["--T", "0.001", "--format", "json"], lines(u))
        j = json.loads(out)
        rc, ini, err = run(["--T", "0.001", "--format", "ini"], lines(u))
        self.assertEqual(rc, 0, err)
        kv = dict(line.split(" = ") for line in ini.splitlines() if not line.startswith("#"))
        self.assertEqual(set(kv), {"F", "alpha", "T"})
        self.assertEqual(float(kv["F"]), j["F"])
        self.assertEqual(float(kv["alpha"]), j["alpha"])
        self.assertEqual(float(kv["T"]), 0.001)
        rc, text, err = run(["--T", "0.001"], lines(u))
        self.assertEqual(rc, 0, err)
        self.assertIn("choice     F = %s" % kv["F"], text)
        self.assertIn("qsmf-filter --F %s --alpha %s --T 0.001 < RECORDING" % (kv["F"], kv["alpha"]), text)

    def test_the_printed_command_runs(self):
        u, _ = dropout_recording(3)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "rec.txt")
            with open(path, "w") as f:
                f.write(lines(u))
            rc, text, err = run(["--T", "0.01", "--sentinel", "0"], lines(u))
            self.assertEqual(rc, 0, err)
            cmd = [ln for ln in text.splitlines() if ln.startswith("command")][0][len("command"):].strip()
            self.assertIn("awk", cmd)  # the sentinels are held: turned into nan first
            cmd = cmd.replace("RECORDING", path).replace("qsmf-filter", FILTER, 1)
            p = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, timeout=60)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertEqual(len(p.stdout.splitlines()), len(u))
            self.assertIn("samples rejected", p.stderr)  # the held ones

    def test_csv_input_reads_the_same_samples(self):
        u, _ = impulsive_sine(4, n=3000)
        rc, plain, err = run(["--T", "0.001", "--format", "json"], lines(u))
        csv_named = "t,pos\n" + "".join("%r,%r\n" % (k * 0.001, v) for k, v in enumerate(u))
        csv_bare = "".join("%r,%r\n" % (k * 0.001, v) for k, v in enumerate(u))
        for args, text in ((["--csv", "--column", "pos"], csv_named), (["--csv", "--column", "2", "--header"], csv_named),
                           (["--csv", "--column", "2"], csv_bare)):
            rc, out, err = run(["--T", "0.001", "--format", "json", *args], text)
            self.assertEqual(rc, 0, err)
            self.assertEqual(json.loads(out)["F"], json.loads(plain)["F"], args)
        rc, text, err = run(["--T", "0.001", "--csv", "--column", "pos"], csv_named)
        self.assertIn("qsmf-filter --csv --column pos --F", text)


class ChoiceTest(unittest.TestCase):
    """The CLI end to end against the truth: the tuned F, alpha through qsmf-filter against the
    best of a grid of (F, alpha) through qsmf-filter (1/6 decade, alpha 1, 2, 4)."""

    def check(self, u, truth, T, sentinel, bound):
        args = ["--T", repr(T), "--format", "json"] + (["--sentinel", "0"] if sentinel else [])
        rc, out, err = run(args, lines(u))
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        hold = j.get("hold_sentinels", False)
        tuned = rmse_of_filter(u, truth, j["F"], j["alpha"], T, hold)
        best = min(rmse_of_filter(u, truth, F, a, T, hold) for F in [j["F"] * 10 ** (i / 6) for i in range(-9, 10)]
                   for a in (1.0, 2.0, 4.0))
        self.assertLess(tuned, bound * best, (j["F"], j["alpha"], tuned, best))
        return j

    def test_dropouts_held(self):
        j = self.check(*dropout_recording(5), 0.01, True, 1.1)
        self.assertIs(j["hold_sentinels"], True)

    def test_impulse_bursts(self):
        self.check(*impulsive_sine(6), 0.001, False, 1.1)

    def test_alpha_list_restricts_the_choice(self):
        u, _ = impulsive_sine(9, n=3000)
        for arg, allowed in (("4", {4.0}), ("1,2.5", {1.0, 2.5})):
            rc, out, err = run(["--T", "0.001", "--format", "json", "--alpha", arg], lines(u))
            self.assertEqual(rc, 0, err)
            self.assertIn(json.loads(out)["alpha"], allowed)


def false_echo_recording(seed, n=20000, T=0.001):
    """A slow sine (cm) at 1 kHz with Gaussian noise and 4 % false echoes (short readings, 30 to
    70 % of the distance): impulses that cannot be told by a value. Returns u and the truth's
    derivative."""
    rng = random.Random(seed)
    u, velocity = [], []
    for k in range(n):
        t = k * T
        x = 50 + 10 * math.sin(2 * math.pi * 0.3 * t)
        velocity.append(10 * 2 * math.pi * 0.3 * math.cos(2 * math.pi * 0.3 * t))
        u.append(x * rng.uniform(0.3, 0.7) if rng.random() < 0.04 else x + rng.gauss(0.0, 0.3))
    return u, velocity


def held_dropout_recording(seed, n=6000, T=0.01):
    """A range finder's distance (cm) at 100 Hz, a slow sine with Gaussian noise, 5 % of the
    samples in bursts of 1-6 missing echoes that read 0 (held with --sentinel 0). Returns u and
    the truth's derivative."""
    rng = random.Random(seed)
    u, velocity, missing = [], [], 0
    for k in range(n):
        t = k * T
        velocity.append(15 * 2 * math.pi * 0.2 * math.cos(2 * math.pi * 0.2 * t))
        if missing == 0 and rng.random() < 0.05 / 3.5:
            missing = rng.randint(1, 6)
        x = 40 + 15 * math.sin(2 * math.pi * 0.2 * t) + rng.gauss(0.0, 0.3)
        u.append(0.0 if missing > 0 else x)
        missing = max(0, missing - 1)
    return u, velocity


def held(u):
    """The recording as qsmf-filter is fed it with the sentinel 0 held (the tuner's choice)."""
    return "".join("nan\n" if x == 0.0 else repr(x) + "\n" for x in u)


def estimator_rmse(args, text, velocity, skip):
    p = subprocess.run([FILTER, *args], input=text, capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    x2 = [float(ln.split()[1]) for ln in p.stdout.splitlines()]
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(x2[skip:], velocity[skip:])) / (len(x2) - skip))


def estimator_args(j, T):
    """qsmf-filter's arguments for qsmf's x2 and for the stage, as the JSON gives them."""
    st = j["velocity"]["stage"]
    x2 = ["--F", repr(j["F"]), "--alpha", repr(j["alpha"]), "--T", T]
    stage = ["--F", repr(st["F"]), "--alpha", repr(st["alpha"]), "--T", T,
             "--velocity-stage", repr(st["ratio"])]
    return x2, stage


def gated_args(j, T):
    """qsmf-filter's arguments for the gated stage, as the JSON's velocity.gated gives them."""
    g = j["velocity"]["gated"]
    return ["--F", repr(g["F"]), "--alpha", repr(g["alpha"]), "--T", T, "--gated-stage",
            repr(g["ratio"]), "--gate", repr(g["gate"])]


def burst_recording(seed, n=20000, T=0.001):
    """A slow sine (cm) at 1 kHz with Gaussian noise and, at 1 % of the samples, a burst of 3
    to 15 readings offset by 3 to 15 cm: impulses that a value cannot tell and a Kalman filter on
    the input cannot refuse. Returns u and the truth's derivative."""
    rng = random.Random(seed)
    u, velocity, left, off = [], [], 0, 0.0
    for k in range(n):
        t = k * T
        x = 50 + 10 * math.sin(2 * math.pi * 0.3 * t)
        velocity.append(10 * 2 * math.pi * 0.3 * math.cos(2 * math.pi * 0.3 * t))
        if left == 0 and rng.random() < 0.01:
            left, off = rng.randint(3, 15), rng.choice((-1, 1)) * rng.uniform(3.0, 15.0)
        u.append(x + rng.gauss(0.0, 0.3) + (off if left > 0 else 0.0))
        left = max(0, left - 1)
    return u, velocity


class DerivativeTest(unittest.TestCase):
    """--objective derivative: the velocity estimator chosen without the truth (qsmf's x2 or the
    velocity stage, each at its own F and alpha, scored the same way), and the qsmf-filter
    arguments that reproduce it (issue 23)."""

    def test_false_echoes_get_the_better_of_x2_and_the_stage_and_its_args_give_it(self):
        for seed in (3, 4):
            u, velocity = false_echo_recording(seed)
            rc, out, err = run(["--T", "0.001", "--objective", "derivative", "--format", "json"],
                               lines(u))
            self.assertEqual(rc, 0, err)
            j = json.loads(out)
            v = j["velocity"]
            self.assertIn(v["estimator"], ("x2", "stage", "gated"))
            a_x2, a_stage = estimator_args(j, "0.001")
            each = {"x2": a_x2, "stage": a_stage, "gated": gated_args(j, "0.001")}
            rmse = {k: estimator_rmse(a, lines(u), velocity, 2000) for k, a in each.items()}
            chosen = rmse[v["estimator"]]
            # Against the truth, the choice is the best one (a near tie may go either way: 2 %
            # is about the estimate's own scatter between them).
            self.assertLessEqual(chosen, 1.02 * min(rmse.values()), (seed, v["estimator"], rmse))
            args = j["qsmf_filter_args"]
            want = each[v["estimator"]]
            self.assertEqual(args[0::2], want[0::2])
            self.assertEqual([float(x) for x in args[1::2]], [float(x) for x in want[1::2]])
            self.assertEqual(estimator_rmse(args, lines(u), velocity, 2000), chosen)
            # The text output's command line is the same arguments.
            rc, text, err = run(["--T", "0.001", "--objective", "derivative"], lines(u))
            self.assertIn("qsmf-filter " + " ".join(args) + " < RECORDING", text)
            self.assertIn("velocity   " + {"stage": "the velocity stage", "x2": "qsmf's x2",
                                          "gated": "the gated stage"}[v["estimator"]], text)

    def test_dense_bursts_get_the_gated_stage_and_its_args_give_the_velocity_it_describes(self):
        for seed in (1, 2):
            u, velocity = burst_recording(seed)
            rc, out, err = run(["--T", "0.001", "--objective", "derivative", "--format", "json"],
                               lines(u))
            self.assertEqual(rc, 0, err)
            j = json.loads(out)
            v = j["velocity"]
            self.assertEqual(v["estimator"], "gated", v)
            args = j["qsmf_filter_args"]
            self.assertEqual(args[0::2], ["--F", "--alpha", "--T", "--gated-stage", "--gate"])
            g = v["gated"]
            self.assertEqual([float(x) for x in args[1::2]],
                             [g["F"], g["alpha"], 0.001, g["ratio"], g["gate"]])
            got = estimator_rmse(args, lines(u), velocity, 2000)
            # The same filter as --filter gated-stage spelled out, bit for bit.
            self.assertEqual(got, estimator_rmse(
                ["--filter", "gated-stage", "--F", args[1], "--alpha", args[3], "--T", "0.001",
                 "--ratio", args[7], "--gate", args[9]], lines(u), velocity, 2000))
            # The velocity it describes: its expected RMSE against the truth's within 15 %, and
            # better than x2 and the stage (measured 1.24x on these recordings).
            self.assertLess(abs(g["expected_rmse_x2"] / got - 1), 0.15, (g, got))
            a_x2, a_stage = estimator_args(j, "0.001")
            for other in (a_x2, a_stage):
                self.assertLess(got, estimator_rmse(other, lines(u), velocity, 2000) / 1.1)
            rc, text, err = run(["--T", "0.001", "--objective", "derivative"], lines(u))
            self.assertIn("qsmf-filter " + " ".join(args) + " < RECORDING", text)
            self.assertIn("velocity   the gated stage (F = ", text)
            # The ini output's node keys are the gated stage's (as --config --write-config
            # writes them, NodeTest): its F and alpha, velocity = gated, its ratio and gate.
            rc, ini, err = run(["--T", "0.001", "--objective", "derivative", "--format", "ini"],
                               lines(u))
            self.assertIn("\nF = %s\nalpha = %s\n" % (args[1], args[3]), ini)
            self.assertIn("\nvelocity = gated\nvelocity_ratio = %s\nvelocity_gate = %s\n"
                          % tuple(args[7::2]), ini)

    def test_on_held_dropouts_the_velocity_is_within_1_05_of_the_kalman_oracle(self):
        # Issue 23's done-when: where the bad samples are known and held, a Kalman filter on the
        # input is the alternative to beat; its oracle is the best ratio of a grid that sees the
        # truth (Lambda = ratio T^2 at 4 per decade from 1e-8 to 1000).
        u, velocity = held_dropout_recording(1)
        rc, out, err = run(["--T", "0.01", "--objective", "derivative", "--sentinel", "0",
                            "--format", "json"], lines(u))
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        text = held(u) if j["hold_sentinels"] else lines(u)
        got = estimator_rmse(j["qsmf_filter_args"], text, velocity, 600)
        oracle = min(estimator_rmse(["--filter", "kalman", "--ratio", repr(10 ** (i / 4) / 1e-4),
                              "--T", "0.01"], held(u), velocity, 600) for i in range(-32, 12))
        self.assertLessEqual(got, 1.05 * oracle, (j["velocity"], got, oracle))

    def test_a_clean_fast_sine_gets_the_better_of_the_two_too(self):
        # A 200 Hz sine at 1 kHz with almost no noise: the CV model fits it only at a tracking
        # index near 300, where the Kalman filter passes its readings through.
        rng = random.Random(4)
        w = 2 * math.pi * 200
        u = [math.sin(w * k * 0.001) + rng.gauss(0.0, 1e-4) for k in range(4000)]
        velocity = [w * math.cos(w * k * 0.001) for k in range(4000)]
        rc, out, err = run(["--T", "0.001", "--objective", "derivative", "--format", "json"], lines(u))
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        a_x2, a_stage = estimator_args(j, "0.001")
        x2 = estimator_rmse(a_x2, lines(u), velocity, 400)
        stage = estimator_rmse(a_stage, lines(u), velocity, 400)
        chosen, other = (stage, x2) if j["velocity"]["estimator"] == "stage" else (x2, stage)
        self.assertLessEqual(chosen, 1.02 * other, (j["velocity"], x2, stage))

    def test_the_value_objective_has_the_args_and_no_velocity(self):
        u, _ = impulsive_sine(2)
        rc, out, err = run(["--T", "0.001", "--format", "json"], lines(u))
        j = json.loads(out)
        self.assertNotIn("velocity", j)
        self.assertEqual(j["qsmf_filter_args"][0::2], ["--F", "--alpha", "--T"])
        self.assertEqual([float(x) for x in j["qsmf_filter_args"][1::2]], [j["F"], j["alpha"], 0.001])


class ErrorTest(unittest.TestCase):
    def assert_usage_error(self, args, text, *needles):
        rc, out, err = run(args, text)
        self.assertEqual(rc, 2, f"{args}: {err}")
        self.assertTrue(err.startswith("qsmf-tune: "), err)
        self.assertEqual(out, "")
        for n in needles:
            self.assertIn(n, err, args)
        return err

    def test_unparsable_line_names_its_number(self):
        good = lines(impulsive_sine(7, n=400)[0])
        for bad in ["abc", "1.2.3", "5abc", "1 2", "1,5", "--1"]:
            self.assert_usage_error(["--T", "0.001"], good + bad + "\n" + good, "line 401", f"'{bad}'")
        self.assert_usage_error(["--T", "0.001", "--csv", "--column", "2"], "0,1\n0,x\n", "line 2, column 2: 'x'")
        self.assert_usage_error(["--T", "0.001", "--csv", "--column", "pos"], "t,x\n1,2\n", "no column 'pos'")

    def test_control_bytes_are_refused_as_qsmf_filter_refuses_them(self):
        good = lines(impulsive_sine(7, n=400)[0])
        self.assert_usage_error(["--T", "0.001"], good + "2\x003\n", "line 401", "control character \\x00")

    def test_bad_period(self):
        for T in ["0", "-0.01", "nan", "inf", "1ms"]:
            self.assert_usage_error(["--T", T], "1\n", "--T")

    def test_too_few_samples_and_everything_masked(self):
        self.assert_usage_error(["--T", "0.001"], lines([1.0] * 40), "too few samples: 40",
                                "record at least 0.01 s more")
        self.assert_usage_error(["--T", "0.001", "--sentinel", "0"], lines([0.0] * 500), "every sample is masked")
        self.assert_usage_error(["--T", "0.001", "--range", "5:6"], lines([1.0] * 500), "every sample is masked")
        self.assert_usage_error(["--T", "0.001"], "nan\ninf\n-inf\n" * 100, "too few samples: 0 finite")

    def test_nonfinite_samples_are_skipped_and_counted(self):
        u, _ = impulsive_sine(8, n=3000)
        text = lines(u).replace("\n", "\nnan\n", 7) + "inf\n-inf\n"
        rc, out, err = run(["--T", "0.001", "--format", "json"], text)
        self.assertEqual(rc, 0, err)
        self.assertEqual(json.loads(out)["diagnostics"]["nonfinite"], 9)
        self.assertIn("9 samples not finite", err)

    def test_every_missing_option_in_one_message(self):
        err = self.assert_usage_error([], "", "missing --T SECONDS")
        err = self.assert_usage_error(["--config", "node.conf"], "", "missing --channel NAME, --replay CANDUMP.LOG")
        err = self.assert_usage_error(["--channel", "x", "--write-config", "o"], "", "missing --T SECONDS",
                                      "--channel (needs --config)", "--write-config (needs --config)")
        self.assert_usage_error(["--config", "c", "--channel", "x", "--replay", "l", "--T", "1", "--csv"], "",
                                "--T (the channel's T is used)", "--csv/--header/--column")

    def test_bad_options(self):
        self.assert_usage_error(["--T", "0.001", "--bogus"], "", "--bogus")
        self.assert_usage_error(["--T", "0.001", "file.txt"], "", "file.txt")
        self.assert_usage_error(["--T", "0.001", "--T", "0.002"], "", "--T is given twice")
        self.assert_usage_error(["--T", "0.001", "--sentinel", "x"], "", "--sentinel", "'x'")
        self.assert_usage_error(["--T", "0.001", "--sentinel", "nan"], "", "--sentinel")
        self.assert_usage_error(["--T", "0.001", "--range", "5:1"], "", "--range", "LO < HI")
        self.assert_usage_error(["--T", "0.001", "--range", "5"], "", "--range", "LO:HI")
        self.assert_usage_error(["--T", "0.001", "--format", "xml"], "", "--format", "'xml'")
        self.assert_usage_error(["--T", "0.001", "--objective", "speed"], "", "--objective", "'speed'")
        self.assert_usage_error(["--T", "0.001", "--column", "2"], "", "--column (needs --csv)")
        self.assert_usage_error(["--T", "0.001", "--alpha", "0.5"], "", "--alpha", ">= 1")
        self.assert_usage_error(["--T", "0.001", "--alpha", "2,x"], "", "--alpha", "'x'")

    def test_control_bytes_in_arguments_are_escaped_in_messages(self):
        self.assert_usage_error(["--T", "0.001", "--bog\x1bus"], "", "'--bog\\x1bus'")
        self.assert_usage_error(["--T", "0.001", "--format", "js\x07"], "", "'js\\x07'")
        self.assert_usage_error(["--T", "0.001", "a\tb\x7f"], "", "\\x7f")

    def test_help(self):
        rc, out, err = run(["--help"])
        self.assertEqual(rc, 0)
        for word in ("--sentinel", "--range", "--config", "--write-config", "--format", "--objective"):
            self.assertIn(word, out)


def encoder_counts(seed, T=0.005, cpr=360, seconds=20.0):
    """A small robot wheel's encoder counts read every T (90 lines x4): rests and moves of half a
    turn to two turns in 1-3 s (minimum jerk), the count the floor of the angle, so a few counts
    per sample (a staircase); the truth is the velocity in counts/s."""
    rng = random.Random(seed)
    segments, t = [], 0.0
    pos = 0.0
    while t < seconds:
        rest = rng.uniform(0.3, 1.0)
        dur = rng.uniform(1.0, 3.0)
        by = rng.choice((-1, 1)) * rng.uniform(0.5, 2.0) * cpr
        segments.append((t + rest, dur, pos, by))
        t += rest + dur
        pos += by
    counts, vel = [], []
    for k in range(int(seconds / T)):
        tk = k * T
        p, v = 0.0, 0.0
        for t0, dur, p0, by in segments:
            if tk >= t0 + dur:
                p = p0 + by
            elif tk >= t0:
                s = (tk - t0) / dur
                p = p0 + by * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
                v = by / dur * (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4)
                break
            else:
                p = p0
                break
        counts.append(math.floor(p + rng.gauss(0.0, 0.1)))
        vel.append(v)
    return counts, vel


def x2_rmse(args, text, truth):
    rc, out, err = run(args, text, FILTER)
    assert rc == 0, err
    rows = [line.split(",") for line in out.splitlines() if line[0] != "x"]
    x2 = [float(r[1]) for r in rows]
    k0 = len(x2) // 10
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(x2[k0:], truth[k0:])) / (len(x2) - k0))


class ObjectiveTest(unittest.TestCase):
    """--objective value|derivative|both (issue 20)."""

    @classmethod
    def setUpClass(cls):
        cls.counts, cls.vel = encoder_counts(1)
        cls.csv = "".join("%d,%d\n" % (k * 5, c) for k, c in enumerate(cls.counts))

    def tune(self, *args, text=None):
        rc, out, err = run(["--T", "0.005", "--csv", "--column", "2", "--format", "json", *args],
                           text or self.csv)
        self.assertEqual(rc, 0, err)
        return json.loads(out)

    def test_counts_in_velocity_out(self):
        # Issue 20's "done when": on a counts column, an F inside its range, and qsmf-filter's x2
        # on it a velocity close to the best a grid that sees the truth finds.
        j = self.tune("--objective", "derivative")
        self.assertEqual(j["objective"], "derivative")
        d = j["diagnostics"]
        self.assertGreater(j["F"], 10 * d["F_min"])
        self.assertLess(j["F"], d["F_max"] / 10)
        self.assertFalse([w for w in j["warnings"] if "edge of the searched range" in w])
        base = ["--csv", "--column", "2", "--T", "0.005"]
        tuned = x2_rmse(base + ["--F", repr(j["F"]), "--alpha", repr(j["alpha"])], self.csv, self.vel)
        best = min(x2_rmse(base + ["--F", repr(j["F"] * 10 ** (i / 6)), "--alpha", repr(a)], self.csv, self.vel)
                   for i in range(-6, 7) for a in (1.0, 2.0, 4.0))
        self.assertLess(tuned, 1.15 * best, (j["F"], j["alpha"], tuned, best))
        # The value's choice is far higher (nearly no filtering: x2 the counts' staircase) and its
        # x2 worse.
        v = self.tune()
        self.assertEqual(v["objective"], "value")
        self.assertGreater(v["F"], 10 * j["F"])
        self.assertGreater(x2_rmse(base + ["--F", repr(v["F"]), "--alpha", repr(v["alpha"])], self.csv,
                                   self.vel), 1.2 * tuned)
        self.assertLess(j["expected_rmse_x2"], v["expected_rmse_x2"])

    def test_every_format_names_the_objective_and_both_errors(self):
        j = self.tune("--objective", "derivative")
        for key in ("expected_rmse", "expected_rmse_x2", "expected_lag_s"):
            self.assertIsInstance(j[key], (int, float), key)
        rc, ini, err = run(["--T", "0.005", "--csv", "--column", "2", "--objective", "derivative", "--format",
                            "ini"], self.csv)
        self.assertEqual(rc, 0, err)
        self.assertTrue(ini.startswith("# qsmf-tune, objective derivative: expected rmse x1 "), ini)
        self.assertIn(" /s, noise sigma ", ini)
        self.assertIn("\nF = ", ini)
        rc, text, err = run(["--T", "0.005", "--csv", "--column", "2", "--objective", "derivative"], self.csv)
        self.assertIn("objective  derivative (the error of x2, the derivative)", text)
        self.assertIn("expected   rmse x1 ", text)
        # The command and the ini's node keys are the velocity's (x2's, or the stage's F, alpha and
        # velocity = stage with its ratio, or the gated stage's with velocity = gated, its ratio
        # and its gate).
        self.assertIn("qsmf-filter --csv --column 2 " + " ".join(j["qsmf_filter_args"]), text)
        if j["velocity"]["estimator"] == "gated":
            args = j["qsmf_filter_args"]
            self.assertIn("\nF = %s\nalpha = %s\n" % (args[1], args[3]), ini)
            self.assertIn("\nvelocity = gated\nvelocity_ratio = %s\nvelocity_gate = %s\n"
                          % tuple(args[7::2]), ini)
            return
        self.assertIn("qsmf-filter --csv --column 2 --F %s " % ini.split("\nF = ")[1].split("\n")[0], text)
        self.assertIn("\nvelocity = %s\n" % j["velocity"]["estimator"], ini)
        if j["velocity"]["estimator"] == "stage":
            self.assertIn("\nvelocity_ratio = %s\n" % j["qsmf_filter_args"][-1], ini)

    def test_both(self):
        b = self.tune("--objective", "both")
        v, d = self.tune(), self.tune("--objective", "derivative")
        self.assertEqual(b["objective"], "both")
        both = b["both"]
        self.assertGreaterEqual(both["x1_ratio"], 1.0)
        self.assertGreaterEqual(both["x2_ratio"], 1.0)
        self.assertEqual(both["served"], max(both["x1_ratio"], both["x2_ratio"]) <= 1.10)
        self.assertLessEqual(d["F"] * 0.99, b["F"])
        self.assertLessEqual(b["F"], v["F"] * 1.01)
        for own in (both["value"], both["derivative"]):
            for key in ("F", "alpha", "expected_rmse", "expected_rmse_x2"):
                self.assertIn(key, own)
        if not both["served"]:
            self.assertTrue([w for w in b["warnings"] if w.startswith("no single (F, alpha)")])
        rc, text, err = run(["--T", "0.005", "--csv", "--column", "2", "--objective", "both"], self.csv)
        self.assertIn("both       the value's own choice: F = ", text)
        self.assertIn("both       the derivative's own choice: F = ", text)

    def test_steps(self):
        # Four jumps of 0.4-1.1 at rest under noise of 0.01 (a seeded generator): the derivative
        # takes them as steps and says so; --steps off reads them as motion; a bad value is refused.
        rng = random.Random(4)
        levels = [0.0, 0.8, -0.3, 0.5, 1.6]
        text = "".join("%.6f\n" % (lv + rng.gauss(0, 0.01)) for lv in levels for _ in range(700))
        rc, out, err = run(["--T", "0.001", "--objective", "derivative", "--format", "json"], text)
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        self.assertEqual(j["diagnostics"]["steps"], 4)
        self.assertTrue([w for w in j["warnings"] if w.startswith("the input jumps 4 times")], j["warnings"])
        rc, out, err = run(["--T", "0.001", "--objective", "derivative", "--format", "json",
                            "--steps", "off"], text)
        self.assertEqual(rc, 0, err)
        off = json.loads(out)
        self.assertEqual(off["diagnostics"]["steps"], 0)
        self.assertGreater(off["expected_rmse_x2"], 10 * j["expected_rmse_x2"])
        rc, out, err = run(["--T", "0.001", "--steps", "maybe"], text)
        self.assertEqual(rc, 2)
        self.assertIn("--steps: 'maybe' is not on or off", err)

    def test_bad_objective(self):
        rc, out, err = run(["--T", "0.005", "--objective", "x2"], "1\n")
        self.assertEqual(rc, 2)
        self.assertIn("--objective: 'x2' is not value, derivative or both", err)
        rc, out, err = run(["--T", "0.005", "--objective", "value", "--objective", "both"], "1\n")
        self.assertEqual(rc, 2)
        self.assertIn("--objective is given twice", err)

    def test_short_recordings(self):
        u, _ = dropout_recording(11, n=110)
        for objective in ("value", "derivative"):
            rc, out, err = run(["--T", "0.01", "--sentinel", "0", "--objective", objective, "--format", "json"], lines(u))
            self.assertEqual(rc, 0, err)
            j = json.loads(out)
            self.assertTrue([w for w in j["warnings"] if w.startswith("short recording: 110 samples (1.1 s at T = 0.01 s)")],
                            j["warnings"])
        rc, out, err = run(["--T", "0.01"], lines(u[:40]))
        self.assertEqual(rc, 2)
        self.assertIn("too few samples: 40 finite (0.4 s at T = 0.01 s)", err)
        self.assertIn("record at least 0.1 s more", err)


class TimeTest(unittest.TestCase):
    """--csv --time-column: a logger's jittered time stamps (issue 20)."""

    @classmethod
    def setUpClass(cls):
        counts, vel = encoder_counts(2, T=0.001, seconds=20.0)
        rng = random.Random(5)
        cls.rows, cls.vel = [], []
        k = 0
        t = 24.364
        while k < len(counts):  # read every 5 +- 1.5 ms: the count at that time
            cls.rows.append((t, counts[k]))
            cls.vel.append(vel[k])
            step = 0.005 + rng.uniform(-0.0015, 0.0015)
            t += step
            k = int(round((t - 24.364) / 0.001))
        cls.ms = "".join("%d, %d\n" % (round(1000 * a), c) for a, c in cls.rows)

    def test_tunes_at_the_median_interval_and_says_how_much_they_jitter(self):
        args = ["--csv", "--column", "2", "--time-column", "1", "--time-unit", "ms", "--objective", "derivative"]
        rc, out, err = run(args + ["--format", "json"], self.ms)
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        ts = j["timestamps"]
        self.assertEqual(j["T"], 0.005)
        self.assertIs(ts["T_is_median"], True)
        self.assertAlmostEqual(ts["jitter"], 0.2, delta=0.05)
        self.assertEqual(ts["intervals"], len(self.rows) - 1)
        self.assertTrue([w for w in j["warnings"] if w.startswith("the intervals jitter by +-")])
        # The printed command steps over the measured intervals; its x2 follows the motion.
        rc, text, err = run(args, self.ms)
        cmd = [ln for ln in text.splitlines() if ln.startswith("command")][0].split()
        self.assertIn("--time-column", cmd)
        filt = cmd[cmd.index("qsmf-filter") + 1:cmd.index("<")]
        tuned = x2_rmse(filt, self.ms, self.vel)
        raw = x2_rmse(["--csv", "--column", "2", "--time-column", "1", "--time-unit", "ms", "--F", "1e12",
                       "--alpha", "1"], self.ms, self.vel)
        self.assertLess(tuned, raw / 1.2)
        # --T given: tuned at it.
        rc, out, err = run(args + ["--T", "0.004", "--format", "json"], self.ms)
        self.assertEqual(json.loads(out)["T"], 0.004)

    def test_gaps_are_held_and_clock_times_read(self):
        rows = self.rows[:300] + self.rows[340:]
        clock = "".join("%02d:%02d:%06.3f,%d\n" % (int(a // 3600), int(a % 3600 // 60), a % 60, c) for a, c in rows)
        rc, out, err = run(["--csv", "--column", "2", "--time-column", "1", "--format", "json"], clock)
        self.assertEqual(rc, 0, err)
        ts = json.loads(out)["timestamps"]
        self.assertEqual(ts["gaps"], 1)
        self.assertGreater(ts["held"], 30)

    def test_bad_times_exit_2_naming_the_line(self):
        args = ["--csv", "--column", "2", "--time-column", "1"]
        text = "".join("%r,%d\n" % (0.01 * k, k) for k in range(300))
        for bad, needle in [(text + "2.99,4\n", "line 301, column 1: time '2.99' is not after the previous sample's (line 300)"),
                            (text + "x,4\n", "line 301, column 1: 'x' is not a time"),
                            (text.replace("0.5,", "0.5.1,", 1), "line 51, column 1: '0.5.1' is not a time")]:
            rc, out, err = run(args, bad)
            self.assertEqual(rc, 2, needle)
            self.assertIn(needle, err)
            self.assertEqual(out, "")
        for extra, needle in [(["--T", "0.01", "--time-column", "1"], "--time-column (needs --csv)"),
                              (["--T", "0.01", "--time-unit", "ms"], "--time-unit (needs --time-column)"),
                              (["--csv", "--time-column", "1", "--time-unit", "h"], "--time-unit: 'h' is not s or ms")]:
            rc, out, err = run(extra, "1\n")
            self.assertEqual(rc, 2, extra)
            self.assertIn(needle, err, extra)


class NodeTest(unittest.TestCase):
    """--config/--channel/--replay: the example configuration's ultrasonic channel (no echo = 80 cm)
    from the frames qsmf-sim plays for its ultrasonic-80cm scenario (the same sensor)."""

    @classmethod
    def setUpClass(cls):
        if not (CONFIG and SIM and NODE and WORKDIR):
            raise RuntimeError("NodeTest needs --config, --sim, --node and --workdir")
        cls.dir = os.path.join(WORKDIR, "node")
        shutil.rmtree(cls.dir, ignore_errors=True)
        os.makedirs(cls.dir)
        p = subprocess.run([SIM, "--hil-replay", "--scenario", "ultrasonic-80cm", "--quiet", "--no-traces",
                            "--node", NODE, "--out", cls.dir], capture_output=True, text=True, timeout=300)
        if p.returncode != 0:
            raise RuntimeError("qsmf-sim --hil-replay failed: " + p.stderr)
        cls.log = os.path.join(cls.dir, "hil-ultrasonic-80cm", "sensor.log")
        with open(os.path.join(cls.dir, "table.csv")) as f:
            cls.sim_row = [line.split(",") for line in f if line.startswith("ultrasonic-80cm,qsmf,")][0]

    def tune(self, *extra):
        return run(["--config", CONFIG, "--channel", "range", "--replay", self.log, *extra])

    def test_decodes_what_the_sim_filtered(self):
        # The sim's headline qsmf row tuned the samples its HAL codec decoded; the candump path
        # decodes the frames with the node's decoder and codec: the same samples, the same choice.
        rc, out, err = self.tune("--format", "json")
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        self.assertEqual(j["T"], 0.01)
        self.assertIs(j["hold_sentinels"], True)  # the channel's no-echo value, 80 cm
        self.assertEqual(j["diagnostics"]["samples"], 4001)
        self.assertEqual("F=%.4g alpha=%.3g held" % (j["F"], j["alpha"]), self.sim_row[2])
        rc, text, err = self.tune()
        self.assertEqual(rc, 0, err)
        self.assertIn("4001 for [channel range] (0x110): 4001 samples", text)
        self.assertIn("no_echo = no-sample in [channel range]", text)
        self.assertNotIn("qsmf-filter", text)

    def test_write_config_replaces_F_and_alpha_only(self):
        out_conf = os.path.join(self.dir, "tuned.conf")
        rc, out, err = self.tune("--format", "json", "--write-config", out_conf)
        self.assertEqual(rc, 0, err)
        j = json.loads(out)
        with open(CONFIG, "rb") as f:
            before = f.read().decode().split("\n")
        with open(out_conf, "rb") as f:
            after = f.read().decode().split("\n")
        self.assertEqual(len(before), len(after))
        changed = [(a, b) for a, b in zip(before, after) if a != b]
        self.assertEqual(len(changed), 2, changed)
        section = before.index("[channel range]")
        for old, new in changed:
            k = before.index(old)
            self.assertGreater(k, section)  # in [channel range], not in [channel wheel]
            key = old.split("=")[0]
            self.assertEqual(new.split("=")[0], key)
            self.assertEqual(old.split("#")[1:], new.split("#")[1:])  # the comment is kept
            value = new.split("=")[1].split("#")[0].strip()
            self.assertEqual(float(value), j["F"] if key.strip() == "F" else j["alpha"])
        # qsmf-node reads it.
        p = subprocess.run([NODE, "--config", out_conf, "--replay", self.log, "--write",
                            os.path.join(self.dir, "out.log"), "--quiet"], capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_write_config_on_an_F_auto_channel_fixes_F(self):
        # The channel's F = auto becomes the tuned F; F_min, F_max and objective, which only
        # F = auto takes, go (qsmf-node would refuse them), and qsmf-tune says so.
        with open(CONFIG) as f:
            text = f.read()
        head, sep, rest = text.partition("[channel range]\n")
        body, nxt, tail = rest.partition("\n[")
        body = re.sub(r"^F = [^\n]*$", "F = auto\nF_min = 1\nF_max = 1e9\nobjective = derivative", body,
                      count=1, flags=re.M)
        conf = os.path.join(self.dir, "auto.conf")
        with open(conf, "w") as f:
            f.write(head + sep + body + nxt + tail)
        out_conf = os.path.join(self.dir, "auto_tuned.conf")
        rc, out, err = run(["--config", conf, "--channel", "range", "--replay", self.log, "--format", "json",
                            "--write-config", out_conf])
        self.assertEqual(rc, 0, err)
        self.assertIn("[channel range] had F = auto; it now has the tuned F", err)
        with open(out_conf) as f:
            written = f.read()
        section = written.partition("[channel range]\n")[2].partition("\n[")[0]
        self.assertNotIn("F_min", section)
        self.assertNotIn("F_max", section)
        self.assertNotIn("objective", section)
        self.assertEqual(float(re.search(r"^F = (\S+)", section, re.M).group(1)), json.loads(out)["F"])
        p = subprocess.run([NODE, "--config", out_conf, "--replay", self.log, "--write",
                            os.path.join(self.dir, "out_auto.log"), "--quiet"], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)

    def test_tune_for_derivative(self):
        # The channel's tune_for says which objective --write-config tunes for; --objective wins.
        with open(CONFIG) as f:
            text = f.read()
        self.assertIn("tune_for = value", text)
        conf = os.path.join(self.dir, "tune_for.conf")
        with open(conf, "w") as f:
            f.write(text.replace("[channel range]\n", "[channel range]\ntune_for = derivative\n"))
        out_conf = os.path.join(self.dir, "tuned_d.conf")
        rc, out, err = run(["--config", conf, "--channel", "range", "--replay", self.log, "--format", "json",
                            "--write-config", out_conf])
        self.assertEqual(rc, 0, err)
        d = json.loads(out)
        self.assertEqual(d["objective"], "derivative")
        rc, out, err = self.tune("--format", "json")
        v = json.loads(out)
        self.assertEqual(v["objective"], "value")
        self.assertLess(d["F"], v["F"])
        with open(out_conf) as f:
            written = [line.split("#")[0].split("=") for line in f.read().split("[channel range]")[1].splitlines()]
        keys = {k.strip(): v.strip() for k, v in (kv for kv in written if len(kv) == 2)}
        # The velocity it chose: x2's F and alpha, the stage's with velocity = stage and its
        # ratio, or the gated stage's with velocity = gated, its ratio and gate (qsmf_filter_args
        # has the same settings), and qsmf-node reads the result. On this recording (the sim's
        # ultrasonic with its no-echo values at 80 cm) the gated stage is the choice.
        args = d["qsmf_filter_args"]
        self.assertEqual(float(keys["F"]), float(args[1]))
        self.assertEqual(float(keys["alpha"]), float(args[3]))
        self.assertEqual(keys["velocity"], d["velocity"]["estimator"])
        self.assertEqual(d["velocity"]["estimator"], "gated")
        g = d["velocity"]["gated"]
        self.assertEqual(args[6:], ["--gated-stage", keys["velocity_ratio"], "--gate", keys["velocity_gate"]])
        self.assertEqual((float(keys["F"]), float(keys["alpha"])), (g["F"], g["alpha"]))
        self.assertEqual(float(keys["velocity_ratio"]), g["ratio"])
        self.assertEqual(float(keys["velocity_gate"]), g["gate"])
        out_log = os.path.join(self.dir, "out_d.log")
        p = subprocess.run([NODE, "--config", out_conf, "--replay", self.log, "--write", out_log, "--quiet"],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)
        # The node ran the gated stage (its published velocity is checked bit for bit against
        # qsmf::GatedStage in tests/hal/test_channel.cpp): every input frame gave an output.
        self.assertGreater(os.path.getsize(out_log), 0)
        rc, page, err = run(["--config", conf, "--channel", "range", "--replay", self.log])
        self.assertIn("config     [channel range]: F = %s, alpha = %s, velocity = gated, velocity_ratio = %s, "
                      "velocity_gate = %s for the derivative" % (keys["F"], keys["alpha"], keys["velocity_ratio"],
                                                               keys["velocity_gate"]), page)
        # Tuned again, the written configuration keeps one line per key (its velocity keys, now
        # after alpha, are replaced where they stand) and gives the same choice.
        again = os.path.join(self.dir, "tuned_d_again.conf")
        rc, out2, err = run(["--config", out_conf, "--channel", "range", "--replay", self.log, "--format", "json",
                             "--write-config", again])
        self.assertEqual(rc, 0, err)
        with open(out_conf) as f, open(again) as g:
            self.assertEqual(f.read(), g.read())
        # Over time stamps (T = from-timestamps) the tuner's gated search, which scores at one
        # period, is off: the velocity is x2 or the stage, and the gated stage's keys of the
        # configuration written above go (velocity_gate; with x2 velocity_ratio too).
        timed = os.path.join(self.dir, "tune_for_timed.conf")
        with open(out_conf) as f:
            head, tail = f.read().split("[channel range]\n", 1)
        self.assertIn("\nvelocity_gate = ", tail.split("\n[")[0])
        tail = re.sub(r"^T = [^\n]*$", "T = from-timestamps\nnominal_T = 0.01\ntimestamps = receive", tail,
                      count=1, flags=re.M)
        self.assertIn("T = from-timestamps", tail.split("\n[")[0])
        with open(timed, "w") as f:
            f.write(head + "[channel range]\n" + tail)
        timed_out = os.path.join(self.dir, "tuned_timed.conf")
        rc, out, err = run(["--config", timed, "--channel", "range", "--replay", self.log, "--format", "json",
                            "--write-config", timed_out])
        self.assertEqual(rc, 0, err)
        t = json.loads(out)["velocity"]
        self.assertIn(t["estimator"], ("x2", "stage"))
        with open(timed_out) as f:
            section = f.read().split("[channel range]")[1].split("\n[")[0]
        self.assertEqual(re.findall(r"^velocity = (\S+)", section, re.M), [t["estimator"]])
        self.assertNotIn("velocity_gate", section)
        self.assertEqual(re.findall(r"^velocity_ratio = (\S+)", section, re.M),
                         ["%g" % t["stage"]["ratio"]] if t["estimator"] == "stage" else [])
        p = subprocess.run([NODE, "--config", timed_out, "--replay", self.log, "--write",
                            os.path.join(self.dir, "out_timed.log"), "--quiet"], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(p.returncode, 0, p.stderr)
        # A fixed-point channel has no stage: there the velocity is x2.
        fixed = os.path.join(self.dir, "tune_for_fixed.conf")
        head, tail = text.split("[channel range]\n", 1)
        tail = re.sub(r"^policy = .*$", "policy = fixed", tail, count=1, flags=re.M)
        if "policy = fixed" not in tail:
            tail = "policy = fixed\n" + tail
        with open(fixed, "w") as f:
            f.write(head + "[channel range]\ntune_for = derivative\n" + tail)
        rc, out, err = run(["--config", fixed, "--channel", "range", "--replay", self.log, "--format", "json"])
        self.assertEqual(rc, 0, err)
        self.assertEqual(json.loads(out)["velocity"]["estimator"], "x2")
        rc, out, err = run(["--config", conf, "--channel", "range", "--replay", self.log, "--format", "json",
                            "--objective", "value"])
        self.assertEqual(json.loads(out)["F"], v["F"])
        rc, page, err = run(["--config", conf, "--channel", "range", "--replay", self.log])
        self.assertIn("for the derivative (the channel's tune_for)", page)
        bad = os.path.join(self.dir, "bad_tune_for.conf")
        with open(bad, "w") as f:
            f.write(text.replace("tune_for = value", "tune_for = speed"))
        rc, out, err = run(["--config", bad, "--channel", "range", "--replay", self.log])
        self.assertEqual(rc, 2)
        self.assertIn("tune_for", err)
        self.assertIn("expected value or derivative, got 'speed'", err)

    def test_errors(self):
        rc, out, err = run(["--config", CONFIG, "--channel", "nosuch", "--replay", self.log])
        self.assertEqual(rc, 2)
        self.assertIn("has no [channel nosuch] (it has: wheel, range)", err)
        rc, out, err = run(["--config", CONFIG, "--channel", "range", "--replay", os.path.join(self.dir, "nope.log")])
        self.assertEqual(rc, 2)
        self.assertIn("cannot open", err)
        bad = os.path.join(self.dir, "bad.conf")
        with open(bad, "w") as f:
            f.write("[channel x]\nsensor = laser\n")
        rc, out, err = run(["--config", bad, "--channel", "x", "--replay", self.log])
        self.assertEqual(rc, 2)
        self.assertIn("bad.conf:2:", err)
        rc, out, err = run(["--config", CONFIG, "--channel", "wheel", "--replay", self.log])  # 0x100: none in it
        self.assertEqual(rc, 2)
        self.assertIn("no frame for [channel wheel] (0x100)", err)
        broken = os.path.join(self.dir, "broken.log")
        with open(self.log) as f, open(broken, "w") as g:
            lines = f.read().splitlines()
            g.write("\n".join(lines[:10] + ["(0000000001.5) vcan0 110#00"] + lines[10:]) + "\n")
        rc, out, err = run(["--config", CONFIG, "--channel", "range", "--replay", broken])
        self.assertEqual(rc, 2)
        self.assertIn("line 11", err)


def main():
    global BINARY, FILTER, CONFIG, SIM, NODE, WORKDIR
    parser = argparse.ArgumentParser()
    parser.add_argument("--binary", required=True)
    parser.add_argument("--filter", required=True)
    parser.add_argument("--config")
    parser.add_argument("--sim")
    parser.add_argument("--node")
    parser.add_argument("--workdir")
    args, rest = parser.parse_known_args()
    BINARY, FILTER, CONFIG, SIM, NODE, WORKDIR = (args.binary, args.filter, args.config, args.sim, args.node,
                                                  args.workdir)
    unittest.main(argv=[sys.argv[0], "-v", *rest])


if __name__ == "__main__":
    main()
