// The viewer: loads the trace (or an animation's frames, one trace each), keeps the view's state
// (in the address's hash), and puts the stage strip, the frame strip, the stage's tables, its
// picture, the equation panel and the pixel history on the page.
import { el, clear, note, code } from "./dom.js";
import { TraceError, arr, isObj, str, own } from "./check.js";
import { STAGES, stageFile, loadTrace, loadLocation, frameBase, traceBase } from "./load.js";
import { readHash, writeHash } from "./hash.js";
import { loadKatex } from "./katex.js";
import { planSays, renderStrip, stageInfo, STAGE_TITLES } from "./strip.js";
import { renderEquations, stageEquations } from "./eqpanel.js";
import { equation } from "./equations.js";
import { createInspector } from "./inspector.js";
import { createWhy } from "./why.js";
import { aboutTrace } from "./about.js";
import { VIEWS, PICTURES } from "./registry.js";
import { stageFiles } from "./pictures/files.js";
import { createFrameBar } from "./frames.js";
import { showAccuracy } from "./accuracy.js";
import { fmt } from "./format.js";
import { isEmbedded, embeddedSummary } from "./embedded.js";
import { stageDifferences, blendCard, compareSummary } from "./compare.js";
import { collectTables, withCounterparts } from "./table.js";

const $ = (id) => document.getElementById(id);

let trace = null;
let state = {};
let view = null;
let picture = null;
let inspector = null;
let why = null;
// A second trace to compare with (#compare=URL): its trace, per stage what differs, its inspector.
let compared = null;
let diffs = null;
let comparedInspector = null;
// An animation (animation.json): its checked index, the frame strip, and the frames read so far.
let animation = null;
let frameBar = null;
let frameToken = 0;
const frameCache = new Map();
const CACHED_FRAMES = 8;

// The keys that belong to one stage's selection; the rest (pixel, trace, frame, zoom) stay.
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

// The trace to show: its objects' names, the pixel inspector on its final image, a stage.
function adopt(t) {
  trace = t;
  trace.names = arr(own(trace.files.world, "objects")).map((o) => (isObj(o) ? str(o.name) : ""));
  if (!trace.names.length) trace.names = arr(own(trace.manifest.scene, "objects")).map((o) => (isObj(o) ? str(o.name) : ""));
  const size = `${trace.W} × ${trace.H} pixels`;
  const entry = animation && animation.frames.find((f) => f.frame === state.frame);
  $("trace-info").textContent = entry
    ? `${animation.sceneFile || str(trace.manifest.scene_file) || "scene"} · animation, frame ${entry.frame} (t = ${fmt(entry.t)} s) · ${size} · ${trace.base.href}`
    : `${str(trace.manifest.scene_file) || "scene"} · ${size} · ${isEmbedded() ? embeddedSummary() : trace.base.href}`;
  inspector = createInspector({ trace, select });
  clear($("pixel")).append(inspector.node);
  why = createWhy({ trace });
  clear($("why-card")).append(why.node);
  if (compared) {
    comparedInspector = createInspector({ trace: compared, select, suffix: "-compared", title: "Pixel history of the compared trace" });
    $("pixel").append(comparedInspector.node);
  }
  if (!STAGES.includes(state.stage)) state.stage = STAGES.find((s) => trace.files[s]) || "world";
}

// --- an animation: one trace per frame, the stage and the selection kept from frame to frame ---

function frameListed(frame) {
  return Boolean(animation) && animation.frames.some((f) => f.frame === frame);
}

async function readFrame(frame) {
  if (frameCache.has(frame)) return frameCache.get(frame);
  const base = frameBase(animation, frame);
  if (!base) throw new TraceError(`frame ${frame} is not listed in animation.json`);
  const t = await loadTrace(base);
  frameCache.set(frame, t);
  if (frameCache.size > CACHED_FRAMES) frameCache.delete(frameCache.keys().next().value);
  return t;
}

// Shows a frame animation.json lists (callers check): reads its trace, keeps state.stage and
// the selection, and redraws. A later call wins over one still reading.
async function showFrame(frame) {
  const token = ++frameToken;
  state.frame = frame;
  writeHash(state);
  frameBar.update(frame, trace ? trace.names : [], true);
  document.body.dataset.loading = "true";
  let t;
  try {
    t = await readFrame(frame);
  } catch (e) {
    if (token !== frameToken) return;
    delete document.body.dataset.loading;
    frameBar.update(frame, trace ? trace.names : [], false);
    $("main").hidden = true;
    $("message").hidden = false;
    clear($("message")).append(el("strong", {}, `Frame ${frame} cannot be shown. `),
      e instanceof TraceError ? e.message : `its trace could not be read (${e.message})`, " Step to another frame.");
    document.body.dataset.frame = String(frame);
    return;
  }
  if (token !== frameToken) return;
  $("main").hidden = false;
  $("message").hidden = true;
  clear($("message"));
  adopt(t);
  frameBar.update(frame, trace.names, false);
  showStage();
  delete document.body.dataset.loading;
  document.body.dataset.frame = String(frame);
}

function goFrame(frame) {
  if (!frameListed(frame)) return;
  frameBar.warn(null);
  if (frame !== state.frame || document.body.dataset.frame !== String(frame)) showFrame(frame);
}

function stageHeader(stage) {
  const info = stageInfo(trace.manifest, stage);
  const k = STAGES.indexOf(stage) + 1;
  const data = trace.files[stage];
  return el("header", { class: "stage-head" },
    el("h2", {}, `${k} · ${stage}: ${STAGE_TITLES[stage]}`),
    info.why ? note("plan", info.reduced ? "Reduced by the plan: " : "Plan: ", planSays(info)) : null,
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

// The stage's view; when comparing, with the cells that differ from the compared trace's marked.
function stageView(stage, data) {
  const build = () => VIEWS[stage]({ trace, data, stage, select });
  const other = compared && compared.files[stage];
  if (!other) return build();
  let tables = null;
  try {
    tables = collectTables(() => VIEWS[stage]({ trace: compared, data: other, stage, select: () => {} }));
  } catch (e) {
    if (!(e instanceof TraceError) && !(e instanceof TypeError)) throw e;
  }
  return tables ? withCounterparts(tables, build) : build();
}

function showStage() {
  const stage = state.stage;
  renderStrip($("strip"), trace.manifest, stage, (s) => select({ stage: s }), diffs);
  const left = clear($("left"));
  left.append(aboutTrace(trace.manifest), compared ? compareSummary(compared, diffs) : null, stageHeader(stage));
  view = null;
  const data = trace.files[stage];
  if (data) {
    try {
      view = stageView(stage, data);
      left.append(view.node);
      const files = stageFiles(trace, data);
      if (files) left.append(files);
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
  why.update(state).catch((e) => clear($("why")).append(note("error", `explain's answer could not be shown (${e.message})`)));
  if (comparedInspector) guard(() => comparedInspector.update(state));
  if (focused) {
    const again = document.querySelector(`[data-focus="${CSS.escape(focused)}"]`);
    if (again && again !== document.activeElement) again.focus();
  }
}

// Left and right arrows step through the stages; up and down move between a table's rows;
// in an animation [ and ] (or Page Up and Page Down) step through the frames.
function onKey(e) {
  if (e.altKey || e.ctrlKey || e.metaKey) return;
  const t = e.target;
  const range = Boolean(t && t.tagName === "INPUT" && t.type === "range");
  if (t && (t.tagName === "TEXTAREA" || t.tagName === "SELECT" || (t.tagName === "INPUT" && !range))) return;
  // A slider keeps its own Page Up and Page Down; [ and ] mean frames everywhere.
  if (frameBar && (e.key === "[" || e.key === "]" || (!range && (e.key === "PageUp" || e.key === "PageDown")))) {
    e.preventDefault();
    frameBar.step(e.key === "]" || e.key === "PageDown" ? 1 : -1);
    return;
  }
  if (range || !trace) return;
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

function onHashChange() {
  const next = readHash();
  if ((next.trace || "") !== (state.trace || "") || (next.compare || "") !== (state.compare || "")) {
    location.reload();
    return;
  }
  const stage = STAGES.includes(next.stage) ? next.stage : state.stage;
  const stageChanged = stage !== state.stage;
  const redraw = () => {
    if (!trace) return;
    if (stageChanged) showStage();
    else update();
  };
  if (!animation) {
    delete next.frame;
    state = { ...next, stage };
    redraw();
    return;
  }
  if (!frameListed(next.frame)) {
    // Not a frame animation.json lists: stay on the frame shown, and say so.
    frameBar.warn(next.frame === undefined ? null : `Frame ${next.frame} is not in this animation; still showing frame ${state.frame}.`);
    state = { ...next, stage, frame: state.frame };
    writeHash(state);
    redraw();
    return;
  }
  const frameChanged = next.frame !== state.frame;
  state = { ...next, stage };
  frameBar.warn(null);
  if (frameChanged) showFrame(next.frame);
  else redraw();
}

// The trace #compare= names, beside the one shown; one that cannot be read is said, and the
// page goes on without it.
async function loadCompared(shown) {
  const box = $("compare");
  try {
    if (isEmbedded()) throw new TraceError("an exported file holds one trace; compare two trace folders with pipetrace view A B");
    const found = await loadLocation(traceBase(state.compare));
    if (!found.trace) throw new TraceError("it is not a single trace (an animation or an accuracy study is not compared)");
    compared = found.trace;
    compared.names = arr(own(compared.files.world, "objects")).map((o) => (isObj(o) ? str(o.name) : ""));
  } catch (e) {
    box.hidden = false;
    clear(box).append(note("error", "The trace to compare with cannot be shown: ", e instanceof Error ? e.message : String(e)));
    return;
  }
  diffs = stageDifferences(shown, compared);
  box.hidden = false;
  clear(box).append(shown.W === compared.W && shown.H === compared.H ? blendCard(shown, compared)
    : note("warn", `The two images differ in size (${shown.W} × ${shown.H} and ${compared.W} × ${compared.H}): they are not blended.`));
}

async function boot() {
  $("boot-hint").remove();
  state = readHash();
  window.addEventListener("keydown", onKey);
  const katexReady = loadKatex();
  if (location.protocol === "file:" && !state.trace && !isEmbedded()) {
    $("trace-info").textContent = "no trace";
    showError("Opened as a file without a trace: add #trace=file:///path/to/trace/ to the address (see web/README.md), or run pipetrace view TRACE_DIR.");
    return;
  }
  let found;
  try {
    found = await loadLocation(traceBase(state.trace));
    await katexReady;
  } catch (e) {
    $("trace-info").textContent = "no trace";
    showError(e instanceof TraceError ? e.message : `the trace could not be read (${e.message})`);
    return;
  }
  if (found.accuracy) {
    // An accuracy study (bench --accuracy): its own page, its own address and keys.
    showAccuracy(found.accuracy);
    document.body.dataset.ready = "true";
    return;
  }
  window.addEventListener("hashchange", onHashChange);
  if (found.trace) {
    // A single trace: there are no frames to keep in the address.
    if (state.frame !== undefined) {
      delete state.frame;
      writeHash(state);
    }
    if (state.compare) await loadCompared(found.trace);
    adopt(found.trace);
    showStage();
    document.body.dataset.ready = "true";
    return;
  }
  animation = found.animation;
  frameBar = createFrameBar({ animation, onPick: goFrame });
  const bar = $("frames");
  clear(bar).append(frameBar.node);
  bar.hidden = false;
  let frame = state.frame;
  if (!frameListed(frame)) {
    const first = animation.frames[0].frame, last = animation.frames.at(-1).frame;
    if (frame !== undefined) frameBar.warn(`Frame ${frame} is not in this animation (it has frames ${first} to ${last}); showing frame ${first}.`);
    frame = first;
  }
  $("trace-info").textContent = `${animation.sceneFile || "scene"} · animation of ${animation.frames.length} frames`;
  await showFrame(frame);
  document.body.dataset.ready = "true";
}

boot().catch((e) => showError(`the viewer failed: ${e.message}`));
