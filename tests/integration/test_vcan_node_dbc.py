#!/usr/bin/python3
"""qsmf-node with sensor = dbc channels on a live vcan0 (MTU 72), classical CAN and CAN FD.

dbc_node.conf filters ImuFd.GyroZ (a 12-byte CAN FD message, the signal in bytes 8..11, beyond
what a classical frame holds) into the DBC's GyroZFiltered (a 16-byte CAN FD message), and
WheelClassic.Speed (8 bytes, Motorola order) into qsmf's output frame 0x603. The frames are
packed here from the DBC by python3-canmatrix (Debian's, written by others) and sent with one
`cansend vcan0 ID##FLAGS...` each (vcan_dbc_bus.sh, inside tools/vcan/vcan-run); candump -L logs
the bus. Checked on the host afterwards:
- every input got one output, in order; GyroZFiltered came as a CAN FD frame of 16 bytes;
- the outputs, decoded by canmatrix (GyroZFiltered) or unpacked from hal/PROTOCOL.md's layout
  with its CRC-8 (0x603), are algorithm (21) as the paper writes it (tests/tools/cli_reference.py)
  on the values sent, within half an LSB (policy = double); status 0, counters +1 per output;
- the node exits 0 on SIGTERM and its counters balance;
- on vcan1 with MTU 16 (classical only) the same config is refused at start-up, naming the MTU.
Usage: test_vcan_node_dbc.py --node qsmf-node --work DIR --vcan-run VCAN_RUN [--launcher L] --timeout S
"""
import argparse
import logging
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "tools"))
import cli_reference as ref  # noqa: E402
import qsmf_wire  # noqa: E402

logging.disable(logging.WARNING)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

DBC = os.path.join(HERE, "dbc_node.dbc")
CONF = os.path.join(HERE, "dbc_node.conf")
N = 40  # frames per message
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def parse_candump(path):
    """[(ident, fd, data)] in log order, from candump -L lines."""
    out = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) != 3:
                continue
            ident, rest = parts[2].split("#", 1)
            fd = rest.startswith("#")
            data = bytes.fromhex(rest[2:] if fd else rest)
            out.append((int(ident, 16), fd, data))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--node", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--vcan-run", required=True)
    ap.add_argument("--launcher")
    ap.add_argument("--timeout", type=int, default=120)
    a = ap.parse_args()
    work = os.path.join(a.work, "dbc")
    os.makedirs(work, exist_ok=True)

    db = canmatrix.formats.loadp_flat(DBC)
    imu = db.frame_by_id(canmatrix.ArbitrationId(0x600))
    wheel = db.frame_by_id(canmatrix.ArbitrationId(0x602))
    gyro_out = db.frame_by_id(canmatrix.ArbitrationId(0x601))
    rng = random.Random(14)
    gyro = [round(30 * k / N + rng.gauss(0, 0.8), 3) for k in range(N)]
    speed = [round(1.5 - 0.02 * k + rng.gauss(0, 0.05), 3) for k in range(N)]
    frames = []
    for k in range(N):
        d = imu.encode({"Counter": k % 256, "GyroX": -1.0, "GyroZ": gyro[k]})
        frames.append("600##0" + bytes(d).hex().upper())
        d = wheel.encode({"Speed": speed[k], "Counter": k % 16})
        frames.append("602#" + bytes(d).hex().upper())
    with open(os.path.join(work, "frames.txt"), "w") as f:
        f.write("\n".join(frames) + "\n")

    cmd = [a.vcan_run, "--timeout", str(a.timeout)]
    if a.launcher:
        cmd += ["--launcher", a.launcher]
    cmd += ["--", "bash", os.path.join(HERE, "vcan_dbc_bus.sh"), work, a.node, CONF]
    r = subprocess.run(cmd)
    if r.returncode != 0:
        sys.exit(f"the bus half failed (vcan-run exit status {r.returncode})")

    seen = parse_candump(os.path.join(work, "candump.log"))
    ins = [(i, fd, d) for i, fd, d in seen if i in (0x600, 0x602)]
    check(len(ins) == 2 * N, f"candump saw the {2 * N} frames sent ({len(ins)})")
    check(all(fd == (i == 0x600) and len(d) == (12 if i == 0x600 else 8) for i, fd, d in ins),
          "ImuFd went as 12-byte CAN FD frames, WheelClassic as 8-byte classical ones")
    # The sent values as canmatrix decodes them back (the raw values the DBC's factor rounds to).
    sent_gyro = [float(imu.decode(bytearray(d))["GyroZ"].phys_value) for i, _, d in ins if i == 0x600]
    sent_speed = [float(wheel.decode(bytearray(d))["Speed"].phys_value) for i, _, d in ins if i == 0x602]

    out601 = [(fd, d) for i, fd, d in seen if i == 0x601]
    out603 = [(fd, d) for i, fd, d in seen if i == 0x603]
    check(len(out601) == len(sent_gyro), f"one GyroZFiltered per ImuFd ({len(out601)}/{len(sent_gyro)})")
    check(len(out603) == len(sent_speed), f"one 0x603 output per WheelClassic ({len(out603)}/{len(sent_speed)})")
    check(all(fd and len(d) == 16 for fd, d in out601), "GyroZFiltered came as 16-byte CAN FD frames")
    check(all(not fd and len(d) == 8 for fd, d in out603), "0x603 came as 8-byte classical frames")

    exp = ref.qsmf_paper(sent_gyro, 5000.0, 4.0, 0.01, sent_gyro[0], 0.0) if sent_gyro else []
    bad = 0
    for k, ((_, d), (x1, x2)) in enumerate(zip(out601, exp)):
        s = gyro_out.decode(bytearray(d))
        v, dv = float(s["Rate"].phys_value), float(s["RateDot"].phys_value)
        if abs(v - x1) > 0.00005 + 1e-9 or abs(dv - x2) > 0.0005 + 1e-7 or s["Status"].raw_value != 0 or \
                s["Counter"].raw_value != k % 16:
            bad += 1
            if bad <= 5:
                print(f"  GyroZFiltered {k}: {v} {dv} status {s['Status'].raw_value} counter "
                      f"{s['Counter'].raw_value}; (21) {x1} {x2}")
    check(bad == 0 and len(exp) == N, "GyroZFiltered (canmatrix) is (21) on the sent GyroZ, status 0, counter +1")
    exp = ref.qsmf_paper(sent_speed, 50.0, 4.0, 0.01, sent_speed[0], 0.0) if sent_speed else []
    bad = 0
    for k, ((_, d), (x1, x2)) in enumerate(zip(out603, exp)):
        crc_ok = d[7] == qsmf_wire.crc8h2f(qsmf_wire.data_id(0x603) + d[:7])
        v = int.from_bytes(d[0:3], "little", signed=True) * 0.0001
        dv = int.from_bytes(d[3:6], "little", signed=True) * 0.001
        if not crc_ok or abs(v - x1) > 0.00005 + 1e-9 or abs(dv - x2) > 0.0005 + 1e-7 or d[6] != ((k % 16) << 4):
            bad += 1
            if bad <= 5:
                print(f"  0x603 {k}: {d.hex()} -> {v} {dv}; (21) {x1} {x2}")
    check(bad == 0 and len(exp) == N, "0x603 (PROTOCOL.md, CRC-8) is (21) on the sent Speed, status 0, alive +1")

    rc = int(open(os.path.join(work, "node.rc")).read())
    check(rc == 0, f"qsmf-node exits 0 after SIGTERM ({rc})")
    st = dict(line.split() for line in open(os.path.join(work, "node.stats")))
    check(st["balanced"] == "1" and int(st["filtered"]) == 2 * N and int(st["lost"]) == 0,
          f"counters: filtered {st['filtered']} of {2 * N}, lost {st['lost']}, balanced {st['balanced']}")
    rc = int(open(os.path.join(work, "mtu.rc")).read())
    err = open(os.path.join(work, "mtu.stderr")).read()
    check(rc == 1 and "vcan1: MTU 16 is not CAN FD's 72" in err,
          f"on a classical-only vcan1 (MTU 16) the node refuses to start ({rc}: {err.strip()})")
    if failures:
        sys.exit(f"{len(failures)} checks failed")


if __name__ == "__main__":
    main()
