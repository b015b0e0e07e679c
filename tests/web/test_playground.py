#!/usr/bin/env python3
"""The browser playground in a real browser (headless Chromium through Selenium): the page's
series, tuning, export and error messages against the command-line tools on the same files.

  test_playground.py --web build/wasm/web --bin build/ci/bin [--screenshot docs/img/playground.png]

1. a recording (sine, noise, impulses) opened with the file picker: the plotted x1 and x2 of qsmf
   and of each comparator are bit for bit qsmf-filter's output for the page's own command line,
   and the tuned F and alpha are qsmf-tune's;
2. the F slider moved: qsmf is filtered again, and again equals qsmf-filter with the new F;
3. the export names that command line, the node's lines and the firmware's Params;
4. a CSV with a value and a truth column, picked by name: the same check, with the RMSE shown;
5. a bad file: the page shows qsmf-filter's own message, and a good file afterwards works;
6. 10^6 samples: the time a slider move takes to filter them all, printed (a figure, not
   asserted: the machines are shared).
"""
import argparse
import functools
import http.server
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import threading
import time

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

FAILURES = []


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        FAILURES.append(what)


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


def serve(directory):
    handler = functools.partial(QuietHandler, directory=directory)
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    return httpd


def browser():
    o = Options()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,1000"):
        o.add_argument(a)
    o.binary_location = "/usr/bin/chromium"
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=o)


def wait_for(d, script, what, timeout=120):
    end = time.time() + timeout
    while time.time() < end:
        if d.execute_script(script):
            return
        time.sleep(0.05)
    raise AssertionError("timed out waiting for " + what)


def idle(d):
    wait_for(d, "return window.playground && !window.playground.state.busy", "the page to finish")


def open_file(d, path):
    d.execute_script("window.playground.state.series = {}; window.playground.state.busy = true;")
    d.find_element(By.ID, "file").send_keys(path)
    wait_for(d, "const s = window.playground.state; return !s.busy && "
                "(s.series.qsmf !== undefined || document.getElementById('error').textContent)",
             "the recording to be filtered")


def tool(bin_dir, name, args, path):
    with open(path, "rb") as f:
        p = subprocess.run([os.path.join(bin_dir, name)] + args, stdin=f, capture_output=True)
    return p


def filter_output(bin_dir, args, path):
    p = tool(bin_dir, "qsmf-filter", args, path)
    assert p.returncode == 0, p.stderr.decode()
    rows = [line.replace(",", " ").split() for line in p.stdout.decode().splitlines()]
    rows = [r for r in rows if r and r[0] != "x1"]
    return [float(r[0]) for r in rows], [float(r[1]) for r in rows]


def same_bits(a, b):
    return len(a) == len(b) and all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b))


def page_series(d):
    return d.execute_script(
        "const s = window.playground.state.series; const o = {};"
        "for (const k in s) o[k] = {x1: Array.from(s[k].x1), x2: Array.from(s[k].x2), args: s[k].args};"
        "return o;")


def check_series(d, bin_dir, path, extra_args, label):
    series = page_series(d)
    check(set(series) >= {"qsmf", "median", "butterworth"}, label + ": qsmf and the comparators plotted")
    for name, s in series.items():
        x1, x2 = filter_output(bin_dir, s["args"] + extra_args, path)
        check(same_bits(s["x1"], x1) and same_bits(s["x2"], x2),
              f"{label}: {name}'s x1 and x2 are qsmf-filter {' '.join(s['args'] + extra_args)}'s, bit for bit")


def recording(path, n, seed, csv=False):
    rng = random.Random(seed)
    with open(path, "w") as f:
        if csv:
            f.write("time,distance,truth\n")
        for k in range(n):
            x = 10 * math.sin(2 * math.pi * 0.3 * k * 0.01)
            u = x + rng.gauss(0, 0.2) + (rng.choice([-8, 8]) if rng.random() < 0.03 else 0)
            f.write(f"{k * 0.01:.2f},{u!r},{x!r}\n" if csv else f"{u!r}\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--web", required=True)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--screenshot", help="also save the page with the CSV recording as a PNG")
    a = ap.parse_args()
    for need in ("index.html", "app.js", "qsmf.js", "uPlot.iife.min.js"):
        if not os.path.exists(os.path.join(a.web, need)):
            sys.exit(f"FAIL: {need} is not in {a.web}: build the preset wasm first")
    for tool_name in ("qsmf-filter", "qsmf-tune"):
        if not os.access(os.path.join(a.bin, tool_name), os.X_OK):
            sys.exit(f"FAIL: no {tool_name} in {a.bin}: build the preset ci first (tools/test.sh does)")
    httpd = serve(a.web)
    tmp = tempfile.mkdtemp()
    d = browser()
    try:
        d.get(f"http://127.0.0.1:{httpd.server_address[1]}/index.html")
        wait_for(d, "return document.body.dataset.ready === '1'", "the module to load")
        errors = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
        check(not errors, "the page loads without script errors " + str(errors))

        # 1. a plain column
        plain = os.path.join(tmp, "plain.txt")
        recording(plain, 3000, 1)
        d.find_element(By.ID, "T").clear()
        d.find_element(By.ID, "T").send_keys("0.01")
        open_file(d, plain)
        check(d.find_element(By.ID, "error").text == "", "no error for a good recording")
        check_series(d, a.bin, plain, [], "plain column")
        tuned = json.loads(tool(a.bin, "qsmf-tune", ["--T", "0.01", "--format", "json"], plain).stdout)
        page_tuned = d.execute_script("return window.playground.state.tuned")
        check(page_tuned["F"] == tuned["F"] and page_tuned["alpha"] == tuned["alpha"],
              f"the page's tuning (F {page_tuned['F']}, alpha {page_tuned['alpha']}) is qsmf-tune's "
              f"(F {tuned['F']}, alpha {tuned['alpha']})")
        qargs = page_series(d)["qsmf"]["args"]
        check(float(qargs[1]) == tuned["F"] and float(qargs[3]) == tuned["alpha"],
              f"qsmf is filtered with the tuned F and alpha exactly ({qargs})")
        check(d.find_element(By.ID, "hint").text != "", "a 'when to use it' hint is shown")

        # 2. the F slider
        before = page_series(d)["qsmf"]["args"]
        d.execute_script("const s = document.getElementById('logF'); s.value = Number(s.value) - 0.5;"
                         "s.dispatchEvent(new Event('input'));")
        idle(d)
        after = page_series(d)["qsmf"]["args"]
        check(after != before, f"the slider changed the command line ({before} -> {after})")
        check_series(d, a.bin, plain, [], "after the slider")

        # 3. the export
        text = d.find_element(By.ID, "export").text
        check("qsmf-filter " + " ".join(after) in text, "the export has the qsmf-filter command line")
        p = d.execute_script("return window.playground.readParams()")
        check(f"F = {p['F']}" in text and f"alpha = {p['alpha']}" in text and f"T = {p['T']}" in text,
              "the export has the node's F, alpha and T lines")
        check(f"qsmf::Params<float> params{{{p['F']}f, {p['alpha']}f, {p['T']}f}}" in text,
              "the export has the firmware's Params line")

        # 4. a CSV with the value and the truth picked by name
        csv = os.path.join(tmp, "log.csv")
        recording(csv, 2000, 2, csv=True)
        d.find_element(By.ID, "column").send_keys("distance")
        d.find_element(By.ID, "truth").send_keys("truth")
        open_file(d, csv)
        check(d.find_element(By.ID, "error").text == "", "no error for the CSV")
        check_series(d, a.bin, csv, ["--csv", "--column", "distance"], "CSV column by name")
        if a.screenshot:
            d.save_screenshot(a.screenshot)
        rows = d.execute_script("return window.playground.state.metrics")
        check(all(r["rmse"] > 0 for r in rows), "an RMSE against the truth column for every filter")

        # 5. bad input: the tool's own message, and the page still works
        bad = os.path.join(tmp, "bad.csv")
        with open(bad, "w") as f:
            f.write("time,distance,truth\n0,1,1\n0.01,abc,1\n")
        open_file(d, bad)
        want = tool(a.bin, "qsmf-filter", ["--F", "1", "--alpha", "1", "--T", "0.01", "--csv",
                                           "--column", "distance"], bad).stderr.decode().strip()
        got = d.find_element(By.ID, "error").text
        check(got == want, f"a bad line gets qsmf-filter's message: page '{got}', tool '{want}'")
        d.find_element(By.ID, "column").clear()
        d.find_element(By.ID, "column").send_keys("speed")
        open_file(d, csv)
        check("speed" in d.find_element(By.ID, "error").text,
              "a missing column is named: " + d.find_element(By.ID, "error").text)
        d.find_element(By.ID, "column").clear()
        d.find_element(By.ID, "column").send_keys("distance")
        open_file(d, csv)
        check(d.find_element(By.ID, "error").text == "" and page_series(d).get("qsmf"),
              "after bad files a good one is filtered again")

        # 6. 10^6 samples: the time of one slider move (every filter shown), a figure
        big = os.path.join(tmp, "big.txt")
        recording(big, 1_000_000, 3)
        d.find_element(By.ID, "csv").click()  # plain column again
        d.find_element(By.ID, "truth").clear()
        open_file(d, big)
        check(d.find_element(By.ID, "error").text == "", "10^6 samples read")
        d.execute_script("const s = document.getElementById('logF'); s.value = Number(s.value) + 0.1;"
                         "s.dispatchEvent(new Event('input'));")
        idle(d)
        t = d.execute_script("return window.playground.state.timings")
        print(f"figure: 10^6 samples, one slider move filters qsmf and "
              f"{len(page_series(d)) - 1} comparators in {t['filter']:.0f} ms, and with the "
              f"metrics and both charts redrawn takes {t['refresh']:.0f} ms; reading took "
              f"{t['read']:.0f} ms, tuning {t.get('tune', float('nan')):.0f} ms")
    finally:
        d.quit()
        httpd.shutdown()
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} check(s) failed")
    print("ok: the playground matches the tools")


if __name__ == "__main__":
    main()
