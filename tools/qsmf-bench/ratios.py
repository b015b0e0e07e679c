#!/usr/bin/env python3
"""Prints qsmf-bench's ratio tables, every ratio from ONE run (one JSON file), so that numerator
and denominator saw the same machine, load and clock:

  1. each filter against the Butterworth biquad of the same number type and channel layout
     (rows kind/type/1ch and kind/type/64ch);
  2. the channel bank (bank/type/Nch) against the one-square-root throughput floor
     (floor/type/Nch), N scalar Filters (filters/type/Nch) and the structure-of-arrays DF2T
     biquad bank (biquad_bank/type/Nch);
  3. one channel (qsmf/type/1ch/class, biquad/type/1ch/class) against the latency floor
     (latency_floor/type/1ch/class) on each input class.

Two measures, each with its ratio, both the MEDIAN over the run's repetitions:
  ns/sample   CPU time per (channel-)sample (Google Benchmark's timing);
  ticks       the fastest block of 16384 samples in TSC ticks per sample (tsc_min/sample): what
              a core of its own sees; the steadier of the two on a busy machine.

  build/<dir>/bin/qsmf-bench --benchmark_repetitions=5 --benchmark_min_time=0.2 \\
      --benchmark_out=bench.json --benchmark_out_format=json
  python3 tools/qsmf-bench/ratios.py bench.json [native.json ...] [--markdown] [--check]

Several files print one set of tables each. --check exits 1 unless, in every file, both measures
meet the bars: a float qsmf step (one channel) at most 3x a float biquad step; 64 float bank
lanes at most 3x the throughput floor (2.5x in a -march=native build, qsmf-bench-native); one
float or double channel at most 1.3x the latency floor on every input class.
"""
import json
import statistics
import sys

BIQUAD_BAR = 3.0
BANK_BAR = {"default": 3.0, "native": 2.5}
LATENCY_BAR = 1.3
BANK_KINDS = ("bank", "filters", "biquad_bank", "floor")


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" or b.get("error_occurred"):
            continue
        runs.setdefault(b.get("run_name", b["name"]), []).append(b)
    figures = {}
    for name, bs in runs.items():
        ns = statistics.median(1e9 / b["items_per_second"] for b in bs)
        ticks = statistics.median(b["tsc_min/sample"] for b in bs)
        figures[name] = (ns, ticks, len(bs))
    return data.get("context", {}), figures


def x(r):
    return "" if r is None else f"{r:.2f}x"


def ratio(figures, num, den):
    """(CPU-time ratio, ticks ratio) of two rows, or (None, None) if one is missing."""
    if num not in figures or den not in figures:
        return None, None
    return figures[num][0] / figures[den][0], figures[num][1] / figures[den][1]


def table(title, header, rows, markdown):
    print()
    print(f"## {title}" if markdown else f"-- {title}")
    if markdown:
        print("| " + " | ".join(header) + " |")
        print("|" + "|".join(["---"] + ["---:"] * (len(header) - 1)) + "|")
        for r in rows:
            print("| " + " | ".join(r) + " |")
    else:
        widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h)
                  for i, h in enumerate(header)]
        print("  ".join(h.ljust(w) if i == 0 else h.rjust(w)
                        for i, (h, w) in enumerate(zip(header, widths))))
        for r in rows:
            print("  ".join(c.ljust(w) if i == 0 else c.rjust(w)
                            for i, (c, w) in enumerate(zip(r, widths))))


def code(name, markdown):
    return f"`{name}`" if markdown else name


def figure(figures, name):
    ns, ticks, _ = figures[name]
    return f"{ns:.3f}", f"{ticks:.2f}"


def report(path, markdown):
    """Prints the tables of one run; returns the list of (bar, met) checks."""
    context, figures = load(path)
    ghz = float(context.get("tsc_ghz", "nan"))
    flags = context.get("qsmf_flags", "default")
    reps = max((n for _, _, n in figures.values()), default=0)
    load_avg = context.get("load_avg", [])
    load_avg = " ".join(f"{v:.1f}" for v in load_avg) if isinstance(load_avg, list) else str(load_avg)
    print(f"# {path}: qsmf-bench, flags {flags}, median of {reps} repetition(s); host "
          f"{context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs, TSC {ghz:.3f} GHz, "
          f"load average {load_avg}; {context.get('compiler', '?')}; {context.get('qsmf_build', '?')}")
    checks = []

    # 1. Against the Butterworth biquad of the same type and layout.
    rows = []
    for name in figures:
        parts = name.split("/")
        if len(parts) != 3 or parts[2] not in ("1ch", "64ch") or parts[0] in BANK_KINDS:
            continue
        r_ns, r_t = ratio(figures, name, f"butterworth/{parts[1]}/{parts[2]}")
        rows.append([code(name, markdown), *figure(figures, name), x(r_ns), x(r_t)])
    if rows:
        table("each filter / Butterworth (same type and channel layout)",
              ["benchmark", "ns/sample", "ticks", "/ bw (CPU)", "/ bw (ticks)"], rows, markdown)
        r_ns, r_t = ratio(figures, "qsmf/float/1ch", "butterworth/float/1ch")
        if r_ns is not None:
            met = r_ns <= BIQUAD_BAR and r_t <= BIQUAD_BAR
            checks.append((f"qsmf/float/1ch / butterworth/float/1ch: {r_ns:.2f}x (CPU time), "
                           f"{r_t:.2f}x (fastest block) <= {BIQUAD_BAR:g}x", met))

    # 2. The bank against the throughput floor, N Filters and the biquad bank.
    rows = []
    for ty in ("float", "double"):
        for n in sorted({int(k.split("/")[2][:-2]) for k in figures
                         if k.startswith(f"bank/{ty}/")}):
            floor = f"floor/{ty}/{n}ch"
            for kind in BANK_KINDS:
                name = f"{kind}/{ty}/{n}ch"
                if name not in figures:
                    continue
                r_ns, r_t = ratio(figures, name, floor)
                vs_bq = ratio(figures, name, f"biquad_bank/{ty}/{n}ch") if kind == "bank" else (None, None)
                rows.append([code(name, markdown), *figure(figures, name), x(r_ns), x(r_t),
                             x(vs_bq[0]), x(vs_bq[1])])
    if rows:
        table("channel bank, per channel-sample / the one-square-root floor",
              ["benchmark", "ns/ch-sample", "ticks", "/ floor (CPU)", "/ floor (ticks)",
               "bank / biquad bank (CPU)", "(ticks)"], rows, markdown)
        bar = BANK_BAR.get(flags, BANK_BAR["default"])
        r_ns, r_t = ratio(figures, "bank/float/64ch", "floor/float/64ch")
        if r_ns is not None:
            checks.append((f"bank/float/64ch / floor/float/64ch ({flags} flags): {r_ns:.2f}x (CPU), "
                           f"{r_t:.2f}x (ticks) <= {bar:g}x", r_ns <= bar and r_t <= bar))

    # 3. One channel against the latency floor, per input class.
    rows = []
    for ty in ("float", "double"):
        for name in [k for k in figures if k.startswith(f"latency_floor/{ty}/1ch/")]:
            cls = name.split("/")[3]
            for kind in ("qsmf", "biquad", "latency_floor"):
                row = f"{kind}/{ty}/1ch/{cls}"
                if row not in figures:
                    continue
                r_ns, r_t = ratio(figures, row, name)
                rows.append([code(row, markdown), *figure(figures, row), x(r_ns), x(r_t)])
                if kind == "qsmf" and r_ns is not None:
                    checks.append((f"{row} / latency floor: {r_ns:.2f}x (CPU), {r_t:.2f}x (ticks) "
                                   f"<= {LATENCY_BAR:g}x", r_ns <= LATENCY_BAR and r_t <= LATENCY_BAR))
    if rows:
        table("one channel / the latency floor (sub, abs, add, sqrt, mul, sub, add)",
              ["benchmark", "ns/sample", "ticks", "/ floor (CPU)", "/ floor (ticks)"], rows,
              markdown)

    print()
    for what, met in checks:
        print(f"{'within' if met else 'ABOVE '}: {what}")
    return checks


def main(argv):
    paths = [a for a in argv[1:] if not a.startswith("--")]
    markdown = "--markdown" in argv
    check = "--check" in argv
    if not paths:
        print(__doc__, file=sys.stderr)
        return 2
    ok = True
    for i, path in enumerate(paths):
        if i:
            print()
        checks = report(path, markdown)
        if not checks:
            print(f"{path}: no row the bars need")
            ok = False
        ok = ok and all(met for _, met in checks)
    return 0 if ok or not check else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
