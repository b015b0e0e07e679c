#!/usr/bin/python3
"""DBC check: Debian's python3-canmatrix loads hal/qsmf.dbc and decodes frames made by qsmf's
encoders and channels (printed by tests/hal/dbc_frames) to the physical values the C++ side
computed. Also checks each frame's CRC-8 with an implementation written here from the AUTOSAR
CRC8H2F definition, independent of the C++ one.
Usage: dbc_check.py path/to/dbc_frames path/to/qsmf.dbc
"""
import logging
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
from qsmf_wire import crc8h2f  # noqa: E402  the tests' one CRC-8/AUTOSAR, independent of the C++

logging.disable(logging.WARNING)  # canmatrix warns about formats it cannot import (ldf, ...)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402


def main():
    frames_tool, dbc_path = sys.argv[1], sys.argv[2]
    assert crc8h2f(b"123456789") == 0xDF, "reference CRC broken"
    db = canmatrix.formats.loadp_flat(dbc_path)
    out = subprocess.run([frames_tool], capture_output=True, text=True, check=True).stdout
    failures = checked = 0
    seen = set()
    for line in out.splitlines():
        frame_text, name, sigs = line.split("\t")
        id_text, data_text = frame_text.split("#")
        can_id = int(id_text, 16)
        extended = len(id_text) == 8
        data = bytes.fromhex(data_text)
        frame = db.frame_by_id(canmatrix.ArbitrationId(can_id, extended=extended))
        if frame is None or frame.name != name:
            print(f"{frame_text}: DBC has {frame and frame.name}, expected {name}")
            failures += 1
            continue
        seen.add(name)
        if frame.size != len(data):
            print(f"{frame_text}: DBC size {frame.size} != frame length {len(data)}")
            failures += 1
        data_id = (can_id | (0x80000000 if extended else 0)).to_bytes(4, "little")
        if crc8h2f(data_id + data[:-1]) != data[-1]:
            print(f"{frame_text}: CRC mismatch")
            failures += 1
        decoded = frame.decode(bytearray(data))
        if int(decoded["Crc"].raw_value) != data[-1]:
            print(f"{frame_text}: DBC Crc signal {decoded['Crc'].raw_value} != last byte")
            failures += 1
        for item in filter(None, sigs.split(",")):
            sig, value = item.split("=")
            expect = float(value)
            if sig not in decoded:
                print(f"{frame_text}: {name} has no decoded signal {sig} (got {sorted(decoded)})")
                failures += 1
                continue
            got = float(decoded[sig].phys_value)
            factor = float(frame.signal_by_name(sig).factor)
            # A value the node rounded to the wire's LSB is within half an LSB of what it computed,
            # plus the rounding of value * (1 / LSB) itself, which float channels do in float
            # (2^-24 relative: 562.92499f * 100 rounds to 56292.5 and then up to 56293).
            tol = factor / 2 * (1 + 1e-6) + 2.0**-23 * abs(expect)
            checked += 1
            if abs(got - expect) > tol:
                failures += 1
                if failures < 20:
                    print(f"{frame_text}: {name}.{sig} = {got}, expected {expect} (tol {tol})")
    want = {"EncoderRaw", "UltrasonicRaw", "EncoderAngleOut", "EncoderVelocityOut", "UltrasonicOut",
            "NodeStatus"}
    if seen != want:
        print("messages not exercised:", want - seen)
        failures += 1
    # No-echo has its value description in the DBC.
    echo = db.frame_by_name("UltrasonicRaw").signal_by_name("EchoTime")
    if echo.values.get(65535) != "NoEcho":
        print("EchoTime 65535 is not described as NoEcho:", echo.values)
        failures += 1
    print(f"{checked} signals checked, {failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
