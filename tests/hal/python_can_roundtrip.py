#!/usr/bin/python3
"""Round trip of qsmf's candump log reader/writer against python-can's (Debian python3-can).

1. python-can's CanutilsLogWriter writes random frames (11/29-bit, data, RTR, CAN FD with
   BRS/ESI, error frames) to a log;
2. qsmf's reader reads it and qsmf's writer writes it again (tests/hal/candump_rewrite);
3. python-can's CanutilsLogReader reads qsmf's log: every frame must come back equal;
4. can-utils' log2long must accept qsmf's log line by line;
5. a corrupted line is refused with its line number.
Usage: python_can_roundtrip.py path/to/candump_rewrite [log2long]
"""
import os
import random
import subprocess
import sys
import tempfile

import can

FD_LENS = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64]


def random_messages(rng, n):
    t = 1436509053.0
    msgs = []
    for i in range(n):
        t += rng.randint(0, 2_000_000) / 1e6
        kind = rng.random()
        ext = rng.random() < 0.4
        arb = rng.randint(0, 0x1FFFFFFF if ext else 0x7FF)
        if kind < 0.05:
            msgs.append(can.Message(timestamp=t, is_error_frame=True, channel="vcan0"))
        elif kind < 0.15:
            msgs.append(can.Message(timestamp=t, arbitration_id=arb, is_extended_id=ext,
                                    is_remote_frame=True, dlc=0, channel="vcan0"))
        elif kind < 0.45:
            n_bytes = rng.choice(FD_LENS)
            msgs.append(can.Message(timestamp=t, arbitration_id=arb, is_extended_id=ext, is_fd=True,
                                    bitrate_switch=rng.random() < 0.5,
                                    error_state_indicator=rng.random() < 0.5,
                                    data=bytes(rng.randrange(256) for _ in range(n_bytes)),
                                    channel="vcan0"))
        else:
            n_bytes = rng.randint(0, 8)
            msgs.append(can.Message(timestamp=t, arbitration_id=arb, is_extended_id=ext,
                                    data=bytes(rng.randrange(256) for _ in range(n_bytes)),
                                    channel="vcan0"))
    return msgs


def same(a, b):
    if a.is_error_frame or b.is_error_frame:
        return a.is_error_frame == b.is_error_frame and round(a.timestamp, 6) == round(b.timestamp, 6)
    return (round(a.timestamp, 6) == round(b.timestamp, 6) and a.arbitration_id == b.arbitration_id
            and a.is_extended_id == b.is_extended_id and a.is_remote_frame == b.is_remote_frame
            and a.is_fd == b.is_fd and a.bitrate_switch == b.bitrate_switch
            and a.error_state_indicator == b.error_state_indicator
            and (a.is_remote_frame or bytes(a.data) == bytes(b.data)) and a.channel == b.channel)


def main():
    rewrite = sys.argv[1]
    log2long = sys.argv[2] if len(sys.argv) > 2 else "/usr/bin/log2long"
    rng = random.Random(20240613)
    msgs = random_messages(rng, 2000)
    failures = 0
    with tempfile.TemporaryDirectory() as d:
        a, b = os.path.join(d, "python.log"), os.path.join(d, "qsmf.log")
        with can.CanutilsLogWriter(a) as w:
            for m in msgs:
                w.on_message_received(m)
        r = subprocess.run([rewrite, a, b], capture_output=True, text=True)
        if r.returncode != 0:
            print("candump_rewrite failed on python-can's log:", r.stderr)
            return 1
        back = list(can.CanutilsLogReader(b))
        if len(back) != len(msgs):
            print(f"frame count {len(back)} != {len(msgs)}")
            return 1
        for i, (m, k) in enumerate(zip(msgs, back)):
            if not same(m, k):
                failures += 1
                if failures < 10:
                    print(f"frame {i}: wrote {m}\n          read  {k}")
        # Our own output is plain candump -l: 10-digit seconds, 6-digit fraction, no direction.
        with open(b) as f:
            lines = f.read().splitlines()
        for line in lines:
            ts = line[1:line.index(")")]
            if len(ts.split(".")[0]) < 10 or len(ts.split(".")[1]) != 6:
                failures += 1
                print("timestamp not in candump form:", line)
                break
        r = subprocess.run([log2long], input="\n".join(lines) + "\n", capture_output=True, text=True)
        if r.returncode != 0 or len(r.stdout.splitlines()) != len(lines):
            failures += 1
            print("log2long refused qsmf's log:", r.stderr[:200])
        # A corrupted line: refused with its line number.
        with open(a) as f:
            text = f.read().splitlines()
        text.insert(7, "(1436509053.650713) vcan0 123#ABC")
        with open(a, "w") as f:
            f.write("\n".join(text) + "\n")
        r = subprocess.run([rewrite, a, b], capture_output=True, text=True)
        if r.returncode != 2 or "line 8" not in r.stderr or "odd number" not in r.stderr:
            failures += 1
            print("corrupted line not reported:", r.returncode, r.stderr)
    print(f"{len(msgs)} frames round-tripped, {failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
