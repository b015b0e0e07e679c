#!/usr/bin/env python3
"""Prints qsmf-bench's figures and each filter's cost relative to the Butterworth biquad of the
same number type and channel layout, all taken from ONE run (its --benchmark_format=json output),
so that machine load and clock affect numerator and denominator alike.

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
        tsc = statistics.median(b["tsc/sample"] for b in bs)
        figures[name] = (ns, tsc, len(bs))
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
    rows = []
    for name, (ns, tsc, n) in figures.items():
        ref = reference_of(name)
        ratio = ns / figures[ref][0] if ref in figures else None
        rows.append((name, ns, tsc, ratio, ref if ref in figures else "-", n))
    reps = max(r[5] for r in rows) if rows else 0
    print(f"# qsmf-bench, {reps} repetition(s), median; host: {context.get('host_name', '?')}, "
          f"{context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz, "
          f"TSC {context.get('tsc_ghz', '?')} GHz, build: {context.get('qsmf_build', '?')}")
    if markdown:
        print("| benchmark | ns/sample | TSC ticks/sample | / Butterworth (same type, channels) |")
        print("|---|---:|---:|---:|")
        for name, ns, tsc, ratio, ref, _ in rows:
            print(f"| `{name}` | {ns:.2f} | {tsc:.1f} | {'' if ratio is None else f'{ratio:.2f}x'} |")
    else:
        print(f"{'benchmark':26} {'ns/sample':>10} {'tsc/sample':>11} {'/ butterworth':>14}  (reference)")
        for name, ns, tsc, ratio, ref, _ in rows:
            r = "" if ratio is None else f"{ratio:.2f}x"
            print(f"{name:26} {ns:10.2f} {tsc:11.1f} {r:>14}  ({ref})")
    ok = True
    for ch in ("1ch", "64ch"):
        q, b = figures.get(f"qsmf/float/{ch}"), figures.get(f"butterworth/float/{ch}")
        if q and b:
            ratio = q[0] / b[0]
            met = ratio <= BAR
            if ch == "1ch":
                ok = met
            print(f"qsmf/float/{ch} / butterworth/float/{ch} = {ratio:.2f}x"
                  f" ({'within' if met else 'ABOVE'} the {BAR:g}x bar{'' if ch == '1ch' else ', for information'})")
        elif ch == "1ch":
            ok = False
            print("qsmf/float/1ch or butterworth/float/1ch missing from the run")
    return 0 if ok or not check else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
