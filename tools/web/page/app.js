// The qsmf playground: a recording in, the library's filters and tuner on it (qsmf.js, the core
// compiled to WebAssembly), two linked uPlot charts, metrics and the lines to take away.
// Everything numeric is the module's: the page only arranges arguments and draws.
"use strict";

const $ = (id) => document.getElementById(id);
const state = {
  module: null, name: "", text: "", kind: "text", dbc: null, u: null, truth: null, tuned: null,
  times: null, perSecond: 1, nominalT: NaN, tuneU: null, counts: "",
  series: {}, timings: {}, plots: [], busy: false, pending: false, stepsShown: [],
};

// A candump -l log: "(1718100000.000000) can0 655#A0001DD000000000" lines.
function isCandump(text) {
  return /^\s*\(\d+\.\d+\)\s+\S+\s+[0-9A-Fa-f]+#/.test(text.slice(0, 200));
}

// The recording has time stamps (a candump log, a CSV with a time column) and T is taken from
// them: the median interval, as qsmf-filter and qsmf-tune take it when --T is not given.
function timeColumn() {
  return $("csv").checked ? $("time-column").value.trim() : "";
}
function hasStamps() {
  return state.kind === "candump" || timeColumn() !== "";
}
function TFromStamps() {
  return hasStamps() && $("T-stamps").checked;
}

// The shortest decimal that JavaScript reads back as x (as the tools print parameters).
function fmt(x) {
  for (let p = 1; p <= 17; ++p) {
    const s = Number(x.toPrecision(p)).toString();
    if (Number(s) === x) return s;
  }
  return String(x);
}

// F and alpha as the tuner chose them until a slider moves (a slider's position would round
// them), then as the sliders say: F to 4 significant digits, as the tuner rounds it.
function readParams() {
  let T = $("T").value.trim();
  if (TFromStamps()) {  // the log's median interval; a CSV's, as the tuner found it
    const t = state.kind === "candump" ? state.nominalT : state.tuned && state.tuned.T;
    T = t > 0 ? fmt(t) : "";
  }
  const F = state.F !== undefined ? fmt(state.F)
                                  : fmt(Number(Math.pow(10, Number($("logF").value)).toPrecision(4)));
  const alpha = state.alpha !== undefined ? fmt(state.alpha) : fmt(Number($("alpha").value));
  return { T, F, alpha };
}

// The options that make qsmf-filter read this recording; timed: for a filter that steps over
// the time stamps (qsmf), else the time column is left out (the comparators have a fixed period).
function inputArgs(timed) {
  const a = [];
  if (state.kind === "candump") {
    a.push("--candump", state.name, "--dbc", state.dbc.name, "--signal", $("signal").value);
    if ($("counter").value.trim()) a.push("--counter", $("counter").value.trim());
    if ($("range").value.trim()) a.push("--range", $("range").value.trim());
  } else if ($("csv").checked) {
    a.push("--csv");
    if ($("column").value.trim()) a.push("--column", $("column").value.trim());
    if (timed) a.push(...timeArgs());
  }
  return a;
}

function timeArgs() {
  if (!timeColumn()) return [];
  return ["--time-column", timeColumn()].concat($("time-unit").value === "ms" ? ["--time-unit", "ms"] : []);
}

// qsmf's --T: with the time stamps, qsmf-filter's own rule (a log: --T from-timestamps; a time
// column: no --T, the median interval); else the period.
function qsmfT(p) {
  if (!TFromStamps()) return ["--T", p.T];
  return state.kind === "candump" ? ["--T", "from-timestamps"] : [];
}

// qsmf-filter's whole command line for each filter shown (without the program name).
function filterArgs() {
  const p = readParams();
  const fixed = inputArgs(false);
  const qsmf = ["--F", p.F, "--alpha", p.alpha].concat(qsmfT(p));
  const out = { qsmf: qsmf.concat(inputArgs(true)) };
  const v = state.tuned && state.tuned.velocity;
  if (v && v.estimator === "stage" && v.stage)  // the tuner's velocity, at the stage's own tuning
    out["velocity-stage"] = ["--F", fmt(v.stage.F), "--alpha", fmt(v.stage.alpha)]
                                .concat(qsmfT(p), ["--velocity-stage", fmt(v.stage.ratio)],
                                        inputArgs(true));
  // The tuner's gated stage, as its qsmf_filter_args give it; at a fixed period, as the
  // comparators are: qsmf-filter's gated stage takes no step over dt (no --time-column, no --T
  // from-timestamps), so with time stamps it runs at their median interval, the tuner's T.
  if (v && v.estimator === "gated" && v.gated)
    out["gated-stage"] = ["--F", fmt(v.gated.F), "--alpha", fmt(v.gated.alpha), "--T", p.T,
                          "--gated-stage", fmt(v.gated.ratio), "--gate", fmt(v.gated.gate)]
                             .concat(fixed);
  if ($("use-median").checked)
    out.median = ["--filter", "median", "--window", $("median-window").value.trim(), "--T", p.T]
                     .concat(fixed);
  if ($("use-butterworth").checked)
    out.butterworth = ["--filter", "butterworth", "--cutoff", $("butterworth-cutoff").value.trim(),
                       "--T", p.T].concat(fixed);
  if ($("use-one-euro").checked)
    out["one-euro"] = ["--filter", "one-euro", "--min-cutoff",
                       $("one-euro-min-cutoff").value.trim(), "--beta",
                       $("one-euro-beta").value.trim(), "--T", p.T].concat(fixed);
  return out;
}

function showError(message) {
  $("error").textContent = message || "";
}

function setStatus(message) {
  $("status").textContent = message;
}

// Reads the recording's text as qsmf-filter would (its option parser and line reader, or its
// candump and DBC readers).
function readRecording() {
  const p = readParams();
  const base = ["--F", p.F, "--alpha", p.alpha].concat(qsmfT(p));
  state.u = null;
  state.truth = null;
  state.times = null;
  state.counts = "";
  if (state.kind === "candump") {
    if (!state.dbc) throw new Error("a candump log: open its DBC file too (and pick the signal)");
    const r = state.module.readCandump(base.concat(inputArgs(true)), state.text, state.dbc.text);
    if (r.error) throw new Error(r.error);
    state.u = r.values;
    state.times = r.micros;  // whole microseconds since the first sample
    state.perSecond = 1e6;
    state.nominalT = r.T;
    state.tuneU = r.tuneValues;
    state.counts = state.name + ": " + r.counts;
    return;
  }
  const r = state.module.readSamples(base.concat(inputArgs(true)), state.text);
  if (r.error) throw new Error(r.error);
  state.u = r.values;
  state.tuneU = r.values;
  if (r.times) {
    state.times = r.times;  // seconds
    state.perSecond = 1;
  }
  const truthCol = $("truth").value.trim();
  if (truthCol) {
    if (!$("csv").checked) throw new Error("a truth column needs a CSV recording (tick CSV)");
    const t = state.module.readSamples(base.concat(["--csv", "--column", truthCol], timeArgs()),
                                       state.text);
    if (t.error) throw new Error(t.error);
    state.truth = t.values;
  }
}

function parseList(text) {
  return text.split(",").map((s) => s.trim()).filter((s) => s.length).map(Number);
}

function tune() {
  const p = readParams();
  const sentinels = parseList($("sentinels").value);
  let range = null;  // a log's range is its decoder's (--range in inputArgs), not the tuner's
  if ($("range").value.trim() && state.kind !== "candump") {
    range = $("range").value.split(":").map(Number);
    if (range.length !== 2 || range.some((x) => !Number.isFinite(x)))
      throw new Error("qsmf-tune: --range: expected LO:HI, got '" + $("range").value + "'");
  }
  if (sentinels.some((x) => !Number.isFinite(x)))
    throw new Error("qsmf-tune: --sentinel: not a number in '" + $("sentinels").value + "'");
  const objective = $("objective").value;
  const t0 = performance.now();
  // As qsmf-tune takes each source: a time column onto its median period (or the given T), a
  // log's samples one a period with the lost ones held, a plain column at T.
  let r;
  if (state.kind === "text" && state.times)
    r = state.module.tuneTimed(state.times, state.u, TFromStamps() ? null : Number(p.T), sentinels,
                               range, objective);
  else
    r = state.module.tune(state.tuneU, Number(p.T), sentinels, range, objective);
  state.timings.tune = performance.now() - t0;
  if (r.error) throw new Error(r.error);
  state.tuned = JSON.parse(r.json);
  state.F = state.tuned.F;
  state.alpha = state.tuned.alpha;
  $("logF").value = Math.log10(state.tuned.F);
  $("alpha").value = state.tuned.alpha;
  // The tuner scored the sentinel readings both as values and held (refused, as NaN) and says
  // which is better; qsmf-filter holds them when they are written nan (a log's it cannot).
  $("hold").checked = state.kind !== "candump" && state.tuned.hold_sentinels === true;
  $("hold").disabled = state.kind === "candump";
  hint();
}

// The sentinel values the filters hold (take as NaN), if the hold box is ticked.
function heldSentinels() {
  return $("hold").checked && state.kind !== "candump" ? parseList($("sentinels").value) : [];
}

// "When to use it", from the tuner's diagnostics (the README's rule of thumb).
function hint() {
  const d = state.tuned && state.tuned.diagnostics;
  if (!d) { $("hint").textContent = ""; return; }
  const bad = (d.impulse_fraction || 0) + (d.sentinel_fraction || 0);
  let text;
  if (bad >= 0.01)
    text = "Impulses or missing readings in " + (100 * bad).toFixed(1) +
           "% of the samples: this is what qsmf is for (a median or a low-pass would smear them).";
  else
    text = "Few impulses (" + (100 * bad).toFixed(2) + "%): a plain low-pass or a Kalman filter " +
           "may do as well here; compare below.";
  if (state.tuned.warnings && state.tuned.warnings.length)
    text += " Tuner: " + state.tuned.warnings.join(" ");
  $("hint").textContent = text;
}

// Every filter over the recording, with the module; the time it took.
function filterAll() {
  const args = filterArgs();
  const t0 = performance.now();
  const series = {};
  const clock = state.times ? { t: state.times, perSecond: state.perSecond,
                                nominalT: Number(readParams().T) } : null;
  const held = heldSentinels();
  let u = state.u;
  if (held.length) {
    u = Float64Array.from(state.u, (x) => (held.includes(x) ? NaN : x));
  }
  for (const [name, a] of Object.entries(args)) {
    const r = state.module.filter(a, u, clock);
    if (r.error) throw new Error(r.error);
    series[name] = { x1: r.x1, x2: r.x2, rejected: r.rejected, args: a, held };
  }
  state.timings.filter = performance.now() - t0;
  state.series = series;
}

function rmse(y, truth, from) {
  let s = 0, n = 0;
  for (let k = from; k < y.length; ++k) { const e = y[k] - truth[k]; s += e * e; ++n; }
  return Math.sqrt(s / n);
}

// The delay (in samples, 0..100) that best aligns y with the truth: a filter's lag.
function lagSamples(y, truth, from) {
  let best = 0, bestErr = Infinity;
  for (let d = 0; d <= 100 && d < y.length - from; ++d) {
    let s = 0;
    for (let k = from + d; k < y.length; ++k) { const e = y[k] - truth[k - d]; s += e * e; }
    if (s < bestErr) { bestErr = s; best = d; }
  }
  return best;
}

// RMS of the output's second difference: how rough it is, with no truth to compare.
function roughness(y) {
  let s = 0;
  for (let k = 2; k < y.length; ++k) { const e = y[k] - 2 * y[k - 1] + y[k - 2]; s += e * e; }
  return Math.sqrt(s / Math.max(1, y.length - 2));
}

function metrics() {
  const T = Number(readParams().T);
  const from = Math.floor(state.u.length / 10);  // as the sim: the first tenth is warm-up
  const rows = [];
  for (const [name, s] of Object.entries(state.series)) {
    rows.push({
      name,
      rmse: state.truth ? rmse(s.x1, state.truth, from) : NaN,
      lag: state.truth ? lagSamples(s.x1, state.truth, from) * T : NaN,
      roughness: roughness(s.x1),
      rejected: s.rejected,
    });
  }
  state.metrics = rows;
  const body = $("metrics").querySelector("tbody");
  body.textContent = "";
  for (const r of rows) {
    const tr = document.createElement("tr");
    const cells = [r.name, Number.isNaN(r.rmse) ? "(no truth)" : r.rmse.toPrecision(4),
                   Number.isNaN(r.lag) ? "" : r.lag.toPrecision(3), r.roughness.toPrecision(4),
                   String(r.rejected)];
    for (const c of cells) { const td = document.createElement("td"); td.textContent = c; tr.append(td); }
    body.append(tr);
  }
  if (state.tuned) {
    const tr = document.createElement("tr");
    tr.innerHTML = "<td colspan=5></td>";
    tr.firstChild.textContent = "tuner's expected RMSE of x1 (no truth needed): " +
                                state.tuned.expected_rmse.toPrecision(4);
    body.append(tr);
  }
}

// A number as a C++ float literal: "3" is "3.0f" ("3f" does not compile), "1e-05" "1e-05f".
function floatLiteral(text) {
  return /[.eE]/.test(text) ? text + "f" : text + ".0f";
}

function exportText() {
  const p = readParams();
  const args = state.series.qsmf.args;
  let stdin = state.kind === "candump" ? "" : " < " + (state.name || "recording.txt");
  let pipe = "";
  const held = heldSentinels();
  if (held.length && !$("csv").checked) {  // as qsmf-tune writes it
    const cond = held.map((x) => "$1 == " + fmt(x)).join(" || ");
    pipe = "awk '{ print (" + cond + ") ? \"nan\" : $1 }' " + (state.name || "recording.txt") + " | ";
    stdin = "";
  } else if (held.length) {
    stdin += "  (with the sentinel readings replaced by nan)";
  }
  const lines = [
    "# qsmf-filter",
    pipe + "qsmf-filter " + args.join(" ") + stdin,
  ];
  for (const name of ["velocity-stage", "gated-stage"])
    if (state.series[name])
      lines.push(pipe + "qsmf-filter " + state.series[name].args.join(" ") + stdin +
                 "   # the tuner's velocity");
  lines.push(
    "",
    "# qsmf-node: the channel's filter lines",
    "F = " + p.F,
    "alpha = " + p.alpha);
  if (state.kind === "candump" && TFromStamps())
    lines.push("T = from-timestamps", "nominal_T = " + p.T);
  else
    lines.push("T = " + p.T);
  lines.push(
    "",
    "// firmware (C++)",
    "constexpr qsmf::Params<float> params{" + [p.F, p.alpha, p.T].map(floatLiteral).join(", ") +
        "};");
  $("export").textContent = lines.join("\n");
  return $("export").textContent;
}

const colours = { input: "#bbb", truth: "#000", qsmf: "#d62728", median: "#1f77b4",
                  butterworth: "#2ca02c", "one-euro": "#9467bd", "velocity-stage": "#ff7f0e",
                  "gated-stage": "#8c564b" };

function draw() {
  for (const p of state.plots) p.destroy();
  state.plots = [];
  const T = Number(readParams().T);
  const n = state.u.length;
  const t = new Float64Array(n);
  for (let k = 0; k < n; ++k)
    t[k] = state.times ? state.times[k] / state.perSecond : k * T;
  const width = Math.max(400, $("plots").clientWidth - 10);
  const sync = uPlot.sync("qsmf");
  const linked = (u) => {  // zooming one chart zooms the other
    for (const p of state.plots)
      if (p !== u) p.setScale("x", { min: u.scales.x.min, max: u.scales.x.max });
  };
  const make = (title, cols, el) => {
    const data = [t];
    const series = [{ label: "t [s]" }];
    for (const [label, y] of cols) {
      data.push(y);
      series.push({ label, stroke: colours[label] || "#555", width: label === "input" ? 1 : 1.5,
                    points: { show: false } });
    }
    const u = new uPlot({ title, width, height: 260, series, cursor: { sync: { key: sync.key } },
                          hooks: { setSelect: [linked] }, scales: { x: { time: false } } },
                        data, el);
    sync.sub(u);
    state.plots.push(u);
  };
  // uPlot draws a gap at null, not at NaN (a refused or lost reading).
  const gaps = (y) => (y.some(Number.isNaN) ? Array.from(y, (x) => (Number.isNaN(x) ? null : x)) : y);
  const value = [["input", gaps(state.u)]];
  if (state.truth) value.push(["truth", state.truth]);
  for (const [name, s] of Object.entries(state.series)) value.push([name, s.x1]);
  make("value x1", value, $("plot-value"));
  const deriv = Object.entries(state.series).map(([name, s]) => [name, s.x2]);
  make("derivative x2 (per s)", deriv, $("plot-derivative"));
}

// Filter, measure and draw again; what a slider move does.
function refresh() {
  if (!state.u) return;
  state.refreshes = (state.refreshes || 0) + 1;
  const t0 = performance.now();
  try {
    showError("");
    const p = readParams();
    $("T").disabled = TFromStamps();  // the time stamps' T is in the status line
    $("Fout").textContent = p.F;
    $("alphaout").textContent = p.alpha;
    filterAll();
    metrics();
    exportText();
    draw();
    state.timings.refresh = performance.now() - t0;
    setStatus(state.u.length + " samples; filtered in " + state.timings.filter.toFixed(1) + " ms" +
              (state.timings.tune !== undefined ? ", tuned in " + state.timings.tune.toFixed(0) + " ms" : "") +
              (TFromStamps() ? "; T " + p.T + " s, the median interval" : "") +
              (state.counts ? "\n" + state.counts : ""));
  } catch (e) {
    showError(e.message);
  }
}

// A dragged slider sends input events faster than 10^6 samples re-filter: the ones that arrive
// while a re-filter is due make that one re-filter, at the slider's latest position.
function refreshSoon() {
  if (state.pending) return;
  state.pending = true;
  setTimeout(() => {
    state.pending = false;
    refresh();
  }, 0);
}

// Long work in steps, each after the browser has painted the status line and the progress bar:
// the module's calls are synchronous, and reading, tuning and filtering 10^6 samples take
// seconds together.
function inSteps(steps) {
  state.busy = true;
  state.stepsShown = [];  // the steps of the last long work only
  const bar = $("progress");
  bar.hidden = false;
  let i = 0;
  const next = () => {
    if (i >= steps.length) {
      bar.hidden = true;
      state.busy = false;
      return;
    }
    const [what, work] = steps[i];
    const message = typeof what === "function" ? what() : what;
    setStatus(message + " (step " + (i + 1) + " of " + steps.length + ")");
    bar.value = i / steps.length;
    // What was shown, for the page's test: a poll from outside sees a step only if it lands in
    // the 20 ms before the step's synchronous work.
    state.stepsShown.push(message);
    ++i;
    setTimeout(() => {
      try {
        work();
      } catch (e) {
        showError(e.message);
        setStatus("");
        i = steps.length;
      }
      next();
    }, 20);
  };
  next();
}

function load(text, name) {
  state.text = text;
  state.name = name;
  state.kind = isCandump(text) ? "candump" : "text";
  state.tuned = null;
  state.series = {};
  state.timings = {};
  showError("");
  if (state.kind === "text" && /,/.test(text.slice(0, 200))) $("csv").checked = true;
  if (state.kind === "candump" && !state.dbc) {
    setStatus(name + " is a candump log: open its DBC file and pick the signal");
    return;
  }
  inSteps([
    ["reading " + name, () => {
      const t0 = performance.now();
      readRecording();
      state.timings.read = performance.now() - t0;
    }],
    [() => "tuning " + (state.u ? state.u.length : "the") + " samples", () => tune()],
    ["filtering and drawing", () => refresh()],
  ]);
}

// A DBC file: its signals offered for the signal field (which keeps what it holds, so that a
// DBC without that signal gets qsmf-filter's message), and a candump log read again with it.
function setDbc(text, name) {
  const r = state.module.dbcSignals(name, text);
  if (r.error) {
    showError(r.error);
    return;
  }
  state.dbc = { name, text };
  $("dbc-name").textContent = name;
  const list = $("signals");
  list.textContent = "";
  const signals = r.signals.split("\n").filter((x) => x.length);
  for (const sg of signals) {
    const o = document.createElement("option");
    o.value = sg;
    list.append(o);
  }
  if (!$("signal").value.trim() && signals.length) $("signal").value = signals[0];
  if (state.kind === "candump" && state.text) load(state.text, state.name);
}

function isDbc(name, text) {
  return /\.dbc$/i.test(name) || /^BO_ \d+/m.test(text.slice(0, 20000));
}

function openFile(file, asDbc) {
  const reader = new FileReader();
  reader.onload = () => {
    const text = String(reader.result);
    if (asDbc || isDbc(file.name, text)) setDbc(text, file.name);
    else load(text, file.name);
  };
  reader.onerror = () => showError("could not read " + file.name);
  reader.readAsText(file);
}

function reload() {
  if (state.text) load(state.text, state.name);
}

function wire() {
  const picked = (asDbc) => (e) => {
    for (const f of e.target.files) openFile(f, asDbc);
    e.target.value = "";  // so that choosing the same file again (edited, or after an error) reads it
  };
  $("file").addEventListener("change", picked(false));
  $("dbc-file").addEventListener("change", picked(true));
  const drop = $("drop");
  drop.addEventListener("dragover", (e) => { e.preventDefault(); drop.classList.add("over"); });
  drop.addEventListener("dragleave", () => drop.classList.remove("over"));
  drop.addEventListener("drop", (e) => {
    e.preventDefault();
    drop.classList.remove("over");
    for (const f of e.dataTransfer.files) openFile(f, false);
  });
  $("load").addEventListener("click", reload);
  $("tune").addEventListener("click", () => inSteps([["tuning", () => { tune(); refresh(); }]]));
  $("objective").addEventListener("change", () => {
    if (state.u) inSteps([["tuning for the " + $("objective").value, () => { tune(); refresh(); }]]);
  });
  for (const id of ["signal", "counter", "T-stamps"])
    $(id).addEventListener("change", () => { if (state.kind === "candump" || id === "T-stamps") reload(); });
  $("hold").addEventListener("change", refresh);
  $("logF").addEventListener("input", () => { state.F = undefined; refreshSoon(); });
  $("alpha").addEventListener("input", () => { state.alpha = undefined; refreshSoon(); });
  for (const id of ["use-median", "median-window", "use-butterworth", "butterworth-cutoff",
                    "use-one-euro", "one-euro-min-cutoff", "one-euro-beta", "T"])
    $(id).addEventListener("change", refresh);
}

createQsmf().then((m) => {
  state.module = m;
  $("version").textContent = m.version();
  wire();
  document.body.dataset.ready = "1";
});

// For scripts and the browser test (tests/web): the state and the entry points.
window.playground = { state, load, refresh, exportText, readParams };
