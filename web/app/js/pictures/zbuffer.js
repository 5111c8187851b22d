// The z-buffer, polygon by polygon: a slider steps through the snapshots 07-depth.json names
// (after-polygon-NNNN.png, then final.png), from the cleared buffer to the last polygon.
import { el, note } from "../dom.js";
import { pictureURL } from "../load.js";
import { leftOut } from "../embedded.js";
import { arr, isObj, isInt, own } from "../check.js";
import { pixelImage, fitWidth } from "./image.js";

// The slider's steps: the cleared buffer, then one per drawn polygon.
function steps(data) {
  const records = arr(data.records).filter((r) => isObj(r) && isInt(r.polygon));
  return [{ polygon: undefined, name: null, label: "cleared: Z = 1 everywhere (black)" },
    ...records.map((r, k) => {
      const last = k === records.length - 1;
      const snap = isObj(r.snapshot) ? r.snapshot : last ? own(data, "final") : null;
      return { polygon: r.polygon, name: isObj(snap) ? own(snap, "png") : undefined, label: `after polygon ${r.polygon} (${k + 1} of ${records.length})` };
    })];
}

export function zbufferPicture({ trace, select }) {
  const data = trace.files.depth;
  if (!data) return { node: note("warn", "No z-buffer pictures: the depth stage is not in this trace."), update() {} };
  const list = steps(data);
  const pic = pixelImage({ W: trace.W, H: trace.H, alt: "the z-buffer after the chosen polygon", width: fitWidth(trace.W, 480), onPixel: (p) => select({ pixel: p }) });
  const slider = el("input", { type: "range", min: "0", max: String(list.length - 1), step: "1", value: String(list.length - 1),
    id: "zslider", "data-focus": "zslider", "aria-label": "z-buffer after polygon" });
  const label = el("output", { for: "zslider", class: "slider-label" });
  const file = el("p", { class: "note file" });
  slider.addEventListener("input", () => {
    const k = Number(slider.value);
    select({ snap: k, polygon: list[k].polygon });
  });
  const node = el("div", {},
    el("h2", {}, "Z-buffer, polygon by polygon"),
    el("div", { class: "slider-row" }, el("label", { for: "zslider" }, "step"), slider, label),
    pic.node, file,
    el("p", { class: "note" }, "Nearer is whiter; black is empty. Click a pixel to see its history."));
  return {
    node,
    update(state) {
      let k = isInt(state.snap) && state.snap >= 0 && state.snap < list.length ? state.snap : -1;
      if (k < 0 && state.polygon !== undefined) k = list.findIndex((s) => s.polygon === state.polygon);
      if (k < 0) k = list.length - 1;
      slider.value = String(k);
      const step = list[k];
      label.textContent = step.label;
      file.replaceChildren();
      if (k === 0) {
        pic.setSrc(null, "empty: every Z is 1");
        pic.node.classList.add("empty");
      } else {
        pic.node.classList.remove("empty");
        const url = pictureURL(trace.base, step.name, "snapshot");
        if (url) {
          pic.setSrc(url);
          file.append("file: ", el("code", { class: "snapshot-file" }, step.name));
        } else if (leftOut(step.name)) {
          pic.setSrc(null, "this snapshot was left out of the exported file to keep it under its size limit");
          file.append("left out: ", el("code", {}, step.name), " (open the trace folder with pipetrace view to see it)");
        } else if (step.name === undefined || step.name === null) {
          pic.setSrc(null, "no snapshot after this polygon (the trace took one every few polygons: --snapshot-every)");
        } else {
          pic.setSrc(null, "this snapshot's file name was refused");
          file.append(el("span", { class: "bad-path" }, "refused snapshot path: ", el("code", {}, typeof step.name === "string" ? step.name : "(not a string)"),
            " — pipetrace writes only 07-depth/NAME.png"));
        }
      }
      pic.setPixel(state.pixel || null);
    },
  };
}
