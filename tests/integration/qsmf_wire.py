#!/usr/bin/python3
"""An independent Python model of what qsmf-node does, for the vcan integration tests.

Written from hal/PROTOCOL.md and the paper, sharing no code with the C++ (hal/, boards/linux):
  - CRC-8/AUTOSAR (CRC8H2F: poly 0x2F, init 0xFF, xorout 0xFF) over the 4-byte little-endian
    data ID (the identifier, bit 31 set for 29-bit) and the payload before the CRC byte;
  - EncoderRaw (0x100) and UltrasonicRaw (0x110) sensor frames, as a sensor would send them;
  - the node's encoder velocity channel: delta = int32(count - last) per nominal period T, and
    the ultrasonic channel: distance = (331.3 + 0.606 theta) * t / 2;
  - the filter: algorithm (21) exactly as the paper writes it, in float64, started at the first
    sample (x1 = u0, x2 = 0), with a gap of k lost frames stepped as one step of (k+1) T;
  - candump -l log lines.
"""
import math


def crc8h2f(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x2F) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


assert crc8h2f(b"123456789") == 0xDF  # the catalogue check value of CRC-8/AUTOSAR


def data_id(can_id, extended=False):
    v = can_id | (0x80000000 if extended else 0)
    return bytes([v & 0xFF, (v >> 8) & 0xFF, (v >> 16) & 0xFF, (v >> 24) & 0xFF])


def seal(can_id, payload, extended=False):
    """payload without the CRC byte -> full frame data with the CRC appended."""
    return bytes(payload) + bytes([crc8h2f(data_id(can_id, extended) + bytes(payload))])


def encoder_frame(count, ts_us, alive, can_id=0x100):
    p = (count & 0xFFFFFFFF).to_bytes(4, "little") + (ts_us & 0xFFFF).to_bytes(2, "little") + bytes([alive & 0xFF])
    return seal(can_id, p)


def ultrasonic_frame(echo_us, ts_us, alive, can_id=0x110):
    p = (echo_us & 0xFFFF).to_bytes(2, "little") + (ts_us & 0xFFFF).to_bytes(2, "little") + bytes([alive & 0xFF])
    return seal(can_id, p)


def log_line(t, can_id, data, iface="vcan0", extended=False):
    sec = int(t)
    us = int(round((t - sec) * 1e6))
    if us >= 1000000:
        sec, us = sec + 1, us - 1000000
    ident = "%08X" % can_id if extended else "%03X" % can_id
    return "(%010d.%06d) %s %s#%s" % (sec, us, iface, ident, data.hex().upper())


def parse_log_line(line):
    """'(t) iface ID#DATA' -> (t, iface, can_id, data); data is None for a remote frame (ID#R)."""
    ts, iface, frame = line.split()[:3]
    t = float(ts.strip("()"))
    ident, data = frame.split("#", 1)
    return t, iface, int(ident, 16), None if data.startswith("R") else bytes.fromhex(data)


def sgn(z):
    return 1.0 if z > 0.0 else (-1.0 if z < 0.0 else 0.0)


def gsat(a, z, b):
    return b if z > b else (a if z < a else z)


class Filter21:
    """Algorithm (21) as written in the paper (x2 in units per second)."""

    def __init__(self, F, alpha, T):
        self.F, self.alpha, self.T = F, alpha, T
        self.x1 = 0.0
        self.x2 = 0.0
        self.started = False

    def step(self, u, T=None):
        T = self.T if T is None else T
        if not self.started:  # the node's start_at_first_sample = yes
            self.x1, self.x2, self.started = u, 0.0, True
            return
        F, a = self.F, self.alpha
        d = self.x1 - u
        FT = F * T
        x2s = sgn(d) * (FT - math.sqrt(FT * FT + 2.0 * F * abs(d)))
        x2n = self.x2 - gsat(gsat(-a * T * F, self.x2, -T * F), self.x2 - x2s, gsat(T * F, self.x2, a * T * F))
        self.x1 = T * x2n + self.x1
        self.x2 = x2n


def int24(v):
    r = int(math.floor(abs(v) + 0.5)) * (1 if v >= 0 else -1)
    return max(-0x800000, min(0x7FFFFF, r))


class EncoderVelocityChannel:
    """EncoderRaw -> velocity in deg/s -> (21) -> EncoderVelocityOut raw (0.01 deg/s, 0.1 deg/s^2)."""

    def __init__(self, F, alpha, T, counts_per_rev=4096):
        self.f = Filter21(F, alpha, T)
        self.T = T
        self.deg_per_count = 360.0 / counts_per_rev
        self.last = None
        self.alive = None

    def on_frame(self, count, alive):
        """Returns (value_deg_s, accel_deg_s2) or None when the frame only primes."""
        lost = 0
        if self.alive is not None:
            lost = ((alive - self.alive) % 256) - 1
        self.alive = alive
        if self.last is None:
            self.last = count
            return None
        d = (count - self.last) & 0xFFFFFFFF
        delta = d - (1 << 32) if d & 0x80000000 else d
        self.last = count
        periods = lost + 1
        u = delta * self.deg_per_count / (self.T * periods)
        self.u = u  # the sample the filter took (the gated stage's Kalman filter's input)
        self.f.step(u, self.T * periods)
        return self.f.x1, self.f.x2


class UltrasonicChannel:
    """UltrasonicRaw -> distance in cm -> (21) -> UltrasonicOut raw (0.001 cm, 0.001 cm/s)."""

    def __init__(self, F, alpha, T, temperature=20.0, max_range_cm=80.0, no_echo="max-range"):
        self.f = Filter21(F, alpha, T)
        self.T = T
        self.cm_per_us = (331.3 + 0.606 * temperature) * 5e-5
        self.max_range = max_range_cm
        self.no_echo = no_echo
        self.alive = None

    def on_frame(self, echo_us, alive):
        lost = 0
        if self.alive is not None:
            lost = ((alive - self.alive) % 256) - 1
        self.alive = alive
        if echo_us == 0xFFFF:
            if self.no_echo == "no-sample":
                return self.f.x1, self.f.x2
            u = 0.0 if self.no_echo == "zero" else self.max_range
        else:
            u = echo_us * self.cm_per_us
        self.f.step(u, self.T * (lost + 1))
        return self.f.x1, self.f.x2
