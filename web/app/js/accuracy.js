// The accuracy page (a folder written by pipetrace bench --accuracy, accuracy.json checked by
// accuracy-check.js): the scene and the reference, a plot of error against time with one point
// per setting and the Pareto front, a sortable table of every setting, and the selected
// setting's picture beside the ray-cast reference and its error picture. The selection is in
// the address (#setting=shading-flat); the arrow keys move it.
import { el, clear, note, code } from "./dom.js";
import { fmt, num, vec } from "./format.js";
import { IMAGE, SETTING_ID, METRICS, STAGES, paretoMismatches } from "./accuracy-check.js";
import { accuracyPlot, knobStyles, legendSwatch } from "./accuracy-plot.js";
import { accuracyTable } from "./accuracy-table.js";

const $ = (id) => document.getElementById(id);

const label = (s) => (s.baseline ? "baseline" : `${s.knob} = ${s.value}`);

// "3 ms (2.85-3.3)": a median and, beside it, the spread of the runs.
export const timeWords = (t) => `${fmt(t.total)} ms (${fmt(t.range[0])}-${fmt(t.range[1])})`;

// "shading gouraud, interpolation perspective, ...": the baseline's knobs by name.
const baselineWords = (study) => study.baseline.map((b) => `${b.knob} ${typeof b.value === "number" ? fmt(b.value) : b.value}`).join(", ");

// How the times were taken: the file's sentence, the threads, the buffers and the order.
function timingWords(study) {
  const t = study.timing;
  const runs = `the median of ${study.runs} run${study.runs === 1 ? "" : "s"} per setting, and the spread of the runs`;
  return [t.method || runs, t.threads !== undefined ? `${t.threads} thread${t.threads === 1 ? "" : "s"}` : null,
    t.buffers ? `buffers ${t.buffers}` : null, t.order || null].filter(Boolean).join("; ");
}

// A point's or a row's words: its knob, value, time and errors.
function describe(s) {
  const e = s.error;
  return `${label(s)}: ${timeWords(s.time)}; RMSE ${fmt(e.rmse_mean)} (R ${fmt(e.rmse[0])}, G ${fmt(e.rmse[1])}, B ${fmt(e.rmse[2])}); ` +
    `max ${fmt(e.max_mean)}; coverage wrong ${fmt(e.coverage_wrong)} px; depth order wrong ${fmt(e.depth_order_wrong)} px; ` +
    `highlight ${fmt(e.highlight.difference)}${s.pareto ? "; on the Pareto front" : ""}`;
}

// A picture the study names, inside its folder; null for any other name (accuracy-check.js
// refused those already: this is the second lock).
function imageURL(base, name) {
  return typeof name === "string" && IMAGE.test(name) ? new URL(name, base).href : null;
}

// The page's own styles, beside the viewer's (no inline style sheet: the CSP allows only files).
function addStyles() {
  if (document.querySelector("link[data-accuracy]")) return;
  document.head.append(el("link", { rel: "stylesheet", href: new URL("../accuracy.css", import.meta.url).href, "data-accuracy": "" }));
}

function facts(study) {
  const r = study.reference;
  const metrics = METRICS.filter((k) => study.metrics[k]);
  return el("header", { class: "stage-head acc-head" },
    el("h2", {}, "Accuracy against time: ", study.sceneFile || "the scene"),
    el("dl", { class: "kv", id: "acc-facts" },
      el("dt", {}, "scene"), el("dd", { "data-fact": "scene" }, study.sceneFile || "—"),
      el("dt", {}, "image"), el("dd", { "data-fact": "image" }, `${study.width} × ${study.height} pixels`),
      el("dt", {}, "timing"), el("dd", { "data-fact": "runs" }, timingWords(study)),
      el("dt", {}, "reference"), el("dd", { "data-fact": "reference" }, r.method, ", ", num(r.rays), " rays per pixel, made in ", num(r.seconds), " s"),
      el("dt", {}, "baseline"), el("dd", { "data-fact": "baseline" }, study.baseline.length ? `baseline: ${baselineWords(study)}` : "—"),
      lastFacts(study),
      el("dt", {}, "settings"), el("dd", { "data-fact": "settings" },
        `${study.settings.length}: each changes one knob of the baseline and is compared with the reference`)),
    metrics.length ? el("details", { class: "about" }, el("summary", {}, "What the errors mean"),
      el("dl", { class: "kv" }, metrics.map((k) => [el("dt", {}, k), el("dd", {}, study.metrics[k])]))) : null);
}

// The baseline's two timings side by side: how far apart they are is the noise floor.
function lastFacts(study) {
  const base = study.settings.find((s) => s.baseline);
  if (!study.baselineLast || !base) return null;
  return [el("dt", {}, "noise floor"), el("dd", { "data-fact": "baseline-last" },
    `the baseline timed first ${timeWords(base.time)}, timed again after every other setting ${timeWords(study.baselineLast)}`)];
}

function legend(study, styles) {
  const counts = new Map();
  for (const s of study.settings) counts.set(s.knob, (counts.get(s.knob) || 0) + 1);
  return el("ul", { class: "acc-legend", id: "acc-legend", "aria-label": "legend" },
    [...styles].map(([knob, style]) => el("li", { "data-knob": knob }, legendSwatch(style), `${knob} (${counts.get(knob)})`)),
    study.settings.some((s) => s.baseline) ? el("li", {}, legendSwatch(null, "baseline"), "the baseline") : null,
    el("li", {}, legendSwatch(null, "range"), "the spread of the runs"),
    study.baselineLast && study.settings.some((s) => s.baseline)
      ? el("li", { id: "acc-legend-last" }, legendSwatch(null, "last"), "the baseline timed again last (drawn just below it)") : null,
    study.settings.some((s) => s.pareto) ? el("li", {}, legendSwatch(null, "front"), "Pareto front: the least error for the time") : null);
}

// One of the three pictures: an image, a mark on the brightest highlight, words if it is missing.
function figure(kind, caption, W, H) {
  const img = el("img", { id: `acc-image-${kind}`, class: "pixelated", alt: caption, width: String(W), height: String(H) });
  const mark = el("div", { class: "pixel-marker", hidden: true });
  const missing = el("div", { class: "image-missing", hidden: true });
  const cap = el("figcaption", {}, caption);
  img.addEventListener("error", () => {
    img.hidden = true;
    missing.hidden = false;
    missing.textContent = `${img.dataset.name} could not be read`;
  });
  const node = el("figure", { class: "acc-fig", "data-kind": kind },
    el("div", { class: "acc-frame", style: `aspect-ratio: ${W} / ${H}` }, img, mark, missing), cap);
  return {
    node,
    set(src, name, words, at) {
      cap.textContent = words;
      img.dataset.name = name;
      if (img.getAttribute("src") !== src) {
        img.hidden = false;
        missing.hidden = true;
        img.setAttribute("src", src);
      }
      mark.hidden = !at;
      if (at) {
        mark.style.left = `${(at[0] / W) * 100}%`;
        mark.style.top = `${(at[1] / H) * 100}%`;
        mark.style.width = `${100 / W}%`;
        mark.style.height = `${100 / H}%`;
      }
    },
  };
}

// A time in full: the median and range of the total, then each stage's median and range.
function timeDetails(t) {
  const range = (r) => (r ? [" (", num(r[0]), "-", num(r[1]), ")"] : []);
  const stages = STAGES.filter((st) => t.stages[st] !== null);
  return [num(t.total), " ms", ...range(t.range), ", the median (in brackets the spread of the runs)",
    stages.length ? ["; ", stages.map((st, k) => [k ? ", " : "", `${st} `, num(t.stages[st]), ...range(t.ranges[st])])] : null];
}

// The selected setting: its picture, the reference, its error picture and all its numbers.
function selectionPanel(study) {
  const W = study.width, H = study.height;
  const title = el("h2", { id: "acc-selected-title" });
  const tags = el("p", { class: "acc-tags" });
  const rendered = figure("setting", "this setting", W, H);
  const reference = figure("reference", "the reference", W, H);
  const error = figure("error", "the error", W, H);
  const numbers = el("dl", { class: "kv", id: "acc-selected-facts" });
  const node = el("div", { class: "acc-selected", id: "acc-selected" }, title, tags,
    el("div", { class: "acc-figs" }, rendered.node, reference.node, error.node), numbers);
  return {
    node,
    show(s) {
      const e = s.error, h = e.highlight;
      title.textContent = label(s);
      clear(tags).append(...[code(s.id), s.baseline ? el("span", { class: "chip" }, "baseline") : null,
        s.pareto ? el("span", { class: "chip" }, "on the Pareto front") : null].filter(Boolean));
      rendered.set(imageURL(study.base, s.image), s.image, `${label(s)} (${s.image}); the mark: its brightest highlight`, h.rendered_at);
      reference.set(imageURL(study.base, study.reference.image), study.reference.image,
        `the ray-cast reference (${study.reference.image}); the mark: its brightest highlight`, h.reference_at);
      error.set(imageURL(study.base, s.errorImage), s.errorImage, `|this setting − reference| per pixel, × 4 (${s.errorImage})`, null);
      clear(numbers).append(
        el("dt", {}, "time"), el("dd", { "data-fact": "time" }, timeDetails(s.time)),
        el("dt", {}, "RMSE"), el("dd", { "data-fact": "rmse" }, num(e.rmse_mean), " mean of R, G, B ", vec(e.rmse)),
        el("dt", {}, "max"), el("dd", { "data-fact": "max" }, num(e.max_mean), " mean of R, G, B ", vec(e.max)),
        el("dt", {}, "coverage wrong"), el("dd", { "data-fact": "coverage" }, num(e.coverage_wrong), " pixels"),
        el("dt", {}, "depth order wrong"), el("dd", { "data-fact": "depth-order" }, num(e.depth_order_wrong), " pixels"),
        el("dt", {}, "highlight"), el("dd", { "data-fact": "highlight" }, "reference ", num(h.reference), " at ", vec(h.reference_at),
          ", this setting ", num(h.rendered), " at ", vec(h.rendered_at), ", difference ", num(h.difference)),
        el("dt", {}, "polygons"), el("dd", { "data-fact": "polygons" }, num(s.polygons)));
    },
  };
}

// --- the address: #setting=ID (and #trace=, kept as it is) ---

const hashParams = () => new URLSearchParams(location.hash.replace(/^#/, ""));

function hashSetting() {
  const v = hashParams().get("setting");
  return v === null ? undefined : v;
}

function writeSetting(id) {
  const old = hashParams();
  const params = new URLSearchParams();
  if (old.get("trace")) params.set("trace", old.get("trace"));
  params.set("setting", id);
  history.replaceState(null, "", `#${params.toString().replace(/%2F/g, "/").replace(/%3A/g, ":")}`);
}

// study: { base, ...checkAccuracy(accuracy.json) }.
export function showAccuracy(study) {
  addStyles();
  document.body.classList.add("accuracy-page");
  const settings = study.settings;
  const byId = new Map(settings.map((s) => [s.id, s]));
  $("trace-info").textContent = `${study.sceneFile || "scene"} · accuracy against time, ${settings.length} settings · ` +
    `${study.width} × ${study.height} pixels · ${study.base.href}`;

  let selected = null;
  const styles = knobStyles(settings);
  const readout = el("p", { class: "acc-readout", id: "acc-readout", "aria-live": "polite" });
  const showReadout = (id) => {
    const s = byId.get(id) || byId.get(selected);
    readout.textContent = s ? `${id && id !== selected ? "" : "Selected: "}${describe(s)}` : "";
  };
  const plot = accuracyPlot({ settings, styles, describe, last: study.baselineLast, onPick: (id) => select(id), onHover: showReadout });
  const table = accuracyTable({ study, onSelect: (id) => select(id) });
  const panel = selectionPanel(study);
  const warning = el("p", { class: "note warn", id: "acc-warning", role: "status", hidden: true });

  function select(id, { write = true } = {}) {
    const s = byId.get(id);
    if (!s) return;
    selected = id;
    plot.select(id);
    table.select(id);
    panel.show(s);
    showReadout(null);
    if (write) writeSetting(id);
    document.body.dataset.setting = id;
  }

  const wrong = paretoMismatches(settings);
  const left = clear($("left"));
  // (append() would write a null as the word "null": leave the missing parts out.)
  left.append(...[facts(study),
    wrong.length ? note("warn", `accuracy.json's pareto flags do not match its numbers for ${wrong.slice(0, 8).join(", ")}` +
      `${wrong.length > 8 ? ` and ${wrong.length - 8} more` : ""}: `,
      "the front drawn is the one the file gives; run pipetrace bench --accuracy again.") : null,
    warning,
    el("section", { class: "acc-plot-card", "aria-label": "error against time" },
      el("h3", {}, "Error against time, one point per setting"), plot.node, legend(study, styles), readout,
      el("p", { class: "note" }, "Hover or focus a point for its numbers; click it (or its row) to see its picture. ",
        "← and → step through the settings by time, ↑ and ↓ through the table's rows.")),
    table.node].filter(Boolean));
  clear($("picture")).append(panel.node);
  $("equations").hidden = true;
  $("pixel").hidden = true;

  // The first setting shown: the address's, else the baseline, else the first.
  const first = settings.find((s) => s.baseline) || settings[0];
  const asked = hashSetting();
  if (asked !== undefined && !(SETTING_ID.test(asked) && byId.has(asked))) {
    warning.hidden = false;
    warning.textContent = `There is no setting ${JSON.stringify(asked.slice(0, 64))} in this study; showing ${first.id}.`;
  }
  select(byId.has(asked) ? asked : first.id);

  const byTime = [...settings].sort((a, b) => a.time.total - b.time.total || a.error.rmse_mean - b.error.rmse_mean).map((s) => s.id);
  window.addEventListener("keydown", (e) => onKey(e, { byTime, table, plot, select, selected: () => selected }));
  const trace = hashParams().get("trace") || "";
  window.addEventListener("hashchange", () => {
    if ((hashParams().get("trace") || "") !== trace) {
      location.reload();
      return;
    }
    const id = hashSetting();
    if (id === selected) return;
    if (id === undefined) {
      writeSetting(selected);
    } else if (byId.has(id)) {
      warning.hidden = true;
      select(id, { write: false });
    } else {
      warning.hidden = false;
      warning.textContent = `There is no setting ${JSON.stringify(id.slice(0, 64))} in this study; still showing ${selected}.`;
      writeSetting(selected);
    }
  });
}

// ← → by time (along the plot), ↑ ↓ through the table's rows as sorted. Focus follows when it
// was on a point or a row's button.
function onKey(e, { byTime, table, plot, select, selected }) {
  if (e.altKey || e.ctrlKey || e.metaKey) return;
  const t = e.target;
  if (t && (t.tagName === "INPUT" || t.tagName === "TEXTAREA" || t.tagName === "SELECT")) return;
  const order = e.key === "ArrowLeft" || e.key === "ArrowRight" ? byTime : e.key === "ArrowUp" || e.key === "ArrowDown" ? table.order() : null;
  if (!order) return;
  const k = order.indexOf(selected()) + (e.key === "ArrowRight" || e.key === "ArrowDown" ? 1 : -1);
  e.preventDefault();
  if (k < 0 || k >= order.length) return;
  const onPoint = Boolean(t && t.closest && t.closest("#acc-plot .point"));
  const onRow = Boolean(t && t.closest && t.closest("#acc-table button.rowsel"));
  select(order[k]);
  if (onPoint) plot.point(order[k]).focus();
  else if (onRow) table.button(order[k]).focus();
}
