// The qsmf playground: a recording in, the library's filters and tuner on it (qsmf.js, the core
// compiled to WebAssembly), two linked uPlot charts, metrics and the lines to take away.
// Everything numeric is the module's: the page only arranges arguments and draws.
"use strict";

const $ = (id) => document.getElementById(id);
const state = {
  module: null, name: "", text: "", u: null, truth: null, tuned: null,
  series: {}, timings: {}, plots: [], busy: false,
};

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
  const T = $("T").value.trim();
  const F = state.F !== undefined ? fmt(state.F)
                                  : fmt(Number(Math.pow(10, Number($("logF").value)).toPrecision(4)));
  const alpha = state.alpha !== undefined ? fmt(state.alpha) : fmt(Number($("alpha").value));
  return { T, F, alpha };
}

function inputArgs() {
  const a = [];
  if ($("csv").checked) {
    a.push("--csv");
    if ($("column").value.trim()) a.push("--column", $("column").value.trim());
  }
  return a;
}

// qsmf-filter's command line for each filter shown (without the program name).
function filterArgs() {
  const p = readParams();
  const out = { qsmf: ["--F", p.F, "--alpha", p.alpha, "--T", p.T] };
  if ($("use-median").checked)
    out.median = ["--filter", "median", "--window", $("median-window").value.trim(), "--T", p.T];
  if ($("use-butterworth").checked)
    out.butterworth = ["--filter", "butterworth", "--cutoff", $("butterworth-cutoff").value.trim(),
                       "--T", p.T];
  if ($("use-one-euro").checked)
    out["one-euro"] = ["--filter", "one-euro", "--min-cutoff",
                       $("one-euro-min-cutoff").value.trim(), "--beta",
                       $("one-euro-beta").value.trim(), "--T", p.T];
  return out;
}

function showError(message) {
  $("error").textContent = message || "";
}

function setStatus(message) {
  $("status").textContent = message;
}

// Reads the recording's text as qsmf-filter would (its option parser and line reader).
function readRecording() {
  const p = readParams();
  const base = ["--F", p.F, "--alpha", p.alpha, "--T", p.T];
  const r = state.module.readSamples(base.concat(inputArgs()), state.text);
  if (r.error) throw new Error(r.error);
  state.u = r.values;
  state.truth = null;
  const truthCol = $("truth").value.trim();
  if (truthCol) {
    if (!$("csv").checked) throw new Error("a truth column needs a CSV recording (tick CSV)");
    const t = state.module.readSamples(base.concat(["--csv", "--column", truthCol]), state.text);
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
  let range = null;
  if ($("range").value.trim()) {
    range = $("range").value.split(":").map(Number);
    if (range.length !== 2 || range.some((x) => !Number.isFinite(x)))
      throw new Error("qsmf-tune: --range: expected LO:HI, got '" + $("range").value + "'");
  }
  if (sentinels.some((x) => !Number.isFinite(x)))
    throw new Error("qsmf-tune: --sentinel: not a number in '" + $("sentinels").value + "'");
  const t0 = performance.now();
  const r = state.module.tune(state.u, Number(p.T), sentinels, range);
  state.timings.tune = performance.now() - t0;
  if (r.error) throw new Error(r.error);
  state.tuned = JSON.parse(r.json);
  state.F = state.tuned.F;
  state.alpha = state.tuned.alpha;
  $("logF").value = Math.log10(state.tuned.F);
  $("alpha").value = state.tuned.alpha;
  hint();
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
  for (const [name, a] of Object.entries(args)) {
    const r = state.module.filter(a, state.u);
    if (r.error) throw new Error(r.error);
    series[name] = { x1: r.x1, x2: r.x2, rejected: r.rejected, args: a };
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

function exportText() {
  const p = readParams();
  const args = state.series.qsmf.args.concat(inputArgs());
  const lines = [
    "# qsmf-filter",
    "qsmf-filter " + args.join(" ") + " < " + (state.name || "recording.txt"),
    "",
    "# qsmf-node: the channel's filter lines",
    "F = " + p.F,
    "alpha = " + p.alpha,
    "T = " + p.T,
    "",
    "// firmware (C++)",
    "constexpr qsmf::Params<float> params{" + p.F + "f, " + p.alpha + "f, " + p.T + "f};",
  ];
  $("export").textContent = lines.join("\n");
  return $("export").textContent;
}

const colours = { input: "#bbb", truth: "#000", qsmf: "#d62728", median: "#1f77b4",
                  butterworth: "#2ca02c", "one-euro": "#9467bd" };

function draw() {
  for (const p of state.plots) p.destroy();
  state.plots = [];
  const T = Number(readParams().T);
  const n = state.u.length;
  const t = new Float64Array(n);
  for (let k = 0; k < n; ++k) t[k] = k * T;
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
  const value = [["input", state.u]];
  if (state.truth) value.push(["truth", state.truth]);
  for (const [name, s] of Object.entries(state.series)) value.push([name, s.x1]);
  make("value x1", value, $("plot-value"));
  const deriv = Object.entries(state.series).map(([name, s]) => [name, s.x2]);
  make("derivative x2 (per s)", deriv, $("plot-derivative"));
}

// Filter, measure and draw again; what a slider move does.
function refresh() {
  if (!state.u) return;
  const t0 = performance.now();
  try {
    showError("");
    const p = readParams();
    $("Fout").textContent = p.F;
    $("alphaout").textContent = p.alpha;
    filterAll();
    metrics();
    exportText();
    draw();
    state.timings.refresh = performance.now() - t0;
    setStatus(state.u.length + " samples; filtered in " + state.timings.filter.toFixed(1) + " ms" +
              (state.timings.tune !== undefined ? ", tuned in " + state.timings.tune.toFixed(0) + " ms" : ""));
  } catch (e) {
    showError(e.message);
  }
}

// Long work runs after the browser has painted the status line.
function later(message, work) {
  setStatus(message);
  state.busy = true;
  setTimeout(() => {
    try { work(); } catch (e) { showError(e.message); }
    state.busy = false;
  }, 20);
}

function load(text, name) {
  state.text = text;
  state.name = name;
  state.tuned = null;
  state.timings = {};
  if (/,/.test(text.slice(0, 200))) $("csv").checked = true;
  later("reading " + name + " ...", () => {
    showError("");
    const t0 = performance.now();
    readRecording();
    state.timings.read = performance.now() - t0;
    setStatus("tuning " + state.u.length + " samples ...");
    tune();
    refresh();
  });
}

function openFile(file) {
  const reader = new FileReader();
  reader.onload = () => load(String(reader.result), file.name);
  reader.onerror = () => showError("could not read " + file.name);
  reader.readAsText(file);
}

function wire() {
  $("file").addEventListener("change", (e) => {
    if (e.target.files[0]) openFile(e.target.files[0]);
    e.target.value = "";  // so that choosing the same file again (edited, or after an error) reads it
  });
  const drop = $("drop");
  drop.addEventListener("dragover", (e) => { e.preventDefault(); drop.classList.add("over"); });
  drop.addEventListener("dragleave", () => drop.classList.remove("over"));
  drop.addEventListener("drop", (e) => {
    e.preventDefault();
    drop.classList.remove("over");
    if (e.dataTransfer.files[0]) openFile(e.dataTransfer.files[0]);
  });
  $("load").addEventListener("click", () => { if (state.text) load(state.text, state.name); });
  $("tune").addEventListener("click", () => later("tuning ...", () => { tune(); refresh(); }));
  $("logF").addEventListener("input", () => { state.F = undefined; refresh(); });
  $("alpha").addEventListener("input", () => { state.alpha = undefined; refresh(); });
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
