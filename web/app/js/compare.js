// Two traces side by side (#compare=URL; pipetrace view A B): which stages differ and in how many
// records, the two final images blended or swapped, and, through table.js, each table's cells
// that differ. Numbers that agree to 9 significant digits count as the same: two builds may
// round the last bits differently, and the viewer shows 6.
import { el } from "./dom.js";
import { arr, isObj, own } from "./check.js";
import { STAGES, pictureURL } from "./load.js";
import { fitWidth } from "./pictures/image.js";

// A number as the comparison sees it: to 9 significant digits.
export const toNine = (x) => Number(x.toPrecision(9));
const canonical = (record) => JSON.stringify(record, (k, v) => (typeof v === "number" && Number.isFinite(v) ? toNine(v) : v));

// The top-level fields in which two records differ.
export function differingFields(a, b) {
  if (!isObj(a) || !isObj(b)) return canonical(a) === canonical(b) ? [] : ["(the whole record)"];
  const keys = [...new Set([...Object.keys(a), ...Object.keys(b)])];
  return keys.filter((k) => canonical(own(a, k)) !== canonical(own(b, k)));
}

// Per stage, whether the two traces differ there and in how many records (by position: two
// traces of one scene list their records in the same order), or why it cannot be said.
export function stageDifferences(a, b) {
  const out = {};
  for (const stage of STAGES) {
    const fa = a.files[stage], fb = b.files[stage];
    if (!fa && !fb) continue;
    if (!fa || !fb) {
      out[stage] = { differ: true, records: null, why: `traced in ${fa ? "this trace" : "the compared trace"} only` };
      continue;
    }
    const ra = arr(fa.records), rb = arr(fb.records);
    let records = Math.abs(ra.length - rb.length);
    for (let k = 0; k < Math.min(ra.length, rb.length); k++) if (canonical(ra[k]) !== canonical(rb[k])) records++;
    out[stage] = { differ: records > 0, records, why: records ? `${records} record${records === 1 ? "" : "s"} differ` : "the same records" };
  }
  return out;
}

// The two final images, one over the other: a slider sets how much of the compared one shows,
// a button swaps which is on top.
export function blendCard(a, b) {
  const srcA = pictureURL(a.base, own(a.manifest.frame, "colour"), "frame");
  const srcB = pictureURL(b.base, own(b.manifest.frame, "colour"), "frame");
  const width = fitWidth(a.W, 384);
  const under = el("img", { class: "pixelated", id: "blend-under", alt: "this trace's final image", width: String(width) });
  const over = el("img", { class: "pixelated blend-over", id: "blend-over", alt: "the compared trace's final image", width: String(width) });
  const slider = el("input", { type: "range", min: "0", max: "100", step: "1", value: "50", id: "blend", "aria-label": "how much of the image on top shows" });
  const label = el("output", { for: "blend", class: "slider-label" });
  const swap = el("button", { type: "button", id: "blend-swap" }, "swap");
  let swapped = false;
  const draw = () => {
    const [bottom, top] = swapped ? [srcB, srcA] : [srcA, srcB];
    if (bottom) under.setAttribute("src", bottom);
    if (top) over.setAttribute("src", top);
    over.style.opacity = String(Number(slider.value) / 100);
    label.textContent = `${slider.value}% of ${swapped ? "this trace" : "the compared trace"} over ${swapped ? "the compared trace" : "this trace"}`;
  };
  slider.addEventListener("input", draw);
  swap.addEventListener("click", () => {
    swapped = !swapped;
    draw();
  });
  draw();
  return el("div", {},
    el("h2", {}, "The two final images"),
    el("div", { class: "blend", style: `width: ${width}px; aspect-ratio: ${a.W} / ${a.H}` }, under, over),
    el("div", { class: "slider-row" }, el("label", { for: "blend" }, "blend"), slider, swap),
    label,
    el("p", { class: "note" }, "This trace: ", el("code", {}, a.base.href), el("br"), "Compared: ", el("code", {}, b.base.href)));
}

// What the header says: the trace compared with, and the stages that differ.
export function compareSummary(b, diffs) {
  const differing = Object.entries(diffs).filter(([, d]) => d.differ).map(([s]) => s);
  return el("p", { class: "compare-summary", id: "compare-summary" }, "Compared with ", el("code", {}, b.base.href), ": ",
    differing.length ? `the stages ${differing.join(", ")} differ (marked in the strip; in each table the cells that differ are marked, the compared value in their tooltip).`
      : "no stage differs.");
}

export const differsFrom = (diffs, stage) => isObj(diffs) && isObj(diffs[stage]) && diffs[stage].differ;
