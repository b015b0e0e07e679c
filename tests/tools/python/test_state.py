"""State: an array call continues from the filter's state (f(u[:n]); f(u[n:]) is f(u), bit for
bit, as lfilter's zi is), step() is the array call one sample at a time, pickles and copies carry
the whole state (they continue exactly as the original does), and reset() sets it.
"""
import copy
import pickle

import numpy as np
import pytest

import qsmf
from conftest import noisy_impulsive

ALL = ["float64", "float32", "q16_16", "q8_24", "q24_8", "q1_15"]
FLOAT = ["float64", "float32"]
MAKERS = [
    ("Filter", lambda d: qsmf.Filter(200, 4, 0.001, dtype=d), ALL),
    ("EsdsBe", lambda d: qsmf.EsdsBe(200, 0.001, dtype=d), ALL),
    ("EsdsEuler", lambda d: qsmf.EsdsEuler(200, 0.001, dtype=d), FLOAT),
    ("EsdsRk4", lambda d: qsmf.EsdsRk4(200, 0.001, dtype=d), FLOAT),
    ("Butterworth", lambda d: qsmf.Butterworth(10, 0.001, dtype=d), ALL),
    ("Median", lambda d: qsmf.Median(9, 0.001, dtype=d), ALL),
    ("OneEuro", lambda d: qsmf.OneEuro(0.001, 1.0, 0.05, 1.0, dtype=d), FLOAT),
]
CASES = [(name, make, d) for name, make, dts in MAKERS for d in dts]
IDS = [f"{c[0]}-{c[2]}" for c in CASES]


def signal(dtype):
    u = noisy_impulsive(1200, seed=7, scale=0.5 if dtype == "q1_15" else 1.0)
    u[[0, 1, 400, 401]] = [np.nan, np.inf, np.nan, -np.inf]  # the first accepted sample is u[2]
    return u.astype(np.float32) if dtype == "float32" else u


def same(a, b):
    """Bit for bit (NaN never appears in an output; compare the raw bits anyway)."""
    a, b = np.asarray(a), np.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def counters(f):
    return (f.rejected, f.clamped, f.saturated, f.started, f.value, f.derivative)


@pytest.mark.parametrize("name,make,dtype", CASES, ids=IDS)
def test_split_calls_continue_exactly(name, make, dtype):
    u = signal(dtype)
    w1, w2 = make(dtype)(u)
    for n in (0, 1, 2, 3, 137, 401, len(u)):
        f = make(dtype)
        a1, a2 = f(u[:n])
        b1, b2 = f(u[n:])
        assert same(np.r_[a1, b1], w1) and same(np.r_[a2, b2], w2), f"split at {n}"
    # Many pieces, some empty.
    f = make(dtype)
    cuts = [0, 0, 5, 6, 6, 300, 301, 999, len(u)]
    parts = [f(u[a:b]) for a, b in zip(cuts, cuts[1:])]
    assert same(np.concatenate([p[0] for p in parts]), w1)
    assert same(np.concatenate([p[1] for p in parts]), w2)


@pytest.mark.parametrize("name,make,dtype", CASES, ids=IDS)
def test_step_is_the_array_call_one_sample_at_a_time(name, make, dtype):
    u = signal(dtype)[:300]
    w1, w2 = make(dtype)(u)
    f = make(dtype)
    got1, got2 = [], []
    for x in u:
        y = f.step(float(x))
        assert y == f.value
        got1.append(y)
        got2.append(f.derivative)
    assert np.array_equal(np.array(got1), w1.astype(np.float64))
    assert np.array_equal(np.array(got2), w2.astype(np.float64))


@pytest.mark.parametrize("dtype", FLOAT)
def test_variable_period_continues_and_counts_bad_periods(dtype):
    rng = np.random.default_rng(3)
    u = signal(dtype)[:1000]
    dt = rng.uniform(0.0005, 0.002, len(u)).astype(u.dtype)
    dt[[10, 11, 500]] = [0.0, -1.0, np.nan]  # refused like a NaN sample
    w1, w2 = qsmf.Filter(200, 4, 0.001, dtype=dtype)(u, dt)
    f = qsmf.Filter(200, 4, 0.001, dtype=dtype)
    a = f(u[:321], dt[:321])
    b = f(u[321:], dt[321:])
    assert same(np.r_[a[0], b[0]], w1) and same(np.r_[a[1], b[1]], w2)
    assert f.rejected == 4 + 3  # four bad samples (two before the start), three bad periods
    g = qsmf.Filter(200, 4, 0.001, dtype=dtype)
    steps = [g.step(float(x), float(d)) for x, d in zip(u, dt)]
    assert np.array_equal(np.array(steps), w1.astype(np.float64))


@pytest.mark.parametrize("protocol", [0, 2, pickle.HIGHEST_PROTOCOL])
@pytest.mark.parametrize("name,make,dtype", CASES, ids=IDS)
def test_pickle_continues_exactly(name, make, dtype, protocol):
    u = signal(dtype)
    for n in (0, 1, 500):  # not started, rejected first sample only, mid-stream
        f = make(dtype)
        f(u[:n])
        g = pickle.loads(pickle.dumps(f, protocol=protocol))
        assert type(g) is type(f) and repr(g) == repr(f) and g.dtype == dtype
        assert counters(g) == counters(f) and g.state == f.state and g.coeffs == f.coeffs
        a, b = f(u[n:]), g(u[n:])
        assert same(a[0], b[0]) and same(a[1], b[1]) and counters(g) == counters(f)


@pytest.mark.parametrize("name,make,dtype", CASES, ids=IDS)
def test_copies_are_independent(name, make, dtype):
    u = signal(dtype)
    f = make(dtype)
    f(u[:600])
    for g in (copy.copy(f), copy.deepcopy(f), copy.deepcopy([f])[0]):
        assert type(g) is type(f) and counters(g) == counters(f)
        before = counters(f)
        b = g(u[600:])
        assert counters(f) == before  # advancing the copy left the original alone
        a = f(u[600:])
        assert same(a[0], b[0]) and same(a[1], b[1])
        f = make(dtype)
        f(u[:600])


@pytest.mark.parametrize("name,make,dtype", CASES, ids=IDS)
def test_reset(name, make, dtype):
    u = signal(dtype)[2:800]  # starts with accepted samples
    # reset(x1, x2) is the constructor's x0/v0, and both are qsmf-filter's --x0/--v0.
    f = make(dtype)
    f(u[:100])
    f.reset(0.25, -2.0)
    g = make(dtype)
    g.reset(0.25, -2.0)
    assert f.started and g.started
    a, b = f(u), g(u)
    assert same(a[0], b[0]) and same(a[1], b[1])
    # reset() is a new filter: not started, counters zero.
    f = make(dtype)
    f(signal(dtype)[:500])
    assert f.rejected > 0
    f.reset()
    assert not f.started and f.rejected == 0 and f.clamped == 0 and f.saturated == 0
    a, b = f(u), make(dtype)(u)
    assert same(a[0], b[0]) and same(a[1], b[1])
    # reset(x1) is reset(x1, 0).
    f, g = make(dtype), make(dtype)
    f.reset(0.5)
    g.reset(0.5, 0.0)
    assert f.value == g.value and f.derivative == g.derivative == 0.0


def test_a_filter_waits_for_its_first_accepted_sample():
    f = qsmf.Filter(200, 4, 0.001)
    assert not f.started and f.value == 0.0 and f.rejected == 0
    x1, x2 = f([np.nan, np.inf])
    assert not f.started and f.rejected == 2 and list(x1) == [0.0, 0.0]
    assert f.step(3.0) == 3.0 and f.derivative == 0.0 and f.started  # starts at rest at 3
    g = qsmf.Filter(200, 4, 0.001, x0=0.0, v0=0.0)  # as the paper: at rest at zero
    assert g.started and g.step(3.0) == pytest.approx(2e-4)


def test_state_and_coeffs_are_the_cores():
    f = qsmf.Filter(200, 4, 0.001)
    f(noisy_impulsive(300, seed=1))
    s, k = f.state, f.coeffs
    assert s["x1"] == f.value and s["x2"] == f.derivative and s["rejected"] == 0 and s["started"]
    assert k["F"] == 200 and k["alpha"] == 4 and k["T"] == 0.001
    assert k["c"] == 200 * 0.001 * 0.001 and k["ac"] == 4 * k["c"] and k["inv_T"] == 1 / 0.001
    q = qsmf.Filter(200, 4, 0.001, dtype="q16_16")
    q([0.0, 1.0])
    s, k = q.state, q.coeffs
    assert k["scale"] == 28 and k["guard"] == 12 and s["scale"] == 28
    assert k["c"] == round(200 * 0.001 ** 2 * 2 ** 28)
    assert s["x1"] == ((s["x1_raw"] + 2 ** 11) >> 12) / 2 ** 16 == q.value  # rounded, ties up
    b = qsmf.Butterworth(10, 0.001, dtype="q16_16")
    assert set(b.coeffs) == {"b0", "b1", "b2", "a1", "a2"}
    assert all(isinstance(v, int) for v in b.coeffs.values())  # Q3.29
    assert qsmf.Median(9, 0.001).coeffs == {"window": 9}
    assert qsmf.Median(9, 0.001).params == {"window": 9, "T": 0.001}
    assert qsmf.OneEuro(0.001).params == {"T": 0.001, "min_cutoff": 1.0, "beta": 0.0,
                                          "d_cutoff": 1.0}
    assert repr(qsmf.Filter(200, 4, 0.001, dtype="q16_16")) == \
        "qsmf.Filter(F=200, alpha=4, T=0.001, dtype='q16_16')"
