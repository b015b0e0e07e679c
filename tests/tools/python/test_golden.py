"""The module against the committed golden vectors of the independent Python references
(tests/core/reference/qsmf_reference.py: (21) as the paper writes it; tests/core/comparators/
make_golden.py: scipy's Butterworth, numpy's median, integer models, the 1-euro paper, ESDS
integrations), with the same bounds as the C++ tests that check the core against them
(tests/core/test_golden.cpp, tests/core/comparators/test_*.cpp): exact where those are exact.
"""
import glob
import os

import numpy as np
import pytest

import qsmf


# ---- qsmf and ESDS-BE: tests/core/golden/*.csv --------------------------------------------------

def core_cases(source_dir):
    return sorted(glob.glob(os.path.join(source_dir, "tests/core/golden/*.csv")))


def read_core(path):
    with open(path) as f:
        lines = f.read().splitlines()
    assert lines[1] == "params,F,alpha,T,x1_0,x2_0,variable_dt" and lines[3] == "u,dt,x1,x2", path
    F, alpha, T, x10, x20, variable = (float(v) for v in lines[2].split(","))
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[4:]])
    return F, alpha, T, x10, x20, variable != 0, rows


# (K1, K2) of tests/core/test_golden.cpp: |x1 - ref| <= K1 eps S, |x2 - ref| <= K2 eps S / T.
BOUNDS = {"float64": (128.0, 1.0), "float32": (192.0, 24.0)}


def test_every_core_case_is_found(source_dir):
    assert len(core_cases(source_dir)) >= 14


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_qsmf_matches_the_papers_algorithm(source_dir, dtype):
    worst = {}
    for path in core_cases(source_dir):
        F, alpha, T, x10, x20, variable, rows = read_core(path)
        u, dt, r1, r2 = rows.T
        kinds = [qsmf.Filter(F, alpha, T, dtype=dtype, x0=x10, v0=x20)]
        if alpha == 1.0:
            kinds.append(qsmf.EsdsBe(F, T, dtype=dtype, x0=x10, v0=x20))
        for f in kinds:
            x1, x2 = f(u, dt if variable else None)
            assert f.rejected == 0
            eps = float(np.finfo(dtype).eps)
            S = max(abs(x10), np.abs(u).max(), np.abs(r1).max(), 1e-300)
            e1 = np.abs(x1.astype(np.float64) - r1).max() / (eps * S)
            e2 = np.abs(x2.astype(np.float64) - r2).max() / (eps * S / dt.min())
            K1, K2 = BOUNDS[dtype]
            name = os.path.basename(path)
            assert e1 <= K1 and e2 <= K2, f"{name} {type(f).__name__}: {e1:.2f}, {e2:.2f}"
            worst[name] = (round(e1, 2), round(e2, 2))
    print(dtype, "max |dx1| / (eps S), max |dx2| / (eps S / T):", worst)


def test_step_u_T_is_step_u(source_dir):
    """step(u, dt) with dt == T gives step(u)'s bits (the core's promise), through the module."""
    for path in core_cases(source_dir):
        F, alpha, T, x10, x20, _, rows = read_core(path)
        u = rows[:, 0]
        for dtype in ("float64", "float32"):
            a = qsmf.Filter(F, alpha, T, dtype=dtype, x0=x10, v0=x20)
            b = qsmf.Filter(F, alpha, T, dtype=dtype, x0=x10, v0=x20)
            ya = a(u)
            yb = b(u, np.full(len(u), T))
            assert np.array_equal(ya[0], yb[0]) and np.array_equal(ya[1], yb[1]), path


# ---- comparators: tests/core/comparators/golden/*.txt ---------------------------------------------

def load(source_dir, name):
    path = os.path.join(source_dir, "tests/core/comparators/golden", name)
    rows = []
    with open(path) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                rows.append([float(v) for v in line.split()])
    return np.array(rows[0]), np.array(rows[1:])


@pytest.mark.parametrize("stem,cls", [("esds_euler", qsmf.EsdsEuler), ("esds_rk4", qsmf.EsdsRk4)])
def test_esds_bit_exact_against_python_integrations(source_dir, stem, cls):
    for i in range(3):
        (F, T), rows = load(source_dir, f"{stem}_{i}.txt")
        x1, x2 = cls(F, T, x0=0.0, v0=0.0)(rows[:, 0])  # "from rest at 0"
        assert np.array_equal(x1, rows[:, 1]) and np.array_equal(x2, rows[:, 2]), f"case {i}"


def test_butterworth_matches_scipy(source_dir):
    for i in range(6):
        p, rows = load(source_dir, f"butterworth_{i}.txt")
        fc, T, b0 = p[0], p[1], p[2]
        u = rows[:, 0]
        scale = np.abs(u).max()
        d = qsmf.Butterworth(fc, T, x0=0.0, v0=0.0)
        y, _ = d(u)
        assert np.abs(y - rows[:, 1]).max() <= 1e-11 * scale, f"case {i}"
        k = d.coeffs
        tol_b = 1e-15 / (4.0 * b0)
        for j, name in enumerate(["b0", "b1", "b2", "a1", "a2"]):
            tol = (tol_b if j < 3 else 1e-15) * abs(p[2 + j])
            assert abs(k[name] - p[2 + j]) <= tol, f"case {i} {name}"
        y32, _ = qsmf.Butterworth(fc, T, dtype="float32", x0=0.0, v0=0.0)(u)
        bound = scale * 2.0 ** -24 * (8.0 + 1.0 / (4.0 * b0))
        assert np.abs(y32.astype(np.float64) - rows[:, 2]).max() <= bound, f"case {i}"


def test_butterworth_q16_16_bit_exact_against_the_integer_model(source_dir):
    checked = 0
    for i in range(7):
        p, rows = load(source_dir, f"butterworth_fixed_{i}.txt")
        fc, T, frac, bits, saturations = p[:5]
        if (frac, bits) != (16, 32):
            continue  # Q<int16_t, 12> cases: a format the module does not offer
        checked += 1
        f = qsmf.Butterworth(fc, T, dtype="q16_16", x0=0.0, v0=0.0)
        assert [f.coeffs[n] for n in ("b0", "b1", "b2", "a1", "a2")] == [int(c) for c in p[5:10]]
        y, _ = f(rows[:, 0] / 65536.0)
        assert np.array_equal(y * 65536.0, rows[:, 1]), f"case {i}"
        assert f.saturated == int(saturations)
    assert checked >= 4


@pytest.mark.parametrize("N", [1, 3, 5, 9, 21])
def test_median_equals_numpy_median(source_dir, N):
    (n, T), rows = load(source_dir, f"median_{N}.txt")
    assert n == N
    # Window pre-filled with u[0]: the module's start at the first sample.
    y, _ = qsmf.median(rows[:, 0], N, T)
    assert np.array_equal(y, rows[:, 1])
    y32, _ = qsmf.median(rows[:, 0], N, T, dtype="float32")
    assert np.array_equal(y32, rows[:, 1].astype(np.float32))


@pytest.mark.parametrize("N", [9, 21])
def test_median_q16_16_exact(source_dir, N):
    (n, T), rows = load(source_dir, f"median_q16_{N}.txt")
    y, _ = qsmf.median(rows[:, 0] / 65536.0, N, T, dtype="q16_16")
    assert np.array_equal(y * 65536.0, rows[:, 1])


@pytest.mark.parametrize("dtype,rel", [("float64", (1e-12, 1e-10, 1e-9)),
                                       ("float32", (1e-6, 1e-5, 1e-4))])
def test_one_euro_matches_the_papers_pseudocode(source_dir, dtype, rel):
    for i in range(4):
        (min_cutoff, beta, d_cutoff, T), rows = load(source_dir, f"one_euro_{i}.txt")
        u, x, speed = rows.T
        f = qsmf.OneEuro(T, min_cutoff, beta, d_cutoff, dtype=dtype)  # starts at u[0], at rest
        y, dy = f(u)
        d = np.diff(np.r_[u[0], x]) / T  # the reference output's backward difference
        assert np.abs(y - x).max() <= rel[0] * np.abs(u).max(), f"case {i}"
        assert np.abs(dy - d).max() <= rel[2] * np.abs(d).max(), f"case {i}"
        assert abs(f.state["speed"] - speed[-1]) <= rel[1] * np.abs(speed).max(), f"case {i}"
