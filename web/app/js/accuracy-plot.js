// The accuracy study's scatter plot (SVG): error (RMSE, mean of R, G, B) against time per frame,
// one point per setting at its median time, coloured and shaped by its knob, with a bar over the
// spread of its runs under it, the baseline ringed (and its second timing, after every
// other setting, as a hollow bar just below it: the noise floor), and the Pareto
// front (the settings no other beats on both) as a step line: from each front point the line
// runs right at its error to the next point's time, then down to it. Read as: with this much
// time, this is the least error any setting reaches.
//
// The axes (web/README.md says the same, and the accuracy test recomputes them from it):
// time runs over every bar, from the lowest end of any to the highest. It is on a log scale
// when the highest is more than 10 times the lowest, from the
// largest 1-2-5 number (1, 2, 5 times a power of ten) at or below the smallest time to the
// smallest one at or above the largest; else linear from and to multiples of a 1-2-5 step about
// a fifth of the range. Error is linear from 0 to the first multiple of a 1-2-5 step about a
// fifth of the largest error that reaches it. rect.plot-area is where those ranges map.
import { svg } from "./dom.js";
import { fmt } from "./format.js";

const EPS = 1e-9;
const VIEW = { w: 720, h: 430 };
const AREA = { x: 84, y: 22, w: 612, h: 330 };
const PAD = 10; // the axes' frame sits this far outside the plot area, so no point sits on it

// The 1-2-5 number at or above x (x > 0).
export function step125(x) {
  const p = 10 ** Math.floor(Math.log10(x));
  const f = x / p;
  return (f <= 1 + EPS ? 1 : f <= 2 + EPS ? 2 : f <= 5 + EPS ? 5 : 10) * p;
}

// The largest 1-2-5 number at or below x, the smallest at or above.
function floor125(x) {
  const k = Math.floor(Math.log10(x));
  for (const m of [10, 5, 2, 1]) if (m * 10 ** k <= x * (1 + EPS)) return m * 10 ** k;
  return 0.5 * 10 ** k;
}
function ceil125(x) {
  const k = Math.floor(Math.log10(x));
  for (const m of [1, 2, 5, 10]) if (m * 10 ** k >= x * (1 - EPS)) return m * 10 ** k;
  return 20 * 10 ** k;
}

function linearTicks(lo, hi, step) {
  const n = Math.round((hi - lo) / step);
  return Array.from({ length: n + 1 }, (_, k) => lo + k * step);
}

// The time axis for times (all > 0): { log, lo, hi, ticks }.
export function timeAxis(times) {
  const min = Math.min(...times), max = Math.max(...times);
  if (max > 10 * min) {
    const lo = floor125(min), hi = ceil125(max);
    const decades = Math.log10(hi / lo);
    const ticks = [];
    for (let k = Math.floor(Math.log10(lo)) - 1; k <= Math.ceil(Math.log10(hi)); k++)
      for (const m of decades > 4 ? [1] : [1, 2, 5]) {
        const v = m * 10 ** k;
        if (v >= lo * (1 - EPS) && v <= hi * (1 + EPS)) ticks.push(v);
      }
    return { log: true, lo, hi, ticks };
  }
  const step = step125((max - min || max) / 5);
  let lo = Math.floor(min / step + EPS) * step, hi = Math.ceil(max / step - EPS) * step;
  if (hi <= lo) {
    lo = Math.max(0, lo - step);
    hi += step;
  }
  return { log: false, lo, hi, ticks: linearTicks(lo, hi, step) };
}

// The error axis for errors (all >= 0): { log: false, lo: 0, hi, ticks }.
export function errorAxis(errors) {
  const max = Math.max(...errors);
  if (!(max > 0)) return { log: false, lo: 0, hi: 1, ticks: linearTicks(0, 1, 0.2) };
  const step = step125(max / 5);
  const hi = Math.ceil(max / step - EPS) * step;
  return { log: false, lo: 0, hi, ticks: linearTicks(0, hi, step) };
}

// v on the axis, mapped to the screen from a (at lo) to b (at hi).
function place(axis, v, a, b) {
  const u = axis.log ? Math.log(v / axis.lo) / Math.log(axis.hi / axis.lo) : (v - axis.lo) / (axis.hi - axis.lo);
  return a + u * (b - a);
}

const r2 = (x) => Math.round(x * 100) / 100;

// --- markers: a shape and a colour per knob (Okabe-Ito colours, easy to tell apart) ---

const COLOURS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#8C564B", "#6B6B6B"];
const SHAPES = {
  circle: () => svg("circle", { r: "6" }),
  square: () => svg("rect", { x: "-5.5", y: "-5.5", width: "11", height: "11" }),
  up: () => svg("path", { d: "M0,-7.5L6.8,5L-6.8,5Z" }),
  diamond: () => svg("path", { d: "M0,-7.5L7.5,0L0,7.5L-7.5,0Z" }),
  down: () => svg("path", { d: "M0,7.5L6.8,-5L-6.8,-5Z" }),
  plus: () => svg("path", { d: "M-2.6,-7.5h5.2v4.9h4.9v5.2h-4.9v4.9h-5.2v-4.9h-4.9v-5.2h4.9Z" }),
  star: () => svg("path", { d: "M0,-8.5L2.2,-2.7L8.1,-2.6L3.5,1L5.2,6.9L0,3.5L-5.2,6.9L-3.5,1L-8.1,-2.6L-2.2,-2.7Z" }),
};
const SHAPE_ORDER = ["circle", "square", "up", "diamond", "down", "plus"];

// { knob: { colour, shape } } for the knobs in the order they first appear; the baseline is a black star.
export function knobStyles(settings) {
  const styles = new Map();
  for (const s of settings) {
    if (styles.has(s.knob)) continue;
    if (s.knob === "baseline") {
      styles.set(s.knob, { colour: "#111111", shape: "star" });
      continue;
    }
    const k = [...styles.keys()].filter((n) => n !== "baseline").length;
    styles.set(s.knob, { colour: COLOURS[k % COLOURS.length], shape: SHAPE_ORDER[k % SHAPE_ORDER.length] });
  }
  return styles;
}

export function marker(style) {
  return svg("g", { class: "marker", fill: style.colour }, SHAPES[style.shape]());
}

// A small SVG of a marker (or the front's line), for the legend.
export function legendSwatch(style, what) {
  const box = svg("svg", { class: "swatch-svg", viewBox: "-10 -10 20 20", width: "18", height: "18", "aria-hidden": "true" });
  if (what === "front") box.append(svg("path", { class: "pareto-front", d: "M-9,-5H2V6" }));
  else if (what === "range") box.append(svg("path", { class: "range-swatch", d: "M-9,0H9M-9,-4V4M9,-4V4" }));
  else if (what === "last") box.append(svg("path", { class: "last-swatch", d: "M-9,0H9M-9,-4V4M9,-4V4" }), svg("circle", { class: "last-swatch", r: "3.5" }));
  else if (what === "baseline") box.append(svg("circle", { class: "baseline-ring", r: "8" }));
  else box.append(marker(style));
  return box;
}

const TICK = 4; // half the height of a bar's end ticks
const BELOW = 11; // the baseline timed last sits this far below the baseline's point

// A bar over a spread at height y: a thin line with a tick at each end.
function rangeBar(cls, x0, x1, y, attrs) {
  return svg("g", { class: cls, ...attrs },
    svg("line", { class: "bar", x1: x0, x2: x1, y1: y, y2: y }),
    svg("line", { class: "end", x1: x0, x2: x0, y1: r2(y - TICK), y2: r2(y + TICK) }),
    svg("line", { class: "end", x1: x1, x2: x1, y1: r2(y - TICK), y2: r2(y + TICK) }));
}

// The baseline timed again after every other setting: its bar, hollow, just below the baseline's
// point (the same error; set apart only so both can be seen), and a hollow circle at its median.
function lastBar(last, base, x, y) {
  const at = r2(y(base.error.rmse_mean) + BELOW);
  const words = `the baseline timed again after every other setting: ${fmt(last.total)} ms (${fmt(last.range[0])}-${fmt(last.range[1])})`;
  const g = rangeBar("baseline-last", x(last.range[0]), x(last.range[1]), at, { "data-median": String(last.total) });
  g.append(svg("circle", { class: "median", cx: x(last.total), cy: at, r: "3.5" }), svg("title", {}, words));
  return g;
}

// The plot. settings: checked settings; styles: knobStyles(settings); describe(s): a point's words;
// last: the baseline timed last (its time, or null); onPick(id) selects a setting; onHover(id |
// null) says which point the pointer or focus is on.
export function accuracyPlot({ settings, styles, describe, last, onPick, onHover }) {
  const base = settings.find((s) => s.baseline);
  const shownLast = last && base ? last : null;
  const xa = timeAxis([...settings, ...(shownLast ? [{ time: shownLast }] : [])].flatMap((s) => s.time.range));
  const ya = errorAxis(settings.map((s) => s.error.rmse_mean));
  const x = (v) => r2(place(xa, v, AREA.x, AREA.x + AREA.w));
  const y = (v) => r2(place(ya, v, AREA.y + AREA.h, AREA.y));
  const bottom = AREA.y + AREA.h + PAD, left = AREA.x - PAD, right = AREA.x + AREA.w + PAD, top = AREA.y - PAD;

  const axes = svg("g", { class: "axes" },
    svg("rect", { class: "frame", x: left, y: top, width: right - left, height: bottom - top }),
    xa.ticks.map((v) => svg("g", { class: "tick x" },
      svg("line", { class: "grid", x1: x(v), x2: x(v), y1: top, y2: bottom }),
      svg("line", { x1: x(v), x2: x(v), y1: bottom, y2: bottom + 5 }),
      svg("text", { x: x(v), y: bottom + 19, "text-anchor": "middle" }, fmt(v)))),
    ya.ticks.map((v) => svg("g", { class: "tick y" },
      svg("line", { class: "grid", x1: left, x2: right, y1: y(v), y2: y(v) }),
      svg("line", { x1: left - 5, x2: left, y1: y(v), y2: y(v) }),
      svg("text", { x: left - 8, y: y(v) + 4, "text-anchor": "end" }, fmt(v)))),
    svg("text", { class: "axis-title", x: AREA.x + AREA.w / 2, y: VIEW.h - 14, "text-anchor": "middle" },
      `time per frame, ms: the median (total of all stages); bars: the spread of the runs${xa.log ? "; log scale" : ""}`),
    svg("text", { class: "axis-title", x: 16, y: AREA.y + AREA.h / 2, "text-anchor": "middle", transform: `rotate(-90 16 ${AREA.y + AREA.h / 2})` },
      "error: RMSE, mean of R, G, B"));

  const front = settings.filter((s) => s.pareto).sort((a, b) => a.time.total - b.time.total || b.error.rmse_mean - a.error.rmse_mean);
  const steps = [];
  front.forEach((s, k) => {
    if (k) steps.push(`${x(s.time.total)},${y(front[k - 1].error.rmse_mean)}`);
    steps.push(`${x(s.time.total)},${y(s.error.rmse_mean)}`);
  });
  const line = front.length ? svg("polyline", { class: "pareto-front", points: steps.join(" "), "data-ids": front.map((s) => s.id).join(" ") }) : null;

  // The bars go under every mark, so no bar hides a point.
  const bars = svg("g", { class: "ranges" },
    settings.map((s) => rangeBar("range", x(s.time.range[0]), x(s.time.range[1]), y(s.error.rmse_mean),
      { "data-id": s.id, stroke: styles.get(s.knob).colour })),
    shownLast ? lastBar(shownLast, base, x, y) : null);

  const points = new Map();
  const layer = svg("g", { class: "points" });
  for (const s of settings) {
    const g = svg("g", { class: `point${s.baseline ? " baseline" : ""}${s.pareto ? " on-front" : ""}`, "data-id": s.id, "data-knob": s.knob,
      transform: `translate(${x(s.time.total)} ${y(s.error.rmse_mean)})`, tabindex: "0", role: "button", "aria-pressed": "false",
      "aria-label": describe(s) },
    svg("title", {}, describe(s)),
    svg("circle", { class: "select-ring", r: "12" }),
    s.baseline ? svg("circle", { class: "baseline-ring", r: "10" }) : null,
    marker(styles.get(s.knob)),
    s.baseline ? svg("text", { class: "point-label", x: "13", y: "-9" }, "baseline") : null);
    g.addEventListener("click", () => onPick(s.id));
    g.addEventListener("keydown", (e) => {
      if (e.key === "Enter" || e.key === " ") {
        e.preventDefault();
        onPick(s.id);
      }
    });
    g.addEventListener("pointerenter", () => onHover(s.id));
    g.addEventListener("pointerleave", () => onHover(null));
    g.addEventListener("focus", () => onHover(s.id));
    g.addEventListener("blur", () => onHover(null));
    points.set(s.id, g);
    layer.append(g);
  }
  const node = svg("svg", { class: "accuracy-plot", id: "acc-plot", viewBox: `0 0 ${VIEW.w} ${VIEW.h}`, role: "group",
    "aria-label": `error against time, one point per setting${xa.log ? "; time on a log scale" : ""}`,
    "data-x-scale": xa.log ? "log" : "linear" },
  svg("rect", { class: "plot-area", x: AREA.x, y: AREA.y, width: AREA.w, height: AREA.h }),
  axes, bars, line, layer);

  return {
    node,
    point: (id) => points.get(id),
    select(id) {
      for (const [k, g] of points) {
        g.classList.toggle("selected", k === id);
        g.setAttribute("aria-pressed", k === id ? "true" : "false");
      }
    },
  };
}
