#!/usr/bin/python3
"""qsmf-node --replay with sensor = dbc channels (the worked example's diffdrive.conf: both wheel
speeds of one Motorola-order message with a rolling counter; the left one out as qsmf's output
frame 0x310, the right one as the DBC's RightWheelFiltered 0x311), checked independently:

- the recorded log is qsmf-sim's two wheel scenarios packed by make_log.py from the DBC's layout;
  python3-canmatrix (Debian's, written by others) decodes it with diffdrive.dbc;
- a model written here from the DBC and hal/PROTOCOL.md: repeated counters and values outside
  [min|max] rejected (no output, the next output's Rejected bit), counter gaps of k frames set
  Lost and step the filter once over (k + 1) T (as the node's other channels do), algorithm (21)
  as the paper writes it (tests/tools/cli_reference.py) started at the first sample;
- 0x311 decoded by canmatrix with diffdrive.dbc; 0x310 unpacked from PROTOCOL.md's output layout
  (int24 value and derivative, status bits, 4-bit alive, CRC-8/AUTOSAR from qsmf_wire.py);
- the node's --stats counts against the log's;
- --emit-dbc: canmatrix reads the node's DBC; 0x310 decoded with it is what PROTOCOL.md's layout
  gives, 0x311 is diffdrive.dbc's message, and an encoder and an ultrasonic channel's messages
  are hal/qsmf.dbc's;
- the range key (issue 18), on tests/hal/dbc/radar (a signed speed declared [0|127.5]): without
  it every negative speed is rejected_range (--stats, the summary's "range"), with range = LO:HI
  only those outside LO:HI, with range = off none; the outputs are (21) on canmatrix's values of
  the frames not rejected; a bad range is refused naming the config's file:line.
Usage: test_node_dbc_replay.py --node qsmf-node --sim qsmf-sim --work DIR
"""
import argparse
import logging
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
sys.path.insert(0, os.path.join(ROOT, "tests", "tools"))
sys.path.insert(0, os.path.join(ROOT, "tests", "integration"))
import cli_reference as ref  # noqa: E402
import qsmf_wire  # noqa: E402

import numpy as np  # noqa: E402

logging.disable(logging.WARNING)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

EXAMPLE = os.path.join(ROOT, "boards", "linux", "examples", "diffdrive")
DBC = os.path.join(EXAMPLE, "diffdrive.dbc")
CONF = os.path.join(EXAMPLE, "diffdrive.conf")
F, ALPHA, T = (float(np.float32(x)) for x in (200, 4, 0.01))  # policy = float: the float parameters
failures = []


def fail(msg):
    failures.append(msg)
    if len(failures) <= 20:
        print("FAIL:", msg)


def log_frames(path):
    out = []
    with open(path) as f:
        for line in f:
            stamp, _, frame = line.split()
            ident, data = frame.split("#")
            out.append((stamp[1:-1], int(ident, 16), bytes.fromhex(data)))
    return out


class Model:
    """One channel as the DBC and PROTOCOL.md say it behaves."""

    def __init__(self, signal):
        self.signal = signal
        self.counter = None
        self.x = None
        self.pending = 0
        self.alive = 0

    def on_frame(self, decoded):
        c = decoded["Counter"][0]
        gap = 0
        if self.counter is not None:
            if c == self.counter:
                self.pending |= 1  # repeated: rejected
                return None
            gap = (c - self.counter - 1) % 16
        self.counter = c
        if gap:
            self.pending |= 8
        u = decoded[self.signal][1]
        if not -20.0005 <= u <= 20.0005:
            self.pending |= 1  # outside [min|max]: rejected, never filtered
            return None
        u = float(np.float32(u))
        if self.x is None:
            self.x = (u, 0.0)
        else:
            (self.x,) = ref.qsmf_paper([u], F, ALPHA, T * (gap + 1), *self.x)
        status, self.pending = self.pending, 0
        alive, self.alive = self.alive, self.alive + 1
        return self.x[0], self.x[1], status, alive


RADAR = os.path.join(ROOT, "tests", "hal", "dbc", "radar")
HALF_STEP = 0.03125 / 2  # RelSpeed's bound is met within half a raw step


def check_range_key(node, work):
    db = canmatrix.formats.loadp_flat(os.path.join(RADAR, "radar.dbc"))
    track = db.frame_by_id(canmatrix.ArbitrationId(0x655))
    log = os.path.join(RADAR, "radar.log")
    frames = log_frames(log)
    speeds = [(stamp, float(track.decode(bytearray(d))["RelSpeed"].phys_value)) for stamp, i, d in frames
              if i == 0x655]
    cases = (("", lambda v: v >= -HALF_STEP),
             ("range = -55:55\n", lambda v: abs(v) <= 55 + HALF_STEP),
             ("range = off\n", lambda v: True))
    seen = set()
    for key, inside in cases:
        conf = os.path.join(work, "radar.conf")
        with open(conf, "w") as f:
            f.write("[node]\nstatus_period_ms = 0\n[channel speed]\nsensor = dbc\n"
                    f"dbc = {os.path.join(RADAR, 'radar.dbc')}\nsignal = RadarTrack.RelSpeed\ncounter = Counter\n"
                    f"{key}output_id = 0x310\nvalue_lsb = 0.001\nderivative_lsb = 0.01\nF = 6000\nalpha = 2\n"
                    "T = 0.02\npolicy = double\n")
        out, stats = os.path.join(work, "radar-out.log"), os.path.join(work, "radar-stats.txt")
        p = subprocess.run([node, "--config", conf, "--replay", log, "--write", out, "--stats", stats],
                           capture_output=True, text=True, timeout=60)
        name = key.strip() or "the DBC's range"
        if p.returncode != 0:
            fail(f"{name}: qsmf-node failed ({p.returncode}): {p.stderr}")
            continue
        expected, x, pending = [], None, 0
        for stamp, v in speeds:
            if not inside(v):
                pending |= 1  # rejected: the next output's Rejected bit
                continue
            x = (v, 0.0) if x is None else ref.qsmf_paper([v], 6000.0, 2.0, 0.02, *x)[0]
            expected.append((stamp, *x, pending))
            pending = 0
        got = [(stamp, int.from_bytes(d[0:3], "little", signed=True) * 0.001,
                int.from_bytes(d[3:6], "little", signed=True) * 0.01, d[6] & 0x0F)
               for stamp, i, d in log_frames(out) if i == 0x310]
        if len(got) != len(expected):
            fail(f"{name}: {len(got)} outputs, {len(expected)} frames inside the range")
        for (gs, g1, g2, gst), (es, x1, x2, est) in zip(got, expected):
            if gs != es or abs(g1 - x1) > 0.0005 + 1e-9 or abs(g2 - x2) > 0.005 + 1e-9 or gst != est:
                fail(f"{name}: output at {gs} ({g1}, {g2}, status {gst}), (21) at {es} ({x1}, {x2}, status {est})")
                break
        refused = len(speeds) - len(expected)
        st = dict(line.split() for line in open(stats))
        want = {"rejected_range": refused, "filtered": len(expected), "rejected_id": len(frames) - len(speeds),
                "balanced": 1}
        for k, v in want.items():
            if int(st[k]) != v:
                fail(f"{name}: --stats {k} {st[k]}, expected {v}")
        if f"rejected by reason: id {len(frames) - len(speeds)} format 0 length 0 crc 0 repeated 0 range {refused}\n" \
                not in p.stderr:
            fail(f"{name}: the summary does not say range {refused}: {p.stderr}")
        seen.add(refused)
    if seen != {203, 4, 0}:
        fail(f"range key: rejected_range {sorted(seen)}, expected 203 (the DBC's), 4 (-55:55) and 0 (off)")
    for value, says in (("5:1", "key 'range': '5:1' needs finite LO < HI (or off: no range)"),
                        ("abc", "key 'range': 'abc' is not LO:HI or off"),
                        ("nan:0", "key 'range': 'nan:0' needs finite LO < HI")):
        conf = os.path.join(work, "radar-bad.conf")
        with open(conf, "w") as f:
            f.write(f"[channel speed]\nsensor = dbc\ndbc = {os.path.join(RADAR, 'radar.dbc')}\n"
                    f"signal = RadarTrack.RelSpeed\nrange = {value}\noutput_id = 0x310\nF = 1\nalpha = 1\nT = 0.02\n")
        p = subprocess.run([node, "--config", conf, "--replay", log, "--write", os.path.join(work, "x.log")],
                           capture_output=True, text=True, timeout=60)
        if p.returncode == 0 or f"{conf}:5: {says}" not in p.stderr:
            fail(f"range = {value}: exit {p.returncode}, {p.stderr!r}; expected {conf}:5: {says}")
    print(f"range key: rejected_range {sorted(seen, reverse=True)} (the DBC's, -55:55, off)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--node", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    subprocess.run([a.sim, "--scenario", os.path.join(EXAMPLE, "wheel-left.ini") + "," +
                    os.path.join(EXAMPLE, "wheel-right.ini"), "--out", a.work, "--quiet"], check=True,
                   capture_output=True, timeout=120)
    recorded = os.path.join(a.work, "recorded.log")
    with open(recorded, "w") as out:
        subprocess.run([sys.executable, os.path.join(EXAMPLE, "make_log.py"), a.work], stdout=out, check=True)
    filtered, stats = os.path.join(a.work, "filtered.log"), os.path.join(a.work, "stats.txt")
    p = subprocess.run([a.node, "--config", CONF, "--replay", recorded, "--write", filtered, "--stats", stats,
                        "--no-status", "--quiet"], capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        sys.exit(f"qsmf-node failed ({p.returncode}): {p.stderr}")

    db = canmatrix.formats.loadp_flat(DBC)
    wheels = db.frame_by_id(canmatrix.ArbitrationId(0x120))
    out_msg = db.frame_by_id(canmatrix.ArbitrationId(0x311))
    models = {0x310: Model("LeftSpeed"), 0x311: Model("RightSpeed")}
    expected = {0x310: [], 0x311: []}
    inputs = log_frames(recorded)
    for stamp, ident, data in inputs:
        if ident != 0x120:
            continue
        decoded = {k: (v.raw_value, float(v.phys_value)) for k, v in wheels.decode(bytearray(data)).items()}
        for oid, m in models.items():
            r = m.on_frame(decoded)
            if r is not None:
                expected[oid].append((stamp, *r))

    got = {0x310: [], 0x311: []}
    for stamp, ident, data in log_frames(filtered):
        if ident == 0x310:
            if data[7] != qsmf_wire.crc8h2f(qsmf_wire.data_id(0x310) + data[:7]):
                fail(f"0x310 at {stamp}: CRC")
            v = int.from_bytes(data[0:3], "little", signed=True) * 0.0001
            d = int.from_bytes(data[3:6], "little", signed=True) * 0.001
            got[0x310].append((stamp, v, d, data[6] & 0x0F, data[6] >> 4))
        elif ident == 0x311:
            s = {k: float(v.phys_value) for k, v in out_msg.decode(bytearray(data)).items()}
            got[0x311].append((stamp, s["Speed"], s["Accel"], int(s["Status"]), int(s["Counter"])))
        else:
            fail(f"unexpected output {ident:#x} at {stamp}")

    # float arithmetic against (21) in double (eps 6e-8): each step's rounding feeds back through
    # the sliding mode, as in the CLI's FloatTest (up to ~1e-5 relative there): x1 within 2e-4 +
    # half an LSB of speeds of size ~10, x2 = dx1/T within 2/T times that.
    lsb = {0x310: (0.0001, 0.001), 0x311: (0.0001, 0.001)}
    worst = {}
    for oid in (0x310, 0x311):
        if len(got[oid]) != len(expected[oid]):
            fail(f"{oid:#x}: {len(got[oid])} outputs, the model publishes {len(expected[oid])}")
        e1 = e2 = 0.0
        for (gs, g1, g2, gst, gal), (es, x1, x2, est, eal) in zip(got[oid], expected[oid]):
            if gs != es:
                fail(f"{oid:#x}: output at {gs}, the model's at {es}")
                break
            e1, e2 = max(e1, abs(g1 - x1)), max(e2, abs(g2 - x2))
            if abs(g1 - x1) > 2e-4 + lsb[oid][0] / 2:
                fail(f"{oid:#x} at {gs}: value {g1} vs (21) {x1}")
            if abs(g2 - x2) > 2 / T * 2e-4 + lsb[oid][1] / 2:
                fail(f"{oid:#x} at {gs}: derivative {g2} vs (21) {x2}")
            if gst != est:
                fail(f"{oid:#x} at {gs}: status {gst:#x}, the model's {est:#x}")
            if gal != eal % 16:
                fail(f"{oid:#x} at {gs}: alive/counter {gal}, the model's {eal % 16}")
        worst[oid] = (e1, e2)
        flags = [st for *_, st, _ in expected[oid]]
        if not any(st & 1 for st in flags) or not any(st & 8 for st in flags):
            fail(f"{oid:#x}: the log should hold rejected (out of range) and lost frames")

    # --emit-dbc: canmatrix reads the node's DBC back; 0x310 decodes with it as PROTOCOL.md says,
    # 0x311 is the example DBC's message, 0x700 the status frame.
    emitted = os.path.join(a.work, "filtered.dbc")
    p = subprocess.run([a.node, "--config", CONF, "--emit-dbc", emitted], capture_output=True, text=True,
                       timeout=60)
    if p.returncode != 0:
        sys.exit(f"qsmf-node --emit-dbc failed: {p.stderr}")
    node_db = canmatrix.formats.loadp_flat(emitted)
    ids = sorted(f.arbitration_id.id for f in node_db.frames)
    if ids != [0x310, 0x311, 0x700]:
        fail(f"--emit-dbc: messages {[hex(i) for i in ids]}, expected 0x310, 0x311, 0x700")
    left_db = node_db.frame_by_id(canmatrix.ArbitrationId(0x310))
    for (stamp, v, d, st, al), (_, data) in zip(got[0x310], ((s_, d_) for s_, i_, d_ in log_frames(filtered)
                                                              if i_ == 0x310)):
        dec = {k: float(x.phys_value) for k, x in left_db.decode(bytearray(data)).items()}
        status = int(dec["Rejected"]) | int(dec["Stale"]) << 1 | int(dec["Saturated"]) << 2 | int(dec["Lost"]) << 3
        if abs(dec["Value"] - v) > 1e-9 or abs(dec["Derivative"] - d) > 1e-9 or status != st or \
                int(dec["Alive"]) != al:
            fail(f"0x310 at {stamp}: the emitted DBC decodes {dec}, PROTOCOL.md {v} {d} {st} {al}")
            break
    right_db = node_db.frame_by_id(canmatrix.ArbitrationId(0x311))
    if [(x.name, x.start_bit, x.size, x.factor) for x in right_db.signals] != \
            [(x.name, x.start_bit, x.size, x.factor) for x in out_msg.signals]:
        fail("--emit-dbc: RightWheelFiltered differs from diffdrive.dbc's")
    # An encoder and an ultrasonic channel (the node's example config) as hal/qsmf.dbc has them.
    p = subprocess.run([a.node, "--config", os.path.join(ROOT, "boards", "linux", "qsmf-node.example.conf"),
                        "--emit-dbc", "-"], capture_output=True, text=True, timeout=60)
    example_db = canmatrix.formats.loads_flat(p.stdout, "dbc") if p.returncode == 0 else None
    protocol_db = canmatrix.formats.loadp_flat(os.path.join(ROOT, "hal", "qsmf.dbc"))
    if example_db is None:
        fail(f"--emit-dbc of qsmf-node.example.conf failed: {p.stderr}")
    else:
        for ident in (0x201, 0x210, 0x700):
            mine, theirs = (db_.frame_by_id(canmatrix.ArbitrationId(ident)) for db_ in (example_db, protocol_db))
            key = [(x.name, x.start_bit, x.size, x.is_signed, x.factor, x.offset, x.mux_val) for x in theirs.signals]
            if mine is None or [(x.name, x.start_bit, x.size, x.is_signed, x.factor, x.offset, x.mux_val)
                                for x in mine.signals] != key:
                fail(f"--emit-dbc of the example config: {ident:#x} differs from hal/qsmf.dbc")

    s = dict(line.split() for line in open(stats))
    n120 = sum(1 for _, i, _ in inputs if i == 0x120)
    want = {"frames_in": n120 * 2 + sum(1 for _, i, _ in inputs if i != 0x120),
            "rejected_id": sum(1 for _, i, _ in inputs if i != 0x120),
            "filtered": len(expected[0x310]) + len(expected[0x311]),
            "frames_out": len(expected[0x310]) + len(expected[0x311]),
            "balanced": 1}
    # Both channels read the same message's counter: each counts its gaps.
    counters = [wheels.decode(bytearray(d))["Counter"].raw_value for _, i, d in inputs if i == 0x120]
    want["lost"] = 2 * sum((b - a - 1) % 16 for a, b in zip(counters, counters[1:]))
    for k, v in want.items():
        if int(s[k]) != v:
            fail(f"--stats {k} {s[k]}, expected {v}")
    check_range_key(a.node, a.work)
    print(f"outputs 0x310 {len(got[0x310])}, 0x311 {len(got[0x311])}; largest |x1 - (21)|, |x2 - (21)|: "
          + ", ".join(f"{oid:#x} {w[0]:.2e} {w[1]:.2e}" for oid, w in worst.items()))
    if failures:
        sys.exit(f"{len(failures)} failures")
    print("ok")


if __name__ == "__main__":
    main()
