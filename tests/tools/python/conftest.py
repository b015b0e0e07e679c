"""Shared fixtures of the qsmf Python module tests (run by ctest, tests/tools/python/CMakeLists.txt).

ctest sets PYTHONPATH to the build tree's package and passes the paths the tests need in the
environment; a missing one is an error, never a skipped test.
"""
import os
import random
import subprocess

import numpy as np
import pytest


def env_path(name):
    value = os.environ.get(name)
    if not value:
        raise RuntimeError(f"{name} is not set: run these tests through ctest "
                           "(ctest --test-dir build/ci -L python)")
    return value


@pytest.fixture(scope="session")
def source_dir():
    return env_path("QSMF_SOURCE_DIR")


@pytest.fixture(scope="session")
def cli():
    """Runs the built qsmf-filter: cli(args, samples_text) -> (returncode, stdout, stderr)."""
    binary = env_path("QSMF_FILTER")

    def run(args, text):
        p = subprocess.run([binary, *args], input=text, capture_output=True, text=True,
                           timeout=120)
        return p.returncode, p.stdout, p.stderr
    return run


def noisy_impulsive(n, seed, scale=1.0):
    """A step and a ramp with Gaussian noise and 3 % outliers (as tests/tools/test_qsmf_filter.py)."""
    rng = random.Random(seed)
    us = []
    for k in range(n):
        truth = 0.0 if k < n // 5 else (1.5 if k < n // 2 else 1.5 - 2.0 * (k - n // 2) / n)
        u = truth + rng.gauss(0.0, 0.02)
        if rng.random() < 0.03:
            u = truth + rng.choice((-1, 1)) * rng.uniform(0.3, 3.0)
        us.append(u * scale)
    return np.array(us, dtype=np.float64)
