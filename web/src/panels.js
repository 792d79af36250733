// panels.js: the page's panels, each drawn from one API answer: the drawing, the parameter
// sliders, the probe statistics, the analog's compare table, the transfer function, and a
// generic view of the ac and operating-point answers. Nothing here knows an element type:
// what is shown is what the answers hold.

import { fmt, plots, polesZeros } from "./plots.js";

const el = (tag, attrs = {}, text) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
};

export function showSvg(parent, svgText) {
  // The server's drawing (netsim's own SVG), without scripts or event handlers should a
  // netlist's text have smuggled any into it.
  if (parent.svgText === svgText) return;     // the server's drawing cache: often the same
  parent.svgText = svgText;
  parent.replaceChildren();
  if (!svgText) return;
  const doc = new DOMParser().parseFromString(svgText, "image/svg+xml");
  const svg = doc.documentElement;
  if (svg.nodeName !== "svg") return;
  svg.querySelectorAll("script, foreignObject").forEach((n) => n.remove());
  for (const n of [svg, ...svg.querySelectorAll("*")]) {
    for (const a of [...n.attributes]) if (/^on/i.test(a.name) || /javascript:/i.test(a.value)) n.removeAttribute(a.name);
  }
  svg.removeAttribute("width");
  svg.removeAttribute("height");
  parent.appendChild(document.importNode(svg, true));
}

export function table(parent, head, rows, cls) {
  // a <table> of strings (a cell may be {text, attrs}: a cell with a class or data-*)
  const t = el("table", cls ? { class: cls } : {});
  const tr = el("tr");
  head.forEach((h) => tr.appendChild(el("th", {}, h)));
  t.appendChild(el("thead")).appendChild(tr);
  const body = t.appendChild(el("tbody"));
  for (const r of rows) {
    const row = body.appendChild(el("tr"));
    for (const c of r) {
      const cell = typeof c === "object" && c !== null ? el("td", c.attrs || {}, c.text) : el("td", {}, c);
      row.appendChild(cell);
    }
  }
  parent.appendChild(t);
  return t;
}

export function statsTable(parent, tr) {
  // RMS, min, max, mean of each probe, to 4 significant digits
  parent.replaceChildren();
  if (!tr) return;
  table(parent, ["probe", "unit", "RMS", "min", "max", "mean"], tr.probes.map((p) => [
    p.name, p.unit,
    { text: fmt(p.rms), attrs: { class: "num rms", "data-probe": p.name } },
    { text: fmt(p.min), attrs: { class: "num" } }, { text: fmt(p.max), attrs: { class: "num" } },
    { text: fmt(p.mean), attrs: { class: "num" } }]), "stats");
}

// ---- sliders ----

function scaleOf(p) {
  // slider position 0..1000 <-> value: logarithmic over a positive range, else linear
  const lo = Number(p.min), hi = Number(p.max);
  if (lo > 0 && hi > lo) {
    return { toValue: (s) => lo * (hi / lo) ** (s / 1000), toPos: (v) => (1000 * Math.log(v / lo)) / Math.log(hi / lo) };
  }
  const a = Number.isFinite(lo) ? lo : -1, b = Number.isFinite(hi) && hi > a ? hi : a + 1;
  return { toValue: (s) => a + ((b - a) * s) / 1000, toPos: (v) => (1000 * (v - a)) / (b - a) };
}

export function sliders(parent, params, set, onSet) {
  // One slider per parameter of /api/check. Moving one sets set[name] to the value text
  // shown beside it (the same text `netsim run --set name=TEXT` would take) and calls
  // onSet(); double-clicking the label puts the netlist's own value back.
  // the same parameters as written: keep the sliders as they are (moved or not)
  const names = params.map((p) => `${p.name}=${p.text}`).join(",");
  if (parent.dataset.names === names) return;
  parent.dataset.names = names;
  parent.replaceChildren();
  for (const p of params) {
    // a number the student wrote gets a slider; one computed from others (expression) does not
    if (typeof p.value !== "number" || !Number.isFinite(p.value) || p.expression) continue;
    const sc = scaleOf(p);
    const row = el("div", { class: "slider", "data-param": p.name });
    const label = el("label", { title: "double-click: back to the netlist's value" });
    const name = el("span", { class: "pname" }, p.name);
    const value = el("output", { class: "pvalue" });
    label.append(name, " = ", value);
    const input = el("input", { type: "range", min: "0", max: "1000", step: "1", "aria-label": p.name });
    const show = (text, moved) => {
      value.textContent = text;
      row.dataset.set = text;
      row.classList.toggle("moved", moved);
    };
    const setPos = (v) => { input.value = String(Math.round(Math.min(1000, Math.max(0, sc.toPos(v))))); };
    if (set[p.name] !== undefined) { show(set[p.name], true); setPos(parseFloat(set[p.name])); }
    else { show(p.text || `${fmt(p.value)} ${p.unit}`.trim(), false); setPos(p.value); }
    input.addEventListener("input", () => {
      const text = `${fmt(sc.toValue(Number(input.value)))} ${p.unit || ""}`.trim();
      set[p.name] = text;
      show(text, true);
      onSet();
    });
    label.addEventListener("dblclick", () => {
      delete set[p.name];
      show(p.text || `${fmt(p.value)} ${p.unit}`.trim(), false);
      setPos(p.value);
      onSet();
    });
    row.append(label, input);
    parent.appendChild(row);
  }
}

// ---- analog, tf, ac, operating point ----

export function compareTable(parent, compare) {
  parent.replaceChildren();
  if (!compare) return;
  table(parent, ["source", "analog", "RMS (source)", "RMS (analog)", "error", "ok"], compare.rows.map((r) => [
    r.a, r.b, { text: fmt(r.rms_a), attrs: { class: "num" } }, { text: fmt(r.rms_b), attrs: { class: "num" } },
    { text: fmt(r.error, 3), attrs: { class: "num" } },
    { text: r.ok ? "ok" : "FAIL", attrs: { class: r.ok ? "ok" : "fail" } }]), "compare");
}

function parts(parent, names) {
  // parent's named child boxes, made once (so the plots among them can be reused)
  if (!parent.parts) {
    parent.parts = {};
    for (const [name, cls] of names) parent.parts[name] = parent.appendChild(el("div", cls ? { class: cls } : {}));
  }
  return parent.parts;
}

export function tfPanel(parent, tf) {
  // G(s), its Bode plot, poles and zeros, and the modes
  const p = parts(parent, [["head"], ["bode", "plots"], ["pz", "pz-row"], ["modes"]]);
  for (const k of ["head", "pz", "modes"]) p[k].replaceChildren();
  if (!tf) { plots(p.bode, []); return; }
  p.head.appendChild(el("p", { class: "latex" }, tf.text || tf.latex || ""));
  p.head.appendChild(el("p", {}, `input ${tf.input_label || tf.input}, output ${tf.output}${tf.unit ? ` (unit ${tf.unit})` : ""}`));
  const f = tf.bode ? tf.bode.f : [];
  plots(p.bode, tf.bode ? [
    { title: "|G| (dB)", x: f, xLabel: "f", xUnit: "Hz", logX: true, file: "bode.csv",
      series: [{ label: "|G|", unit: "dB", values: tf.bode.mag_db }] },
    { title: "phase (°)", x: f, xLabel: "f", xUnit: "Hz", logX: true, file: "bode_phase.csv",
      series: [{ label: "phase", unit: "°", values: tf.bode.phase_deg }] }] : []);
  polesZeros(p.pz, tf.poles || [], tf.zeros || []);
  const lists = p.pz.appendChild(el("div"));
  const cx = ([a, b]) => `${fmt(a)} ${b < 0 ? "−" : "+"} ${fmt(Math.abs(b))}j`;
  table(lists, ["poles (1/s)"], (tf.poles || []).map((z) => [cx(z)]));
  table(lists, ["zeros (1/s)"], (tf.zeros || []).map((z) => [cx(z)]));
  if (tf.gain !== undefined) lists.appendChild(el("p", {}, `gain ${fmt(tf.gain)}`));
  if (tf.modes && tf.modes.length) {
    // every key of the modes, less one that only repeats another (f_n beside natural_frequency_hz)
    const all = [...new Set(tf.modes.flatMap((m) => Object.keys(m)))];
    const same = (a, b) => tf.modes.every((m) => JSON.stringify(m[a]) === JSON.stringify(m[b]));
    const keys = all.filter((k, i) => !all.slice(0, i).some((j) => same(j, k)));
    const cell = (v) => (typeof v === "number" ? fmt(v)
      : Array.isArray(v) && v.length === 2 && v.every((x) => typeof x === "number") ? cx(v)
      : typeof v === "string" ? v : JSON.stringify(v ?? ""));
    table(p.modes, keys, tf.modes.map((m) => keys.map((k) => cell(m[k]))), "modes");
  }
}

export function acPanel(parent, ac) {
  // The netlist's own ac analysis: each output's magnitude (dB) and phase against f, as the
  // server sends them ({f, input, probes: [{name, unit, mag_db, phase_deg}]}); another
  // shape falls back to the generic view
  const p = parts(parent, [["head"], ["plots", "plots"], ["other"]]);
  p.head.replaceChildren();
  p.other.replaceChildren();
  if (!ac || !Array.isArray(ac.f) || !Array.isArray(ac.probes)) {
    plots(p.plots, []);
    if (ac) genericPanel(p.other, ac, "ac");
    return;
  }
  p.head.appendChild(el("p", {}, `input ${ac.input}${ac.input_as ? ` (${ac.input_as})` : ""}`));
  const mag = ac.probes.map((p) => ({ label: `|${p.name}|`, unit: `dB re 1 ${p.unit}`, values: p.mag_db }));
  const ph = ac.probes.map((p) => ({ label: `∠${p.name}`, unit: "°", values: p.phase_deg }));
  plots(p.plots, [
    { title: "magnitude (dB)", x: ac.f, xLabel: "f", xUnit: "Hz", logX: true, series: mag, file: "ac_magnitude.csv", yLabel: "dB" },
    { title: "phase (°)", x: ac.f, xLabel: "f", xUnit: "Hz", logX: true, series: ph, file: "ac_phase.csv" }]);
}

function scalars(obj, prefix = "") {
  // [path, value] of every scalar in obj, depth first
  const out = [];
  for (const [k, v] of Object.entries(obj || {})) {
    const p = prefix ? `${prefix}.${k}` : k;
    if (v !== null && typeof v === "object" && !Array.isArray(v)) out.push(...scalars(v, p));
    else if (!Array.isArray(v)) out.push([p, v]);
  }
  return out;
}

function arrays(obj, prefix = "") {
  // [path, array] of every numeric array in obj
  const out = [];
  for (const [k, v] of Object.entries(obj || {})) {
    const p = prefix ? `${prefix}.${k}` : k;
    if (Array.isArray(v) && v.length && v.every((x) => typeof x === "number")) out.push([p, v]);
    else if (v && typeof v === "object" && !Array.isArray(v)) out.push(...arrays(v, p));
  }
  return out;
}

export function genericPanel(parent, data, title) {
  // Any answer (ac, operating_point): its numeric arrays plotted against its frequency
  // (or first) array, its scalars as a table of name and value.
  parent.replaceChildren();
  if (!data) return;
  const arr = arrays(data);
  const xi = arr.findIndex(([p]) => /(^|\.)(f|freq|f_hz|frequency)$/.test(p));
  if (arr.length > 1 && xi >= 0) {
    const [xp, x] = arr[xi];
    const groups = new Map();
    for (const [p, v] of arr) {
      if (p === xp || v.length !== x.length) continue;
      const leaf = p.split(".").pop();
      if (!groups.has(leaf)) groups.set(leaf, []);
      groups.get(leaf).push({ label: p.slice(0, -leaf.length - 1) || leaf, unit: /db/i.test(leaf) ? "dB" : /deg/.test(leaf) ? "°" : "", values: v });
    }
    const box = parent.appendChild(el("div", { class: "plots" }));
    plots(box, [...groups].map(([leaf, series]) => (
      { title: `${title}: ${leaf}`, x, xLabel: "f", xUnit: "Hz", logX: true, series, file: `${title}_${leaf}.csv` })));
  }
  const rows = scalars(data).map(([p, v]) => [p, { text: typeof v === "number" ? fmt(v, 6) : String(v), attrs: { class: "num" } }]);
  if (rows.length) table(parent, ["", "value"], rows, "generic");
}
