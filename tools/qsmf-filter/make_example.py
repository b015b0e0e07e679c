#!/usr/bin/env python3
"""Writes example.txt: the README's first demo input for qsmf-filter.

A position sensor sampled at 1 kHz (T = 1 ms) for 1.2 s: at rest at 0, a step to 1 at t = 0.1 s,
Gaussian noise (sigma 0.01) on every sample and impulsive outliers, as an ultrasonic or optical
sensor produces them: about 2 % of the samples are replaced by a wild reading (+-0.5 to +-2 off
the truth), plus one burst of 3 consecutive outliers at t = 0.7 s. With F = 200 the continuous
filter needs 2*sqrt(1/200) = 0.14 s to settle on the step, so the output shows the step, the
settling and the impulses being ignored.

Deterministic (fixed seed, Python's own Mersenne Twister), so the committed file can be
regenerated bit for bit:  python3 tools/qsmf-filter/make_example.py > tools/qsmf-filter/example.txt
"""
import random

T = 0.001
N = 1200
STEP_AT = 100        # sample index of the step (t = 0.1 s)
BURST_AT = 700       # 3 outliers in a row (t = 0.7 s)
OUTLIER_RATE = 0.02


def main() -> None:
    rng = random.Random(20190601)
    for k in range(N):
        truth = 0.0 if k < STEP_AT else 1.0
        u = truth + rng.gauss(0.0, 0.01)
        if rng.random() < OUTLIER_RATE or BURST_AT <= k < BURST_AT + 3:
            u = truth + rng.choice((-1.0, 1.0)) * rng.uniform(0.5, 2.0)
        print(f"{u:.6f}")


if __name__ == "__main__":
    main()
