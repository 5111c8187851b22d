// The viewer: loads the trace, keeps the view's state (in the address's hash), and puts the
// stage strip, the stage's tables, its picture, the equation panel and the pixel history on
// the page.
import { el, clear, note, code } from "./dom.js";
import { TraceError, arr, isObj, str, own } from "./check.js";
import { STAGES, stageFile, loadTrace, traceBase } from "./load.js";
import { readHash, writeHash } from "./hash.js";
import { loadKatex } from "./katex.js";
import { renderStrip, stageInfo, STAGE_TITLES } from "./strip.js";
import { renderEquations, stageEquations } from "./eqpanel.js";
import { equation } from "./equations.js";
import { createInspector } from "./inspector.js";
import { aboutTrace } from "./about.js";
import { VIEWS, PICTURES } from "./registry.js";

const $ = (id) => document.getElementById(id);

let trace = null;
let state = {};
let view = null;
let picture = null;
let inspector = null;

// The keys that belong to one stage's selection; the rest (pixel, trace, zoom) stay.
const STAGE_KEYS = ["polygon", "vertex", "object", "scanline", "plane", "crossing", "corner", "snap", "table"];

function select(patch) {
  const next = { ...state, ...patch };
  if (patch.stage && patch.stage !== state.stage) for (const k of STAGE_KEYS) if (!(k in patch)) delete next[k];
  for (const k of Object.keys(next)) if (next[k] === undefined) delete next[k];
  const stageChanged = next.stage !== state.stage;
  state = next;
  writeHash(state);
  if (stageChanged) showStage();
  else update();
}

// The trace cannot be shown at all: say why instead of an empty page.
function showError(message) {
  $("main").hidden = true;
  $("message").hidden = false;
  clear($("message")).append(el("strong", {}, "This trace cannot be shown. "), message);
}

function stageHeader(stage) {
  const info = stageInfo(trace.manifest, stage);
  const k = STAGES.indexOf(stage) + 1;
  const data = trace.files[stage];
  return el("header", { class: "stage-head" },
    el("h2", {}, `${k} · ${stage}: ${STAGE_TITLES[stage]}`),
    info.why ? note(info.run ? "plan" : "warn", info.run ? "Plan: " : "Skipped by the plan: ", info.why) : null,
    data ? el("p", { class: "eq-chips" }, "Equations: ", arr(data.eq).filter((id) => equation(id)).map((id) =>
      el("span", { class: "chip", title: equation(id).title }, id))) : null);
}

// Why there is nothing to show for a stage, with what to do about it.
function missingStage(stage) {
  const info = stageInfo(trace.manifest, stage);
  if (trace.errors[stage]) return note("error", trace.errors[stage]);
  if (!info.traced) {
    const only = arr(own(own(trace.manifest, "trace_filter"), "stages")).filter((s) => STAGES.includes(s));
    return note("warn", `This stage is not in the trace${only.length ? ` (it was traced with --stages ${only.join(",")})` : ""}. To see it, trace the scene again: `,
      code(`pipetrace trace SCENE -o DIR --stages ${stage}`), " (or without --stages for every stage).");
  }
  return note("error", `${stageFile(stage)} was not loaded.`);
}

function showStage() {
  const stage = state.stage;
  renderStrip($("strip"), trace.manifest, stage, (s) => select({ stage: s }));
  const left = clear($("left"));
  left.append(aboutTrace(trace.manifest), stageHeader(stage));
  view = null;
  const data = trace.files[stage];
  if (data) {
    try {
      view = VIEWS[stage]({ trace, data, stage, select });
      left.append(view.node);
    } catch (e) {
      if (!(e instanceof TraceError) && !(e instanceof TypeError)) throw e;
      view = null;
      left.append(note("error", `${stageFile(stage)} does not have the shape pipetrace writes (${e.message}); trace the scene again.`));
    }
  } else {
    left.append(missingStage(stage));
  }
  try {
    picture = PICTURES[stage]({ trace, stage, select });
  } catch (e) {
    picture = { node: note("error", `The picture cannot be drawn: ${e.message}`), update() {} };
  }
  clear($("picture")).append(picture.node);
  update();
}

function update() {
  const focused = document.activeElement && document.activeElement.dataset ? document.activeElement.dataset.focus : undefined;
  const guard = (f) => {
    try {
      f();
    } catch (e) {
      if (!(e instanceof TraceError) && !(e instanceof TypeError)) throw e;
      $("message").hidden = false;
      clear($("message")).append(`Part of this trace does not have the shape pipetrace writes (${e.message}).`);
    }
  };
  guard(() => view && view.update(state));
  guard(() => picture.update(state));
  guard(() => {
    const eqs = view ? view.equations(state) : null;
    const data = trace.files[state.stage];
    if (eqs && eqs.items.length) renderEquations($("equations"), eqs.title, eqs.items);
    else renderEquations($("equations"), `The equations of this stage${eqs && eqs.title ? ` (${eqs.title})` : ""}:`,
      stageEquations(arr(data && data.eq)), "No equations for this stage.");
  });
  guard(() => inspector.update(state));
  if (focused) {
    const again = document.querySelector(`[data-focus="${CSS.escape(focused)}"]`);
    if (again && again !== document.activeElement) again.focus();
  }
}

// Left and right arrows step through the stages; up and down move between a table's rows.
function onKey(e) {
  if (e.altKey || e.ctrlKey || e.metaKey) return;
  const t = e.target;
  if (t && (t.tagName === "INPUT" || t.tagName === "TEXTAREA" || t.tagName === "SELECT")) return;
  if (e.key === "ArrowLeft" || e.key === "ArrowRight") {
    const k = STAGES.indexOf(state.stage) + (e.key === "ArrowRight" ? 1 : -1);
    if (k >= 0 && k < STAGES.length) {
      e.preventDefault();
      const inStrip = Boolean(t && t.closest && t.closest("#strip"));
      select({ stage: STAGES[k] });
      const b = document.querySelector(`#strip button[data-stage="${STAGES[k]}"]`);
      if (b && inStrip) b.focus();
    }
  } else if ((e.key === "ArrowDown" || e.key === "ArrowUp") && t && t.classList && t.classList.contains("rowsel")) {
    const rows = [...t.closest("tbody").querySelectorAll(":scope > tr > th > button.rowsel")];
    const next = rows[rows.indexOf(t) + (e.key === "ArrowDown" ? 1 : -1)];
    if (next) {
      e.preventDefault();
      next.focus();
      next.click();
    }
  }
}

async function boot() {
  $("boot-hint").remove();
  state = readHash();
  window.addEventListener("keydown", onKey);
  const katexReady = loadKatex();
  if (location.protocol === "file:" && !state.trace) {
    $("trace-info").textContent = "no trace";
    showError("Opened as a file without a trace: add #trace=file:///path/to/trace/ to the address (see web/README.md), or run pipetrace view TRACE_DIR.");
    return;
  }
  try {
    trace = await loadTrace(traceBase(state.trace));
    await katexReady;
  } catch (e) {
    $("trace-info").textContent = "no trace";
    showError(e instanceof TraceError ? e.message : `the trace could not be read (${e.message})`);
    return;
  }
  trace.names = arr(own(trace.files.world, "objects")).map((o) => (isObj(o) ? str(o.name) : ""));
  if (!trace.names.length) trace.names = arr(own(trace.manifest.scene, "objects")).map((o) => (isObj(o) ? str(o.name) : ""));
  $("trace-info").textContent = `${str(trace.manifest.scene_file) || "scene"} · ${trace.W} × ${trace.H} pixels · ${trace.base.href}`;
  inspector = createInspector({ trace, select });
  clear($("pixel")).append(inspector.node);
  if (!STAGES.includes(state.stage)) state.stage = STAGES.find((s) => trace.files[s]) || "world";
  window.addEventListener("hashchange", () => {
    const next = readHash();
    if ((next.trace || "") !== (state.trace || "")) location.reload();
    else {
      const stageChanged = next.stage !== state.stage;
      state = { ...next, stage: STAGES.includes(next.stage) ? next.stage : state.stage };
      if (stageChanged) showStage();
      else update();
    }
  });
  showStage();
  document.body.dataset.ready = "true";
}

boot().catch((e) => showError(`the viewer failed: ${e.message}`));
