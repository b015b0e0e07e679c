"""Bad parameters and bad input: a ValueError naming the parameter and the core's reason
(qsmf::to_string(Status), Status.reason here), a TypeError for input that is not a 1-D array of
real numbers, conversions where they lose nothing that matters, and refused samples counted.
"""
import warnings

import numpy as np
import pytest

import qsmf
from qsmf import Status

nan, inf = float("nan"), float("inf")

# (constructor, its validate(), the status, what the message names)
PARAMETER_CASES = [
    (lambda: qsmf.Filter(-1, 4, 1e-3), lambda: qsmf.validate(-1, 4, 1e-3), Status.bad_F, "F=-1"),
    (lambda: qsmf.Filter(nan, 4, 1e-3), lambda: qsmf.validate(nan, 4, 1e-3), Status.bad_F, "F=nan"),
    (lambda: qsmf.Filter(200, 0.5, 1e-3), lambda: qsmf.validate(200, 0.5, 1e-3),
     Status.bad_alpha, "alpha=0.5"),
    (lambda: qsmf.Filter(200, 4, 0), lambda: qsmf.validate(200, 4, 0), Status.bad_T, "T=0"),
    (lambda: qsmf.Filter(200, 4, -inf), lambda: qsmf.validate(200, 4, -inf), Status.bad_T,
     "T=-inf"),
    (lambda: qsmf.Filter(1e300, 4, 1e10), lambda: qsmf.validate(1e300, 4, 1e10),
     Status.bad_range, "F=1e+300, alpha=4, T=1e+10"),
    (lambda: qsmf.Filter(1e30, 4, 1e5, dtype="float32"),
     lambda: qsmf.validate(1e30, 4, 1e5, dtype="float32"), Status.bad_range,
     "F=1e+30, alpha=4, T=1e+05 (as float32)"),
    (lambda: qsmf.Filter(200, 4, 1, dtype="q16_16"),
     lambda: qsmf.validate(200, 4, 1, dtype="q16_16"), Status.fixed_overflow,
     "dtype=q16_16 with F=200, alpha=4, T=1"),
    (lambda: qsmf.EsdsBe(1e-3, 1e-3, dtype="q8_24"),
     lambda: qsmf.EsdsBe.validate(1e-3, 1e-3, dtype="q8_24"), Status.fixed_resolution,
     "dtype=q8_24 with F=0.001, T=0.001"),
    (lambda: qsmf.EsdsEuler(200, 0), lambda: qsmf.EsdsEuler.validate(200, 0), Status.bad_T, "T=0"),
    (lambda: qsmf.EsdsRk4(0, 1e-3), lambda: qsmf.EsdsRk4.validate(0, 1e-3), Status.bad_F, "F=0"),
    (lambda: qsmf.Butterworth(600, 1e-3), lambda: qsmf.Butterworth.validate(600, 1e-3),
     Status.bad_cutoff, "cutoff=600 with T=0.001"),
    (lambda: qsmf.Butterworth(10, 0), lambda: qsmf.Butterworth.validate(10, 0), Status.bad_T,
     "T=0"),
    (lambda: qsmf.Butterworth(0.001, 1e-3, dtype="float32"),
     lambda: qsmf.Butterworth.validate(0.001, 1e-3, dtype="float32"), Status.unstable_coeffs,
     "cutoff=0.001 with T=0.001 (as float32)"),
    (lambda: qsmf.Butterworth(10, 1e-10, dtype="q16_16"),
     lambda: qsmf.Butterworth.validate(10, 1e-10, dtype="q16_16"), Status.fixed_overflow,
     "dtype=q16_16 with cutoff=10, T=1e-10"),
    (lambda: qsmf.Median(8, 1e-3), lambda: qsmf.Median.validate(8, 1e-3), Status.bad_window,
     "window=8 (at most 4095 here)"),
    (lambda: qsmf.Median(-3, 1e-3), lambda: qsmf.Median.validate(-3, 1e-3), Status.bad_window,
     "window=-3 (at most 4095 here)"),
    (lambda: qsmf.Median(4097, 1e-3), lambda: qsmf.Median.validate(4097, 1e-3),
     Status.bad_window, "window=4097 (at most 4095 here)"),
    (lambda: qsmf.Median(9, nan), lambda: qsmf.Median.validate(9, nan), Status.bad_T, "T=nan"),
    (lambda: qsmf.OneEuro(1e-3, min_cutoff=0), lambda: qsmf.OneEuro.validate(1e-3, min_cutoff=0),
     Status.bad_cutoff, "min_cutoff=0 with T=0.001"),
    (lambda: qsmf.OneEuro(1e-3, d_cutoff=600), lambda: qsmf.OneEuro.validate(1e-3, d_cutoff=600),
     Status.bad_cutoff, "d_cutoff=600 with T=0.001"),
    (lambda: qsmf.OneEuro(1e-3, beta=-1), lambda: qsmf.OneEuro.validate(1e-3, beta=-1),
     Status.bad_param, "beta=-1"),
]


@pytest.mark.parametrize("make,check,status,what", PARAMETER_CASES,
                         ids=[c[3] for c in PARAMETER_CASES])
def test_invalid_parameters_name_the_parameter_and_the_cores_reason(make, check, status, what):
    assert check() == status
    with pytest.raises(ValueError) as e:
        make()
    assert str(e.value) == f"invalid parameter: {what}: {status.reason}"


def test_status_reasons_are_the_cores():
    assert Status.ok.reason == "ok"
    assert Status.bad_alpha.reason == "alpha must be finite and >= 1"
    assert qsmf.validate(200, 4, 0.001) == Status.ok
    assert qsmf.validate(200, 4, 0.001, dtype="q1_15") == Status.ok
    assert len({s.reason for s in Status.__members__.values()}) == len(Status.__members__)


def test_number_types():
    with pytest.raises(ValueError, match=r"dtype: unknown number type 'int16' \(choose float64, "
                                         r"float32, q16_16, q8_24, q24_8 or q1_15\)"):
        qsmf.Filter(200, 4, 0.001, dtype=np.int16)
    with pytest.raises(ValueError, match="dtype q16_16: one_euro has no fixed-point version"):
        qsmf.OneEuro(0.001, dtype="q16_16")
    for cls in (qsmf.EsdsEuler, qsmf.EsdsRk4):
        with pytest.raises(ValueError, match="has no fixed-point version"):
            cls(200, 0.001, dtype="q24_8")
    with pytest.raises(TypeError, match="dtype: expected a name"):
        qsmf.Filter(200, 4, 0.001, dtype=object())
    assert qsmf.Filter(200, 4, 0.001, dtype=np.float32).dtype == "float32"
    assert qsmf.Filter(200, 4, 0.001, dtype="double").dtype == "float64"
    assert qsmf.Filter(200, 4, 0.001, dtype=float).dtype == "float64"
    with pytest.raises(TypeError):
        qsmf.Filter("fast", 4, 0.001)
    with pytest.raises(TypeError):
        qsmf.Median(9.5, 0.001)


@pytest.mark.parametrize("bad,message", [
    (np.zeros((3, 2)), "u: expected a 1-D array, got shape (3, 2)"),
    (np.float64(1.0), "u: expected a 1-D array, got shape () (a single number: use step())"),
    (np.array([1 + 2j]), "u: expected real numbers, got an array of dtype complex128"),
    (np.array([True, False]), "u: expected real numbers, got an array of dtype bool"),
    (["1.5", "2"], "u: expected real numbers, got an array of dtype <U3"),
    ([1.0, None], "u: expected real numbers, got an array of dtype object"),
    ({"u": 1}, "u: expected real numbers, got an array of dtype object"),
])
def test_input_that_is_not_a_1d_real_array_is_a_type_error(bad, message):
    with pytest.raises(TypeError) as e:
        qsmf.filter(bad, 200, 4, 0.001)
    assert str(e.value) == message
    with pytest.raises(TypeError):
        qsmf.Median(3, 0.001)(bad)


def test_input_is_converted_without_changing_it():
    rng = np.random.default_rng(1)
    base = rng.normal(size=2001)
    want = qsmf.filter(base[::3].copy(), 200, 4, 0.001)
    views = [base[::3],                                   # strided
             base[::-1][::-1][::3],                       # strided twice
             base[::3].astype(">f8"),                     # big-endian
             list(base[::3]),                             # a list
             tuple(base[::3])]
    for v in views:
        got = qsmf.filter(v, 200, 4, 0.001)
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
    ints = np.arange(-50, 50, dtype=np.int16)
    a = qsmf.filter(ints, 200, 4, 0.001)
    b = qsmf.filter(ints.astype(np.float64), 200, 4, 0.001)
    assert np.array_equal(a[0], b[0])
    # float64 into a float32 filter: rounded once to float32, as astype does.
    a = qsmf.filter(base, 200, 4, 0.001, dtype="float32")
    b = qsmf.filter(base.astype(np.float32), 200, 4, 0.001, dtype="float32")
    assert a[0].dtype == np.float32 and np.array_equal(a[0], b[0])
    # The input is read, never written, and the outputs are new arrays.
    u = base.copy()
    x1, x2 = qsmf.filter(u, 200, 4, 0.001)
    assert np.array_equal(u, base) and not np.shares_memory(x1, u) and x1.flags.writeable
    e1, e2 = qsmf.filter([], 200, 4, 0.001, dtype="float32")
    assert e1.shape == (0,) and e1.dtype == np.float32 and e2.shape == (0,)


def test_refused_samples_hold_the_output_and_are_counted():
    u = np.r_[1.0, 1.0, nan, 2.0, inf, -inf, 1e308, 2.0]  # 1e308 > max/4: out of range
    f = qsmf.Filter(200, 4, 0.001)
    x1, _ = f(u)
    assert f.rejected == 4
    assert x1[2] == x1[1] and x1[4] == x1[5] == x1[6] == x1[3]
    with pytest.warns(qsmf.RejectedSampleWarning, match="^4 samples rejected"):
        qsmf.filter(u, 200, 4, 0.001)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        qsmf.filter(u[:2], 200, 4, 0.001)  # no warning without a refused sample
    # Fixed point cannot hold NaN: refused before conversion; out of range: clamped, counted.
    q = qsmf.Filter(200, 4, 0.001, dtype="q1_15")
    q([0.5, nan, 0.5, 5.0, -5.0])
    assert q.rejected == 1 and q.clamped == 2
    with pytest.warns(qsmf.RejectedSampleWarning, match="^2 samples clamped to the range of q1_15"):
        qsmf.filter([0.5, 5.0, -5.0], 200, 4, 0.001, dtype="q1_15")


def test_periods_and_states():
    f = qsmf.Filter(200, 4, 0.001)
    with pytest.raises(ValueError, match=r"^dt: 2 periods for 3 samples"):
        f([1, 2, 3], [0.001, 0.001])
    with pytest.raises(TypeError, match="^dt: expected a 1-D array"):
        f([1, 2, 3], np.ones((3, 1)))
    for g in (qsmf.Filter(200, 4, 0.001, dtype="q16_16"), qsmf.Butterworth(10, 0.001),
              qsmf.Median(3, 0.001)):
        with pytest.raises(ValueError, match="has a fixed period T"):
            g([1.0], [0.001])
        with pytest.raises(ValueError, match="has a fixed period T"):
            g.step(1.0, 0.001)
    with pytest.raises(ValueError, match=r"^v0 needs x0"):
        qsmf.Filter(200, 4, 0.001, v0=1.0)
    with pytest.raises(ValueError, match=r"^x0=inf: the state must be a finite number"):
        qsmf.Filter(200, 4, 0.001, x0=inf)
    with pytest.raises(ValueError, match=r"^x1=nan: the state must be a finite number"):
        f.reset(nan)
    with pytest.raises(ValueError, match=r"^x2=-inf"):
        f.reset(0.0, -inf)
    assert not f.started  # a refused reset changed nothing


def test_pickles_from_elsewhere_are_refused():
    f = qsmf.Filter(200, 4, 0.001)
    fn, (version, kind, dtype, params, blob) = f.__reduce__()
    assert fn is qsmf._restore
    with pytest.raises(ValueError, match="format 99"):
        qsmf._restore(99, kind, dtype, params, blob)
    with pytest.raises(ValueError, match="written by another build"):
        qsmf._restore(version, kind, dtype, params, blob[:-1])
    with pytest.raises(ValueError, match="written by another build"):
        qsmf._restore(version, "median", dtype, [9, 0.001], blob)
    with pytest.raises(ValueError, match="unknown filter kind 'no_such_kind'"):
        qsmf._restore(version, "no_such_kind", dtype, params, blob)
    with pytest.raises(ValueError, match="3 parameters for kalman, which takes 2"):
        qsmf._restore(version, "kalman", dtype, params, blob)
    with pytest.raises(ValueError, match="alpha=0.5"):
        qsmf._restore(version, kind, dtype, [200, 0.5, 0.001], blob)
