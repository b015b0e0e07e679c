#!/usr/bin/python3
"""The objective derivative's reference of qsmf::AutoFilter (detail/derivative_reference.hpp),
independently: the slope at t = 0 of the least-squares quadratic through block means at the offsets
t = 2..16 (numpy's lstsq on the design matrix, not the header's Cramer's rule). Prints its weights
and sum w^2, which test_auto_filter_derivative.cpp holds as golden values.

  /usr/bin/python3 tests/core/reference/derivative_reference.py
"""
import numpy as np

t = np.arange(2, 10, dtype=float)
X = np.vander(t, 3, increasing=True)  # 1, t, t^2
# Row 1 of the pseudo-inverse: the weights of c1 = the slope at 0.
w = np.linalg.pinv(X)[1]
assert abs(w.sum()) < 1e-12 and abs((w * t).sum() - 1) < 1e-12 and abs((w * t * t).sum()) < 1e-12
print("weights", " ".join(f"{x:.17g}" for x in w))
print(f"w2 {np.sum(w * w):.17g}")
print(f"b3 {np.sum(w * t**3) / 6:.17g}")
