#!/usr/bin/python3
"""qsmf-tune --candump LOG --dbc FILE --signal MESSAGE.SIGNAL against an independent decoding.

The log is the worked example's (boards/linux/examples/diffdrive, made as test_qsmf_filter_dbc.py
makes it). python3-canmatrix decodes the same log with the same DBC; the samples are written one
per line, "nan" where qsmf holds (a value outside the signal's [min|max], each period lost in a
rolling-counter gap), repeats of the counter dropped, and the same tuner reads them from standard
input. Both must choose the same F, alpha and T, so the DBC path reads exactly canmatrix's values
and holds exactly where the node would. T defaults to the median interval between the frames.
--range (issue 18), on tests/hal/dbc/radar (a signed speed declared [0|127.5]): the DBC's range
leaves too few samples and qsmf-tune says why; --range LO:HI and --range off choose what the tuner
chooses on canmatrix's values held outside LO:HI (or nowhere), and the printed qsmf-filter
command carries the range.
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
        self.assert_usage([*self.base, "--csv"], "--csv/--header/--column/--time-column (for standard input)")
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


class TuneRangeTest(unittest.TestCase):
    HALF_STEP = 0.03125 / 2

    @classmethod
    def setUpClass(cls):
        cls.speeds = [v for _, v in example.radar_speeds()]
        cls.base = ["--candump", example.RADAR_LOG, "--dbc", example.RADAR_DBC, "--signal", "RadarTrack.RelSpeed",
                    "--counter", "Counter"]

    def same_as_on_standard_input(self, extra, inside):
        rc, out, err = run([*self.base, *extra, "--format", "json"])
        self.assertEqual(rc, 0, err)
        got = json.loads(out)
        self.assertEqual(got["T"], 0.02)  # the log's period
        lines = "".join((repr(v) if inside(v) else "nan") + "\n" for v in self.speeds)
        rc, out, _ = run(["--T", "0.02", "--format", "json"], lines)
        want = json.loads(out)
        for key in ("F", "alpha", "T"):
            self.assertEqual(got[key], want[key], key)
        self.assertEqual(got["diagnostics"]["nonfinite"], sum(1 for v in self.speeds if not inside(v)))
        rc, text, _ = run([*self.base, *extra])
        self.assertEqual(rc, 0)
        return err, text

    def test_the_dbcs_range_is_reported_with_the_way_out(self):
        # Most of the log's values are outside the DBC's range: what is left is a short recording,
        # tuned with a warning (below the tuner's floor it would exit 2); either way standard error
        # says what the range refused and how to undo it.
        rc, out, err = run(self.base)
        negative = sum(1 for v in self.speeds if v < 0)
        self.assertIn(f"qsmf-tune: {example.RADAR_LOG}: {negative} values refused for range (outside the DBC's "
                      "[0|127.5]): held (if that range is wrong: --range LO:HI or --range off)", err)
        if len(self.speeds) - negative >= 50:
            self.assertEqual(rc, 0, err)
            self.assertIn("warning    short recording", out)
        else:
            self.assertEqual((rc, out), (2, ""), err)
            self.assertIn("too few samples", err)

    def test_range_lo_hi(self):
        err, text = self.same_as_on_standard_input(["--range", "-55:55"], lambda v: abs(v) <= 55 + self.HALF_STEP)
        self.assertIn(f"qsmf-tune: {example.RADAR_LOG}: 4 values refused for range (outside [-55|55]): held\n",
                      err)
        self.assertIn("refused for range 4 (outside [-55|55]), NaN or infinite 0", text)
        command = [line for line in text.splitlines() if line.startswith("command")]
        self.assertEqual(len(command), 1, text)
        self.assertIn("--signal RadarTrack.RelSpeed --counter Counter --range -55:55 --F ", command[0])
        self.assertIn("0 out of range", text)  # the tuner's own mask is not applied on top

    def test_range_off(self):
        err, text = self.same_as_on_standard_input(["--range", "off"], lambda v: True)
        self.assertNotIn("refused for range", err + text)
        self.assertIn("--counter Counter --range off --F ", text)

    def test_range_errors(self):
        for args, says in ((["--range", "5:1"], "--range: '5:1' needs finite LO < HI"),
                           (["--range", "abc"], "--range: 'abc' is not LO:HI or off"),
                           (["--range", "0:nan"], "--range: '0:nan' needs finite LO < HI")):
            rc, out, err = run([*self.base, *args])
            self.assertEqual((rc, out), (2, ""), err)
            self.assertIn(says, err)
        rc, out, err = run(["--T", "0.01", "--range", "off"], "1\n")
        self.assertEqual(rc, 2, err)
        self.assertIn("not applicable: --range off (needs --candump --dbc --signal)", err)
        rc, out, err = run(["--config", "x.conf", "--channel", "a", "--replay", "x.log", "--range", "off"])
        self.assertEqual(rc, 2, err)
        self.assertIn("--range off (a sensor = dbc channel's range key says it)", err)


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
