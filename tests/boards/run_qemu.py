#!/usr/bin/env python3
"""Runs one firmware image under qemu-system-arm and turns every way it can go wrong into a
failure with a message that says which: qemu missing, a hang (timeout), a HardFault (the
firmware's fault handler prints QSMF-FW-FAULT and exits 3), a non-zero exit, no output, or an
output without the expected end marker.

usage: run_qemu.py --qemu PATH --machine M --elf FW.elf --workdir DIR --expect MARKER
                   [--timeout S] [--expect-failure hang|fault|silent]
The firmware runs with DIR as qemu's working directory (its semihosting files land there) and
its output is kept in DIR/report.txt. --expect-failure inverts the verdict for the runner's own
tests: it passes only if the run fails in exactly that way.
"""
import argparse
import os
import shutil
import subprocess
import sys


def run(a):
    """Returns (kind, message); kind is None for a good run."""
    if not a.qemu or not os.path.exists(a.qemu):
        return "setup", f"qemu-system-arm not found ({a.qemu!r}): run tools/setup.sh"
    if not os.path.exists(a.elf):
        return "setup", f"firmware image {a.elf} does not exist: did the firmware build run?"
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    cmd = [a.qemu, "-M", a.machine, "-nographic", "-monitor", "none", "-serial", "none",
           "-semihosting-config", "enable=on,target=native", "-icount", "shift=0",
           "-kernel", a.elf]
    try:
        p = subprocess.run(cmd, cwd=a.workdir, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=a.timeout, text=True,
                           errors="replace")
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        tail = out.strip().splitlines()[-3:]
        return "hang", (f"qemu did not finish within {a.timeout} s: the firmware hangs "
                        f"(last output: {tail if tail else 'none'})")
    out = p.stdout
    with open(os.path.join(a.workdir, "report.txt"), "w") as f:
        f.write(out)
    sys.stdout.write(out)  # qemu prints the semihosting console on stderr: merged here
    faults = [l for l in out.splitlines() if l.startswith("QSMF-FW-FAULT")]
    if faults:
        return "fault", f"the firmware faulted: {faults[0]} (qemu exit code {p.returncode})"
    fails = [l for l in out.splitlines() if l.startswith("QSMF-FW-FAIL")]
    if fails:
        return "exit", f"the firmware reported a failure: {fails[0]}"
    if not out.strip():
        return "silent", f"the firmware printed nothing (qemu exit code {p.returncode})"
    if p.returncode != 0:
        return "exit", f"qemu exited with code {p.returncode} (the firmware's exit code)"
    if not any(l.startswith(a.expect) for l in out.splitlines()):
        return "silent", f"the firmware's output has no {a.expect} line: it stopped early"
    return None, "ok"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qemu", required=True)
    ap.add_argument("--machine", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--expect", required=True)
    ap.add_argument("--timeout", type=float, default=120.0)
    ap.add_argument("--expect-failure", choices=["hang", "fault", "silent"])
    a = ap.parse_args()
    kind, msg = run(a)
    if a.expect_failure:
        if kind == a.expect_failure:
            print(f"PASS: the runner reported the {kind} as a failure: {msg}")
            return 0
        print(f"FAIL: expected the runner to report a {a.expect_failure}, got {kind}: {msg}")
        return 1
    if kind is None:
        print(f"PASS: {os.path.basename(a.elf)} on {a.machine}")
        return 0
    print(f"FAIL: {os.path.basename(a.elf)} on {a.machine}: {msg}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
