"""qsmf.tune against the built qsmf-tune --format json on the same recordings (written as the
shortest decimals that read back as the same doubles): the same dict, key for key and bit for
bit, with every option the function takes; its choice against an oracle that sees the truth
(the best F over a grid, by the RMSE of qsmf.filter's x1); and bad input: ValueError with the
tuner's reason (the reason qsmf-tune prints), TypeError for what is not a 1-D array.
"""
import json
import math
import subprocess

import numpy as np
import pytest

import qsmf
from conftest import env_path, noisy_impulsive


def tune_cli(u, args):
    text = "".join(("nan" if math.isnan(x) else repr(float(x))) + "\n" for x in u)
    p = subprocess.run([env_path("QSMF_TUNE"), *args, "--format", "json"], input=text,
                       capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def sine_with_truth(n, T, seed):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * T
    truth = 2.0 * np.sin(2 * np.pi * 0.7 * t) + 0.5 * np.sin(2 * np.pi * 2.3 * t)
    u = truth + rng.normal(0, 0.03, n)
    hit = rng.random(n) < 0.03
    u[hit] += rng.choice((-1, 1), hit.sum()) * rng.uniform(0.5, 3, hit.sum())
    return u, truth


def ultrasonic_like(n, seed):
    """Distances in cm at 10 ms with 5 % missing echoes read as 80 cm (a sentinel)."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.01
    u = 50 + 10 * np.sin(2 * np.pi * 0.2 * t) + rng.normal(0, 0.3, n)
    u[rng.random(n) < 0.05] = 80.0
    return u


CASES = {
    "impulsive": (lambda: noisy_impulsive(3000, 7), 0.001, {}, []),
    "sine": (lambda: sine_with_truth(4000, 0.001, 3)[0], 0.001, {}, []),
    "sentinel": (lambda: ultrasonic_like(2000, 5), 0.01, {"sentinels": [80.0]},
                 ["--sentinel", "80"]),
    "range": (lambda: ultrasonic_like(2000, 6), 0.01, {"range": (20, 70)}, ["--range", "20:70"]),
    "alpha": (lambda: noisy_impulsive(2000, 8), 0.001, {"alphas": [4]}, ["--alpha", "4"]),
    "prediction": (lambda: noisy_impulsive(2000, 9), 0.001, {"score": "prediction"},
                   ["--score", "prediction"]),
    "nan": (lambda: np.where(np.arange(2500) % 97 == 5, np.nan, noisy_impulsive(2500, 10)),
            0.001, {}, []),
}


@pytest.mark.parametrize("name", list(CASES))
def test_same_result_as_qsmf_tune_json(name):
    make, T, kw, args = CASES[name]
    u = make()
    rc, out, err = tune_cli(u, ["--T", repr(T), *args])
    assert rc == 0, err
    want = json.loads(out)
    got = qsmf.tune(u, T, **kw)
    assert got == want
    assert got["diagnostics"]["samples"] == len(u)
    if name == "sentinel":
        assert "hold_sentinels" in got and got["diagnostics"]["sentinel"] > 0
    if name == "nan":
        assert got["diagnostics"]["nonfinite"] == int(np.isnan(u).sum()) > 0
    # float32 and integer arrays and lists are converted to float64 first, as for filter().
    assert qsmf.tune(list(u), T, **kw) == want


def test_choice_against_an_oracle_that_sees_the_truth():
    T = 0.001
    u, truth = sine_with_truth(6000, T, 11)
    r = qsmf.tune(u, T)
    skip = len(u) // 10  # the tuner's warm-up, not scored

    def rmse(F, alpha):
        x1, _ = qsmf.filter(u, F, alpha, T)
        return float(np.sqrt(np.mean((x1[skip:] - truth[skip:]) ** 2)))

    chosen = rmse(r["F"], r["alpha"])
    best = min(rmse(F, a) for F in np.geomspace(r["F"] / 30, r["F"] * 30, 41)
               for a in (1, 2, 4, 8))
    # docs/tuning.md: the choice within 1.3x of the oracle's RMSE on its validation set.
    assert chosen <= 1.3 * best, (chosen, best, r["F"], r["alpha"])
    # Its own estimate of that RMSE (from the recording alone) within a factor 2.
    assert 0.5 * chosen <= r["expected_rmse"] <= 2 * chosen, (r["expected_rmse"], chosen)


def test_errors_say_why():
    u = noisy_impulsive(1000, 1)
    for T in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="T must be finite and > 0"):
            qsmf.tune(u, T)
    short = u[:50]
    with pytest.raises(ValueError, match="too few samples") as e:
        qsmf.tune(short, 0.001)
    rc, _, err = tune_cli(short, ["--T", "0.001"])
    assert rc == 2 and str(e.value) in err  # qsmf-tune prints the same reason
    with pytest.raises(ValueError, match="too few samples: 0 finite"):
        qsmf.tune(np.full(1000, np.nan), 0.001)
    with pytest.raises(ValueError, match="every sample is masked"):
        qsmf.tune(np.full(1000, 80.0), 0.01, sentinels=[80.0])
    with pytest.raises(ValueError, match="every alpha must be finite and >= 1"):
        qsmf.tune(u, 0.001, alphas=[0.5])
    with pytest.raises(ValueError, match="no alpha to try"):
        qsmf.tune(u, 0.001, alphas=[])
    with pytest.raises(ValueError, match="range needs finite LO < HI"):
        qsmf.tune(u, 0.001, range=(2, 1))
    with pytest.raises(ValueError, match=r"range: expected \(lo, hi\)"):
        qsmf.tune(u, 0.001, range=(1,))
    with pytest.raises(ValueError, match="a sentinel must be a finite number"):
        qsmf.tune(u, 0.001, sentinels=[np.nan])
    with pytest.raises(ValueError, match="score: expected 'sure' or 'prediction'"):
        qsmf.tune(u, 0.001, score="best")
    with pytest.raises(TypeError, match="1-D"):
        qsmf.tune(u.reshape(2, -1), 0.001)
    with pytest.raises(TypeError, match="real numbers"):
        qsmf.tune(np.array(["1", "2"]), 0.001)


def test_the_derivative_objective_is_qsmf_tunes_and_its_stage_runs():
    rng = np.random.RandomState(3)
    t = np.arange(20000) * 0.001
    u = 50 + 10 * np.sin(2 * np.pi * 0.3 * t) + 0.3 * rng.randn(t.size)
    echo = rng.rand(t.size) < 0.04
    u[echo] *= rng.uniform(0.3, 0.7, echo.sum())  # false echoes
    r = qsmf.tune(u, 0.001, objective="derivative")
    assert r["velocity"]["estimator"] == "stage"
    assert r["qsmf_filter_args"][-2:] == ["--velocity-stage", qsmf_tune_shortest(r["velocity"]["ratio"])]
    truth = 10 * 2 * np.pi * 0.3 * np.cos(2 * np.pi * 0.3 * t)
    _, x2 = qsmf.filter(u, r["F"], r["alpha"], 0.001)
    _, v = qsmf.velocity_stage(u, r["F"], r["alpha"], 0.001, r["velocity"]["ratio"])
    rmse = lambda d: float(np.sqrt(np.mean((d[2000:] - truth[2000:]) ** 2)))
    assert rmse(v) < 0.5 * rmse(x2)
    assert "velocity" not in qsmf.tune(u, 0.001)
    with pytest.raises(ValueError, match="objective"):
        qsmf.tune(u, 0.001, objective="speed")


def qsmf_tune_shortest(x):
    """The shortest text that reads back as x, as qsmf-tune writes its numbers."""
    for d in range(1, 18):
        s = "%.*g" % (d, x)
        if float(s) == x:
            return s
    return repr(x)
