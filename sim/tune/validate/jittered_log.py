#!/usr/bin/env python3
"""A small robot's wheel encoder as a serial logger writes it ("ms, counts" every 5 +- 1.5 ms,
1440 counts per revolution, a trapezoidal move: 1 s accelerating to 2 rev/s, 2 s cruising, 1 s
braking, at rest 0.5 s either side), tuned by qsmf-tune --objective derivative from its time
stamps and filtered by the qsmf-filter command it prints; x2 against the true velocity, beside
the best of a grid of (F, alpha) that sees the truth and the unfiltered difference (docs/tuning.md,
"Time stamps").
    sim/tune/validate/jittered_log.py [BUILD_DIR]      (default build/default)
"""
import json
import math
import os
import random
import subprocess
import sys

build = sys.argv[1] if len(sys.argv) > 1 else "build/default"
TUNE, FILTER = os.path.join(build, "bin", "qsmf-tune"), os.path.join(build, "bin", "qsmf-filter")
CPR = 1440


def pos(t):  # revolutions
    if t < 0.5:
        return 0.0
    t -= 0.5
    if t < 1:
        return t * t
    if t < 3:
        return 1.0 + 2.0 * (t - 1)
    if t < 4:
        return 5.0 + 2.0 * (t - 3) - (t - 3) ** 2
    return 6.0


def vel(t):  # revolutions per second
    t -= 0.5
    return 0.0 if t < 0 or t >= 4 else 2 * t if t < 1 else 2.0 if t < 3 else 2.0 - 2 * (t - 3)


rng = random.Random(1)
t, lines, truth = 24.364, [], []
while t < 24.364 + 5.0:
    lines.append("%d, %d\n" % (round(1000 * t), math.floor(pos(t - 24.364) * CPR + 3628)))
    truth.append(vel(t - 24.364) * CPR)
    t += 0.005 + rng.uniform(-0.0015, 0.0015)
log = "".join(lines)
args = ["--csv", "--column", "2", "--time-column", "1", "--time-unit", "ms"]
j = json.loads(subprocess.run([TUNE, *args, "--objective", "derivative", "--format", "json"], input=log,
                              capture_output=True, text=True, check=True).stdout)


def rmse(F, alpha):
    out = subprocess.run([FILTER, *args, "--F", repr(F), "--alpha", repr(alpha), "--T", repr(j["T"])],
                         input=log, capture_output=True, text=True, check=True).stdout
    x2 = [float(line.split(",")[1]) for line in out.splitlines()]
    k0 = len(x2) // 10
    return math.sqrt(sum((a - b) ** 2 for a, b in zip(x2[k0:], truth[k0:])) / (len(x2) - k0))


tuned = rmse(j["F"], j["alpha"])
best = min((rmse(j["F"] * 10 ** (i / 8), a), j["F"] * 10 ** (i / 8), a) for i in range(-16, 17)
           for a in (1, 1.5, 2, 3, 4))
print("%d samples, T = %g s (median), jitter +-%.0f %%" % (len(lines), j["T"], 100 * j["timestamps"]["jitter"]))
print("tuned F = %g, alpha = %g: x2 rmse %.1f counts/s" % (j["F"], j["alpha"], tuned))
print("best of the grid F = %.4g, alpha = %g: %.1f (tuned / best %.3f)" % (best[1], best[2], best[0], tuned / best[0]))
print("unfiltered difference (F = 1e12, alpha = 1): %.1f" % rmse(1e12, 1))
