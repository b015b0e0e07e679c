#!/usr/bin/python3
"""Per-frame cost of qsmf::hal::Channel::on_frame (decode + codec + filter + encode), in host
x86-64 instructions counted by callgrind (deterministic), for each codec and sample policy.
Counts only qsmf_run_frames() (--toggle-collect), over N frames; prints instructions per frame.
Usage: measure_channel_cost.py path/to/qsmf_channel_cost [N] [--max-per-frame M]
Exit 1 if any kind exceeds M instructions per frame (a generous regression bound, default 2000).
"""
import os
import re
import subprocess
import sys
import tempfile

KINDS = ["enc-angle-float", "enc-vel-float", "enc-vel-double", "enc-vel-q16",
         "us-float", "us-double", "us-q16"]


def count(binary, kind, n):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "cg.out")
        r = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                            "--toggle-collect=qsmf_run_frames", binary, kind, str(n)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(f"{kind}: {r.stderr[-500:]}")
        m = re.search(r"Collected\s*:\s*(\d+)", r.stderr)
        return int(m.group(1))


def main():
    args = sys.argv[1:]
    limit = 2000
    if "--max-per-frame" in args:
        i = args.index("--max-per-frame")
        limit = int(args[i + 1])
        del args[i:i + 2]
    binary = args[0]
    n = int(args[1]) if len(args) > 1 else 20000
    worst = 0
    print(f"{'channel':<18}{'instr/frame':>12}   (callgrind, {n} frames, x86-64)")
    for kind in KINDS:
        # Two runs, n and 2n frames: the difference removes the fixed cost of the call.
        a, b = count(binary, kind, n), count(binary, kind, 2 * n)
        per = (b - a) / n
        worst = max(worst, per)
        print(f"{kind:<18}{per:>12.1f}")
    if worst > limit:
        print(f"FAIL: {worst:.0f} instructions per frame > {limit}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
