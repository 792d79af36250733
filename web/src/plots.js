// plots.js: the page's plots, all uPlot (small, fast on 10^4-point series, canvas-drawn).
//
// Every plot: drag to zoom (x), double-click to zoom out, the legend shows the values under
// the cursor with their units, and "CSV" downloads the data shown (the zoomed x range).

import uPlot from "uplot";

const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
                "#17becf", "#7f7f7f", "#bcbd22"];

export function fmt(v, digits = 4) {
  // v to `digits` significant digits, plainly (1.234e-5 only outside 1e-3 .. 1e5)
  if (v === null || v === undefined || Number.isNaN(v)) return "–";
  if (v === 0) return "0";
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(digits - 1).replace(/\.?0+e/, "e");
  return String(Number(v.toPrecision(digits)));
}

function csvOf(u, names) {
  // the CSV text of the points of u inside its current x range
  const [xs, ...ys] = u.data;
  const { min, max } = u.scales.x;
  const rows = [names.join(",")];
  for (let i = 0; i < xs.length; i++) {
    if (xs[i] < min || xs[i] > max) continue;
    rows.push([xs[i], ...ys.map((y) => y[i])].map((v) => (v == null ? "" : String(v))).join(","));
  }
  return rows.join("\n") + "\n";
}

function download(name, text) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type: "text/csv" }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

function card(parent, title) {
  // a titled box with a CSV button, holding one plot
  const box = document.createElement("div");
  box.className = "plot";
  const head = document.createElement("div");
  head.className = "plot-head";
  head.innerHTML = `<span class="plot-title"></span><button class="csv" title="download the data shown as CSV">CSV</button>`;
  head.querySelector(".plot-title").textContent = title;
  box.appendChild(head);
  parent.appendChild(box);
  return box;
}

function widthOf(el) {
  return Math.max(240, Math.floor(el.getBoundingClientRect().width) - 8);
}

export function plot(parent, { title, x, xLabel, xUnit, series, logX = false, height = 200, file, yLabel }) {
  // One uPlot in a card. series: [{label, unit, values, dash?, scaleBy?}] (scaleBy: the
  // plotted values are values*scaleBy, the legend shows the true value); yLabel: the y
  // axis' title (default: the series' units). Returns the uPlot.
  const box = card(parent, title);
  const opts = {
    width: widthOf(parent.classList.contains("plots") ? box : parent),
    height,
    cursor: { drag: { x: true, y: false }, focus: { prox: 16 } },
    focus: { alpha: 0.35 },
    legend: { live: true },
    scales: { x: logX ? { time: false, distr: 3 } : { time: false } },
    series: [
      { label: xLabel, value: (u, v) => (v == null ? "–" : `${fmt(v)} ${xUnit}`) },
      ...series.map((s, i) => ({
        label: s.label,
        stroke: s.color || COLORS[i % COLORS.length],
        width: 1.5,
        dash: s.dash,
        value: (u, v) => (v == null ? "–" : `${fmt(s.scaleBy ? v / s.scaleBy : v)} ${s.unit}`),
      })),
    ],
    axes: [{ label: `${xLabel} (${xUnit})` },
           { label: yLabel || [...new Set(series.filter((s) => !s.scaleBy).map((s) => s.unit))].join(", "), size: 60 }],
  };
  const u = new uPlot(opts, dataOf({ x, series }), box);
  const names = [`${xLabel} [${xUnit}]`, ...series.map((s) => `${s.label} [${s.unit}]`)];
  box.querySelector(".csv").onclick = () => download(file || `${title}.csv`, csvOf(u, names));
  u.observer = new ResizeObserver(() => u.setSize({ width: widthOf(box), height }));
  u.observer.observe(box);
  return u;
}

function dataOf({ x, series }) {
  // uPlot's data: [x, y1, y2, ...], a scaled series multiplied out
  return [x, ...series.map((s) => (s.scaleBy ? s.values.map((v) => v * s.scaleBy) : s.values))];
}

export function plots(parent, specs) {
  // Show `specs` (plot()'s options, one per plot) in parent. When they are the same plots
  // as last time (titles, series, units), only the data is swapped: a slider's re-run then
  // redraws in place, without building the plots anew, and a zoomed plot stays zoomed.
  const key = JSON.stringify(specs.map((s) => [s.title, s.xLabel, s.xUnit, s.logX, s.height, s.yLabel,
    s.series.map((x) => [x.label, x.unit, x.scaleBy])]));
  if (parent.plotKey === key && parent.plots) {
    parent.plots.forEach((u, i) => {
      const { min, max } = u.scales.x;
      const x0 = u.data[0][0], x1 = u.data[0][u.data[0].length - 1];
      const zoomed = min > x0 || max < x1;
      u.setData(dataOf(specs[i]));
      if (zoomed) u.setScale("x", { min, max });
    });
    return;
  }
  for (const u of parent.plots || []) { u.observer.disconnect(); u.destroy(); }
  parent.replaceChildren();
  parent.plotKey = key;
  parent.plots = specs.map((s) => plot(parent, s));
}

export function timePlots(parent, tr, opts = {}) {
  // The probes of a transient ({t, probes: [{name, unit, values}]}), one plot per unit.
  const byUnit = new Map();
  for (const p of (tr && tr.t ? tr.probes : [])) {
    if (!byUnit.has(p.unit)) byUnit.set(p.unit, []);
    byUnit.get(p.unit).push(p);
  }
  plots(parent, [...byUnit].map(([unit, ps]) => ({
    title: ps.map((p) => p.name).join(", "), x: tr.t, xLabel: "t", xUnit: "s",
    series: ps.map((p) => ({ label: p.name, unit: p.unit || unit, values: p.values })),
    file: `${opts.name || "run"}_${(unit || "1").replace(/[^\w]+/g, "_")}.csv`,
  })));
}

export function overlayPlots(parent, mech, analog, compare, name) {
  // The paper's Fig. 7: each compare row's two curves on one plot, the source network's
  // probe solid and the analog's dashed. The server sends both on the source's time grid,
  // the analog's already scaled into the source's unit (values_a, values_b, unit); an
  // answer without them is drawn from the two transients, the analog's curve scaled by
  // rms_a/rms_b (its legend value then stays in its own unit).
  const find = (tr, n) => tr && tr.probes.find((p) => p.name === n);
  const specs = [];
  for (const r of compare ? compare.rows : []) {
    const file = `${name || "analog"}_${r.a}_vs_${r.b}.csv`.replace(/[^\w.]+/g, "_");
    let x, series;
    if (compare.t && r.values_a && r.values_b) {
      x = compare.t;
      series = [{ label: r.a, unit: r.unit, values: r.values_a, color: COLORS[0] },
                { label: `${r.b} (analog)`, unit: r.unit, values: r.values_b, dash: [6, 4], color: COLORS[1] }];
    } else {
      const a = find(mech, r.a), b = find(analog, r.b);
      if (!a || !b) continue;
      x = mech.t;
      series = [{ label: r.a, unit: a.unit, values: a.values, color: COLORS[0] },
                { label: `${r.b} (analog)`, unit: b.unit, values: sameTimes(mech.t, analog.t, b.values),
                  dash: [6, 4], color: COLORS[1], scaleBy: r.rms_b ? r.rms_a / r.rms_b : 1 }];
    }
    specs.push({ title: `${r.a} vs ${r.b}`, x, xLabel: "t", xUnit: "s", height: 160, series, file });
  }
  plots(parent, specs);
}

function sameTimes(t, tb, vb) {
  // vb (given at times tb) at the times t, linearly interpolated (the two runs may not
  // share their output times)
  if (tb.length === t.length && tb.every((v, i) => v === t[i])) return vb;
  const out = new Array(t.length);
  let j = 0;
  for (let i = 0; i < t.length; i++) {
    while (j < tb.length - 2 && tb[j + 1] < t[i]) j++;
    const w = (t[i] - tb[j]) / ((tb[j + 1] - tb[j]) || 1);
    out[i] = vb[j] + Math.min(1, Math.max(0, w)) * (vb[j + 1] - vb[j]);
  }
  return out;
}

export function polesZeros(parent, poles, zeros) {
  // The s-plane: poles as x, zeros as o (a small SVG: uPlot draws lines, not markers alone)
  const pts = [...poles, ...zeros];
  const W = 320, H = 240, pad = 28;
  const re = pts.map((p) => p[0]).concat([0]), im = pts.map((p) => p[1]).concat([0]);
  const span = (v) => { const a = Math.min(...v), b = Math.max(...v); return [a - 0.1 * (b - a || 1), b + 0.1 * (b - a || 1)]; };
  const [x0, x1] = span(re), [y0, y1] = span(im);
  const X = (v) => pad + ((v - x0) / (x1 - x0)) * (W - 2 * pad);
  const Y = (v) => H - pad - ((v - y0) / (y1 - y0)) * (H - 2 * pad);
  let s = `<svg xmlns="http://www.w3.org/2000/svg" class="pz" viewBox="0 0 ${W} ${H}" width="${W}" height="${H}">`;
  s += `<line x1="${pad}" x2="${W - pad}" y1="${Y(0)}" y2="${Y(0)}" class="axis"/>`;
  s += `<line x1="${X(0)}" x2="${X(0)}" y1="${pad}" y2="${H - pad}" class="axis"/>`;
  s += `<text x="${W - 4}" y="${H - 6}" text-anchor="end">Re (1/s)</text><text x="4" y="12">Im (1/s)</text>`;
  for (const [a, b] of poles) {
    const x = X(a), y = Y(b);
    s += `<path d="M${x - 5},${y - 5}L${x + 5},${y + 5}M${x - 5},${y + 5}L${x + 5},${y - 5}" class="pole"><title>pole ${fmt(a)} ${b < 0 ? "−" : "+"} ${fmt(Math.abs(b))}j</title></path>`;
  }
  for (const [a, b] of zeros) s += `<circle cx="${X(a)}" cy="${Y(b)}" r="5" class="zero"><title>zero ${fmt(a)} ${b < 0 ? "−" : "+"} ${fmt(Math.abs(b))}j</title></circle>`;
  parent.insertAdjacentHTML("beforeend", s + "</svg>");
}
