"""The module against the command line: for every filter and number type, qsmf.<filter>(u) gives
bit for bit what the built qsmf-filter prints for the same samples (it prints round-trip digits:
%.17g, %.9g, or the exact decimal of a fixed-point raw value), and counts the same rejected,
clamped and saturated samples as its summary on standard error.
"""
import re
import warnings

import numpy as np
import pytest

import qsmf
from conftest import noisy_impulsive

ALL = ["float64", "float32", "q16_16", "q8_24", "q24_8", "q1_15"]
FLOAT = ["float64", "float32"]
CLI_TYPE = {"float64": "double", "float32": "float", "q16_16": "q16_16", "q8_24": "q8_24",
            "q24_8": "q24_8", "q1_15": "q1_15"}

# (name, qsmf-filter options, the module's function with the same parameters, dtypes)
FILTERS = [
    ("qsmf", ["--F", "200", "--alpha", "4", "--T", "0.001"],
     lambda u, **k: qsmf.filter(u, 200, 4, 0.001, **k), ALL),
    ("qsmf-slow", ["--F", "5", "--alpha", "1.5", "--T", "0.02"],
     lambda u, **k: qsmf.filter(u, 5, 1.5, 0.02, **k), ALL),
    ("esds-be", ["--filter", "esds-be", "--F", "200", "--T", "0.001"],
     lambda u, **k: qsmf.esds_be(u, 200, 0.001, **k), ALL),
    ("esds-euler", ["--filter", "esds-euler", "--F", "200", "--T", "0.001"],
     lambda u, **k: qsmf.esds_euler(u, 200, 0.001, **k), FLOAT),
    ("esds-rk4", ["--filter", "esds-rk4", "--F", "200", "--T", "0.001"],
     lambda u, **k: qsmf.esds_rk4(u, 200, 0.001, **k), FLOAT),
    ("butterworth", ["--filter", "butterworth", "--cutoff", "10", "--T", "0.001"],
     lambda u, **k: qsmf.butterworth(u, 10, 0.001, **k), ALL),
    ("median", ["--filter", "median", "--window", "9", "--T", "0.001"],
     lambda u, **k: qsmf.median(u, 9, 0.001, **k), ALL),
    ("one-euro", ["--filter", "one-euro", "--T", "0.001", "--min-cutoff", "2", "--beta", "0.05",
                  "--d-cutoff", "1.5"],
     lambda u, **k: qsmf.one_euro(u, 0.001, min_cutoff=2, beta=0.05, d_cutoff=1.5, **k), FLOAT),
    ("kalman", ["--filter", "kalman", "--ratio", "3e4", "--T", "0.001"],
     lambda u, **k: qsmf.kalman(u, 3e4, 0.001, **k), FLOAT),
]

CASES = [(name, opts, fn, dt) for name, opts, fn, dts in FILTERS for dt in dts]


def samples(dtype):
    """Noisy, impulsive, with NaN and +-Inf (also first, so that the start is tested), and for
    the narrow fixed formats values beyond their range."""
    u = noisy_impulsive(3000, seed=13, scale=0.5 if dtype == "q1_15" else 1.0)
    u[[0, 1, 700, 701, 1500, 2999]] = [np.nan, np.inf, np.nan, -np.inf, np.nan, np.inf]
    if dtype == "q1_15":
        u[[900, 901]] = [3.0, -7.5]  # clamped to [-1, 1)
    if dtype == "float32":
        return u.astype(np.float32)
    return u


def text_of(u):
    fmt = "%.9g" if u.dtype == np.float32 else "%.17g"
    return "".join(fmt % float(x) + "\n" for x in u)


def parse(stdout, dtype):
    rows = [line.split(" ") for line in stdout.splitlines()]
    out = np.array([[float(a), float(b)] for a, b in rows])
    if dtype == "float32":
        out = out.astype(np.float32)  # %.9g reads back as the same float
    return out[:, 0], out[:, 1]


def bits(a):
    return a.view(np.uint32 if a.dtype == np.float32 else np.uint64)


def summary_count(stderr, what):
    m = re.search(r"qsmf-filter: (\d+) " + what, stderr)
    return int(m.group(1)) if m else 0


@pytest.mark.parametrize("start", ["first-sample", "x0"])
@pytest.mark.parametrize("name,opts,fn,dtype", CASES, ids=[f"{c[0]}-{c[3]}" for c in CASES])
def test_bit_identical_to_qsmf_filter(cli, name, opts, fn, dtype, start):
    u = samples(dtype)
    args = [*opts, "--type", CLI_TYPE[dtype]]
    kw = {"dtype": dtype}
    if start == "x0":
        args += ["--x0", "0.25", "--v0", "-2"]
        kw.update(x0=0.25, v0=-2.0)
    rc, out, err = cli(args, text_of(u))
    assert rc == 0, err
    want1, want2 = parse(out, dtype)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        x1, x2 = fn(u, **kw)
    assert x1.dtype == (np.float32 if dtype == "float32" else np.float64)
    assert len(x1) == len(u) == len(want1)
    mismatch = np.flatnonzero((bits(x1) != bits(want1)) | (bits(x2) != bits(want2)))
    assert mismatch.size == 0, (
        f"{mismatch.size} samples differ, first at {mismatch[0]}: module "
        f"{x1[mismatch[0]]!r} {x2[mismatch[0]]!r}, qsmf-filter {want1[mismatch[0]]!r} "
        f"{want2[mismatch[0]]!r}")
    # The same counters as the command line's summary, and a warning where it prints one.
    rejected = summary_count(err, "samples rejected")
    clamped = summary_count(err, "samples clamped")
    assert rejected >= 5
    messages = [str(w.message) for w in caught if w.category is qsmf.RejectedSampleWarning]
    assert f"{rejected} samples rejected (NaN, Inf or out of the filter's range): the output " \
           "held its last value" in messages
    assert (f"{clamped} samples clamped to the range of {dtype}" in messages) == (clamped > 0)
    if dtype == "q1_15":
        finite = u[np.isfinite(u)] * 32768.0
        assert clamped == np.count_nonzero((finite >= 32767.5) | (finite < -32768.5)) > 0


@pytest.mark.parametrize("name,opts,fn,dtype", CASES, ids=[f"{c[0]}-{c[3]}" for c in CASES])
def test_counters_match_the_summary(cli, name, opts, fn, dtype):
    """The classes' rejected/clamped/saturated are the numbers qsmf-filter's summary prints."""
    u = samples(dtype)
    rc, _, err = cli([*opts, "--type", CLI_TYPE[dtype]], text_of(u))
    assert rc == 0, err
    cls = {"qsmf": lambda d: qsmf.Filter(200, 4, 0.001, dtype=d),
           "qsmf-slow": lambda d: qsmf.Filter(5, 1.5, 0.02, dtype=d),
           "esds-be": lambda d: qsmf.EsdsBe(200, 0.001, dtype=d),
           "esds-euler": lambda d: qsmf.EsdsEuler(200, 0.001, dtype=d),
           "esds-rk4": lambda d: qsmf.EsdsRk4(200, 0.001, dtype=d),
           "butterworth": lambda d: qsmf.Butterworth(10, 0.001, dtype=d),
           "median": lambda d: qsmf.Median(9, 0.001, dtype=d),
           "one-euro": lambda d: qsmf.OneEuro(0.001, 2, 0.05, 1.5, dtype=d),
           "kalman": lambda d: qsmf.Kalman(3e4, 0.001, dtype=d)}[name](dtype)
    f = cls
    f(u)
    assert f.rejected == summary_count(err, "samples rejected")
    assert f.clamped == summary_count(err, "samples clamped")
    assert f.saturated == summary_count(err, "steps saturated")


def test_saturation_is_counted_as_the_cli_counts_it(cli):
    """Steps of +-100 with F = 1e6 drive a q8_24 qsmf's velocity beyond its 8 units per sample:
    both count the same saturated steps, and give the same bits."""
    u = np.tile(np.r_[np.full(100, 100.0), np.full(100, -100.0)], 5)
    rc, out, err = cli(["--F", "1e6", "--alpha", "1", "--T", "0.001", "--type", "q8_24"],
                       text_of(u))
    assert rc == 0, err
    f = qsmf.Filter(1e6, 1, 0.001, dtype="q8_24")
    x1, x2 = f(u)
    w1, w2 = parse(out, "q8_24")
    assert np.array_equal(bits(x1), bits(w1)) and np.array_equal(bits(x2), bits(w2))
    assert f.saturated == summary_count(err, "steps saturated") > 0
