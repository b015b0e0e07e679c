#!/usr/bin/env python3
"""Writes can_frames.hpp: the raw CAN traffic the CAN-node firmware "receives", as const arrays,
and what the decoder must make of it, counted per reason from what was planted.

The frames are built here from hal/PROTOCOL.md alone (CRC-8/AUTOSAR with the data ID, alive
counters, little-endian fields), not with the HAL's encoders, so a HAL that drifted from the
documented protocol would reject good frames and the counter checks would fail.

Traffic (interleaved as on one bus: ten encoder frames, then one ultrasonic frame):
  0x100 EncoderRaw     1 kHz, 4096 counts/rev: a smooth velocity (12 +- 9 counts per frame) with
                       one-frame count glitches (impulsive outliers of the numerical velocity);
                       the count starts 3000 below 0xFFFFFFFF and wraps to 0 early on.
  0x110 UltrasonicRaw  100 Hz: a target moving 33..57 cm, with no-echo markers (0xFFFF) and
                       echo times beyond max_echo_us (out_of_range).
  0x300 other traffic  frames on an identifier neither channel consumes (unrouted).
Planted faults: a corrupted copy (bad CRC) or a truncated/padded copy (wrong length) of a frame
sent just before the good frame (as a retransmission would be), an exact repeat of the previous
frame (repeated alive counter), and frames the sensor sent that never reach the node (alive-counter
gaps: lost). Faults that fail before the alive check leave the counter alone, so they lose nothing.

usage: gen_can_frames.py OUT.hpp
"""
import math
import sys

# ---- protocol (hal/PROTOCOL.md) -------------------------------------------------------------


def crc8_autosar(data):
    """CRC-8/AUTOSAR (CRC8H2F): poly 0x2F, init 0xFF, xorout 0xFF, not reflected."""
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x2F) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


assert crc8_autosar(b"123456789") == 0xDF, "CRC-8/AUTOSAR check value"


def le(value, n):
    return [(value >> (8 * i)) & 0xFF for i in range(n)]


def seal(can_id, payload):
    """payload without its CRC -> payload + CRC over data ID (4 bytes LE, 11-bit id) || payload."""
    return payload + [crc8_autosar(bytes(le(can_id, 4) + payload))]


ENCODER_ID, ULTRASONIC_ID, OTHER_ID = 0x100, 0x110, 0x300
NO_ECHO = 0xFFFF
REASONS = ["none", "wrong_id", "wrong_format", "wrong_length", "bad_crc", "repeated",
           "out_of_range"]  # qsmf::hal::Reject, in its order

# ---- channel configuration (the firmware and the host test build their Channels from it) ------
CONFIG = {
    "encoder_cpr": 4096, "encoder_T": 0.001, "encoder_F": 200000.0, "encoder_alpha": 4.0,
    "ultrasonic_T": 0.01, "ultrasonic_F": 1000.0, "ultrasonic_alpha": 2.0,
    "ultrasonic_temperature_c": 20.0, "ultrasonic_max_range_cm": 80.0,
    "ultrasonic_max_echo_us": 60000,
}


class Stream:
    """One sensor's frames with its planted faults and the decoder outcome each one must get."""

    def __init__(self, can_id):
        self.can_id = can_id
        self.frames = []  # (id, payload bytes)
        self.expected = {r: 0 for r in REASONS}
        self.lost = 0

    def good(self, payload):
        self.frames.append((self.can_id, seal(self.can_id, payload)))

    def bad_crc(self, payload):
        f = seal(self.can_id, payload)
        f[1] ^= 0x10  # one flipped bit: CRC-8/AUTOSAR catches every 1..3-bit error
        self.frames.append((self.can_id, f))
        self.expected["bad_crc"] += 1

    def wrong_length(self, payload, n):
        f = seal(self.can_id, payload)
        f = f[:n] if n < len(f) else f + [0] * (n - len(f))
        self.frames.append((self.can_id, f))
        self.expected["wrong_length"] += 1

    def repeat_last(self):
        self.frames.append(self.frames[-1])
        self.expected["repeated"] += 1

    def sample(self, k, payload, faults, outcome="none"):
        """Frame k of the stream with the faults planted on it (dropped: never sent, counted lost;
        bad_crc / wrong_len: a corrupted copy first; repeat_after: the frame sent twice); the
        good frame itself must decode to outcome."""
        if k in faults["dropped"]:
            self.lost += 1
            return
        if k in faults["bad_crc"]:
            self.bad_crc(payload)
        if k in faults["wrong_len"]:
            self.wrong_length(payload, faults["wrong_len"][k])
        self.good(payload)
        self.expected[outcome] += 1
        if k in faults["repeat_after"]:
            self.repeat_last()


def encoder_stream(n=2000):
    s = Stream(ENCODER_ID)
    glitch = {150: 40, 480: -40, 990: 40, 1520: -35, 1900: 30}  # counts, this frame only
    faults = {"dropped": {400} | {700, 701, 702} | set(range(1300, 1305)),  # gaps of 1, 3, 5
              "bad_crc": {101, 555, 1207, 1800}, "wrong_len": {333: 7, 1444: 6},
              "repeat_after": {250, 900, 1650}}
    start = 0xFFFFFFFF - 3000  # wraps to 0 after about 250 frames
    pos = 0.0
    for k in range(n):
        pos += 12.0 + 9.0 * math.sin(2.0 * math.pi * k / 700.0)
        count = (start + int(round(pos)) + glitch.get(k, 0)) & 0xFFFFFFFF
        s.sample(k, le(count, 4) + le((k * 1000) & 0xFFFF, 2) + [k & 0xFF], faults)
    counts = [int.from_bytes(bytes(f[1][:4]), "little") for f in s.frames]
    assert any(a > 0xF0000000 and b < 0x10000000 for a, b in zip(counts, counts[1:])), \
        "the encoder count must wrap across 0xFFFFFFFF"
    # Velocity mode: the first accepted frame only primes the difference, every later one publishes.
    s.frames_out = s.expected["none"] - 1
    return s


def ultrasonic_stream(n=220):
    s = Stream(ULTRASONIC_ID)
    c = 331.3 + 0.606 * CONFIG["ultrasonic_temperature_c"]  # m/s
    us_per_cm = 1.0 / (c * 5e-5)  # round trip: d[cm] = c * t[us] * 5e-5
    no_echo = {30, 77, 78, 150, 199}
    too_far = {90: 60001, 170: 65000}  # authentic frames (good CRC) with an implausible echo
    faults = {"dropped": {60} | {140, 141}, "bad_crc": {45, 180}, "wrong_len": {110: 8, 205: 5},
              "repeat_after": {20, 125}}
    for k in range(n):
        d_cm = 45.0 + 12.0 * math.sin(2.0 * math.pi * k / 150.0)
        echo = NO_ECHO if k in no_echo else too_far.get(k, int(round(d_cm * us_per_cm)))
        s.sample(k, le(echo, 2) + le((k * 10000) & 0xFFFF, 2) + [k & 0xFF], faults,
                 "out_of_range" if k in too_far else "none")
    # Every accepted frame gives a sample (no echo records the maximum range): one output each.
    s.frames_out = s.expected["none"]
    return s


def interleave(enc, us, other_every=397):
    out, e, u, k = [], 0, 0, 0
    while e < len(enc.frames) or u < len(us.frames):
        for _ in range(10):
            if e < len(enc.frames):
                out.append(enc.frames[e])
                e += 1
        if u < len(us.frames):
            out.append(us.frames[u])
            u += 1
        k += 1
        if k % (other_every // 10) == 0:  # foreign traffic: a well-formed frame of another node
            out.append((OTHER_ID, seal(OTHER_ID, le(k, 4) + [0, 0, 0])))
    return out


def cpp_expected(name, s):
    rej = ", ".join(str(s.expected[r]) if r != "none" else "0" for r in REASONS)
    return (f"inline constexpr Expected {name}{{{len(s.frames)}u, {s.expected['none']}u, "
            f"{{{rej}}}, {s.lost}u, {s.frames_out}u}};\n")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: gen_can_frames.py OUT.hpp")
    enc, us = encoder_stream(), ultrasonic_stream()
    frames = interleave(enc, us)
    unrouted = sum(1 for f in frames if f[0] == OTHER_ID)
    lines = [
        "// Generated by boards/common/gen_can_frames.py: do not edit.\n",
        "#pragma once\n#include <stdint.h>\n\nnamespace qsmf::board::can_frames {\n\n",
        "// A received classical CAN frame as a mailbox holds it (11-bit identifier).\n",
        "struct RawFrame {\n  uint16_t id;\n  uint8_t dlc;\n  uint8_t data[8];\n};\n\n",
        "// What the decoder must count for one stream (reasons indexed as qsmf::hal::Reject).\n",
        "struct Expected {\n  uint32_t frames_in, accepted, rejected[7], lost, frames_out;\n};\n\n",
    ]
    for k, v in CONFIG.items():
        t = "uint32_t" if isinstance(v, int) else "double"
        lines.append(f"inline constexpr {t} {k} = {v!r}{'u' if t == 'uint32_t' else ''};\n")
    lines.append(f"inline constexpr uint16_t encoder_id = 0x{ENCODER_ID:x};\n")
    lines.append(f"inline constexpr uint16_t ultrasonic_id = 0x{ULTRASONIC_ID:x};\n\n")
    lines.append(cpp_expected("expected_encoder", enc))
    lines.append(cpp_expected("expected_ultrasonic", us))
    lines.append(f"inline constexpr uint32_t expected_unrouted = {unrouted}u;\n\n")
    lines.append(f"inline constexpr uint32_t n_frames = {len(frames)}u;\n")
    lines.append("inline constexpr RawFrame frames[n_frames] = {\n")
    for can_id, data in frames:
        body = ", ".join(f"0x{b:02x}" for b in data + [0] * (8 - len(data)))
        lines.append(f"    {{0x{can_id:03x}, {len(data)}, {{{body}}}}},\n")
    lines.append("};\n\n}  // namespace qsmf::board::can_frames\n")
    with open(sys.argv[1], "w") as f:
        f.write("".join(lines))


if __name__ == "__main__":
    main()
