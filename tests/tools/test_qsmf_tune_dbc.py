#!/usr/bin/python3
"""qsmf-tune --candump LOG --dbc FILE --signal MESSAGE.SIGNAL against an independent decoding.

The log is the worked example's (boards/linux/examples/diffdrive, made as test_qsmf_filter_dbc.py
makes it). python3-canmatrix decodes the same log with the same DBC; the samples are written one
per line, "nan" where qsmf holds (a value outside the signal's [min|max], each period lost in a
rolling-counter gap), repeats of the counter dropped, and the same tuner reads them from standard
input. Both must choose the same F, alpha and T, so the DBC path reads exactly canmatrix's values
and holds exactly where the node would. T defaults to the median interval between the frames.
Usage: test_qsmf_tune_dbc.py --binary qsmf-tune --sim qsmf-sim --work DIR [unittest args]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import test_qsmf_filter_dbc as example  # noqa: E402  (the log and canmatrix's decoding of it)

BINARY = None
SIGNAL = "WheelSpeeds.LeftSpeed"


def run(args, text=""):
    p = subprocess.run([BINARY, *args], input=text, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def reference_lines(frames, signal):
    """canmatrix's values as qsmf-tune's standard input, held where the node holds."""
    lines, last = [], None
    for _, ident, decoded in frames:
        if decoded is None:
            continue
        counter = decoded["Counter"][0]
        lost = 0
        if last is not None:
            step = (counter - last) % 16
            if step == 0:
                continue  # a repeat: rejected, not a sample
            lost = step - 1
        last = counter
        lines += ["nan"] * lost
        value = decoded[signal][1]
        lines.append(repr(value) if example.in_range(value) else "nan")
    return "\n".join(lines) + "\n"


def median_interval(frames):
    stamps = [int(s.replace(".", "")) for s, _, d in frames if d is not None]
    return statistics.median_low([b - a for a, b in zip(stamps, stamps[1:]) if b > a]) / 1e6


class TuneDbcTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.frames = example.canmatrix_frames()
        cls.base = ["--candump", example.LOG, "--dbc", example.DBC, "--signal", SIGNAL, "--counter",
                    "Counter"]

    def tuned(self, args, text=""):
        rc, out, err = run([*args, "--format", "json"], text)
        self.assertEqual(rc, 0, err)
        return json.loads(out)

    def test_same_choice_as_canmatrix_values_on_standard_input(self):
        T = median_interval(self.frames)
        got = self.tuned(self.base)
        self.assertAlmostEqual(got["T"], T, delta=1e-9)
        want = self.tuned(["--T", repr(got["T"])], reference_lines(self.frames, "LeftSpeed"))
        # canmatrix's physical values and qsmf's (raw * factor + offset in double) can differ in
        # the last bit: the choice on the grid is the same, the estimate the same to 1e-12.
        for key in ("F", "alpha", "T"):
            self.assertEqual(got[key], want[key], key)
        self.assertAlmostEqual(got["expected_rmse"] / want["expected_rmse"], 1.0, delta=1e-12)
        # --T overrides the median interval.
        self.assertEqual(self.tuned([*self.base, "--T", "0.01"])["T"], 0.01)

    def test_text_gives_a_qsmf_filter_command_on_the_same_files(self):
        rc, out, err = run(self.base)
        self.assertEqual(rc, 0, err)
        command = [l for l in out.splitlines() if l.startswith("command")]
        self.assertEqual(len(command), 1, out)
        self.assertIn("qsmf-filter --candump " + example.LOG + " --dbc " + example.DBC, command[0])
        self.assertNotIn("< RECORDING", command[0])
        self.assertIn("median interval", out)
        self.assertIn("lost", out)  # the log's counts, as qsmf-filter prints them

    def assert_usage(self, args, *needles):
        rc, out, err = run(args)
        self.assertEqual(rc, 2, err)
        self.assertEqual(out, "")
        for n in needles:
            self.assertIn(n, err)

    def test_errors(self):
        self.assert_usage(["--candump", example.LOG, "--signal", SIGNAL], "missing --dbc FILE")
        self.assert_usage([*self.base, "--csv"], "--csv/--header/--column (for standard input)")
        self.assert_usage(["--T", "0.01", "--counter", "Counter"], "--counter (needs --candump")
        self.assert_usage([*self.base, "--config", "x.conf"], "one input at a time")
        self.assert_usage(["--candump", example.LOG, "--dbc", example.DBC, "--signal", "Wheel.Left"],
                          "no message 'Wheel' in " + example.DBC)
        self.assert_usage(["--candump", example.LOG + ".none", "--dbc", example.DBC, "--signal", SIGNAL],
                          example.LOG + ".none: cannot open")
        one = os.path.join(example.WORK, "one-frame.log")
        with open(one, "w") as f:
            f.write("(1718000000.000100) can0 120#0010002000000000\n")
        self.assert_usage(["--candump", one, "--dbc", example.DBC, "--signal", SIGNAL],
                          "fewer than two frames", "give --T")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--work", required=True)
    args, rest = ap.parse_known_args()
    BINARY = args.binary
    example.SIM, example.WORK = args.sim, args.work
    os.makedirs(args.work, exist_ok=True)
    example.LOG = os.path.join(args.work, "recorded.log")
    example.make_log()
    unittest.main(argv=[sys.argv[0], *rest])
