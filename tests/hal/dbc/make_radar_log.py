#!/usr/bin/python3
"""Writes OUT_DIR/radar.log: a candump -l log of radar/radar.dbc, for the range-override tests.

RadarTrack.RelSpeed is a signed 12-bit Motorola signal (0.03125 m/s) whose DBC range [0|127.5]
is too tight: the track closes in (negative speeds) and recedes, 50 m/s at most, with a little
noise and a few impulses of -62 m/s (a ghost reflection). So the DBC's range refuses the
approaches, --range -40:40 refuses the peaks and the impulses, --range off refuses nothing.
One RadarStatus frame (another identifier) every tenth frame. The bits are packed here from
the DBC's layout, not with qsmf's encoder; the tests decode the log with python3-canmatrix.
Usage: make_radar_log.py OUT_DIR   (tests/hal/dbc/CMakeLists.txt checks the committed copy)
"""
import math
import os
import random
import sys

FRAMES, PERIOD_US, START = 400, 20000, 1718100000


def put_motorola(data, start_bit, length, raw):
    """raw's low `length` bits at a Motorola (@0) signal whose MSB is DBC bit start_bit."""
    m = 8 * (start_bit // 8) + 7 - start_bit % 8  # MSB0 numbering: the payload as one bit string
    for i in range(length):
        bit = (raw >> (length - 1 - i)) & 1
        byte, pos = divmod(m + i, 8)
        data[byte] |= bit << (7 - pos)


def main():
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    rng = random.Random(18)
    lines = []
    for k in range(FRAMES):
        t = START * 1000000 + k * PERIOD_US
        speed = 50.0 * math.sin(2 * math.pi * k / 200.0 + 0.3) + rng.gauss(0.0, 0.2)
        if k in (37, 38, 151, 290):
            speed = -62.0
        raw = max(-2048, min(2047, round(speed / 0.03125)))
        distance = max(0, min(4095, round((120.0 + 40.0 * math.cos(2 * math.pi * k / 200.0)) / 0.0625)))
        data = bytearray(8)
        put_motorola(data, 7, 12, distance)
        put_motorola(data, 23, 12, raw & 0xFFF)
        put_motorola(data, 59, 4, k % 16)
        lines.append(f"({t // 1000000}.{t % 1000000:06d}) can0 655#{data.hex().upper()}")
        if k % 10 == 9:
            t += 5000
            lines.append(f"({t // 1000000}.{t % 1000000:06d}) can0 656#0103")
    with open(os.path.join(out_dir, "radar.log"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
