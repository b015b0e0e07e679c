#!/usr/bin/python3
"""A recorded-looking candump -l log of the diff-drive robot's bus (docs/dbc.md, worked example).

Reads the wheel speeds qsmf-sim wrote for wheel-left.ini and wheel-right.ini (the column u of
DIR/wheel-left.trace.csv and DIR/wheel-right.trace.csv: the truth plus the sensor noise the
scenarios describe) and writes to standard output the bus as `candump -l can0` would have logged
it: WheelSpeeds (0x120) every 10 ms, both speeds big-endian (Motorola) as diffdrive.dbc says,
with the motor currents and a 4-bit rolling counter; MotorTemps, BatteryStatus and Heartbeat at
their own rates; time stamps with a little scheduling jitter; and a few WheelSpeeds frames lost
on the way (their counter values are skipped), as a real recording has them.

The frames are packed here from the DBC's layout (start bit, length, byte order, factor), not
with qsmf's encoder: the node decoding them is then a check of its decoder.
Usage: make_log.py DIR > recorded.log
"""
import csv
import os
import random
import sys

T0 = 1718000000  # a recording's epoch seconds (2024-06-10)


def motorola(data, start, length, raw):
    """Store raw (two's complement, length bits) at a DBC Motorola start bit (its MSB)."""
    raw &= (1 << length) - 1
    m = 8 * (start // 8) + 7 - start % 8  # MSB0 index of the most significant bit
    for i in range(length):  # bit i of the big-endian bit string, most significant first
        bit = (raw >> (length - 1 - i)) & 1
        pos = m + i
        byte, off = pos // 8, 7 - pos % 8
        data[byte] = (data[byte] & ~(1 << off)) | (bit << off)


def intel(data, start, length, raw):
    raw &= (1 << length) - 1
    for i in range(length):
        pos = start + i
        data[pos // 8] = (data[pos // 8] & ~(1 << (pos % 8))) | (((raw >> i) & 1) << (pos % 8))


def scaled(value, factor, length, signed=True):
    raw = round(value / factor)
    lo, hi = (-(1 << (length - 1)), (1 << (length - 1)) - 1) if signed else (0, (1 << length) - 1)
    return max(lo, min(hi, raw))


def column(path, name):
    with open(path) as f:
        return [float(r[name]) for r in csv.DictReader(f)]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    left = column(os.path.join(d, "wheel-left.trace.csv"), "u")
    right = column(os.path.join(d, "wheel-right.trace.csv"), "u")
    rng = random.Random(7)
    lines = []  # (microseconds since T0, frame text)
    prev_l = prev_r = 0.0
    for k, (ul, ur) in enumerate(zip(left, right)):
        t_us = k * 10000 + 400 + rng.randint(-150, 150)
        if rng.random() < 0.005:  # lost on the way: never logged, its counter value skipped
            continue
        data = bytearray(8)
        motorola(data, 7, 16, scaled(ul, 0.001, 16))
        motorola(data, 23, 16, scaled(ur, 0.001, 16))
        # currents follow the acceleration (differences of the reported speeds) plus friction
        motorola(data, 39, 12, scaled(0.8 + 0.05 * (ul - prev_l) / 0.01 + rng.gauss(0, 0.05), 0.01, 12))
        motorola(data, 43, 12, scaled(0.8 + 0.05 * (ur - prev_r) / 0.01 + rng.gauss(0, 0.05), 0.01, 12))
        motorola(data, 59, 4, k % 16)
        prev_l, prev_r = ul, ur
        lines.append((t_us, "120#" + data.hex().upper()))
    n = len(left)
    for k in range(0, n * 10000, 100000):  # BatteryStatus every 100 ms
        data = bytearray(8)
        intel(data, 0, 16, scaled(25.2 - 0.00002 * k / 1000, 0.01, 16, False))
        intel(data, 16, 16, scaled(-6.0 + rng.gauss(0, 0.3), 0.01, 16))
        intel(data, 32, 8, scaled(87.0 - 0.000001 * k, 0.5, 8, False))
        lines.append((k + 2300 + rng.randint(0, 200), "510#" + data.hex().upper()))
    for k in range(0, n * 10000, 1000000):  # MotorTemps and Heartbeat every second
        lines.append((k + 5100, "121#%02X%02X%02X00" % (40 + 31, 40 + 33, 40 + 38)))
        lines.append((k + 7700 + rng.randint(0, 300), "700#01"))
    lines.sort()
    out = sys.stdout
    for t_us, frame in lines:
        s, us = divmod(t_us, 1000000)
        out.write(f"({T0 + s:010d}.{us:06d}) can0 {frame}\n")


if __name__ == "__main__":
    main()
