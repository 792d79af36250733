// main.js: the playground page. It holds the state (the text, its path, the parameter
// values set by the sliders), asks the server on each change, and hands each answer to
// the panel that shows it.
//
// An edit waits DEBOUNCE_MS for the next keystroke; a slider runs at once. Only one round of
// requests is in flight at a time: a change meanwhile runs again when it ends, with the
// latest text (and the server cancels superseded requests itself: 409, ignored).

import "uplot/dist/uPlot.min.css";
import "./app.css";
import { get, post } from "./api.js";
import { createEditor } from "./editor.js";
import { timePlots, overlayPlots } from "./plots.js";
import { showSvg, statsTable, sliders, compareTable, tfPanel, acPanel, genericPanel } from "./panels.js";

const DEBOUNCE_MS = 150;
const $ = (id) => document.getElementById(id);

const state = { path: null, set: {}, schema: null, params: [], tab: "analog", last: {},
                diags: { check: [], run: [] } };
let editor, timer = null, busy = false, again = false;

function shown(promise, show) {
  // show(answer) as soon as it arrives, unless stale (null); a refusal (an error status)
  // goes to the status line and does not hide the other answers
  return promise.then((ans) => ans && show(ans)).catch((e) => status(String(e.message || e), "error"));
}

function status(text, cls = "") {
  const s = $("status");
  s.textContent = text;
  s.className = cls;
}

function showDiagnostics(from, list) {
  // markers in the editor, and the same messages listed under it (with their hints): the
  // union of what check and run said of this text (run adds simulation errors), each once
  state.diags[from] = list || [];
  const seen = new Set();
  const diags = [...state.diags.check, ...state.diags.run].filter((d) => {
    const key = `${d.line}:${d.col}:${d.message}`;
    return !seen.has(key) && seen.add(key);
  });
  editor.showDiagnostics(diags);
  const ul = $("diagnostics");
  ul.replaceChildren();
  for (const d of diags || []) {
    const li = document.createElement("li");
    li.className = d.severity;
    li.dataset.line = d.line;
    li.textContent = `${d.line}:${d.col}: ${d.severity}: ${d.message}${d.hint ? ` (hint: ${d.hint})` : ""}`;
    li.onclick = () => {
      const line = editor.view.state.doc.line(Math.min(d.line, editor.view.state.doc.lines));
      editor.view.dispatch({ selection: { anchor: line.from + Math.max(0, d.col - 1) }, scrollIntoView: true });
      editor.view.focus();
    };
    ul.appendChild(li);
  }
}

function body() {
  // what every POST of this text carries; `set` only names parameters the netlist still has
  const names = new Set(state.params.map((p) => p.name));
  const set = Object.fromEntries(Object.entries(state.set).filter(([k]) => !names.size || names.has(k)));
  return { text: editor.text(), path: state.path, set };
}

async function refresh() {
  // check and run the current text, then draw it and run the open tab's analysis
  if (busy) { again = true; return; }
  busy = true;
  document.body.dataset.idle = "0";     // "1" once every answer of the latest state is shown
  const t0 = performance.now();
  try {
    const b = body();
    // the run first, without its drawing (a drawing takes longer than the rail model's
    // simulation); then the drawing (cached by the server under what it shows: most edits
    // keep it) and the open tab's analysis, so the main plots never wait for them
    await Promise.all([
      shown(post("check", b), showCheck),
      shown(post("run", { ...b, svg: false, binary: true }), (run) => showRun(run, t0))
        .then(() => Promise.all([
          shown(post("draw", b), (d) => d.ok && showSvg($("drawing"), d.svg)),
          tabRound(b)])),
    ]);
  } catch (e) {
    status(String(e.message || e), "error");
  } finally {
    busy = false;
    if (again) { again = false; refresh(); } else document.body.dataset.idle = "1";
  }
}

function showCheck(check) {
  showDiagnostics("check", check.diagnostics);
  // what `netsim check` found, in one line under the drawing
  const c = check.check;
  if (c) {
    const n = (x) => (x ? (Array.isArray(x) ? x.length : Object.keys(x).length) : 0);
    const parts = [`${n(c.nodes)} nodes`, `${n(c.elements)} elements`];
    if (c.states && c.states.order !== undefined) parts.push(`order ${c.states.order}`);
    if (c.domains) parts.push(c.domains.join(", "));
    if (c.analyses) parts.push(`analyses: ${c.analyses.join(", ")}`);
    $("summary").textContent = parts.join(" · ");
  }
  if (check.ok || (check.parameters && check.parameters.length)) {   // broken below them: still listed
    state.params = check.parameters || [];
    sliders($("sliders"), state.params, state.set, () => refresh());
  }
}

function schedule() {
  if (state.editAt === undefined) state.editAt = performance.now();   // the first unshown edit
  clearTimeout(timer);
  document.body.dataset.idle = "0";
  timer = setTimeout(refresh, DEBOUNCE_MS);
}

function showRun(run, t0) {
  showDiagnostics("run", run.diagnostics);
  if (!run.ok) {
    const n = (run.diagnostics || []).filter((d) => d.severity === "error").length;
    status(`${n} error${n === 1 ? "" : "s"}: the plots show the last good run`, "error");
    return;
  }
  state.last.run = run;
  if (run.svg) showSvg($("drawing"), run.svg);
  const name = (state.path || "run").split("/").pop().replace(/\.ya?ml$/, "");
  statsTable($("stats"), run.transient);
  timePlots($("plots"), run.transient, { name });
  $("transient").hidden = !run.transient;
  $("tabbtn-ac").hidden = !run.ac;
  acPanel($("tab-ac"), run.ac);
  $("tabbtn-op").hidden = !run.operating_point;
  genericPanel($("tab-op"), run.operating_point, "operating point");
  if (!run.operating_point && state.tab === "op" || !run.ac && state.tab === "ac") openTab("analog");
  // the figures of this round: the server's time, and the page's from request to plots
  // (and from the keystroke, the debounce included, when an edit started it)
  const now = performance.now();
  let text = `ran in ${Math.round(run.elapsed_ms ?? 0)} ms, plots in ${Math.round(now - t0)} ms`;
  if (state.editAt !== undefined) {
    document.body.dataset.editMs = String(Math.round(now - state.editAt));
    text += ` (${document.body.dataset.editMs} ms after the edit)`;
    state.editAt = undefined;
  }
  status(text, "ok");
  document.body.dataset.runs = String(Number(document.body.dataset.runs || 0) + 1);
}

// ---- tabs: analog (mobility/impedance), tf, ac, operating point ----

function tabRound(b) {
  // the open tab's request, its answer shown in that tab (even if another is open by then)
  const tab = state.tab;
  if (tab === "analog") {
    const req = { ...b, binary: true, analogy: $("analogy").value, scale: Number($("scale").value) || 1 };
    return shown(post("analog", req), (ans) => showTab(tab, ans));
  }
  if (tab === "tf") return shown(post("tf", b), (ans) => showTab(tab, ans));
  return Promise.resolve();
}

function showTab(tab, ans) {
  const panel = tab === "analog" ? $("analog-out") : $("tf-out");
  const msg = $(`${tab}-msg`);
  if (!ans.ok) {
    msg.textContent = (ans.diagnostics || []).map((d) => `${d.line}:${d.col}: ${d.message}${d.hint ? ` (hint: ${d.hint})` : ""}`).join("\n");
    panel.classList.add("stale");
    return;
  }
  msg.textContent = "";
  panel.classList.remove("stale");
  if (tab === "analog") {
    $("analog-netlist").textContent = ans.netlist;
    showSvg($("analog-drawing"), ans.svg);
    compareTable($("compare"), ans.compare);
    const mech = state.last.run && state.last.run.transient;
    overlayPlots($("overlay"), mech, ans.transient, ans.compare, "analog");
    $("compare-verdict").textContent = ans.compare ? (ans.compare.ok ? "every pair agrees" : "some pairs differ") : "";
    document.body.dataset.analog = ans.compare && ans.compare.ok ? "ok" : "differs";
  } else {
    tfPanel($("tf-out"), ans);
  }
}

function openTab(name) {
  state.tab = name;
  for (const b of document.querySelectorAll("#tabs button")) b.classList.toggle("active", b.dataset.tab === name);
  for (const s of document.querySelectorAll(".tab")) s.hidden = s.id !== `tab-${name}`;
}

// ---- examples and save ----

function fillExamples(examples) {
  const sel = $("examples");
  const groups = new Map();
  for (const ex of examples) {
    if (!groups.has(ex.group)) groups.set(ex.group, []);
    groups.get(ex.group).push(ex);
  }
  sel.replaceChildren(new Option("examples…", ""));
  for (const [g, exs] of groups) {
    const og = document.createElement("optgroup");
    og.label = g || "netlists";
    for (const ex of exs) og.appendChild(new Option(ex.title || ex.path, ex.path));
    sel.appendChild(og);
  }
  sel.onchange = async () => {
    if (!sel.value) return;
    const ex = await get("example", { path: sel.value });
    open(ex.path, ex.text);
    sel.value = "";
  };
}

function open(path, text) {
  state.path = path;
  state.set = {};
  state.params = [];
  $("sliders").dataset.names = "";
  $("path").textContent = path || "(unsaved)";
  editor.setText(text);
  state.diags = { check: [], run: [] };
  refresh();
}

async function save() {
  try {
    const ans = await post("save", { path: state.path, text: editor.text() });
    if (ans) status(ans.ok ? `saved ${ans.path}` : (ans.error || "not saved"), ans.ok ? "ok" : "error");
  } catch (e) {
    status(`not saved: ${e.message || e}`, "error");
  }
}

async function start() {
  const [session, schema] = await Promise.all([get("session"), get("schema")]);
  state.schema = schema;
  $("version").textContent = session.version ? `netsim ${session.version}` : "";
  fillExamples(session.examples || []);
  editor = createEditor($("editor"), {
    text: "",
    onChange: schedule,
    onSave: save,
    getSchema: () => state.schema,
    getExtra: () => state.params.map((p) => ({ label: p.name, detail: p.text })),
  });
  for (const b of document.querySelectorAll("#tabs button")) b.onclick = () => { openTab(b.dataset.tab); refresh(); };
  $("analogy").onchange = refresh;
  $("scale").onchange = refresh;
  $("save").onclick = save;
  openTab("analog");
  if (session.netlist) open(session.netlist.path, session.netlist.text);
  else if (session.examples && session.examples.length) {
    const ex = await get("example", { path: session.examples[0].path });
    open(ex.path, ex.text);
  }
}

start().catch((e) => status(`could not start: ${e.message || e}`, "error"));
