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
    "derivative": (lambda: sine_with_truth(4000, 0.001, 4)[0], 0.001, {"objective": "derivative"},
                   ["--objective", "derivative"]),
    "both": (lambda: ultrasonic_like(2000, 7), 0.01, {"objective": "both", "sentinels": [80.0]},
             ["--objective", "both", "--sentinel", "80"]),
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
    short = u[:40]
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


def test_the_derivative_objective_chooses_the_better_of_x2_and_the_stage():
    rng = np.random.RandomState(3)
    t = np.arange(20000) * 0.001
    u = 50 + 10 * np.sin(2 * np.pi * 0.3 * t) + 0.3 * rng.randn(t.size)
    echo = rng.rand(t.size) < 0.04
    u[echo] *= rng.uniform(0.3, 0.7, echo.sum())  # false echoes
    r = qsmf.tune(u, 0.001, objective="derivative")
    v = r["velocity"]
    st = v["stage"]
    assert v["x2"]["F"] == r["F"] and v["x2"]["alpha"] == r["alpha"]
    truth = 10 * 2 * np.pi * 0.3 * np.cos(2 * np.pi * 0.3 * t)
    _, x2 = qsmf.filter(u, r["F"], r["alpha"], 0.001)
    _, vs = qsmf.velocity_stage(u, st["F"], st["alpha"], 0.001, st["ratio"])
    rmse = lambda d: float(np.sqrt(np.mean((d[2000:] - truth[2000:]) ** 2)))
    # Against the truth the choice is the better of the two (within 2 %, the estimates' scatter).
    chosen, other = (rmse(vs), rmse(x2)) if v["estimator"] == "stage" else (rmse(x2), rmse(vs))
    assert chosen <= 1.02 * other
    F, alpha = (st["F"], st["alpha"]) if v["estimator"] == "stage" else (r["F"], r["alpha"])
    want = ["--F", F, "--alpha", alpha, "--T", 0.001]
    if v["estimator"] == "stage":
        want += ["--velocity-stage", st["ratio"]]
    args = r["qsmf_filter_args"]
    assert args[0::2] == want[0::2] and [float(a) for a in args[1::2]] == want[1::2]
    assert "velocity" not in qsmf.tune(u, 0.001)
    with pytest.raises(ValueError, match="objective"):
        qsmf.tune(u, 0.001, objective="speed")


def test_objective_derivative_chooses_for_x2():
    T = 0.001
    u, truth = sine_with_truth(6000, T, 12)
    d = np.gradient(truth, T)
    r = qsmf.tune(u, T, objective="derivative")
    v = qsmf.tune(u, T)
    assert r["objective"] == "derivative" and v["objective"] == "value"
    skip = len(u) // 10

    def rmse2(F, alpha):
        _, x2 = qsmf.filter(u, F, alpha, T)
        return float(np.sqrt(np.mean((x2[skip:] - d[skip:]) ** 2)))

    chosen = rmse2(r["F"], r["alpha"])
    best = min(rmse2(F, a) for F in np.geomspace(r["F"] / 30, r["F"] * 30, 41) for a in (1, 2, 4))
    assert chosen <= 1.15 * best, (chosen, best)
    assert rmse2(v["F"], v["alpha"]) > 1.5 * chosen
    assert 0.5 * chosen <= r["expected_rmse_x2"] <= 2 * chosen
    with pytest.raises(ValueError, match="objective: expected 'value', 'derivative' or 'both'"):
        qsmf.tune(u, T, objective="x2")


def jittered(seed, n=3000):
    """A sine read at jittered instants (5 ms +- 1.5 ms), the stamps in s."""
    rng = np.random.default_rng(seed)
    t = 10.0 + np.cumsum(0.005 + rng.uniform(-0.0015, 0.0015, n))
    u = 20 + 5 * np.sin(2 * np.pi * 0.4 * t) + rng.normal(0, 0.05, n)
    return t, u


def test_time_stamps_as_qsmf_tune_and_qsmf_filter_take_them():
    t, u = jittered(3)
    text = "".join("%r,%r\n" % (a, b) for a, b in zip(t, u))
    for objective in ("value", "derivative"):
        p = subprocess.run([env_path("QSMF_TUNE"), "--csv", "--column", "2", "--time-column", "1",
                            "--objective", objective, "--format", "json"], input=text,
                           capture_output=True, text=True, timeout=300)
        assert p.returncode == 0, p.stderr
        want = json.loads(p.stdout)
        got = qsmf.tune(u, t=t, objective=objective)
        assert got == want
        assert got["timestamps"]["T_is_median"] and got["timestamps"]["jitter"] > 0.1
    # qsmf.filter(t=...) steps as qsmf-filter --time-column does, to the bit.
    F, alpha, T = got["F"], got["alpha"], got["T"]
    x1, x2 = qsmf.filter(u, F, alpha, T, t=t)
    p = subprocess.run([env_path("QSMF_FILTER"), "--csv", "--column", "2", "--time-column", "1",
                        "--F", repr(F), "--alpha", repr(alpha), "--T", repr(T)], input=text,
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    cli = np.array([[float(x) for x in line.split(",")] for line in p.stdout.splitlines()])
    assert np.array_equal(cli[:, 0], x1) and np.array_equal(cli[:, 1], x2)
    # A refused sample is not a step: the next dt runs from the last one taken.
    un = u.copy()
    un[100] = np.nan
    y1, _ = qsmf.filter(un, F, alpha, T, t=t)
    p = subprocess.run([env_path("QSMF_FILTER"), "--csv", "--column", "2", "--time-column", "1",
                        "--F", repr(F), "--alpha", repr(alpha), "--T", repr(T)],
                       input="".join("%r,%s\n" % (a, "nan" if np.isnan(b) else repr(b))
                                     for a, b in zip(t, un)),
                       capture_output=True, text=True, timeout=60)
    cli = np.array([float(line.split(",")[0]) for line in p.stdout.splitlines()])
    assert np.array_equal(cli, y1)


def test_time_stamp_errors():
    t, u = jittered(4, n=500)
    bad = t.copy()
    bad[7] = bad[6]
    with pytest.raises(ValueError, match=r"t\[7\] = .* is not after t\[6\]"):
        qsmf.filter(u, 100, 2, 0.005, t=bad)
    with pytest.raises(ValueError, match="time 7 \\(from 0\\).* is not after the one before"):
        qsmf.tune(u, t=bad)
    with pytest.raises(ValueError, match="t: .* time stamps for"):
        qsmf.filter(u, 100, 2, 0.005, t=t[:-1])
    with pytest.raises(ValueError, match="t and dt"):
        qsmf.filter(u, 100, 2, 0.005, t=t, dt=np.full(len(u), 0.005))
    with pytest.raises(ValueError, match="give the sampling period, or the time stamps"):
        qsmf.tune(u)
