#!/usr/bin/python3
"""qsmf-filter --candump LOG --dbc FILE --signal MESSAGE.SIGNAL against independent references.

The log is the worked example's (boards/linux/examples/diffdrive): qsmf-sim runs the two wheel
scenarios, make_log.py packs their speeds into a candump -l log from the DBC's layout (not with
qsmf's encoder). Then:
- the frames qsmf-filter decodes are the ones python3-canmatrix (Debian's, written by others)
  decodes from the same log with the same DBC: same time stamps, same physical values;
- x1, x2 are algorithm (21) as the paper writes it (cli_reference.py) run on canmatrix's values,
  a value outside the signal's [min|max] refused (the state holds); with --T from-timestamps,
  (21) with T replaced by each sample's interval since the last accepted one;
- the counts on standard error are the ones counted here from the log (other identifiers,
  out-of-range values, rolling-counter gaps);
- the filtered speed is closer to the scenario's truth than the recorded one;
- errors name FILE:LINE (log, DBC) or the option, with exit status 2;
- --range (issue 18): on tests/hal/dbc/radar, whose signed RelSpeed is declared [0|127.5], the
  DBC's range refuses every negative speed and says so, --range LO:HI refuses outside LO:HI
  only, --range off nothing finite; x1 and x2 are (21) on canmatrix's values, held where refused.
Usage: test_qsmf_filter_dbc.py --binary qsmf-filter --sim qsmf-sim --work DIR [unittest args]
"""
import argparse
import logging
import math
import os
import re
import statistics
import subprocess
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cli_reference as ref  # noqa: E402

logging.disable(logging.WARNING)  # canmatrix warns about formats it cannot import (ldf, ...)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLE = os.path.join(ROOT, "boards", "linux", "examples", "diffdrive")
DBC = os.path.join(EXAMPLE, "diffdrive.dbc")
RADAR = os.path.join(ROOT, "tests", "hal", "dbc", "radar")
RADAR_DBC, RADAR_LOG = os.path.join(RADAR, "radar.dbc"), os.path.join(RADAR, "radar.log")
BINARY = SIM = WORK = LOG = None
QSMF = ["--F", "200", "--alpha", "4"]


def run(args):
    p = subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def make_log():
    sim = subprocess.run([SIM, "--scenario", os.path.join(EXAMPLE, "wheel-left.ini") + "," +
                          os.path.join(EXAMPLE, "wheel-right.ini"), "--out", WORK, "--quiet"],
                         capture_output=True, text=True, timeout=120)
    if sim.returncode != 0:
        sys.exit("qsmf-sim failed: " + sim.stderr)
    with open(LOG, "w") as out:
        subprocess.run([sys.executable, os.path.join(EXAMPLE, "make_log.py"), WORK], stdout=out, check=True,
                       timeout=120)


def canmatrix_frames():
    """[(stamp text, identifier, {signal: (raw, float physical)} or None)] for every log line."""
    db = canmatrix.formats.loadp_flat(DBC)
    frames = []
    with open(LOG) as f:
        lines = f.read().splitlines()
    for line in lines:
        stamp, _, frame = line.split()
        ident, data = frame.split("#")
        fr = db.frame_by_id(canmatrix.ArbitrationId(int(ident, 16)))
        decoded = None
        if int(ident, 16) == 0x120:
            decoded = {k: (v.raw_value, float(v.phys_value)) for k, v in fr.decode(bytearray.fromhex(data)).items()}
        frames.append((stamp[1:-1], int(ident, 16), decoded))
    return frames


def truth(name):
    """{frame index k: truth} from qsmf-sim's trace (make_log.py sends sample k at k * 10 ms)."""
    import csv
    with open(os.path.join(WORK, name)) as f:
        return {round(float(r["t"]) / 0.01): float(r["truth"]) for r in csv.DictReader(f)}


def counts(err):
    m = re.search(r"frames (\d+): samples (\d+) \(refused (\d+)\), other identifiers (\d+), not selected by "
                  r"the multiplexor (\d+), rejected (\d+).*, lost (\d+)", err)
    assert m, err
    return dict(zip(("frames", "samples", "refused", "other", "not_selected", "rejected", "lost"),
                    map(int, m.groups())))


def in_range(v):  # the DBC's [-20|20], met within half a raw step (0.0005)
    return -20.0005 <= v <= 20.0005


def paper_dt(us, dts, F, alpha, x1, x2):
    """(21) with T replaced by each step's dt (dt None: the first sample, the state as given)."""
    out = []
    for u, T in zip(us, dts):
        if not math.isfinite(u) or (T is not None and not T > 0):
            out.append((x1, x2, False))
            continue
        if T is not None:
            d = x1 - u
            x2s = ref.sgn(d) * (F * T - math.sqrt(F * F * T * T + 2 * F * abs(d)))
            x2 = x2 - ref.gsat(ref.gsat(-alpha * T * F, x2, -T * F), x2 - x2s,
                               ref.gsat(T * F, x2, alpha * T * F))
            x1 = T * x2 + x1
        out.append((x1, x2, True))
    return out


class DbcSignalTest(unittest.TestCase):
    X1_TOL, X2_TOL = 1e-11, 1e-8  # cli_reference's double tolerances for signals of size ~10

    @classmethod
    def setUpClass(cls):
        cls.frames = canmatrix_frames()

    def samples(self, signal):
        return [(s, d[signal][1]) for s, i, d in self.frames if d is not None]

    def filtered(self, signal, *extra):
        rc, out, err = run(["--candump", LOG, "--dbc", DBC, "--signal", "WheelSpeeds." + signal, *QSMF, *extra])
        self.assertEqual(rc, 0, err)
        return [line.split() for line in out.splitlines()], err

    def test_decoded_as_canmatrix_decodes(self):
        for signal in ("LeftSpeed", "RightSpeed"):
            got, _ = self.filtered(signal, "--T", "0.01")
            theirs = self.samples(signal)
            self.assertEqual(len(got), len(theirs))
            for g, (stamp, value) in zip(got, theirs):
                self.assertEqual(len(g), 4)
                self.assertEqual(g[0], stamp)  # the log's time stamp, as written
                self.assertLessEqual(abs(float(g[1]) - value), 1e-12, f"{signal} at {stamp}")

    def test_filter_is_algorithm_21(self):
        for signal in ("LeftSpeed", "RightSpeed"):
            got, err = self.filtered(signal, "--T", "0.01")
            us = [v if in_range(v) else math.nan for _, v in self.samples(signal)]
            self.assertTrue(math.isfinite(us[0]))
            expected = ref.qsmf_paper(us, 200.0, 4.0, 0.01, us[0], 0.0)
            for k, (g, (e1, e2)) in enumerate(zip(got, expected)):
                self.assertLessEqual(abs(float(g[2]) - e1), self.X1_TOL, f"{signal} x1 at sample {k + 1}")
                self.assertLessEqual(abs(float(g[3]) - e2), self.X2_TOL, f"{signal} x2 at sample {k + 1}")
            refused = sum(1 for u in us if math.isnan(u))
            self.assertGreater(refused, 0, "the example has glitches beyond [-20|20]")
            self.assertIn(f"qsmf-filter: {refused} samples rejected", err)

    def test_counts_on_stderr(self):
        ids = [i for _, i, _ in self.frames]
        counters = [d["Counter"][0] for _, _, d in self.frames if d is not None]
        gaps = sum((b - a - 1) % 16 for a, b in zip(counters, counters[1:]))
        self.assertGreater(gaps, 0, "make_log.py drops a few frames")
        for extra, lost in (([], 0), (["--counter", "Counter"], gaps)):
            _, err = self.filtered("LeftSpeed", "--T", "0.01", *extra)
            c = counts(err)
            self.assertEqual(c["frames"], len(ids))
            self.assertEqual(c["other"], sum(1 for i in ids if i != 0x120))
            self.assertEqual(c["samples"], sum(1 for i in ids if i == 0x120))
            self.assertEqual(c["refused"], sum(1 for _, v in self.samples("LeftSpeed") if not in_range(v)))
            self.assertEqual(c["not_selected"] + c["rejected"], 0)
            self.assertEqual(c["lost"], lost)
            self.assertEqual(c["frames"], c["samples"] + c["other"] + c["not_selected"] + c["rejected"])

    def test_from_timestamps(self):
        got, err = self.filtered("RightSpeed", "--T", "from-timestamps")
        theirs = self.samples("RightSpeed")
        micros = [int(s.split(".")[0]) * 1000000 + int(s.split(".")[1]) for s, _ in theirs]
        nominal = statistics.median_high([b - a for a, b in zip(micros, micros[1:]) if b > a])
        m = re.search(r"nominal T (\S+) s", err)
        self.assertTrue(m, err)
        self.assertEqual(float(m.group(1)), nominal / 1e6)
        us = [v if in_range(v) else math.nan for _, v in theirs]
        x1, x2, last = us[0], 0.0, None
        for k, (g, u, t) in enumerate(zip(got, us, micros)):
            dt = None if last is None else (t - last) / 1e6
            (x1n, x2n, took), = paper_dt([u], [dt], 200.0, 4.0, x1, x2)
            x1, x2 = x1n, x2n
            if took:
                last = t
            self.assertLessEqual(abs(float(g[2]) - x1), self.X1_TOL, f"x1 at sample {k + 1}")
            self.assertLessEqual(abs(float(g[3]) - x2), self.X2_TOL, f"x2 at sample {k + 1}")
        jitter = {b - a for a, b in zip(micros, micros[1:])}
        self.assertGreater(len(jitter), 10, "the log's intervals vary, so this differs from a fixed T")

    def test_a_repeated_stamp_is_refused_not_stepped_with_T(self):
        # The 40th frame carrying the signal gets its predecessor's stamp: no time passed, so the
        # filter refuses it (step_clock.hpp) and the next one steps over the whole interval.
        with open(LOG) as f:
            lines = f.read().splitlines()
        wheel = [i for i, line in enumerate(lines) if line.split()[2].startswith("120#")]
        k = wheel[40]
        lines[k] = lines[wheel[39]].split()[0] + " " + " ".join(lines[k].split()[1:])
        log = os.path.join(WORK, "repeated-stamp.log")
        with open(log, "w") as f:
            f.write("\n".join(lines) + "\n")
        rc, out, err = run(["--candump", log, "--dbc", DBC, "--signal", "WheelSpeeds.RightSpeed", *QSMF,
                            "--T", "from-timestamps"])
        self.assertEqual(rc, 0, err)
        got = [line.split() for line in out.splitlines()]
        self.assertEqual(got[40][2:], got[39][2:], "the repeated stamp's sample is held")
        stamps = [line.split()[0][1:-1] for i, line in enumerate(lines) if i in set(wheel)]
        micros = [int(s.split(".")[0]) * 1000000 + int(s.split(".")[1]) for s in stamps]
        us = [v if in_range(v) else math.nan for _, v in self.samples("RightSpeed")]
        x1, x2, last = us[0], 0.0, None
        for j, (g, u, t) in enumerate(zip(got, us, micros)):
            (x1, x2, took), = paper_dt([u], [None if last is None else (t - last) / 1e6], 200.0, 4.0, x1, x2)
            if took:
                last = t
            self.assertLessEqual(abs(float(g[2]) - x1), self.X1_TOL, f"x1 at sample {j + 1}")
        refused_by_range = sum(1 for v in us if not math.isfinite(v))
        self.assertIn(f"qsmf-filter: {refused_by_range + 1} samples rejected", err)

    def test_closer_to_the_truth_than_the_recording(self):
        for signal, trace in (("LeftSpeed", "wheel-left.trace.csv"), ("RightSpeed", "wheel-right.trace.csv")):
            got, _ = self.filtered(signal, "--T", "0.01")
            tr = truth(trace)
            raw = filt = 0.0
            for g in got:
                k = round((float(g[0]) - 1718000000) / 0.01)
                raw += (float(g[1]) - tr[k]) ** 2
                filt += (float(g[2]) - tr[k]) ** 2
            raw, filt = math.sqrt(raw / len(got)), math.sqrt(filt / len(got))
            self.assertLess(filt, 0.5 * raw, f"{signal}: RMS error filtered {filt:.4f}, recorded {raw:.4f}")


def radar_speeds():
    """canmatrix's RelSpeed of every RadarTrack frame of radar.log, in log order."""
    db = canmatrix.formats.loadp_flat(RADAR_DBC)
    track = db.frame_by_id(canmatrix.ArbitrationId(0x655))
    out = []
    with open(RADAR_LOG) as f:
        for line in f:
            stamp, _, frame = line.split()
            ident, data = frame.split("#")
            if int(ident, 16) == 0x655:
                out.append((stamp[1:-1], float(track.decode(bytearray.fromhex(data))["RelSpeed"].phys_value)))
    return out


class RangeOverrideTest(unittest.TestCase):
    """The DBC's range, --range LO:HI and --range off on a signal whose DBC range is too tight."""
    HALF_STEP = 0.03125 / 2  # a bound is met within half a raw step
    X1_TOL, X2_TOL = 1e-10, 1e-7  # speeds of size ~50: five times the wheels' tolerances

    @classmethod
    def setUpClass(cls):
        cls.speeds = radar_speeds()

    def check(self, extra, inside):
        rc, out, err = run(["--candump", RADAR_LOG, "--dbc", RADAR_DBC, "--signal", "RadarTrack.RelSpeed",
                            "--counter", "Counter", "--F", "6000", "--alpha", "2", "--T", "0.02", *extra])
        self.assertEqual(rc, 0, err)
        got = [line.split() for line in out.splitlines()]
        self.assertEqual(len(got), len(self.speeds))
        us = [v if inside(v) else math.nan for _, v in self.speeds]
        expected = ref.qsmf_paper(us, 6000.0, 2.0, 0.02, us[0], 0.0)
        for k, (g, (stamp, v), (e1, e2)) in enumerate(zip(got, self.speeds, expected)):
            self.assertEqual(g[0], stamp)
            self.assertLessEqual(abs(float(g[1]) - v), 1e-12, f"u at {stamp}")  # shown even when refused
            self.assertLessEqual(abs(float(g[2]) - e1), self.X1_TOL, f"x1 at sample {k + 1}")
            self.assertLessEqual(abs(float(g[3]) - e2), self.X2_TOL, f"x2 at sample {k + 1}")
        refused = sum(1 for u in us if math.isnan(u))
        c = counts(err)
        self.assertEqual(c["refused"], refused)
        self.assertEqual(c["other"], 40)
        return refused, err

    def test_the_dbcs_range_refuses_every_approach_and_says_how_to_override_it(self):
        refused, err = self.check([], lambda v: v >= -self.HALF_STEP)
        self.assertEqual(refused, sum(1 for _, v in self.speeds if v < 0))
        self.assertGreater(refused, len(self.speeds) // 3, "the track closes in for half the log")
        self.assertIn(f"; refused for range {refused} (outside [0|127.5]), NaN or infinite 0", err)
        self.assertIn(f"qsmf-filter: {refused} values of RadarTrack.RelSpeed outside the DBC's [0|127.5] "
                      "refused (if that range is wrong: --range LO:HI or --range off)", err)
        self.assertIn(f"qsmf-filter: {refused} samples rejected", err)

    def test_range_lo_hi_refuses_outside_the_given_bounds_only(self):
        refused, err = self.check(["--range", "-55:55"], lambda v: abs(v) <= 55 + self.HALF_STEP)
        self.assertEqual(refused, 4, "the log's four impulses of -62 m/s")
        self.assertIn("; refused for range 4 (outside [-55|55]), NaN or infinite 0", err)
        self.assertNotIn("outside the DBC's", err)
        # A narrower range than the DBC's is an override too (and --range=... is the same option).
        refused, err = self.check(["--range=10:20"], lambda v: 10 - self.HALF_STEP <= v <= 20 + self.HALF_STEP)
        self.assertEqual(refused, sum(1 for _, v in self.speeds if not 10 <= v <= 20))
        self.assertIn(f"; refused for range {refused} (outside [10|20])", err)

    def test_range_off_takes_every_finite_value(self):
        refused, err = self.check(["--range", "off"], lambda v: True)
        self.assertEqual(refused, 0)
        self.assertNotIn("refused for range", err)
        self.assertNotIn("samples rejected", err)

    def test_bad_ranges_are_usage_errors(self):
        base = ["--candump", RADAR_LOG, "--dbc", RADAR_DBC, "--signal", "RadarTrack.RelSpeed", *QSMF, "--T", "0.02"]
        for value, says in (("5:1", "--range: '5:1' needs finite LO < HI (or off: no range)"),
                            ("1:1", "--range: '1:1' needs finite LO < HI"),
                            ("nan:5", "--range: 'nan:5' needs finite LO < HI"),
                            ("-inf:0", "--range: '-inf:0' needs finite LO < HI"),
                            ("abc", "--range: 'abc' is not LO:HI or off"),
                            ("1:x", "--range: '1:x' is not LO:HI or off")):
            rc, out, err = run([*base, "--range", value])
            self.assertEqual((rc, out), (2, ""), err)
            self.assertIn(says, err)
        for args, says in (([*base, "--range", "off", "--range", "off"], "--range is given twice"),
                           ([*base, "--range"], "--range needs a value"),
                           ([*QSMF, "--T", "0.02", "--range", "off"], "--range needs --candump, --dbc and --signal")):
            rc, out, err = run(args)
            self.assertEqual((rc, out), (2, ""), err)
            self.assertIn(says, err)


class DbcErrorTest(unittest.TestCase):
    def assert_fails(self, args, message):
        rc, out, err = run(args)
        self.assertEqual(rc, 2, err)
        self.assertIn(message, err)
        return out

    def test_unknown_signal(self):
        self.assert_fails(["--candump", LOG, "--dbc", DBC, "--signal", "WheelSpeed.Left", *QSMF, "--T", "0.01"],
                          "no message 'WheelSpeed' in " + DBC)
        self.assert_fails(["--candump", LOG, "--dbc", DBC, "--signal", "WheelSpeeds.Left", *QSMF, "--T", "0.01"],
                          "signal WheelSpeeds.Left:")

    def test_bad_log_line_names_it_after_the_good_lines(self):
        bad = os.path.join(WORK, "bad.log")
        with open(bad, "w") as f:
            f.write("(1718000000.000100) can0 120#0010002000000000\n"
                    "(1718000000.010100) can0 120#00100020000000\n"  # 7 bytes: rejected, counted
                    "(1718000000.020100) can0 120#001000200000000G\n")
        out = self.assert_fails(["--candump", bad, "--dbc", DBC, "--signal", "WheelSpeeds.LeftSpeed", *QSMF,
                                 "--T", "0.01"], bad + ":3: column")
        self.assertEqual(out, "1718000000.000100 0.016 0.016 0\n")

    def test_bad_dbc_line(self):
        bad = os.path.join(WORK, "bad.dbc")
        with open(bad, "w") as f:
            f.write('BU_: A\n\nBO_ 288 WheelSpeeds: 8 A\n SG_ LeftSpeed : 7|0@0- (0.001,0) [0|0] "" A\n')
        self.assert_fails(["--candump", LOG, "--dbc", bad, "--signal", "WheelSpeeds.LeftSpeed", *QSMF,
                           "--T", "0.01"], bad + ":4:")

    def test_missing_files(self):
        self.assert_fails(["--candump", LOG + ".none", "--dbc", DBC, "--signal", "WheelSpeeds.LeftSpeed", *QSMF,
                           "--T", "0.01"], LOG + ".none: cannot open")
        self.assert_fails(["--candump", LOG, "--dbc", DBC + ".none", "--signal", "WheelSpeeds.LeftSpeed", *QSMF,
                           "--T", "0.01"], DBC + ".none")

    def test_options(self):
        base = ["--candump", LOG, "--dbc", DBC, "--signal", "WheelSpeeds.LeftSpeed"]
        self.assert_fails(["--candump", LOG, "--signal", "WheelSpeeds.LeftSpeed", *QSMF, "--T", "0.01"],
                          "--candump, --dbc and --signal go together: missing --dbc FILE")
        self.assert_fails([*base, *QSMF, "--T", "0.01", "--csv"], "--csv does not apply to --candump")
        self.assert_fails([*QSMF, "--T", "from-timestamps"], "--T from-timestamps needs --candump")
        self.assert_fails([*base, "--filter", "butterworth", "--cutoff", "5", "--T", "from-timestamps"],
                          "--T from-timestamps needs --filter qsmf, esds-be, kalman, velocity-stage or auto")
        self.assert_fails([*base, *QSMF, "--T", "from-timestamps", "--type", "q16_16"],
                          "--T from-timestamps needs --filter qsmf, esds-be, kalman, velocity-stage or auto")
        self.assert_fails([*base, *QSMF, "--T", "0.01", "--T", "from-timestamps"], "--T is given twice")
        self.assert_fails([*QSMF, "--T", "0.01", "--counter", "Counter"], "--counter needs --candump")
        self.assert_fails([*base, *QSMF, "--T", "0.01", "--counter", "Nope"], "signal WheelSpeeds.LeftSpeed:")


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--work", required=True)
    args, rest = ap.parse_known_args()
    BINARY, SIM, WORK = args.binary, args.sim, args.work
    os.makedirs(WORK, exist_ok=True)
    LOG = os.path.join(WORK, "recorded.log")
    make_log()
    unittest.main(argv=[sys.argv[0], *rest])
