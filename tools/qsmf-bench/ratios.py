#!/usr/bin/env python3
"""Prints qsmf-bench's figures and each filter's cost relative to the Butterworth biquad of the
same number type and channel layout, all taken from ONE run (its JSON output), so that the
machine and its clock are the same for numerator and denominator.

Two measures, each with its ratio:
  ns/sample       CPU time per sample (Google Benchmark's own timing, median of repetitions);
  min ns/sample   the fastest block of 16384 samples (tsc_min/sample / tsc_ghz): a core of its
                  own, undisturbed by other processes; the steadier of the two on a busy machine.

  build/<dir>/bin/qsmf-bench --benchmark_repetitions=5 --benchmark_min_time=0.2 \
      --benchmark_out=bench.json --benchmark_out_format=json
  python3 tools/qsmf-bench/ratios.py bench.json [--markdown] [--check]

With repetitions the median of the repetitions is used. --check exits 1 unless the issue's bar
holds: a float qsmf step (one channel) costs at most 3x a float biquad step.
"""
import json
import statistics
import sys

BAR = 3.0


def load(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        runs.setdefault(name, []).append(b)
    figures = {}
    for name, bs in runs.items():
        ns = statistics.median(1e9 / b["items_per_second"] for b in bs)
        tsc_min = min(b["tsc_min/sample"] for b in bs)
        figures[name] = (ns, tsc_min, len(bs))
    return data.get("context", {}), figures


def reference_of(name):
    """The Butterworth benchmark a filter is compared with: same number type (float for the
    float-only comparators), same channel layout."""
    parts = name.split("/")
    kind, ty, ch = parts[0], parts[1], parts[2]
    return f"butterworth/{ty}/{ch}"


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    markdown = "--markdown" in argv
    check = "--check" in argv
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    context, figures = load(args[0])
    ghz = float(context.get("tsc_ghz", "nan"))
    load_avg = context.get("load_avg", [])
    load_avg = " ".join(f"{v:.1f}" for v in load_avg) if isinstance(load_avg, list) else str(load_avg)
    rows = []
    for name, (ns, tsc_min, n) in figures.items():
        ref = reference_of(name)
        have = ref in figures
        rows.append((name, ns, tsc_min, tsc_min / ghz,
                     ns / figures[ref][0] if have else None,
                     tsc_min / figures[ref][1] if have else None, n))
    reps = max(r[6] for r in rows) if rows else 0
    print(f"# qsmf-bench, {reps} repetition(s); host: {context.get('host_name', '?')}, "
          f"{context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
          f"TSC {ghz:.3f} GHz, load average {load_avg}, build: {context.get('qsmf_build', '?')}")

    def x(r):
        return "" if r is None else f"{r:.2f}x"
    if markdown:
        print("| benchmark | ns/sample (CPU time) | / Butterworth | min ns/sample (TSC ticks) | / Butterworth |")
        print("|---|---:|---:|---:|---:|")
        for name, ns, tsc, mns, r1, r2, _ in rows:
            print(f"| `{name}` | {ns:.2f} | {x(r1)} | {mns:.2f} ({tsc:.1f}) | {x(r2)} |")
    else:
        print(f"{'benchmark':24} {'ns/sample':>9} {'/ bw':>7}  {'min ns':>7} {'ticks':>7} {'/ bw':>7}")
        for name, ns, tsc, mns, r1, r2, _ in rows:
            print(f"{name:24} {ns:9.2f} {x(r1):>7}  {mns:7.2f} {tsc:7.1f} {x(r2):>7}")
    print("(/ bw: relative to butterworth of the same type and channel count; float-only filters "
          "against float)")
    ok = True
    for ch in ("1ch", "64ch"):
        q, b = figures.get(f"qsmf/float/{ch}"), figures.get(f"butterworth/float/{ch}")
        if q and b:
            r_cpu, r_min = q[0] / b[0], q[1] / b[1]
            met = r_cpu <= BAR and r_min <= BAR
            if ch == "1ch":
                ok = met
            print(f"qsmf/float/{ch} / butterworth/float/{ch}: {r_cpu:.2f}x (CPU time), {r_min:.2f}x (fastest block)"
                  f" -> {'within' if met else 'ABOVE'} the {BAR:g}x bar{'' if ch == '1ch' else ' (for information)'}")
        elif ch == "1ch":
            ok = False
            print("qsmf/float/1ch or butterworth/float/1ch missing from the run")
    return 0 if ok or not check else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
