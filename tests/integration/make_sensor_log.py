#!/usr/bin/python3
"""Writes a candump -l log of sensor frames for the vcan tests (deterministic: seeded).

  make_sensor_log.py OUT.log [--frames N] [--skip K,K,...] [--malformed] [--seed S] [--t0 T]

Encoder on 0x100: a motor shaft turning at 900 deg/s + 400 deg/s sine, 4096 counts/rev, starting
near the 32-bit wrap so the count wraps; T = 1 ms; 2 % of the velocity samples carry an impulse of
+-30 counts (the impulsive noise the filter removes). Ultrasonic on 0x110 every 10th frame: a
target at 40 cm +- 10 cm, 5 % "no echo" (0xFFFF). --skip K drops the frames with those indices
(alive-counter gaps). --malformed inserts, after every 50th good frame, one of: a wrong length, a
bad CRC, an unknown identifier, an RTR on 0x100, a 29-bit frame on 0x100, a repeated alive counter;
the kinds are listed in OUT.log.kinds so the test knows what to expect.
"""
import argparse
import math
import random

import qsmf_wire as w


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--frames", type=int, default=2000)
    ap.add_argument("--skip", default="")
    ap.add_argument("--malformed", action="store_true")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--t0", type=float, default=1700000000.0)
    a = ap.parse_args()
    rnd = random.Random(a.seed)
    skip = {int(s) for s in a.skip.split(",") if s}
    cpr = 4096
    count = 0xFFFFFF00  # wraps after ~0.07 s
    pos = 0.0
    alive_e = 0
    alive_u = 0
    lines = []
    kinds = []
    t = a.t0
    good = 0
    for k in range(a.frames):
        t = a.t0 + k * 0.001
        vel = 900.0 + 400.0 * math.sin(2 * math.pi * 0.5 * k * 0.001)  # deg/s
        pos += vel * 0.001 * cpr / 360.0
        c = (0xFFFFFF00 + int(pos)) & 0xFFFFFFFF
        if rnd.random() < 0.02:
            c = (c + rnd.choice((-30, 30))) & 0xFFFFFFFF
        ts = int(k * 1000) & 0xFFFF
        if k % 10 == 0:
            # ultrasonic channel (only every 10th ms)
            if rnd.random() < 0.05:
                echo = 0xFFFF
            else:
                d = 40.0 + 10.0 * math.sin(2 * math.pi * 0.2 * k * 0.001)
                echo = int(round(d / ((331.3 + 0.606 * 20.0) * 5e-5)))
            if k not in skip:
                lines.append(w.log_line(t + 0.0005, 0x110, w.ultrasonic_frame(echo, ts, alive_u)))
            alive_u = (alive_u + 1) & 0xFF
        if k not in skip:
            lines.append(w.log_line(t, 0x100, w.encoder_frame(c, ts, alive_e)))
            good += 1
        alive_e = (alive_e + 1) & 0xFF
        count = c
        if a.malformed and k not in skip and good % 50 == 0:
            kind = ("length", "crc", "id", "rtr", "format", "repeated")[(good // 50 - 1) % 6]
            tt = t + 0.0002
            fr = w.encoder_frame(c, ts, (alive_e - 1) & 0xFF)  # same alive as the frame just sent
            if kind == "length":
                lines.append(w.log_line(tt, 0x100, fr[:7]))
            elif kind == "crc":
                bad = bytearray(w.encoder_frame(c, ts, alive_e))
                bad[7] ^= 0x01
                lines.append(w.log_line(tt, 0x100, bytes(bad)))
            elif kind == "id":
                lines.append(w.log_line(tt, 0x123, w.seal(0x123, b"\x01\x02\x03")))
            elif kind == "rtr":
                lines.append("(%010d.%06d) vcan0 100#R" % (int(tt), int(round((tt - int(tt)) * 1e6)) % 1000000))
            elif kind == "format":
                lines.append(w.log_line(tt, 0x100, w.seal(0x100, fr[:7], True), extended=True))
            elif kind == "repeated":
                lines.append(w.log_line(tt, 0x100, fr))
            kinds.append(kind)
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    if a.malformed:
        with open(a.out + ".kinds", "w") as f:
            f.write("\n".join(kinds) + "\n")


if __name__ == "__main__":
    main()
