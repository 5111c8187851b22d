// The stage strip: the eight stages in pipeline order, each a button. Every stage runs; one whose
// work the plan reduced is marked "reduced", with what was left out and the planner's reason; one
// left out of the trace is marked "not traced".
import { el, clear } from "./dom.js";
import { STAGES } from "./load.js";
import { arr, isObj, str } from "./check.js";

export const STAGE_TITLES = {
  world: "model → world", eye: "world → eye", cull: "backface culling", clip: "clipping",
  screen: "division, viewport", raster: "scanline spans", depth: "z-buffer", shade: "shading",
};

// What the manifest says about a stage: { reduced, leftOut, why, traced, records }.
export function stageInfo(manifest, stage) {
  const plan = arr(manifest.plan.stages).find((s) => isObj(s) && s.stage === stage) || {};
  const entry = arr(manifest.stages).find((s) => isObj(s) && s.stage === stage) || {};
  return { reduced: plan.work === "reduced", leftOut: str(plan.left_out), why: str(plan.why), traced: entry.traced === true, records: entry.records };
}

// "left out: the depth test (E19), because ..." for a reduced stage; the reason for a full one.
export function planSays(info) {
  return info.reduced ? `left out: ${info.leftOut || "(not named)"}, because ${info.why || "no reason given"}` : info.why;
}

// diffs: when comparing two traces, per stage { differ, why } (compare.js).
export function renderStrip(node, manifest, current, onPick, diffs = null) {
  clear(node);
  const list = el("ol", { class: "stages" });
  STAGES.forEach((stage, k) => {
    const info = stageInfo(manifest, stage);
    const badges = [];
    if (info.reduced) badges.push(el("span", { class: "badge reduced" }, "reduced by the plan"));
    if (!info.traced) badges.push(el("span", { class: "badge untraced" }, "not traced"));
    const diff = diffs && diffs[stage];
    if (diff && diff.differ) badges.push(el("span", { class: "badge differs", title: diff.why }, `differs: ${diff.records === null ? "traced in one" : diff.records}`));
    const button = el("button", {
      type: "button",
      class: `stage${info.reduced ? " reduced" : ""}${info.traced ? "" : " untraced"}${diff && diff.differ ? " differs" : ""}`,
      "data-stage": stage,
      "aria-current": stage === current ? "step" : null,
      title: info.why ? `${info.reduced ? "reduced" : "plan"}: ${planSays(info)}` : null,
    },
    el("span", { class: "stage-no" }, String(k + 1)),
    el("span", { class: "stage-name" }, stage),
    el("span", { class: "stage-title" }, STAGE_TITLES[stage]),
    badges);
    button.addEventListener("click", () => onPick(stage));
    list.append(el("li", {}, button, k < STAGES.length - 1 ? el("span", { class: "arrow", "aria-hidden": "true" }, "→") : null));
  });
  node.append(list);
  // What the planner left out of the stages it reduced, and why, always in view.
  const reduced = STAGES.map((s) => [s, stageInfo(manifest, s)]).filter(([, i]) => i.reduced);
  if (reduced.length) {
    node.append(el("ul", { class: "reduced-why" }, reduced.map(([s, i]) => el("li", {}, el("strong", {}, `${s} reduced by the plan: `), planSays(i)))));
  }
}
