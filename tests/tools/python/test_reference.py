"""qsmf.filter against an independent numpy evaluation of algorithm (21), written here from the
paper (x2 in units per second, x2* = sgn(d) (FT - sqrt(F^2 T^2 + 2F|d|)), the nested gsat of
(19), x1 = T x2 + x1) and vectorized over a batch of channels, each with its own signal and its
own F, alpha and T. The core evaluates (21) multiplied through by T, so the two round
differently; they must agree within a few units of the signal's rounding unit eps * S.
"""
import numpy as np
import pytest

import qsmf


def gsat(a, z, b):
    """(19): b if z > b, a if z < a, z otherwise (a <= b)."""
    return np.where(z > b, b, np.where(z < a, a, z))


def reference21(u, F, alpha, T, dtype):
    """(21) for channels in rows: u[c, k], parameters per channel. Starts at (u[:, 0], 0), as
    qsmf.filter does without x0."""
    u = u.astype(dtype)
    F, alpha, T = (np.asarray(p, dtype=dtype) for p in (F, alpha, T))
    two = dtype(2)
    x1 = u[:, 0].copy()
    x2 = np.zeros_like(x1)
    out1 = np.empty_like(u)
    out2 = np.empty_like(u)
    for k in range(u.shape[1]):
        d = x1 - u[:, k]
        FT = F * T
        x2s = np.sign(d) * (FT - np.sqrt(FT * FT + two * F * np.abs(d)))          # (21a)
        x2 = x2 - gsat(gsat(-alpha * T * F, x2, -T * F), x2 - x2s,
                       gsat(T * F, x2, alpha * T * F))                          # (21b)
        x1 = T * x2 + x1                                                        # (21c)
        out1[:, k] = x1
        out2[:, k] = x2
    return out1, out2


def signals(rng, channels, n):
    """Steps, ramps, sines, Gaussian noise and impulses, of different sizes per channel."""
    t = np.arange(n)
    u = np.empty((channels, n))
    for c in range(channels):
        amp = 10.0 ** rng.uniform(-2, 3)
        kind = c % 4
        if kind == 0:
            base = np.where(t >= rng.integers(1, n // 2), amp, 0.0)
        elif kind == 1:
            base = amp * np.sin(2 * np.pi * t / rng.uniform(50, 400))
        elif kind == 2:
            base = amp * np.minimum(t / n * rng.uniform(1, 4), 1.0)
        else:
            base = np.cumsum(rng.normal(0, amp / 30, n))
        noisy = base + rng.normal(0, amp * 0.01, n)
        hits = rng.random(n) < 0.03
        noisy[hits] += rng.choice((-1, 1), hits.sum()) * amp * rng.uniform(0.2, 2.0, hits.sum())
        u[c] = noisy
    return u


# Measured over the 96 channels, against (21) evaluated in float64: median 0.45 (float64) eps S,
# largest 15.0 (a step channel with F = 18 |u|/s^2 and T = 0.27 ms: a bang-bang arc of ~600 samples,
# whose per-step roundings x1 sums). The bound is about twice that. A float32 filter is judged
# against the float64 evaluation too, and must be no less accurate than (21) evaluated literally in
# float32 (within 2x): on slow channels (T well below a millisecond) both drift 10^4 eps S from the
# float64 trajectory, because x1 = x1 + T x2 loses T x2's low bits every step, so a direct float32
# against float32 comparison would only measure which rounding each happens to make.
@pytest.mark.parametrize("dtype,bound", [(np.float64, 32.0), (np.float32, 32.0)])
def test_filter_matches_numpy_evaluation_of_21(dtype, bound):
    rng = np.random.default_rng(21)
    channels, n = 96, 800
    u = signals(rng, channels, n)
    # F from 1 to 10^4 units/s^2 relative to the signal, alpha from 1 to 10, T from 0.1 to 20 ms.
    scale = np.abs(u).max(axis=1)
    F = scale * 10.0 ** rng.uniform(0, 4, channels)
    alpha = rng.uniform(1, 10, channels)
    T = 10.0 ** rng.uniform(-4, np.log10(0.02), channels)
    # Rounded once to the filter's type, so that both sides see the same parameters and input.
    F, alpha, T = (p.astype(dtype).astype(np.float64) for p in (F, alpha, T))
    u = u.astype(dtype)
    r1, r2 = reference21(u.astype(np.float64), F, alpha, T, np.float64)
    l1, l2 = reference21(u, F, alpha, T, dtype)  # (21) literally in the filter's type
    eps = float(np.finfo(dtype).eps)
    worst1 = worst2 = 0.0
    for c in range(channels):
        x1, x2 = qsmf.filter(u[c], F[c], alpha[c], T[c], dtype=np.dtype(dtype).name)
        S = max(np.abs(u[c]).max(), np.abs(r1[c]).max())
        e1 = np.abs(x1.astype(np.float64) - r1[c]).max() / (eps * S)
        e2 = np.abs(x2.astype(np.float64) - r2[c]).max() / (eps * S / T[c])
        b1 = max(bound, 2 * np.abs(l1[c].astype(np.float64) - r1[c]).max() / (eps * S))
        b2 = max(bound, 2 * np.abs(l2[c].astype(np.float64) - r2[c]).max() / (eps * S / T[c]))
        worst1, worst2 = max(worst1, e1), max(worst2, e2)
        assert e1 <= b1 and e2 <= b2, (
            f"channel {c} (F={F[c]:.6g}, alpha={alpha[c]:.4g}, T={T[c]:.4g}): "
            f"|x1 - ref| = {e1:.2f} eps S (bound {b1:.1f}), "
            f"|x2 - ref| = {e2:.2f} eps S / T (bound {b2:.1f})")
    print(f"{np.dtype(dtype).name}: max |x1 - ref| = {worst1:.2f} eps S, "
          f"max |x2 - ref| = {worst2:.2f} eps S / T over {channels} channels")
    # The comparison is not vacuous: the two evaluations do round differently somewhere.
    assert worst1 > 0.0


def test_alpha_1_is_esds_be_and_21_settles_on_the_step():
    """(21) with alpha = 1 is (22) bit for bit, and a clean step is reached exactly: (u, 0)."""
    u = np.r_[np.zeros(10), np.ones(400)]
    a = qsmf.filter(u, 200, 1, 0.001)
    b = qsmf.esds_be(u, 200, 0.001)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    x1, x2 = qsmf.filter(u, 200, 4, 0.001)
    assert x1[-1] == 1.0 and x2[-1] == 0.0
