#!/usr/bin/python3
"""qsmf-node on a real vcan0, driven and checked with can-utils and python3-canmatrix.

Each case prepares its input on the host, runs its bus half (vcan_bus_cases.sh: qsmf-node,
can-utils, iproute2) on a live private vcan0 through tools/vcan/vcan-run, then checks the
results on the host:
  test_vcan_node.py CASE --node BIN --dbc hal/qsmf.dbc --config node_test.conf --work DIR \
                    --vcan-run tools/vcan/vcan-run [--launcher qsmf-uml-launch]

Cases:
  filter     cansend + canplayer feed the node; candump reads its output back; the output equals
             --replay of the frames candump saw, bit for bit; canmatrix decodes it with hal/qsmf.dbc
             and finds the values of the Python reference of (21) (qsmf_wire.py); the counters add up.
  lost       frames left out of the sequence: the node counts exactly those as lost (alive
             counter), sets the Lost bit on the next output, and the values still match.
  malformed  only bad frames (wrong length, bad CRC, unknown id, RTR, 29-bit on an 11-bit id,
             repeated counter, error frames): nothing is filtered, each is counted by reason;
             the same frames through --replay are counted the same way (and the ones the kernel
             filter keeps away from the live node are counted as rejected there).
  recovery   the interface goes down and up, then is deleted and re-created, while the node runs:
             it receives and publishes again each time without being restarted.
  burst      >= 100 000 frames sent by canplayer -t -g 0 (as fast as it can): every frame sent is
             either read (and then filtered or rejected) or counted as dropped by the kernel
             (SO_RXQ_OVFL): sent = in + rx_overflow, in = filtered + primed + held + rejected.
"""
import argparse
import math
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import qsmf_wire as w  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))

IFACE = "vcan0"
SYNC_ID = 0x7F0  # consumed by nobody; used to know that candump is listening
failures = []


def check(cond, what):
    print(("ok    " if cond else "FAIL  ") + what, flush=True)
    if not cond:
        failures.append(what)


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, **kw)


def read_log(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("("):
                out.append(w.parse_log_line(line))
    return out


def bus(args, work, case):
    """Runs the bus half of CASE (vcan_bus_cases.sh) on a live vcan0 through vcan-run."""
    cmd = [args.vcan_run, "--timeout", str(args.timeout)]
    if args.launcher:
        cmd += ["--launcher", args.launcher]
    cmd += ["--", "bash", os.path.join(HERE, "vcan_bus_cases.sh"), case, work, args.node, args.config]
    r = subprocess.run(cmd)
    if r.returncode != 0:
        print("the bus half of case %s failed (vcan-run exit status %d)" % (case, r.returncode))
        sys.exit(1)


def node_stats(work, name="node"):
    rc = int(open(os.path.join(work, name + ".rc")).read())
    check(rc == 0, "qsmf-node exits 0 after SIGTERM (got %d)" % rc)
    return read_stats(os.path.join(work, name + ".stats"))


def read_stats(path):
    s = {}
    with open(path) as f:
        for line in f:
            k, v = line.split()
            s[k] = int(v)
    return s


def replay(args, work, in_path, name, extra=()):
    out = os.path.join(work, name + ".log")
    st = os.path.join(work, name + ".stats")
    run([args.node, "--config", args.config, "--replay", in_path, "--write", out, "--stats", st, "--quiet", *extra])
    return read_log(out), read_stats(st)


def write_log(path, frames):
    with open(path, "w") as f:
        for t, iface, cid, data in frames:
            f.write(w.log_line(t, cid, data, iface, extended=cid > 0x7FF) + "\n")


def balanced(s, what):
    total = s["filtered"] + s["primed"] + s["held"] + s["rejected"]
    check(s["frames_in"] == total and s["balanced"] == 1,
          "%s: in %d = filtered %d + primed %d + held %d + rejected %d"
          % (what, s["frames_in"], s["filtered"], s["primed"], s["held"], s["rejected"]))


def outputs(frames, cid):
    return [f for f in frames if f[2] == cid]


def dbc_check(args, frames_in, frames_out, what):
    """Decode the node's output with canmatrix and compare with the Python reference of (21)."""
    import canmatrix
    import canmatrix.formats
    db = canmatrix.formats.loadp_flat(args.dbc)
    enc = w.EncoderVelocityChannel(F=20000, alpha=4, T=0.001, counts_per_rev=4096)
    ult = w.UltrasonicChannel(F=200, alpha=2, T=0.01, temperature=20, max_range_cm=80, no_echo="max-range")
    ref_e, ref_u = [], []
    for _, _, cid, d in frames_in:
        if cid == 0x100 and len(d) == 8:
            r = enc.on_frame(int.from_bytes(d[0:4], "little"), d[6])
            if r is not None:
                ref_e.append(r)
        elif cid == 0x110 and len(d) == 6:
            ref_u.append(ult.on_frame(int.from_bytes(d[0:2], "little"), d[4]))
    fe = db.frame_by_id(canmatrix.ArbitrationId(0x201))
    fu = db.frame_by_id(canmatrix.ArbitrationId(0x210))
    got_e = [fe.decode(d) for _, _, _, d in outputs(frames_out, 0x201)]
    got_u = [fu.decode(d) for _, _, _, d in outputs(frames_out, 0x210)]
    check(len(got_e) == len(ref_e) and len(got_e) > 0,
          "%s: %d EncoderVelocityOut frames decoded, reference has %d" % (what, len(got_e), len(ref_e)))
    check(len(got_u) == len(ref_u) and len(got_u) > 0,
          "%s: %d UltrasonicOut frames decoded, reference has %d" % (what, len(got_u), len(ref_u)))
    # double channel: within the output's rounding (half an LSB) plus float64 noise of the
    # reference's different operation order; float channel: float32's relative precision.
    worst_e = max((abs(float(g["Velocity"].phys_value) - r[0]) for g, r in zip(got_e, ref_e)), default=0)
    worst_ea = max((abs(float(g["Acceleration"].phys_value) - r[1]) for g, r in zip(got_e, ref_e)), default=0)
    worst_u = max((abs(float(g["Distance"].phys_value) - r[0]) for g, r in zip(got_u, ref_u)), default=0)
    worst_uv = max((abs(float(g["Velocity"].phys_value) - r[1]) for g, r in zip(got_u, ref_u)), default=0)
    check(worst_e <= 0.01 * 0.5 + 1e-6, "%s: DBC Velocity vs reference (21), double: worst %.6f deg/s (LSB 0.01)" % (what, worst_e))
    check(worst_ea <= 0.1 * 0.5 + 1e-4, "%s: DBC Acceleration vs reference, double: worst %.6f deg/s^2 (LSB 0.1)" % (what, worst_ea))
    check(worst_u <= 0.001 * 0.5 + 1e-4, "%s: DBC Distance vs reference, float: worst %.6f cm (LSB 0.001)" % (what, worst_u))
    check(worst_uv <= 0.001 * 0.5 + 2e-3, "%s: DBC Velocity vs reference, float: worst %.6f cm/s (LSB 0.001)" % (what, worst_uv))
    crc_ok = all(d[7] == w.crc8h2f(w.data_id(cid) + d[:7]) for _, _, cid, d in frames_out if cid in (0x201, 0x210, 0x700))
    check(crc_ok, "%s: every output and status frame carries a valid CRC8H2F" % what)
    return got_e, got_u


def make_log(path, *opts):
    run([sys.executable, os.path.join(HERE, "make_sensor_log.py"), path, *opts])
    return open(path).read().splitlines()


def case_filter(args, work):
    lines = make_log(os.path.join(work, "in.log"), "--frames", "3000")
    open(os.path.join(work, "head.log"), "w").write("\n".join(lines[:10]) + "\n")
    open(os.path.join(work, "rest.log"), "w").write("\n".join(lines[10:]) + "\n")
    bus(args, work, "filter")
    st = node_stats(work)
    seen = read_log(os.path.join(work, "candump.log"))
    balanced(st, "live")
    ins = [f for f in seen if f[2] in (0x100, 0x110)]
    check(len(ins) == len(lines), "candump saw all %d sensor frames (%d)" % (len(lines), len(ins)))
    check(st["frames_in"] == len(lines) and st["rejected"] == 0 and st["lost"] == 0 and st["rx_overflow"] == 0,
          "node read all %d frames, none rejected or lost (in %d)" % (len(lines), st["frames_in"]))
    live_out = [f for f in seen if f[2] in (0x201, 0x210)]
    check(st["frames_out"] == len(live_out), "candump saw every output frame the node counted (%d/%d)" % (len(live_out), st["frames_out"]))
    # Replay of exactly what candump saw (kernel timestamps) gives the same bytes.
    cap = os.path.join(work, "captured-inputs.log")
    write_log(cap, ins)
    rep, rst = replay(args, work, cap, "replay", ["--no-status"])
    check([(c, d) for _, _, c, d in live_out] == [(c, d) for _, _, c, d in rep],
          "live output == --replay output, frame for frame (%d frames)" % len(rep))
    balanced(rst, "replay")
    dbc_check(args, ins, live_out, "live")
    status = outputs(seen, 0x700)
    check(len(status) >= 16, "node status frames seen (%d)" % len(status))
    import canmatrix
    import canmatrix.formats
    db = canmatrix.formats.loadp_flat(args.dbc)
    fs = db.frame_by_id(canmatrix.ArbitrationId(0x700))
    last_in = [int(fs.decode(d)["FramesIn"].raw_value) for _, _, _, d in status if d[0] == 0]
    check(bool(last_in) and last_in == sorted(last_in) and last_in[-1] <= st["frames_in"],
          "NodeStatus FramesIn (DBC-decoded) grows and stays <= frames in: %s" % last_in[-3:])


def stage_reference(values, ratio, T):
    """The velocity stage's velocity on qsmf's x1 (values, one per filtered frame): the
    steady-state constant-velocity Kalman filter with Kalata's gains for Lambda = ratio T^2,
    started at the first x1 at rest (qsmf/comparators/kalman_cv.hpp, written out)."""
    lam = ratio * T * T
    s = 2 * lam / (math.sqrt(lam * lam + 8 * lam) + lam)
    a, b = s * (2 - s), 2 * s * s
    x, v, out = None, 0.0, []
    for y in values:
        if x is None:
            x = y
        else:
            p = x + v
            r = y - p
            x, v = p + a * r, v + b * r
        out.append(v / T)
    return out


def gated_reference(samples, values, ratio, gate, T):
    """The gated stage's velocity: the same Kalman filter on the samples u (one per filtered
    frame), fed only those within gate of qsmf's x1 (values) and predicting through the others,
    started at the first sample at rest (qsmf/gated_stage.hpp, written out). Also the smallest
    distance of |u - x1| from the gate, so that the check knows no decision is rounding's."""
    lam = ratio * T * T
    s = 2 * lam / (math.sqrt(lam * lam + 8 * lam) + lam)
    a, b = s * (2 - s), 2 * s * s
    x, v, out, coasted, margin = None, 0.0, [], 0, math.inf
    for u, y in zip(samples, values):
        if x is None:
            x = u
        else:
            p = x + v
            margin = min(margin, abs(abs(u - y) - gate))
            if abs(u - y) <= gate:
                r = u - p
                x, v = p + a * r, v + b * r
            else:
                x = p
                coasted += 1
        out.append(v / T)
    return out, coasted, margin


def velocity_case(args, work, conf, reference, what):
    # The wheel channel's published derivative is the reference's (qsmf's x1 from the Python
    # reference of (21), then reference(x1s, us)), not qsmf's x2, live on vcan0, and the replay
    # gives the same bytes.
    args.config = os.path.join(HERE, conf)
    lines = make_log(os.path.join(work, "in.log"), "--frames", "2000")
    bus(args, work, "lost")  # the bus half: candump, the node, canplayer -I in.log
    st = node_stats(work)
    balanced(st, "live")
    seen = read_log(os.path.join(work, "candump.log"))
    ins = [f for f in seen if f[2] in (0x100, 0x110)]
    check(st["frames_in"] == len(lines) and st["rejected"] == 0 and st["lost"] == 0,
          "node read all %d frames, none rejected or lost (in %d)" % (len(lines), st["frames_in"]))
    import canmatrix
    import canmatrix.formats
    db = canmatrix.formats.loadp_flat(args.dbc)
    enc = w.EncoderVelocityChannel(F=20000, alpha=4, T=0.001, counts_per_rev=4096)
    ref, us = [], []
    for _, _, cid, d in ins:
        if cid == 0x100 and len(d) == 8:
            r = enc.on_frame(int.from_bytes(d[0:4], "little"), d[6])
            if r is not None:
                ref.append(r)
                us.append(enc.u)
    stage = reference([r[0] for r in ref], us)
    fe = db.frame_by_id(canmatrix.ArbitrationId(0x201))
    got = [fe.decode(d) for _, _, _, d in outputs(seen, 0x201)]
    check(len(got) == len(ref) and len(got) > 0,
          "%d EncoderVelocityOut frames, reference has %d" % (len(got), len(ref)))
    acc = [float(g["Acceleration"].phys_value) for g in got]
    vel = [float(g["Velocity"].phys_value) for g in got]
    worst_v = max((abs(g - r[0]) for g, r in zip(vel, ref)), default=1)
    worst_s = max((abs(g - r) for g, r in zip(acc, stage)), default=1)
    off_x2 = max((abs(g - r[1]) for g, r in zip(acc, ref)), default=0)
    check(worst_v <= 0.01 * 0.5 + 1e-6, "Velocity (qsmf's x1) vs reference (21): worst %.6f deg/s" % worst_v)
    check(worst_s <= 0.1 * 0.5 + 1e-4,
          "Acceleration is the %s's: worst %.6f deg/s^2 from the reference (LSB 0.1)" % (what, worst_s))
    check(off_x2 > 10, "... and not qsmf's x2 (up to %.1f deg/s^2 apart)" % off_x2)
    cap = os.path.join(work, "captured-inputs.log")
    write_log(cap, ins)
    rep, _ = replay(args, work, cap, "replay", ["--no-status"])
    live_out = [f for f in seen if f[2] in (0x201, 0x210)]
    check([(c, d) for _, _, c, d in live_out] == [(c, d) for _, _, c, d in rep],
          "live output == --replay output, frame for frame (%d frames)" % len(rep))
    return acc, stage


def case_stage(args, work):
    # velocity = stage on the wheel channel (node_stage.conf): the stage's on qsmf's x1.
    velocity_case(args, work, "node_stage.conf",
                  lambda x1s, us: stage_reference(x1s, 1e5, 0.001), "stage")


def case_gated(args, work):
    # velocity = gated on the wheel channel (node_gated.conf): the Kalman filter on the velocity
    # samples within 500 deg/s of qsmf's x1; the impulses (2 % of the frames) coast, and the
    # result is neither the stage's nor x2.
    info = {}

    def reference(x1s, us):
        out, info["coasted"], info["margin"] = gated_reference(us, x1s, 1e5, 500.0, 0.001)
        info["stage"] = stage_reference(x1s, 1e5, 0.001)
        return out

    acc, gated = velocity_case(args, work, "node_gated.conf", reference, "gated stage")
    check(info["coasted"] >= 20, "the gate refused %d samples (the impulses)" % info["coasted"])
    check(info["margin"] > 1e-6, "no |u - x1| within 1e-6 of the gate (%.3g)" % info["margin"])
    off_stage = max((abs(g - r) for g, r in zip(acc, info["stage"])), default=0)
    check(off_stage > 10, "... and not the velocity stage's (up to %.1f deg/s^2 apart)" % off_stage)


def case_lost(args, work):
    skip = [500, 1000, 1001, 1002, 1003, 1004, 2000]  # encoder frames; 500, 1000, 2000 also ultrasonic
    make_log(os.path.join(work, "in.log"), "--frames", "2500", "--skip", ",".join(map(str, skip)))
    bus(args, work, "lost")
    st = node_stats(work)
    seen = read_log(os.path.join(work, "candump.log"))
    expect = len(skip) + 3
    check(st["lost"] == expect, "node counted %d lost frames (alive-counter gaps), expected %d" % (st["lost"], expect))
    balanced(st, "live")
    ins = [f for f in seen if f[2] in (0x100, 0x110)]
    live_out = [f for f in seen if f[2] in (0x201, 0x210)]
    ge, gu = dbc_check(args, ins, live_out, "lost")
    lost_e = sum(int(g["Lost"].raw_value) for g in ge)
    lost_u = sum(int(g["Lost"].raw_value) for g in gu)
    check(lost_e == 3 and lost_u == 3, "Lost bit set on the output after each gap (encoder %d, ultrasonic %d, expected 3 and 3)" % (lost_e, lost_u))


def malformed_frames():
    """(cansend text, what the live node sees, what replay sees)."""
    good = w.encoder_frame(0x1000, 0, 7)
    bad_crc = bytearray(w.encoder_frame(0x1010, 1000, 8))
    bad_crc[7] ^= 0x80
    us = w.ultrasonic_frame(5000, 0, 1)
    us_bad = us[:5] + bytes([us[5] ^ 0x01])
    return [
        ("100#" + good.hex().upper(), "primed", "primed"),                 # one good frame: primes only
        ("100#" + good.hex().upper(), "repeated", "repeated"),             # same alive counter again
        ("100#" + good[:7].hex().upper(), "length", "length"),             # 7 bytes
        ("100#" + good[:6].hex().upper(), "length", "length"),             # 6 bytes
        ("110#" + w.encoder_frame(1, 2, 3).hex().upper(), "length", "length"),   # 8 bytes on the 6-byte id
        ("100#" + bytes(bad_crc).hex().upper(), "crc", "crc"),
        ("110#" + us_bad.hex().upper(), "crc", "crc"),
        ("123#" + w.seal(0x123, b"\x01").hex().upper(), "kernel", "id"),   # no channel consumes 0x123
        ("100#R", "kernel", "format"),                                      # remote frame
        ("00000100#" + w.seal(0x100, good[:7], True).hex().upper(), "kernel", "format"),  # 29-bit 0x100
        ("20000004#0004000000000000", "bus_error", "bus_error"),            # controller error
        ("200000C8#0000080000000000", "bus_error", "bus_error"),            # protocol + bus-off + bus-error at once
    ]


def case_malformed(args, work):
    frames = malformed_frames()
    open(os.path.join(work, "frames.txt"), "w").write("\n".join(t for t, _, _ in frames) + "\n")
    bus(args, work, "malformed")
    st = node_stats(work)
    seen = read_log(os.path.join(work, "candump.log"))
    live = [k for _, k, _ in frames]
    check(st["filtered"] == 0 and st["frames_out"] == 0, "nothing filtered, nothing published (filtered %d, outputs %d)" % (st["filtered"], st["frames_out"]))
    check(not outputs(seen, 0x201) and not outputs(seen, 0x210), "candump saw no output frame")
    for key in ("length", "crc", "repeated"):
        check(st["rejected_" + key] == live.count(key), "live: rejected_%s = %d (expected %d)" % (key, st["rejected_" + key], live.count(key)))
    check(st["primed"] == 1, "live: the one good frame only primed the velocity difference")
    check(st["bus_errors"] == live.count("bus_error") and st["bus_rx_error_frames"] == live.count("bus_error"),
          "live: %d error frames counted as bus errors" % st["bus_errors"])
    check(st["bus_error_class_controller"] == 1 and st["bus_error_class_protocol"] == 1 and
          st["bus_error_class_bus-off"] == 1 and st["bus_error_class_bus-error"] == 1 and
          st["bus_error_class_tx-timeout"] == 0,
          "live: error classes decoded bit by bit (controller 1, protocol 1, bus-off 1, bus-error 1)")
    check(st["rejected_id"] == 0 and st["rejected_format"] == 0 and st["frames_in"] == live.count("primed") + st["rejected"],
          "live: unknown id, RTR and 29-bit frames never reach the node (kernel CAN_RAW_FILTER)")
    check(len([f for f in seen if f[2] in (0x123,)]) == 1, "candump did see the unknown-id frame on the bus")
    balanced(st, "live")
    # The same frames from a log: replay has no kernel filter, so the decoder counts them.
    src = os.path.join(work, "malformed.log")
    with open(src, "w") as f:
        for i, (text, _, _) in enumerate(frames):
            f.write("(1700000000.%06d) vcan0 %s\n" % (i * 1000, text))
    out, rst = replay(args, work, src, "replay", ["--no-status"])
    rep = [k for _, _, k in frames]
    for key in ("length", "crc", "repeated", "id", "format"):
        check(rst["rejected_" + key] == rep.count(key), "replay: rejected_%s = %d (expected %d)" % (key, rst["rejected_" + key], rep.count(key)))
    check(rst["bus_errors"] == rep.count("bus_error") and rst["filtered"] == 0 and not out,
          "replay: error frames counted, nothing filtered or written")
    balanced(rst, "replay")


def case_recovery(args, work):
    lines = make_log(os.path.join(work, "in.log"), "--frames", "600")
    chunks = [lines[0:200], lines[200:400], lines[400:]]
    for i, c in enumerate(chunks):
        open(os.path.join(work, "chunk%d.log" % i), "w").write("\n".join(c) + "\n")
    bus(args, work, "recovery")
    st = node_stats(work)
    phases = [read_log(os.path.join(work, "candump%d.log" % i)) for i in range(3)]
    check(open(os.path.join(work, "alive-after-delete")).read().strip() == "1", "node still running with the interface deleted")
    n = len(lines)
    check(st["frames_in"] == n, "node read every frame of the three chunks (%d of %d)" % (st["frames_in"], n))
    check(st["bus_link_down"] >= 1 and st["bus_link_up"] >= 1, "link down seen and recovered (down %d, up %d)" % (st["bus_link_down"], st["bus_link_up"]))
    check(st["bus_gone"] == 1 and st["bus_reopened"] == 1, "interface deletion seen, socket re-created (gone %d, reopened %d)" % (st["bus_gone"], st["bus_reopened"]))
    names = ("before the link went down", "after the link came back", "on the re-created interface")
    for i, (ph, name) in enumerate(zip(phases, names)):
        got = len(outputs(ph, 0x201) + outputs(ph, 0x210))
        want = len(chunks[i]) - (1 if i == 0 else 0)  # the first encoder frame only primes
        check(got == want, "outputs %s: %d (expected %d)" % (name, got, want))
    balanced(st, "live")


def case_burst(args, work):
    lines = make_log(os.path.join(work, "all.log"), "--frames", str(args.burst + 1))
    open(os.path.join(work, "burst.log"), "w").write("\n".join(lines[:-1]) + "\n")
    open(os.path.join(work, "trailer.log"), "w").write(lines[-1] + "\n")
    sent = len(lines)
    bus(args, work, "burst")
    st = node_stats(work)
    t0, t1 = map(float, open(os.path.join(work, "burst.times")).read().split())
    print("burst: %d frames sent by canplayer -t -g 0 in %.2f s (%.0f frames/s), then 1 trailer frame"
          % (sent - 1, t1 - t0, (sent - 1) / (t1 - t0)))
    check(sent >= 100000, "burst has at least 100 000 frames (%d)" % sent)
    check(sent == st["frames_in"] + st["rx_overflow"],
          "sent %d = in %d + dropped by the kernel (SO_RXQ_OVFL) %d" % (sent, st["frames_in"], st["rx_overflow"]))
    balanced(st, "burst")
    check(st["lost"] <= st["rx_overflow"] and (st["rx_overflow"] > 0 or st["lost"] == 0),
          "alive-counter losses %d consistent with kernel drops %d" % (st["lost"], st["rx_overflow"]))
    # A run of kernel drops that is a multiple of 256 frames leaves the 8-bit alive counter where
    # it was: the decoder must then call the next frame "repeated" (PROTOCOL.md: gaps of M or
    # more alias). Nothing else may be rejected: every frame sent was valid.
    check(st["rejected"] == st["rejected_repeated"] and (st["rx_overflow"] >= 256 or st["rejected"] == 0),
          "rejected only as aliased alive counters after >= 256 drops (rejected %d, repeated %d)"
          % (st["rejected"], st["rejected_repeated"]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["filter", "lost", "malformed", "recovery", "burst", "stage", "gated"])
    ap.add_argument("--node", required=True)
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--burst", type=int, default=100000)
    ap.add_argument("--vcan-run", required=True, help="tools/vcan/vcan-run")
    ap.add_argument("--launcher", default="", help="qsmf-uml-launch")
    ap.add_argument("--timeout", type=int, default=100, help="for vcan-run, s")
    args = ap.parse_args()
    work = os.path.join(args.work, args.case)
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    globals()["case_" + args.case](args, work)
    if failures:
        print("%d check(s) failed in case %s" % (len(failures), args.case))
        return 1
    print("case %s: all checks passed" % args.case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
