#!/usr/bin/env python3
"""The browser playground in a real browser (headless Chromium through Selenium): the page's
series, tuning, export and error messages against the command-line tools on the same files.

  test_playground.py --web build/wasm/web --bin build/ci/bin [--screenshot docs/img/playground.png]

1. a recording (sine, noise, impulses) opened with the file picker: the plotted x1 and x2 of qsmf
   and of each comparator are bit for bit qsmf-filter's output for the page's own command line,
   and the tuned F and alpha are qsmf-tune's; then a distance sensor's readings with missing
   readings (0) and false echoes, the sentinel and a range given: the tuning is qsmf-tune
   --sentinel --range's, and the readings are held (written nan for qsmf-filter) as it says;
2. the F slider moved: qsmf is filtered again, and again equals qsmf-filter with the new F;
3. the export names that command line, the node's lines and the firmware's Params;
4. a CSV with jittered time stamps, a value and a truth column, picked by name: qsmf steps over
   the measured dt (its series is qsmf-filter --time-column's, without --T, and not the fixed
   period's), the comparators are qsmf-filter's at the median period, the tuning is qsmf-tune
   --time-column's, for the objective value and then derivative, and the RMSE is shown;
5. a candump -l log with its DBC (tests/hal/dbc/radar, its time stamps jittered and some frames
   left out here, so that dt varies and the rolling counter has gaps): the series are
   qsmf-filter --candump --dbc --signal --counter --T from-timestamps's, the tuning qsmf-tune's on
   the same files; the same for a signal whose DBC range refuses half its values, and with
   --range off; a DBC that does not describe the signal, and a log line that does not parse, get
   qsmf-filter's own message;
6. a bad file: the page shows qsmf-filter's own message, and a good file afterwards works;
7. 10^6 samples: a progress bar while the page reads, tunes and filters, and the time a slider
   move takes to filter them all, printed (a figure, not asserted: the machines are shared); the
   same for 10^6 lines of a CSV with a time column.
"""
import argparse
import functools
import http.server
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
import threading
import time

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

FAILURES = []
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WORK = None  # where the page's files are, for the tools that read them by name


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
    wait_for(d, "const s = window.playground && window.playground.state; return s && !s.busy && !s.pending",
             "the page to finish")


def open_file(d, path, field="file"):
    d.execute_script("window.playground.state.series = {}; window.playground.state.busy = true;")
    d.find_element(By.ID, field).send_keys(path)
    wait_for(d, "const s = window.playground.state; return !s.busy && "
                "(s.series.qsmf !== undefined || document.getElementById('error').textContent)",
             "the recording to be filtered")


def tool(bin_dir, name, args, path):
    """The tool on the file as standard input (path), or on the files its options name (path
    None: run in their directory, as the page names them)."""
    if path is None:
        return subprocess.run([os.path.abspath(os.path.join(bin_dir, name))] + args, cwd=WORK,
                              capture_output=True)
    with open(path, "rb") as f:
        p = subprocess.run([os.path.join(bin_dir, name)] + args, stdin=f, capture_output=True)
    return p


def filter_output(bin_dir, args, path):
    p = tool(bin_dir, "qsmf-filter", args, path)
    assert p.returncode == 0, p.stderr.decode()
    rows = [line.replace(",", " ").split() for line in p.stdout.decode().splitlines()]
    rows = [r for r in rows if r and r[0] != "x1"]
    xs = 2 if "--candump" in args else 0  # a log's lines are "t u x1 x2"
    return [float(r[xs]) for r in rows], [float(r[xs + 1]) for r in rows]


def same_bits(a, b):
    return len(a) == len(b) and all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b))


def page_series(d):
    return d.execute_script(
        "const s = window.playground.state.series; const o = {};"
        "for (const k in s) o[k] = {x1: Array.from(s[k].x1), x2: Array.from(s[k].x2), args: s[k].args,"
        " held: s[k].held};"
        "return o;")


def put_in_velocity(d, velocity):
    """The tuner's velocity choice (qsmf-tune's "velocity" object, as JavaScript) put in by hand,
    the page refreshed: the series of a stage the test's recordings do not make the tuner choose."""
    d.execute_script("window.playground.state.tuned.velocity = " + velocity + ";"
                     "window.playground.refresh();")


def check_series(d, bin_dir, path, label):
    """Every plotted series against qsmf-filter run with the page's own command line for it (on
    the recording with the sentinel readings written nan where the page holds them)."""
    series = page_series(d)
    check(set(series) >= {"qsmf", "median", "butterworth"}, label + ": qsmf and the comparators plotted")
    for name, s in series.items():
        given = path
        if s["held"]:
            with open(path) as f:
                lines = f.read().splitlines()
            given = path + ".held"
            with open(given, "w") as f:
                f.write("".join(("nan" if float(x) in s["held"] else x) + "\n" for x in lines))
        x1, x2 = filter_output(bin_dir, s["args"], given)
        check(same_bits(s["x1"], x1) and same_bits(s["x2"], x2),
              f"{label}: {name}'s x1 and x2 are qsmf-filter {' '.join(s['args'])}'s, bit for bit")
    return series


def check_tuned(d, bin_dir, args, path, label):
    p = tool(bin_dir, "qsmf-tune", args + ["--format", "json"], path)
    assert p.returncode == 0, p.stderr.decode()
    tuned = json.loads(p.stdout)
    page = d.execute_script("return window.playground.state.tuned")
    check(page["F"] == tuned["F"] and page["alpha"] == tuned["alpha"] and page["T"] == tuned["T"] and
          page.get("velocity") == tuned.get("velocity"),
          f"{label}: the page's tuning (F {page['F']}, alpha {page['alpha']}, T {page['T']}, velocity "
          f"{page.get('velocity')}) is qsmf-tune {' '.join(args)}'s (F {tuned['F']}, alpha "
          f"{tuned['alpha']}, T {tuned['T']}, velocity {tuned.get('velocity')})")
    qargs = page_series(d)["qsmf"]["args"]
    check(float(qargs[1]) == tuned["F"] and float(qargs[3]) == tuned["alpha"],
          f"{label}: qsmf is filtered with the tuned F and alpha exactly ({qargs})")
    return tuned


def check_params_line(text, p):
    """The export's firmware line compiles against the core's params.hpp and holds the page's F,
    alpha and T as float literals."""
    line = [x for x in text.splitlines() if x.startswith("constexpr qsmf::Params<float>")]
    check(len(line) == 1, "the export has the firmware's Params line")
    if len(line) != 1:
        return
    src = "#include \"qsmf/params.hpp\"\n" + line[0] + "\n" + "".join(
        f"static_assert(params.{k} == float({p[k]}));\n" for k in ("F", "alpha", "T"))
    c = subprocess.run([shutil.which("g++") or "c++", "-std=c++20", "-fsyntax-only", "-Werror",
                        "-I", os.path.join(ROOT, "core", "include"), "-x", "c++", "-"],
                       input=src, capture_output=True, text=True)
    check(c.returncode == 0, f"the Params line compiles with F, alpha and T the page's: {line[0]} "
          + c.stderr.strip()[:300])


def set_field(d, field, text):
    e = d.find_element(By.ID, field)
    e.clear()
    if text:
        e.send_keys(text)


def recording(path, n, seed, csv=False):
    """A sine with noise and impulses; as a CSV, at jittered times (10 ms +- 3 ms), with the truth."""
    rng = random.Random(seed)
    with open(path, "w") as f:
        if csv:
            f.write("time,distance,truth\n")
        for k in range(n):
            t = k * 0.01 + (rng.uniform(-0.003, 0.003) if csv else 0)
            x = 10 * math.sin(2 * math.pi * 0.3 * t)
            u = x + rng.gauss(0, 0.2) + (rng.choice([-8, 8]) if rng.random() < 0.03 else 0)
            f.write(f"{t:.6f},{u!r},{x!r}\n" if csv else f"{u!r}\n")


def slider_figure(d, what):
    """Five F slider moves: the time each took to filter every series, and with the redraw."""
    filt, total = [], []
    for k in range(5):
        d.execute_script("const s = document.getElementById('logF'); s.value = Number(s.value) + 0.02;"
                         "s.dispatchEvent(new Event('input'));")
        idle(d)
        t = d.execute_script("return window.playground.state.timings")
        filt.append(t["filter"])
        total.append(t["refresh"])
    names = d.execute_script("return Object.keys(window.playground.state.series)")  # not 10^6 values
    print(f"figure: {what}, a slider move (5 moves) filters qsmf and {len(names) - 1} "
          f"comparators in {min(filt):.0f}-{max(filt):.0f} ms, and with the metrics and both charts "
          f"redrawn takes {min(total):.0f}-{max(total):.0f} ms; reading took {t['read']:.0f} ms, "
          f"tuning {t.get('tune', float('nan')):.0f} ms")


def echo_recording(path, n, seed):
    """A distance sensor's readings: a slow sine, 4 % missing readings (0) and 3 % false echoes."""
    rng = random.Random(seed)
    with open(path, "w") as f:
        for k in range(n):
            x = 50 + 20 * math.sin(2 * math.pi * 0.2 * k * 0.01)
            r = rng.random()
            u = 0.0 if r < 0.04 else (rng.uniform(5, 30) if r < 0.07 else x + rng.gauss(0, 0.3))
            f.write(f"{u!r}\n")


def candump_fixture(work):
    """tests/hal/dbc/radar's log with its time stamps jittered (20 ms +- 4 ms, in whole us) and
    every 37th RadarTrack frame left out (rolling-counter gaps), and its DBC, into work."""
    rng = random.Random(5)
    radar = os.path.join(ROOT, "tests", "hal", "dbc", "radar")
    shutil.copy(os.path.join(radar, "radar.dbc"), work)
    shutil.copy(os.path.join(ROOT, "tests", "hal", "dbc", "robot.dbc"), os.path.join(work, "other.dbc"))
    out = []
    with open(os.path.join(radar, "radar.log")) as f:
        lines = f.read().splitlines()
    for k, line in enumerate(lines):
        stamp, rest = line.split(" ", 1)
        us = round(float(stamp[1:-1]) * 1e6) + rng.randint(-4000, 4000)
        if rest.split()[1].startswith("655#") and k % 37 == 5:
            continue
        out.append(f"({us // 1000000}.{us % 1000000:06d}) {rest}")
    with open(os.path.join(work, "radar.log"), "w") as f:
        f.write("\n".join(out) + "\n")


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
        set_field(d, "T", "0.01")
        open_file(d, plain)
        check(d.find_element(By.ID, "error").text == "", "no error for a good recording")
        check_series(d, a.bin, plain, "plain column")
        check_tuned(d, a.bin, ["--T", "0.01"], plain, "plain column")
        check(d.find_element(By.ID, "hint").text != "", "a 'when to use it' hint is shown")

        # 1b. a plain column with missing readings (0) and false echoes, the sentinel and a range
        # given: the tuning is qsmf-tune --sentinel --range's, the readings held where it says
        echoes = os.path.join(tmp, "echoes.txt")
        echo_recording(echoes, 3000, 1)
        set_field(d, "sentinels", "0")
        set_field(d, "range", "35:75")
        open_file(d, echoes)
        check(d.find_element(By.ID, "error").text == "", "no error with sentinels and a range")
        tuned = check_tuned(d, a.bin, ["--T", "0.01", "--sentinel", "0", "--range", "35:75"], echoes,
                            "sentinels and range")
        plain_tune = json.loads(tool(a.bin, "qsmf-tune", ["--T", "0.01", "--sentinel", "0", "--format",
                                                          "json"], echoes).stdout)
        check(plain_tune["F"] != tuned["F"], f"the range mattered (F {plain_tune['F']} without it)")
        page = d.execute_script("return window.playground.state.tuned")
        check(page.get("hold_sentinels") == tuned.get("hold_sentinels") is True and
              d.find_element(By.ID, "hold").is_selected(),
              f"the tuner holds the sentinels (hold_sentinels {tuned.get('hold_sentinels')}), the page too")
        series = check_series(d, a.bin, echoes, "sentinels held")
        check(series["qsmf"]["held"] == [0], "the page filtered with the sentinel readings held")
        text = d.find_element(By.ID, "export").text
        check("awk '{ print ($1 == 0) ? \"nan\" : $1 }' echoes.txt | qsmf-filter" in text,
              "the export writes the held readings nan for qsmf-filter, as qsmf-tune does")
        set_field(d, "sentinels", "")
        set_field(d, "range", "")
        open_file(d, plain)

        # 2. the F slider
        before = page_series(d)["qsmf"]["args"]
        d.execute_script("const s = document.getElementById('logF'); s.value = Number(s.value) - 0.5;"
                         "s.dispatchEvent(new Event('input'));")
        idle(d)
        after = page_series(d)["qsmf"]["args"]
        check(after != before, f"the slider changed the command line ({before} -> {after})")
        check_series(d, a.bin, plain, "after the slider")

        # 3. the export
        text = d.find_element(By.ID, "export").text
        check("qsmf-filter " + " ".join(after) in text, "the export has the qsmf-filter command line")
        p = d.execute_script("return window.playground.readParams()")
        check(f"F = {p['F']}" in text and f"alpha = {p['alpha']}" in text and f"T = {p['T']}" in text,
              "the export has the node's F, alpha and T lines")
        check_params_line(text, p)

        # 4. a CSV with jittered time stamps, the value, time and truth columns picked by name
        csv = os.path.join(tmp, "log.csv")
        recording(csv, 2000, 2, csv=True)
        set_field(d, "column", "distance")
        set_field(d, "time-column", "time")
        set_field(d, "truth", "truth")
        open_file(d, csv)
        error = d.find_element(By.ID, "error").text
        check(error == "", "no error for the CSV: " + error)
        series = check_series(d, a.bin, csv, "CSV with a time column")
        want = ["--csv", "--column", "distance", "--time-column", "time"]
        check(series["qsmf"]["args"][4:] == want,
              f"qsmf steps over the time column without --T, as qsmf-filter {' '.join(want)}: "
              f"{series['qsmf']['args']}")
        median_T = series["median"]["args"][5]  # the comparators' fixed period
        fixed = filter_output(a.bin, series["qsmf"]["args"][:4] + ["--T", median_T] + want[:3], csv)
        check(not same_bits(series["qsmf"]["x1"], fixed[0]),
              "the measured dt matters: qsmf at the fixed median period differs")
        check_tuned(d, a.bin, want, csv, "CSV with a time column")
        if a.screenshot:
            d.save_screenshot(a.screenshot)
        rows = d.execute_script("return window.playground.state.metrics")
        check(all(r["rmse"] > 0 for r in rows), "an RMSE against the truth column for every filter")
        # the derivative objective
        d.execute_script("window.playground.state.busy = true;")
        Select(d.find_element(By.ID, "objective")).select_by_value("derivative")
        idle(d)
        check(d.find_element(By.ID, "error").text == "", "no error tuning for the derivative")
        tuned = check_tuned(d, a.bin, want + ["--objective", "derivative"], csv, "derivative objective")
        series = check_series(d, a.bin, csv, "derivative objective")
        estimator = tuned["velocity"]["estimator"]
        check(("velocity-stage" in series) == (estimator == "stage") and
              ("gated-stage" in series) == (estimator == "gated"),
              f"the tuner's velocity estimator ({estimator}) is plotted: {sorted(series)}")
        if estimator == "gated":  # the page's command line is the tuner's qsmf_filter_args
            check(series["gated-stage"]["args"][:10] == tuned["qsmf_filter_args"],
                  f"the gated stage as qsmf-tune gives it: {series['gated-stage']['args']} "
                  f"{tuned['qsmf_filter_args']}")
        # the same recording with its times in ms (--time-unit ms)
        csv_ms = os.path.join(tmp, "log-ms.csv")
        with open(csv) as f, open(csv_ms, "w") as g:
            g.write(f.readline())
            for line in f:
                t, rest = line.split(",", 1)
                g.write(f"{float(t) * 1000:.3f},{rest}")
        Select(d.find_element(By.ID, "time-unit")).select_by_value("ms")
        open_file(d, csv_ms)
        series = check_series(d, a.bin, csv_ms, "time column in ms")
        check(series["qsmf"]["args"][-2:] == ["--time-unit", "ms"], "qsmf-filter --time-unit ms")
        check_tuned(d, a.bin, want + ["--time-unit", "ms", "--objective", "derivative"], csv_ms,
                    "time column in ms")
        Select(d.find_element(By.ID, "time-unit")).select_by_value("s")
        open_file(d, csv)

        # the stage at its own tuning (qsmf-tune's "velocity": {"stage": {F, alpha, ratio}}), put
        # in by hand so that it differs from x2's; the series against qsmf-filter --velocity-stage
        put_in_velocity(d, "{estimator: 'stage', stage: {F: 200, alpha: 4, ratio: 826.4}}")
        series = check_series(d, a.bin, csv, "velocity stage")
        check("velocity-stage" in series and series["velocity-stage"]["args"][:8] ==
              ["--F", "200", "--alpha", "4", "--velocity-stage", "826.4", "--csv", "--column"],
              "the velocity stage is plotted: " + str(series.get("velocity-stage", {}).get("args")))
        # the gated stage (qsmf-tune's "velocity": {"estimator": "gated", "gated": {F, alpha,
        # ratio, gate}}), put in by hand: at the fixed period (the time stamps' median, the
        # tuner's T), as qsmf-filter --gated-stage takes no time column; against qsmf-filter
        put_in_velocity(d, "{estimator: 'gated', gated: {F: 200, alpha: 4, ratio: 826.4, gate: 1.5}}")
        series = check_series(d, a.bin, csv, "gated stage")
        gated = series.get("gated-stage", {}).get("args", [])
        check("velocity-stage" not in series and gated ==
              ["--F", "200", "--alpha", "4", "--T", series["median"]["args"][5], "--gated-stage",
               "826.4", "--gate", "1.5", "--csv", "--column", "distance"],
              "the gated stage is plotted, at the median period: " + str(gated))
        export = d.find_element(By.ID, "export").text
        check("qsmf-filter " + " ".join(gated) + " < log.csv   # the tuner's velocity" in export,
              "the export has the gated stage's command line: " + export)
        Select(d.find_element(By.ID, "objective")).select_by_value("value")
        idle(d)

        # 5. a candump log with its DBC, the signal and its rolling counter picked
        global WORK
        WORK = tmp
        candump_fixture(tmp)
        set_field(d, "signal", "RadarTrack.Distance")
        set_field(d, "counter", "Counter")
        d.find_element(By.ID, "dbc-file").send_keys(os.path.join(tmp, "radar.dbc"))
        wait_for(d, "return document.getElementById('dbc-name').textContent === 'radar.dbc'", "the DBC")
        open_file(d, os.path.join(tmp, "radar.log"))
        check(d.find_element(By.ID, "error").text == "", "no error for the candump log: " +
              d.find_element(By.ID, "error").text)
        series = check_series(d, a.bin, None, "candump log")
        want = ["--T", "from-timestamps", "--candump", "radar.log", "--dbc", "radar.dbc", "--signal",
                "RadarTrack.Distance", "--counter", "Counter"]
        check(series["qsmf"]["args"][4:] == want, f"qsmf reads the log as qsmf-filter {' '.join(want)}: "
              f"{series['qsmf']['args']}")
        fixed = filter_output(a.bin, series["qsmf"]["args"][:4] + ["--T", series["median"]["args"][5]] +
                              want[2:], None)
        check(not same_bits(series["qsmf"]["x1"], fixed[0]),
              "the log's measured dt matters: qsmf at the fixed median period differs")
        check_tuned(d, a.bin, want[2:], None, "candump log")
        # the gated stage on the log: at its median interval (no --T from-timestamps)
        put_in_velocity(d, "{estimator: 'gated', gated: {F: 200, alpha: 4, ratio: 826.4, gate: 0.5}}")
        series = check_series(d, a.bin, None, "candump log, gated stage")
        gated = series.get("gated-stage", {}).get("args", [])
        check(gated == ["--F", "200", "--alpha", "4", "--T", series["median"]["args"][5],
                        "--gated-stage", "826.4", "--gate", "0.5"] + want[2:],
              "the gated stage on the log, at the median interval: " + str(gated))
        status = d.find_element(By.ID, "status").text
        check_params_line(d.find_element(By.ID, "export").text,
                          d.execute_script("return window.playground.readParams()"))
        check("radar.log: frames" in status and "lost" in status,
              "the log's counts are shown as qsmf-filter gives them: " + status)
        # a signal whose DBC range refuses half its values (held; qsmf-filter's advice shown),
        # and the same with --range off
        set_field(d, "signal", "RadarTrack.RelSpeed")
        set_field(d, "counter", "")
        for rng in ("", "off"):
            set_field(d, "range", rng)
            d.execute_script("window.playground.state.series = {}; window.playground.state.busy = true;")
            d.find_element(By.ID, "load").click()
            wait_for(d, "const s = window.playground.state; return !s.busy && "
                        "(s.series.qsmf !== undefined || document.getElementById('error').textContent)",
                     "the log to be read again")
            label = "RelSpeed" + (" --range off" if rng else ", the DBC's range")
            check(d.find_element(By.ID, "error").text == "", label + ": no error")
            series = check_series(d, a.bin, None, label)
            check_tuned(d, a.bin, series["qsmf"]["args"][6:], None, label)
            status = d.find_element(By.ID, "status").text
            advice = ("outside the DBC's [0|127.5] refused (if that range is wrong: --range LO:HI or "
                      "--range off)")
            check((advice in status) == (rng == ""), f"{label}: qsmf-filter's advice on the range "
                  f"{'shown' if rng == '' else 'not shown'}: {status}")
        set_field(d, "range", "")
        set_field(d, "signal", "RadarTrack.Distance")
        set_field(d, "counter", "Counter")

        # a log line that does not parse
        with open(os.path.join(tmp, "radar.log")) as f, open(os.path.join(tmp, "bad.log"), "w") as g:
            g.write("".join(f.readlines()[:60]) + "(1718100001.300000) can0 655#XYZ\n")
        open_file(d, os.path.join(tmp, "bad.log"))
        want_err = tool(a.bin, "qsmf-filter", ["--F", "1", "--alpha", "1"] + want[:2] +
                        ["--candump", "bad.log"] + want[4:], None).stderr.decode().strip()
        got = d.find_element(By.ID, "error").text
        check(got == want_err and "bad.log:61" in got,
              f"a bad log line gets qsmf-filter's message: page '{got}', tool '{want_err}'")
        open_file(d, os.path.join(tmp, "radar.log"))

        # a DBC that does not describe the signal
        open_file(d, os.path.join(tmp, "other.dbc"), "dbc-file")
        want_err = tool(a.bin, "qsmf-filter", ["--F", "1", "--alpha", "1"] + want[:5] + ["other.dbc"] +
                        want[6:], None).stderr.decode().strip()
        got = d.find_element(By.ID, "error").text
        check(got == want_err and want_err, f"a DBC without the signal gets qsmf-filter's message: "
              f"page '{got}', tool '{want_err}'")

        # 6. bad input: the tool's own message, and the page still works
        bad = os.path.join(tmp, "bad.csv")
        with open(bad, "w") as f:
            f.write("time,distance,truth\n0,1,1\n0.01,abc,1\n")
        set_field(d, "time-column", "")
        open_file(d, bad)
        want_err = tool(a.bin, "qsmf-filter", ["--F", "1", "--alpha", "1", "--T", "0.01", "--csv",
                                               "--column", "distance"], bad).stderr.decode().strip()
        got = d.find_element(By.ID, "error").text
        check(got == want_err, f"a bad line gets qsmf-filter's message: page '{got}', tool '{want_err}'")
        set_field(d, "column", "speed")
        open_file(d, csv)
        check("speed" in d.find_element(By.ID, "error").text,
              "a missing column is named: " + d.find_element(By.ID, "error").text)
        set_field(d, "column", "distance")
        open_file(d, csv)
        check(d.find_element(By.ID, "error").text == "" and page_series(d).get("qsmf"),
              "after bad files a good one is filtered again")

        # 7. 10^6 samples: a progress bar, and the time of a slider move (every filter shown)
        big = os.path.join(tmp, "big.txt")
        recording(big, 1_000_000, 3)
        d.execute_script("document.getElementById('csv').checked = false;")  # a plain column again
        set_field(d, "truth", "")
        d.execute_script("window.playground.state.series = {}; window.playground.state.busy = true;"
                         " window.playground.state.stepsShown = [];")
        d.find_element(By.ID, "file").send_keys(big)
        end = time.time() + 120
        while time.time() < end:
            busy = d.execute_script(
                "const s = window.playground.state; return s.busy && s.series.qsmf === undefined;")
            if not busy:
                break
            time.sleep(0.02)
        idle(d)
        # The steps the page showed with the progress bar (a poll from here sees a step only if it
        # lands in the 20 ms the page paints it in: 1 of 3 were seen once on a loaded machine).
        seen = {m.split(" ")[0] for m in d.execute_script("return window.playground.state.stepsShown;")}
        check(d.find_element(By.ID, "error").text == "", "10^6 samples read")
        check(len(seen) >= 2, f"a progress bar and the step shown while 10^6 samples load: {sorted(seen)}")
        check(d.execute_script("return document.getElementById('progress').hidden"),
              "the progress bar is gone when done")
        slider_figure(d, "10^6 samples")
        # a drag: ten input events before the page gets to re-filter make one re-filter, at the
        # slider's last position
        before = d.execute_script("return window.playground.state.refreshes")
        d.execute_script("const s = document.getElementById('logF');"
                         "for (let k = 0; k < 10; ++k) { s.value = Number(s.value) + 0.01;"
                         " s.dispatchEvent(new Event('input')); }")
        idle(d)
        after, qargs, p = d.execute_script("const s = window.playground.state; return [s.refreshes,"
                                           " s.series.qsmf.args, window.playground.readParams()];")
        check(after - before == 1 and qargs[1] == p["F"],
              f"a drag of ten input events re-filters once ({after - before}), at the last F ({qargs[1]})")
        # and 10^6 lines of a CSV with jittered time stamps: qsmf steps over each dt
        big_csv = os.path.join(tmp, "big.csv")
        recording(big_csv, 1_000_000, 4, csv=True)
        set_field(d, "column", "distance")
        set_field(d, "time-column", "time")
        open_file(d, big_csv)
        check(d.find_element(By.ID, "error").text == "", "10^6 time-stamped lines read")
        check("--time-column" in d.execute_script("return window.playground.state.series.qsmf.args"),
              "qsmf steps over the time column")
        slider_figure(d, "10^6 time-stamped CSV lines")
    finally:
        d.quit()
        httpd.shutdown()
    if FAILURES:
        sys.exit(f"FAIL: {len(FAILURES)} check(s) failed")
    print("ok: the playground matches the tools")


if __name__ == "__main__":
    main()
