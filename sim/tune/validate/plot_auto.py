#!/usr/bin/python3
"""AutoFilter's live F over time on the changing recordings, beside each regime's own best fixed F.

    sim/tune/validate/plot_auto.py TRACE.csv OUT.png [--seed S]

TRACE.csv is qsmf-auto-validate --part changing --trace TRACE.csv (docs/tuning.md, "Self-tuning").
One panel per class: the live F as a step line (log scale), the regimes' best fixed F (at
AutoFilter's alpha) as dashed segments over the samples each regime is judged on.
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    seed = "1"
    if "--seed" in argv:
        seed = argv[argv.index("--seed") + 1]
        args = [a for a in args if a != seed]
    if len(args) != 2:
        sys.exit(__doc__)
    live = defaultdict(list)
    best = defaultdict(list)
    with open(args[0], newline="") as f:
        for row in csv.DictReader(f):
            if row["seed"] != seed:
                continue
            if row["kind"] == "live":
                live[row["class"]].append((float(row["t0"]), float(row["F"])))
            else:
                best[row["class"]].append((float(row["t0"]), float(row["t1"]), float(row["F"])))
    if not live:
        sys.exit(f"plot_auto.py: no rows of seed {seed} in {args[0]}")
    classes = list(live)
    fig, axes = plt.subplots(len(classes), 1, figsize=(9, 2.1 * len(classes)), sharex=True)
    for ax, c in zip(axes, classes):
        ts, Fs = zip(*live[c])
        end = max(t1 for _, t1, _ in best[c]) if best[c] else ts[-1]
        ax.step(list(ts) + [end], list(Fs) + [Fs[-1]], where="post", label="AutoFilter F")
        for i, (t0, t1, F) in enumerate(best[c]):
            ax.plot([t0, t1], [F, F], "k--", lw=1, label="regime's best fixed F" if i == 0 else None)
        ax.set_yscale("log")
        ax.set_ylabel("F")
        ax.set_title(c, fontsize=9, loc="left")
    axes[0].legend(fontsize=8, loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(args[1], dpi=90)
    print(f"wrote {args[1]}")


if __name__ == "__main__":
    main(sys.argv)
