"""Issue 23's prototypes for the velocity on impulsive classes, each at its oracle (a grid that
sees the truth, coarse then refined twice) on the validation's recordings, x2 RMSE over the
better of the qsmf-x2 oracle and the Kalman oracle (rows.csv of the C++ validation), median over
the seeds (docs/tuning.md, "The gated stage"):
  build/ci/bin/qsmf-tune-validate --seeds 12 --markdown --estimators --rows out/rows.csv
  build/ci/bin/qsmf-tune-validate --seeds 12 --class CLASS --objective value --write-recordings out/rec
  /usr/bin/python3 velocity_oracles.py out/rows.csv out/rec CLASS[,CLASS] [SEEDS] [ESTIMATORS]
The estimators (velocity_estimators.py; c in decades from the x2 oracle's, Lambda = ratio T^2):
  x2             qsmf's own x2 (a check against the C++ oracle)
  stage          qsmf, then the steady-state Kalman filter on x1 (VelocityStage; a check)
  stage_noclamp  the same, the Kalman filter coasting where qsmf's step was clamped
  kf_gate        a time-varying CV Kalman filter on u, the update skipped where |innovation| >
                 k sqrt(S) (a chi-square gate), coasting; kf_gate_n: at most M refusals in a row
  kf_mask        the same fed by the truth's mask (|u - truth| > 5 sigma refused): a bound
  kf_qres        the Kalman filter on u where |u - x1| <= G sigma (qsmf's residual), coasting;
                 kf_qres_n: at most M refusals in a row
  kf_x1_R        the Kalman filter on x1, R = sigma^2 (1 + w ((u - x1) / sigma)^2) per sample
  kf_u_R         the same on u
sigma is a robust estimate from the second differences of u."""
import csv
import itertools
import sys

import numpy as np

from velocity_estimators import AlphaBeta, KalmanTV, Qsmf, load, robust_sigma

FINE_ALPHAS = [1, 1.25, 1.5, 2, 2.5, 3, 4, 5, 6, 8]


def qsmf_traj(u, c, a):
    f = Qsmf(c, a)
    X1 = np.empty((len(u), len(c)))
    CL = np.empty((len(u), len(c)), bool)
    for k, x in enumerate(u):
        X1[k], CL[k] = f.step(x)
    return X1, CL


class Acc:
    def __init__(self, n, m, T, truth_d):
        self.f = int(np.ceil(0.1 * n))
        self.s = np.zeros(m)
        self.cnt = n - self.f
        self.T, self.td = T, truth_d

    def add(self, k, v):
        if k >= self.f:
            e = v / self.T - self.td[k]
            self.s += e * e

    def rmse(self):
        return np.sqrt(self.s / self.cnt)


def run(name, rec, P):
    """P: dict of equal-length arrays (the combos). Returns the x2 RMSE of each."""
    u, truth, td, T, sigma, mask = rec
    n = len(u)
    m = len(next(iter(P.values())))
    acc = Acc(n, m, T, td)
    R = sigma * sigma
    if "c" in P:
        cfg = sorted(set(zip(P["c"], P["alpha"])))
        idx = {q: i for i, q in enumerate(cfg)}
        X1, CL = qsmf_traj(u, np.array([q[0] for q in cfg]), np.array([q[1] for q in cfg]))
        qi = np.array([idx[(c, a)] for c, a in zip(P["c"], P["alpha"])])
    if name == "x2":
        prev = X1[0, qi]
        for k in range(n):
            x = X1[k, qi]
            acc.add(k, x - prev if k else 0 * x)
            prev = x
        return acc.rmse()
    if name in ("stage", "stage_noclamp"):
        kf = AlphaBeta(P["lam"])
        for k in range(n):
            acc.add(k, kf.step(X1[k, qi], None if name == "stage" else ~CL[k, qi]))
        return acc.rmse()
    if name == "kf_gate":
        kf = KalmanTV(P["lam"], R, P["k"])
        for k in range(n):
            acc.add(k, kf.step(u[k]))
        return acc.rmse()
    if name == "kf_gate_n":
        kf = KalmanTV(P["lam"], R, P["k"], P["M"])
        for k in range(n):
            acc.add(k, kf.step(u[k]))
        return acc.rmse()
    if name == "kf_qres_n":
        kf = KalmanTV(P["lam"], R, np.inf, P["M"])
        G = P["G"] * sigma
        for k in range(n):
            acc.add(k, kf.step(u[k], accept=np.abs(u[k] - X1[k, qi]) <= G))
        return acc.rmse()
    if name == "kf_mask":
        kf = KalmanTV(P["lam"], R)
        for k in range(n):
            acc.add(k, kf.step(u[k], accept=np.broadcast_to(~mask[k], (m,))))
        return acc.rmse()
    if name == "kf_qres":
        kf = KalmanTV(P["lam"], R)
        G = P["G"] * sigma
        for k in range(n):
            acc.add(k, kf.step(u[k], accept=np.abs(u[k] - X1[k, qi]) <= G))
        return acc.rmse()
    if name in ("kf_x1_R", "kf_u_R"):
        kf = KalmanTV(P["lam"], R)
        w = P["w"]
        for k in range(n):
            x1 = X1[k, qi]
            Rk = R * (1 + w * ((u[k] - x1) / sigma) ** 2)
            acc.add(k, kf.step(x1 if name == "kf_x1_R" else u[k], R=Rk))
        return acc.rmse()
    raise ValueError(name)


# The estimators' dimensions: (name, coarse values); c is in decades from the x2 oracle's c.
LAMS = [l / 2 for l in range(-16, 6)]
QS = [("e", [j / 3 for j in range(-3, 13)]), ("alpha", [1, 2, 4, 8])]
DIMS = {
    "x2": QS,
    "stage": QS + [("l", LAMS)],
    "stage_noclamp": QS + [("l", LAMS)],
    "kf_gate": [("l", [l / 4 for l in range(-32, 12)]), ("k", [2, 2.5, 3, 4, 5, 6, 8, np.inf])],
    "kf_gate_n": [("l", [l / 4 for l in range(-32, 12)]), ("k", [2, 2.5, 3, 4, 5, 6, 8]),
                  ("M", [1, 2, 3, 5, 8, 13, 20])],
    "kf_qres_n": QS + [("l", LAMS), ("G", [2, 3, 5, 8, 15, 30]), ("M", [2, 5, 13])],
    "kf_mask": [("l", [l / 8 for l in range(-64, 24)])],
    "kf_qres": QS + [("l", LAMS), ("G", [2, 3, 5, 8, 15, 30])],
    "kf_x1_R": QS + [("l", LAMS), ("w", [0.01, 0.1, 1, 10, 100])],
    "kf_u_R": QS + [("l", LAMS), ("w", [0.01, 0.1, 1, 10, 100])],
}
STEP = {"e": 1 / 3, "l": 0.5}  # coarse spacing of the continuous dimensions (decades)
LISTS = {"k": [1.5, 2, 2.5, 3, 3.5, 4, 5, 6, 8, np.inf], "G": [1.5, 2, 2.5, 3, 4, 5, 6, 8, 11, 15, 20, 30, 50],
         "w": [0.003, 0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30, 100, 300], "alpha": FINE_ALPHAS,
         "M": [1, 2, 3, 4, 5, 6, 8, 10, 13, 16, 20, 30]}


def combos(c0, dims, T):
    names = [d[0] for d in dims]
    pts = list(itertools.product(*[d[1] for d in dims]))
    P = {}
    for i, nm in enumerate(names):
        col = np.array([p[i] for p in pts], float)
        if nm == "e":
            P["c"] = c0 * 10.0 ** col
        elif nm == "l":
            P["lam"] = 10.0 ** col
        else:
            P[nm] = col
    return pts, P


def neighbours(lst, x):
    i = min(range(len(lst)), key=lambda j: abs(np.log(lst[j] / x)) if np.isfinite(lst[j]) and np.isfinite(x) else (0 if lst[j] == x else 99))
    return lst[max(0, i - 1): i + 2]


def oracle(name, rec, c0, T):
    dims = DIMS[name]
    pts, P = combos(c0, dims, T)
    r = run(name, rec, P)
    b = int(np.nanargmin(r))
    best, best_r = pts[b], r[b]
    for _ in range(2):  # two refinements: +-1 coarse step at a quarter, then at a sixteenth
        fine = []
        for (nm, _), x in zip(dims, best):
            if nm in STEP:
                s = STEP[nm] / (4 if _ == 0 else 16)
                fine.append((nm, [x + j * s for j in range(-4, 5)]))
            else:
                fine.append((nm, neighbours(LISTS[nm], x) if _ == 0 else [x]))
        pts, P = combos(c0, fine, T)
        r = run(name, rec, P)
        b = int(np.nanargmin(r))
        if r[b] < best_r:
            best, best_r = pts[b], r[b]
    return best_r, best


def main():
    rows = {(r["class"], r["seed"]): r for r in csv.DictReader(open(sys.argv[1]))}
    recdir, classes = sys.argv[2], sys.argv[3].split(",")
    seeds = [int(s) for s in sys.argv[4].split(",")] if len(sys.argv) > 4 else list(range(1, 13))
    names = sys.argv[5].split(",") if len(sys.argv) > 5 else list(DIMS)
    for cl in classes:
        ratios = {n: [] for n in names}
        for sd in seeds:
            row = rows[(cl, str(sd))]
            u, truth, td, T = load(f"{recdir}/{cl}-{sd}.csv")
            sigma = robust_sigma(u)
            mask = np.abs(u - truth) > 5 * sigma
            rec = (u, truth, td, T, sigma, mask)
            c0 = float(row["oracle2_F"]) * T * T
            den = min(float(row["oracle2_rmse2"]), float(row["oracle_kalman_rmse2"]))
            out = [f"{cl} {sd} den={den:.5g} x2or={float(row['oracle2_rmse2'])/den:.3f} stageor_cpp={float(row['oracle_stage_rmse2'])/den:.3f}"]
            for nm in names:
                r, at = oracle(nm, rec, c0, T)
                ratios[nm].append(r / den)
                out.append(f"{nm}={r/den:.3f}@{','.join('%.3g' % x for x in at)}")
            print(" ".join(out), flush=True)
        print(f"MEDIAN {cl} " + " ".join(f"{n}={np.median(ratios[n]):.3f}" for n in names), flush=True)


if __name__ == "__main__":
    main()
