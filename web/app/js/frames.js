// The frame strip of an animation (pipetrace trace --frames): a slider and buttons to step
// through the frames animation.json lists, and per frame a small mark of the planner's decision
// for each object (E12: accept, clip or reject), so a learner sees where an object leaves the view.
import { el } from "./dom.js";
import { fmt } from "./format.js";

const MARK = { accept: "A", clip: "C", reject: "R" };
const MOST_MARKS = 12;

const objectLabel = (names, k) => `object ${k}${names[k] ? ` (${names[k]})` : ""}`;

function marks(entry) {
  const shown = entry.objects.slice(0, MOST_MARKS).map((d) => el("span", { class: `fmark m-${d}`, "aria-hidden": "true" }, MARK[d]));
  if (entry.objects.length > MOST_MARKS) shown.push(el("span", { class: "fmark more", "aria-hidden": "true" }, `+${entry.objects.length - MOST_MARKS}`));
  return el("span", { class: "fmarks" }, shown);
}

// animation: { fps, frames: [{ frame, t, trace, objects }] }, checked by load.js.
// onPick(frameNumber) asks for another frame.
export function createFrameBar({ animation, onPick }) {
  const frames = animation.frames;
  const indexOf = (frame) => frames.findIndex((f) => f.frame === frame);
  const step = (current, by) => {
    const k = indexOf(current) + by;
    if (k >= 0 && k < frames.length) onPick(frames[k].frame);
  };
  let current = frames[0].frame;

  const prev = el("button", { type: "button", class: "fstep", id: "frame-prev", title: "previous frame ([ or Page Up)" }, "◀ previous");
  const next = el("button", { type: "button", class: "fstep", id: "frame-next", title: "next frame (] or Page Down)" }, "next ▶");
  prev.addEventListener("click", () => step(current, -1));
  next.addEventListener("click", () => step(current, 1));
  const slider = el("input", { type: "range", id: "frame-slider", min: "0", max: String(frames.length - 1), step: "1", value: "0",
    "aria-label": "animation frame" });
  slider.addEventListener("input", () => onPick(frames[Number(slider.value)].frame));
  const label = el("output", { for: "frame-slider", class: "frame-label", id: "frame-label", "aria-live": "polite" });
  const status = el("span", { class: "frame-status", id: "frame-status" });

  const buttons = frames.map((f) => {
    const b = el("button", { type: "button", class: "fcell", "data-frame": String(f.frame) },
      el("span", { class: "fno" }, String(f.frame)), marks(f));
    b.addEventListener("click", () => onPick(f.frame));
    return b;
  });
  const strip = el("ol", { class: "fcells", "aria-label": "frames" }, buttons.map((b) => el("li", {}, b)));
  const legend = el("p", { class: "frame-legend" }, "Per frame, the planner's decision for each object (E12): ",
    el("span", { class: "fmark m-accept" }, "A"), " accept, ", el("span", { class: "fmark m-clip" }, "C"), " clip, ",
    el("span", { class: "fmark m-reject" }, "R"), " reject. Step with [ and ] (or Page Up, Page Down).");
  const warning = el("p", { class: "frame-warning", id: "frame-warning", role: "status", hidden: true });

  const wrap = el("div", { class: "fcells-wrap" }, strip);
  const node = el("div", { class: "frames-bar" },
    el("div", { class: "frame-controls" }, el("strong", {}, "Animation"), prev, slider, next, label, status),
    wrap,
    legend, warning);

  return {
    node,
    step: (by) => step(current, by),
    indexOf,
    // frame: the frame shown (or being loaded); names: the objects' names; loading: true while its trace is read.
    update(frame, names, loading) {
      const k = indexOf(frame);
      if (k < 0) return;
      current = frame;
      const f = frames[k];
      slider.value = String(k);
      slider.setAttribute("aria-valuetext", `frame ${f.frame}, t = ${fmt(f.t)} s`);
      label.textContent = `frame ${f.frame} (${k + 1} of ${frames.length}) · t = ${fmt(f.t)} s`;
      status.textContent = loading ? "loading…" : "";
      prev.disabled = k === 0;
      next.disabled = k === frames.length - 1;
      buttons.forEach((b, n) => {
        const e = frames[n];
        b.setAttribute("aria-current", n === k ? "step" : "false");
        b.title = `frame ${e.frame}, t = ${fmt(e.t)} s: ${e.objects.map((d, o) => `${objectLabel(names, o)} ${d}`).join("; ") || "no objects"}`;
        b.setAttribute("aria-label", b.title);
      });
      // Keep the current frame's cell in view by scrolling the strip only, never the page.
      const cell = buttons[k], box = wrap;
      if (cell.offsetLeft < box.scrollLeft) box.scrollLeft = cell.offsetLeft;
      else if (cell.offsetLeft + cell.offsetWidth > box.scrollLeft + box.clientWidth) box.scrollLeft = cell.offsetLeft + cell.offsetWidth - box.clientWidth;
    },
    // A word about the frame asked for (null: none).
    warn(text) {
      warning.hidden = !text;
      warning.textContent = text || "";
    },
  };
}
