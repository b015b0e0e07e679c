#!/usr/bin/python3
"""Figures like the paper's from qsmf-sim's trace CSVs (Debian's python3-matplotlib).

usage: plot_traces.py OUT_DIR_OF_QSMF_SIM [--png-dir DIR] [--scenario NAME ...] [--small]

For every <name>.trace.csv: <name>.png with (a) the input, the truth and every filter's output,
(b) a zoomed view (the scenario's zoom window, read from table-free metadata: the zoom.csv that
qsmf-sim writes, else the middle tenth), (c) the derivative outputs against the true derivative,
for step-like scenarios (d) the x1-x2 phase portrait of qsmf, ESDS-BE and ESDS-Euler, and, where
the trace has a filter that chooses its own F (qsmf-auto's column F_qsmf-auto), (e) that F over
time.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# One style per filter, so every figure reads the same way.
STYLE = {
    "qsmf": dict(color="#d62728", lw=1.6, zorder=5),
    "qsmf-truthF": dict(color="#d62728", lw=1.0, ls="--"),  # the comparators' qsmf, alpha = 4
    "qsmf-tuned": dict(color="#e377c2", lw=1.0),  # beside a scenario's own F
    "ESDS-BE": dict(color="#1f77b4", lw=1.0),
    "ESDS-Euler": dict(color="#9467bd", lw=1.0),
    "BWF": dict(color="#2ca02c", lw=1.0),
    "BWF-s": dict(color="#2ca02c", lw=1.0, ls="--"),
    "median": dict(color="#ff7f0e", lw=0.7, alpha=0.7),
    "1euro": dict(color="#8c564b", lw=0.8, alpha=0.8),
    "qsmf-auto": dict(color="#17becf", lw=1.0),
}
SKIP = ("qsmf-f32", "qsmf-q16", "qsmf-wire")  # identical to qsmf at plot resolution
# Derivative panel: the filters whose derivative is a state of the filter, plus BWF for reference
# (median's and 1-euro's are differences of their outputs and would cover everything).
DERIV = ("qsmf", "qsmf-truthF", "ESDS-BE", "ESDS-Euler", "BWF", "qsmf-HIL", "qsmf-replay")


def style(name):
    for k, v in STYLE.items():
        if name == k or (k == "median" and name.startswith("median-")):
            return v
    return dict(lw=0.8)


def load(path):
    with open(path) as f:
        head = next(csv.reader(f))
    data = np.genfromtxt(path, delimiter=",", skip_header=1)
    if data.ndim == 1:
        data = data[None, :]
    return {h: data[:, i] for i, h in enumerate(head)}


def read_meta(out_dir):
    meta = {}
    p = os.path.join(out_dir, "meta.csv")
    if os.path.exists(p):
        with open(p) as f:
            for row in csv.DictReader(f):
                meta[row["scenario"]] = row
    return meta


def filters(d):
    return [k[2:] for k in d if k.startswith("y_") and k[2:] not in SKIP]


def plot_one(name, d, meta, png, small):
    t, u = d["t"], d["u"]
    truth = d.get("truth")
    has_truth = truth is not None and not np.all(np.isnan(truth))
    m = meta.get(name, {})
    z0, z1 = float(m.get("zoom_t0", 0) or 0), float(m.get("zoom_t1", 0) or 0)
    if not z1 > z0:
        z0, z1 = t[0] + 0.45 * (t[-1] - t[0]), t[0] + 0.55 * (t[-1] - t[0])
    units = m.get("units", "")
    step_like = name in ("step", "disturbed-steps")
    tuned = [k[2:] for k in d if k.startswith("F_")]  # the filters that choose their own F
    rows = (4 if step_like else 3) + (1 if tuned else 0)
    fig, ax = plt.subplots(rows, 1, figsize=(9, 2.6 * rows) if not small else (7, 2.0 * rows))
    fl = filters(d)

    def draw(a, lo, hi, deriv=False):
        sel = (t >= lo) & (t <= hi)
        if not deriv:
            a.plot(t[sel], u[sel], color="0.75", lw=0.6, label="input", zorder=1)
        ref = d.get("truth_d" if deriv else "truth")
        if ref is not None and has_truth:
            a.plot(t[sel], ref[sel], color="k", lw=1.0, ls=":", label="truth", zorder=6)
        for f in fl:
            if deriv and f not in DERIV:
                continue
            a.plot(t[sel], d[("dy_" if deriv else "y_") + f][sel], label=f, **style(f))
        a.grid(alpha=0.3)
        a.set_xlim(lo, hi)

    draw(ax[0], t[0], t[-1])
    # Keep the impulses from setting the scale: limits from the truth and qsmf's output.
    core = np.concatenate([v for v in (truth if has_truth else None, d["y_qsmf"]) if v is not None])
    core = core[np.isfinite(core)]
    lo, hi = np.min(core), np.max(core)
    pad = 0.25 * (hi - lo if hi > lo else 1.0)
    ax[0].set_ylim(lo - pad, hi + pad)
    ax[0].set_title(f"{name}: input, truth and outputs" + (f" [{units}]" if units else ""), fontsize=10)
    handles, labels = ax[0].get_legend_handles_labels()
    ncol = min(len(labels), 6 if small else 8)  # more entries: more legend rows, not a wider one
    legend_rows = -(-len(labels) // ncol)
    fig.legend(handles, labels, loc="upper center", ncol=ncol, fontsize=7, frameon=False)
    draw(ax[1], z0, z1)
    sel = (t >= z0) & (t <= z1)
    zc = np.concatenate([v[sel] for v in ([truth] if has_truth else []) + [d["y_qsmf"], d["y_BWF"]] if v is not None])
    zc = zc[np.isfinite(zc)]
    zl, zh = np.min(zc), np.max(zc)
    zp = 0.3 * (zh - zl if zh > zl else 1.0)
    ax[1].set_ylim(zl - zp, zh + zp)
    ax[1].set_title(f"zoom {z0:g}-{z1:g} s", fontsize=10)
    draw(ax[2], z0, z1, deriv=True)
    dc = np.concatenate([d["dy_qsmf"][sel]] + ([d["truth_d"][sel]] if has_truth else []))
    dc = dc[np.isfinite(dc)]
    dl, dh = np.min(dc), np.max(dc)
    dp = 0.5 * (dh - dl if dh > dl else 1.0)
    ax[2].set_ylim(dl - dp, dh + dp)
    ax[2].set_title("derivative outputs (qsmf/ESDS: x2; BWF: difference) in the zoom window", fontsize=10)
    ax[2].set_xlabel("t [s]")
    if step_like:
        a = ax[3]
        for f in ("qsmf", "ESDS-BE", "ESDS-Euler"):
            if "y_" + f in d:
                a.plot(d["y_" + f][sel], d["dy_" + f][sel], label=f, **style(f))
        a.set_xlabel("x1")
        a.set_ylabel("x2")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
        a.set_title("phase portrait x1-x2 in the zoom window", fontsize=10)
    if tuned:
        a = ax[-1]
        for f in tuned:
            a.semilogy(t, d["F_" + f], label=f, **style(f))
        a.set_xlim(t[0], t[-1])
        a.set_xlabel("t [s]")
        a.grid(alpha=0.3, which="both")
        a.set_title("the F it chooses over time (" + ", ".join(tuned) + ")", fontsize=10)
    top = (0.96 if not small else 0.95) - (0.02 if not small else 0.03) * (legend_rows - 1)
    fig.tight_layout(rect=(0, 0, 1, top))
    fig.savefig(png, dpi=80 if small else 110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--png-dir")
    ap.add_argument("--scenario", nargs="*")
    ap.add_argument("--small", action="store_true", help="small PNGs for the README")
    a = ap.parse_args()
    png_dir = a.png_dir or a.out_dir
    os.makedirs(png_dir, exist_ok=True)
    meta = read_meta(a.out_dir)
    names = a.scenario or sorted(f[: -len(".trace.csv")] for f in os.listdir(a.out_dir) if f.endswith(".trace.csv"))
    if not names:
        sys.exit(f"plot_traces.py: no *.trace.csv in {a.out_dir} (run qsmf-sim --out {a.out_dir} first)")
    for n in names:
        p = os.path.join(a.out_dir, n + ".trace.csv")
        if not os.path.exists(p):
            sys.exit(f"plot_traces.py: {p} does not exist")
        out = os.path.join(png_dir, n + ".png")
        plot_one(n, load(p), meta, out, a.small)
        print(out)


if __name__ == "__main__":
    main()
