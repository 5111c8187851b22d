// The stage strip: the eight stages in pipeline order, each a button. A stage the plan skipped
// is greyed out with the planner's reason; one left out of the trace is marked "not traced".
import { el, clear } from "./dom.js";
import { STAGES } from "./load.js";
import { arr, isObj, str } from "./check.js";

export const STAGE_TITLES = {
  world: "model → world", eye: "world → eye", cull: "backface culling", clip: "clipping",
  screen: "division, viewport", raster: "scanline spans", depth: "z-buffer", shade: "shading",
};

// What the manifest says about a stage: { run, why, traced, records }.
export function stageInfo(manifest, stage) {
  const plan = arr(manifest.plan.stages).find((s) => isObj(s) && s.stage === stage) || {};
  const entry = arr(manifest.stages).find((s) => isObj(s) && s.stage === stage) || {};
  return { run: plan.run !== false, why: str(plan.why), traced: entry.traced === true, records: entry.records };
}

export function renderStrip(node, manifest, current, onPick) {
  clear(node);
  const list = el("ol", { class: "stages" });
  STAGES.forEach((stage, k) => {
    const info = stageInfo(manifest, stage);
    const badges = [];
    if (!info.run) badges.push(el("span", { class: "badge skipped" }, "skipped by the plan"));
    if (!info.traced) badges.push(el("span", { class: "badge untraced" }, "not traced"));
    const button = el("button", {
      type: "button",
      class: `stage${info.run ? "" : " skipped"}${info.traced ? "" : " untraced"}`,
      "data-stage": stage,
      "aria-current": stage === current ? "step" : null,
      title: info.why ? `${info.run ? "plan" : "skipped"}: ${info.why}` : null,
    },
    el("span", { class: "stage-no" }, String(k + 1)),
    el("span", { class: "stage-name" }, stage),
    el("span", { class: "stage-title" }, STAGE_TITLES[stage]),
    badges);
    button.addEventListener("click", () => onPick(stage));
    list.append(el("li", {}, button, k < STAGES.length - 1 ? el("span", { class: "arrow", "aria-hidden": "true" }, "→") : null));
  });
  node.append(list);
  // The planner's reasons for the stages it skipped, always in view.
  const skipped = STAGES.map((s) => [s, stageInfo(manifest, s)]).filter(([, i]) => !i.run);
  if (skipped.length) {
    node.append(el("ul", { class: "skipped-why" }, skipped.map(([s, i]) => el("li", {}, el("strong", {}, `${s} skipped by the plan: `), i.why || "no reason given"))));
  }
}
