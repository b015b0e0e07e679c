"""Prototype velocity estimators for issue 23's impulsive classes (velocity_oracles.py), in
numpy, vectorised over candidates: every array argument is one value per candidate.
Units: v per sample internally; velocity = v / T. Kalman: CV model, piecewise-constant white
acceleration, Q = Lambda^2 R [[1/4, 1/2], [1/2, 1]] (Kalata's index Lambda = ratio T^2)."""
import numpy as np

EPS = np.finfo(float).eps


def load(path):
    d = np.genfromtxt(path, delimiter=",", names=True)
    t = d["t"]
    return d["u"], d["truth"], d["truth_d"], float(np.median(np.diff(t)))


def rmse_after_warmup(y, truth):
    n = len(truth)
    f = int(np.ceil(0.1 * n))
    return np.sqrt(np.mean((y[f:] - truth[f:, None]) ** 2, axis=0))


def robust_sigma(u):
    d2 = np.diff(u, 2)
    return 1.4826 * np.median(np.abs(d2 - np.median(d2))) / np.sqrt(6.0)


def kalata(lam):
    s = 2 * lam / (np.sqrt(lam * lam + 8 * lam) + lam)
    return s * (2 - s), 2 * s * s


class Qsmf:
    """qsmf's step (filter.hpp) for candidate arrays c = F T^2, alpha."""

    def __init__(self, c, alpha):
        self.c = np.asarray(c, float)
        self.ac = self.c * np.asarray(alpha, float)
        self.x1 = None
        self.v = np.zeros_like(self.c)

    def step(self, u):
        """Returns (x1, clamped) after sample u."""
        if self.x1 is None:
            self.x1 = np.full_like(self.c, u)
            return self.x1, np.zeros(self.c.shape, bool)
        c, ac, v = self.c, self.ac, self.v
        d = self.x1 - u
        ad = np.abs(d)
        m = np.where(ad <= 8 * EPS * c, -ad, c - np.sqrt(2 * c) * np.sqrt(0.5 * c + ad))
        pos = d > 0
        # d > 0: v > c -> v - min(v, ac) (braking, clamped); else clamp m to [v - c, v + ac]
        lo_p, hi_p = v - c, v + ac
        vp = np.where(v > c, v - np.minimum(v, ac), np.clip(m, lo_p, hi_p))
        cp = (v > c) | (m < lo_p) | (m > hi_p)
        lo_n, hi_n = v - ac, v + c
        vn_ = np.where(v < -c, v - np.maximum(v, -ac), np.clip(-m, lo_n, hi_n))
        cn = (v < -c) | (-m < lo_n) | (-m > hi_n)
        vn = np.where(pos, vp, vn_)
        clamped = np.where(pos, cp, cn)
        self.x1 = self.x1 + vn
        self.v = vn
        return self.x1, clamped


class AlphaBeta:
    """Steady-state alpha-beta (KalmanCV) with Kalata's gains; update or coast."""

    def __init__(self, lam):
        self.a, self.b = kalata(np.asarray(lam, float))
        self.x = None
        self.v = np.zeros_like(self.a)

    def step(self, y, accept=None):
        if self.x is None:
            self.x = np.broadcast_to(np.asarray(y, float), self.a.shape).copy()
            return self.v
        p = self.x + self.v
        r = y - p
        if accept is None:
            self.x = p + self.a * r
            self.v = self.v + self.b * r
        else:
            self.x = np.where(accept, p + self.a * r, p)
            self.v = np.where(accept, self.v + self.b * r, self.v)
        return self.v


class KalmanTV:
    """Time-varying CV Kalman filter (P tracked), started at the ungated steady state; R per
    sample (scalar or array); innovation gate |r| <= k sqrt(S) (k = inf: none) and an external
    accept mask; a refused sample coasts (prediction only, P grows)."""

    def __init__(self, lam, R, k=np.inf, max_coast=np.inf):
        lam = np.asarray(lam, float)
        self.k = np.asarray(k, float)
        self.max_coast = np.asarray(max_coast, float)  # after this many refusals in a row: accept
        shape = np.broadcast(lam, self.k, self.max_coast).shape
        self.run = np.zeros(shape)
        self.q = np.broadcast_to(lam * lam * R, shape)
        self.R0 = R
        a, b = kalata(np.broadcast_to(lam, shape))
        q1 = lam * lam  # unit R
        # the steady state's predicted covariance (unit R) from Kalata's gains
        self.P11 = a / (1 - a) * R
        self.P12 = b / (1 - a) * R
        self.P22 = ((a * b + b * b) / (1 - a) - np.broadcast_to(q1, shape) / 2) * R
        self.x = None
        self.v = np.zeros(shape)

    def step(self, y, R=None, accept=None):
        R = self.R0 if R is None else R
        if self.x is None:
            self.x = np.broadcast_to(np.asarray(y, float), self.v.shape).copy()
            return self.v
        x = self.x + self.v  # predicted (P already predicted)
        P11, P12, P22 = self.P11, self.P12, self.P22
        r = y - x
        S = P11 + R
        ok = np.abs(r) <= self.k * np.sqrt(S)
        if accept is not None:
            ok = ok & accept
        ok = ok | (self.run >= self.max_coast)
        self.run = np.where(ok, 0, self.run + 1)
        K1, K2 = P11 / S, P12 / S
        x = np.where(ok, x + K1 * r, x)
        v = np.where(ok, self.v + K2 * r, self.v)
        n11 = np.where(ok, (1 - K1) * P11, P11)
        n12 = np.where(ok, (1 - K1) * P12, P12)
        n22 = np.where(ok, P22 - K2 * P12, P22)
        q = self.q
        self.P11 = n11 + 2 * n12 + n22 + q / 4
        self.P12 = n12 + n22 + q / 2
        self.P22 = n22 + q
        self.x, self.v = x, v
        return self.v
