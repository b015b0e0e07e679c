#!/usr/bin/python3
"""Where the test command's time goes: a Markdown table from a run of tools/test.sh.

    tools/test-times.py [BUILD_DIR] [--title TEXT] > docs/test-times.md

Reads BUILD_DIR/test-times.tsv (stage, build seconds, test seconds, what ran; tools/test.sh writes
it), each stage's ctest JUnit file BUILD_DIR/<stage>/ctest-junit.xml and its test list with labels
BUILD_DIR/<stage>/ctest-tests.json, and prints: one row per
stage with its build and test time, then each ctest stage's ten slowest tests and the share of its
test time by label (a test's time counted once under each of its labels; "-" for none), so that a
new capability's cost shows where it lands. BUILD_DIR defaults to build/.
"""
import argparse
import csv
import json
import os
import sys
import xml.etree.ElementTree as ET


def read_stages(build):
    path = os.path.join(build, "test-times.tsv")
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f, delimiter="\t"))
    except OSError as e:
        sys.exit(f"test-times: cannot read {path} ({e.strerror}): run tools/test.sh first")


def read_labels(path):
    """Each test's labels, from `ctest --show-only=json-v1` (tools/test.sh writes it)."""
    try:
        with open(path) as f:
            tests = json.load(f)["tests"]
    except OSError:
        return {}
    labels = {}
    for t in tests:
        for p in t.get("properties", []):
            if p["name"] == "LABELS":
                labels[t["name"]] = list(p["value"])
    return labels


def read_junit(path, labels):
    """(name, seconds, labels, status) per test case of a ctest --output-junit file."""
    tests = []
    for case in ET.parse(path).getroot().iter("testcase"):
        name = case.get("name")
        tests.append((name, float(case.get("time") or 0), labels.get(name, []),
                      case.get("status") or ""))
    return tests


def seconds(v):
    return "-" if v in ("-", "", None) else f"{int(v):d}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build", nargs="?", default="build")
    ap.add_argument("--title", default="Where the test command's time goes")
    a = ap.parse_args()
    stages = read_stages(a.build)
    out = [f"# {a.title}", "",
           "Made by `tools/test-times.py` from a run of `tools/test.sh` (its "
           "`build/test-times.tsv` and each stage's `ctest --output-junit` file). Times are wall "
           "clock seconds on the 2-core machine the run used; ctest runs `-j 2`, so a stage's test "
           "time is less than the sum of its tests' times.", "",
           "| stage | build s | tests s | stage s | ran |", "|---|---:|---:|---:|---|"]
    total = 0
    for s in stages:
        b, t = s["build_s"], s["test_s"]
        both = sum(int(x) for x in (b, t) if x not in ("-", ""))
        total += both
        out.append(f"| {s['stage']} | {seconds(b)} | {seconds(t)} | {both} | {s['tests']} |")
    out.append(f"| **all** | | | **{total}** ({total / 60:.1f} min) | |")
    for s in stages:
        junit = os.path.join(a.build, s["stage"], "ctest-junit.xml")
        if not os.path.exists(junit):
            continue
        tests = read_junit(junit, read_labels(os.path.join(a.build, s["stage"],
                                                           "ctest-tests.json")))
        run = sum(t[1] for t in tests)
        out += ["", f"## {s['stage']}: {len(tests)} tests, {run:.0f} s of test time", "",
                "| slowest tests | s | labels |", "|---|---:|---|"]
        for name, secs, labels, _ in sorted(tests, key=lambda x: -x[1])[:10]:
            out.append(f"| `{name}` | {secs:.1f} | {', '.join(labels) or '-'} |")
        by_label = {}
        for _, secs, labels, _ in tests:
            for lab in labels or ["-"]:
                n, t = by_label.get(lab, (0, 0.0))
                by_label[lab] = (n + 1, t + secs)
        out += ["", "| label | tests | s | share |", "|---|---:|---:|---:|"]
        for lab, (n, t) in sorted(by_label.items(), key=lambda x: -x[1][1]):
            out.append(f"| {lab} | {n} | {t:.0f} | {100 * t / run if run else 0:.0f} % |")
    print("\n".join(out))


if __name__ == "__main__":
    main()
