#!/usr/bin/python3
"""The worked example's figure (docs/dbc.md): both wheel speeds as recorded, as qsmf-node
published them, and the truth the sim started from.

Reads, from DIR (the commands in docs/dbc.md write them there):
  wheel-left.trace.csv, wheel-right.trace.csv  qsmf-sim's traces (t, truth)
  recorded.log                                 the bus as make_log.py wrote it
  filtered.log                                 what qsmf-node --replay published
  filtered.dbc                                 what qsmf-node --emit-dbc wrote
and decodes both logs with python3-canmatrix (the recorded one with diffdrive.dbc beside this
script, the node's output with the DBC the node emitted), so the figure shows what any DBC tool
reads from the two logs. Prints the RMS error of raw and filtered speeds against the truth.
Usage: plot_diffdrive.py DIR OUT.png
"""
import csv
import logging
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

logging.disable(logging.WARNING)  # canmatrix warns about formats it cannot import (ldf, ...)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def read_log(path, db):
    """{message name: [(t, {signal: value})]} for the frames db describes."""
    out = {}
    for line in open(path):
        if not line.startswith("("):
            continue
        stamp, _, frame = line.split()[:3]
        t = float(stamp[1:-1])
        ident, data = frame.split("#", 1)
        fd = data.startswith("#")
        data = data[2:] if fd else data
        fr = db.frame_by_id(canmatrix.ArbitrationId(int(ident, 16), extended=len(ident) == 8))
        if fr is None:
            continue
        dec = fr.decode(bytearray(bytes.fromhex(data)))
        out.setdefault(fr.name, []).append((t, {k: float(v.phys_value) for k, v in dec.items()}))
    return out


def truth(path):
    t, y = [], []
    with open(path) as f:
        for r in csv.DictReader(f):
            t.append(float(r["t"]))
            y.append(float(r["truth"]))
    return np.array(t), np.array(y)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    d, png = sys.argv[1], sys.argv[2]
    rec = read_log(os.path.join(d, "recorded.log"), canmatrix.formats.loadp_flat(os.path.join(HERE, "diffdrive.dbc")))
    out = read_log(os.path.join(d, "filtered.log"), canmatrix.formats.loadp_flat(os.path.join(d, "filtered.dbc")))
    t0 = rec["WheelSpeeds"][0][0] - 0.0004  # the recording starts 0.4 ms after the sim's t = 0
    wheels = [
        ("left", "LeftSpeed", "leftOut", "Value", "wheel-left.trace.csv"),
        ("right", "RightSpeed", "RightWheelFiltered", "Speed", "wheel-right.trace.csv"),
    ]
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), gridspec_kw=dict(width_ratios=[2.2, 1]))
    zoom = (2.6, 3.6)
    for row, (name, sig, out_msg, out_sig, trace) in enumerate(wheels):
        tt, yt = truth(os.path.join(d, trace))
        tr = np.array([t - t0 for t, _ in rec["WheelSpeeds"]])
        yr = np.array([s[sig] for _, s in rec["WheelSpeeds"]])
        tf = np.array([t - t0 for t, _ in out[out_msg]])
        yf = np.array([s[out_sig] for _, s in out[out_msg]])
        raw_err = yr - np.interp(tr, tt, yt)
        filt_err = yf - np.interp(tf, tt, yt)
        print(f"{name} wheel: {len(yr)} frames recorded, {len(yf)} outputs; RMS error against the truth: "
              f"recorded {np.sqrt(np.mean(raw_err ** 2)):.3f} rad/s, qsmf-node {np.sqrt(np.mean(filt_err ** 2)):.3f} rad/s; "
              f"max |error| recorded {np.max(np.abs(raw_err)):.2f}, qsmf-node {np.max(np.abs(filt_err)):.2f}")
        for col, (lo, hi) in enumerate([(tt[0], tt[-1]), zoom]):
            ax = axes[row][col]
            m = (tr >= lo) & (tr <= hi)
            ax.plot(tr[m], yr[m], ".", color="0.55", ms=2.5 if col == 0 else 4, label=f"recorded {sig} (WheelSpeeds 0x120)")
            mt = (tt >= lo) & (tt <= hi)
            ax.plot(tt[mt], yt[mt], color="k", lw=0.8, label="truth (qsmf-sim)")
            mf = (tf >= lo) & (tf <= hi)
            ax.plot(tf[mf], yf[mf], color="#d62728", lw=1.4, label=f"qsmf-node: {out_msg}.{out_sig}")
            ax.set_xlim(lo, hi)
            ax.grid(alpha=0.3)
            if col == 0:
                ax.set_ylabel(f"{name} wheel, rad/s")
                ax.axvspan(*zoom, color="0.9", zorder=0)
                ax.legend(loc="upper right", fontsize=8)
            if row == 1:
                ax.set_xlabel("time, s" + (" (zoom)" if col else ""))
    fig.suptitle("diff-drive robot: wheel speeds from a recorded bus, filtered by qsmf-node from its DBC "
                 "(F = 200 rad/s², α = 4, T = 10 ms)", fontsize=10)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    main()
