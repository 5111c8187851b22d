// The pixel inspector: the final image (click a pixel), a form to type a pixel, and the
// chosen pixel's history when the trace recorded a window containing it.
import { el, clear, note, code } from "./dom.js";
import { num, vec, swatch, value } from "./format.js";
import { pictureURL } from "./load.js";
import { isObj, isVec, own, windowOf, inWindow, str } from "./check.js";
import { pixelHistory } from "./pixel.js";
import { depthFragment, interpolation, reflection } from "./substitute.js";
import { equationBlock } from "./eqpanel.js";
import { pixelImage, fitWidth } from "./pictures/image.js";
import { verdictCell } from "./stages/common.js";

const head = (...names) => el("thead", {}, el("tr", {}, names.map((h) => el("th", { scope: "col" }, h))));

function spansTable(h, select) {
  if (!h.spans.length) return note("note", "No span covers it: no polygon reached this pixel (it shows the background).");
  return el("table", { class: "records inner", "data-table": "pixel-spans" }, head("polygon", "xstart", "xend", "pixels", ""),
    el("tbody", {}, h.spans.map((s) => {
      const b = el("button", { type: "button" }, "show span");
      b.addEventListener("click", () => select({ stage: "raster", polygon: s.polygon, scanline: s.scanline }));
      return el("tr", { "data-polygon": String(s.polygon) }, el("td", {}, num(s.polygon)), el("td", {}, num(s.xstart)), el("td", {}, num(s.xend)),
        el("td", {}, `${s.first} … ${s.last}`), el("td", {}, b));
    })));
}

// The equations of one fragment: its depth test, its interpolation and its reflection terms.
function fragmentEquations(trace, f, h) {
  const items = [];
  if (f.z !== undefined) items.push(...depthFragment(f, h.pixel));
  const s = f.shade;
  if (isObj(s)) {
    const sp = h.spans.find((x) => x.polygon === f.polygon);
    items.push(...interpolation(s, sp));
    if (isObj(s.reflection)) items.push(...reflection(s.reflection, shadeC(trace, f.polygon), s.colour));
  }
  return items;
}

function shadeC(trace, polygon) {
  const rec = (trace.files.shade ? trace.files.shade.records : []).find((r) => isObj(r) && r.polygon === polygon);
  return rec ? rec.C : undefined;
}

function fragmentsTable(trace, h) {
  if (!h.fragments.length) return note("note", "No fragment reached this pixel: it shows the background.");
  const rows = [];
  h.fragments.forEach((f, k) => {
    const s = isObj(f.shade) ? f.shade : {};
    const values = isObj(s.values) ? Object.entries(s.values).map(([name, v]) => el("div", {}, `${name} = `, value(v))) : [];
    if (isVec(s.texel)) values.push(el("div", {}, "texel = ", vec(s.texel)));
    rows.push(el("tr", { class: "fragment", "data-polygon": String(f.polygon) },
      el("td", {}, String(k + 1)),
      el("td", {}, num(f.polygon)),
      el("td", {}, f.object ? el("span", { class: "obj-name" }, f.object.name) : "—"),
      el("td", { class: "z" }, f.z === undefined ? "—" : num(f.z)),
      el("td", { class: "Z" }, f.Z_before === undefined ? "—" : num(f.Z_before)),
      el("td", { class: "kept" }, f.kept === undefined ? "—" : verdictCell(f.kept)),
      el("td", {}, str(s.shading) || "—", " ", el("span", { class: "muted" }, str(s.eq)), values),
      el("td", { class: "colour" }, isVec(s.colour) ? [swatch(s.colour), vec(s.colour)] : "—",
        s.visible === true ? el("div", { class: "shown" }, "shown") : s.visible === false ? el("div", { class: "muted" }, "hidden: another fragment is in front") : null)));
    const eqs = fragmentEquations(trace, f, h);
    if (eqs.length) {
      rows.push(el("tr", { class: "fragment-eqs" }, el("td", { colspan: "8" },
        el("details", {}, el("summary", {}, `equations of fragment ${k + 1}`), eqs.map(equationBlock)))));
    }
  });
  return el("div", { class: "table-wrap" }, el("table", { class: "records inner", "data-table": "pixel-fragments" },
    head("#", "polygon", "object", "z", "Z before", "E19", "shading", "colour"), el("tbody", {}, rows)));
}

function history(trace, p, select) {
  const [i, j] = p;
  const w = windowOf(trace.manifest);
  const rerun = `pipetrace trace SCENE -o DIR --window ${i},${j},${i + 1},${j + 1}`;
  const scene = str(trace.manifest.scene_file);
  const how = [" To record it, trace the scene again with a window around it: ", code(rerun), scene ? ` (the scene was ${scene}).` : "."];
  if (i >= trace.W || j >= trace.H) return [note("warn", `Pixel (${i}, ${j}) is outside the ${trace.W} × ${trace.H} image.`)];
  if (!w) return [note("warn", `This trace has no pixel window, so it holds no per-fragment detail for pixel (${i}, ${j}); with pipetrace view, the Why card shows what pipetrace explain replays of its depth test.`, ...how)];
  if (!inWindow(w, i, j)) return [note("warn", `Pixel (${i}, ${j}) is outside the trace's window (columns ${w[0]}–${w[2] - 1}, rows ${w[1]}–${w[3] - 1}).`, ...how)];
  const h = pixelHistory(trace, i, j);
  const fin = h.final;
  return [
    el("p", { class: "pixel-title" }, `Pixel (${i}, ${j}), centre (${i + 0.5}, ${j + 0.5})`),
    h.notTraced.length ? note("warn", `Stages not in this trace: ${h.notTraced.join(", ")}.`) : null,
    el("h3", {}, `Spans covering it (E16, E17: xstart ≤ ${i + 0.5} < xend)`), spansTable(h, select),
    el("h3", {}, "Fragments in draw order (E19, then shading)"), fragmentsTable(trace, h),
    el("p", { class: "final" }, "Final: ", fin.polygon === undefined ? "the background" :
      [swatch(fin.colour), vec(fin.colour), ` from polygon ${fin.polygon}`], fin.depth === undefined ? "" : [", depth ", num(fin.depth)]),
  ];
}

// `suffix` tells apart the ids of a second inspector on the page (a compared trace's).
export function createInspector({ trace, select, suffix = "", title = "Pixel history" }) {
  const src = pictureURL(trace.base, own(trace.manifest.frame, "colour"), "frame");
  const pic = pixelImage({ W: trace.W, H: trace.H, alt: "the final image, colour.png", width: fitWidth(trace.W, 384), onPixel: (p) => select({ pixel: p }) });
  pic.img.id = `final-image${suffix}`;
  pic.setSrc(src, "the frame's file name (frame.colour) is not one pipetrace writes");
  const iIn = el("input", { type: "number", min: "0", max: String(trace.W - 1), id: `pixel-i${suffix}`, "aria-label": "column i" });
  const jIn = el("input", { type: "number", min: "0", max: String(trace.H - 1), id: `pixel-j${suffix}`, "aria-label": "row j" });
  const form = el("form", { class: "pixel-form" }, el("label", { for: `pixel-i${suffix}` }, "pixel i "), iIn, el("label", { for: `pixel-j${suffix}` }, " j "), jIn,
    el("button", { type: "submit" }, "show"));
  form.addEventListener("submit", (e) => {
    e.preventDefault();
    const i = Number(iIn.value), j = Number(jIn.value);
    if (Number.isInteger(i) && Number.isInteger(j) && i >= 0 && j >= 0 && i < trace.W && j < trace.H) select({ pixel: [i, j] });
  });
  const out = el("div", { id: `pixel-history${suffix}`, "aria-live": "polite" });
  const node = el("div", {}, el("h2", {}, title), el("p", { class: "note" }, "The final image (colour.png): click a pixel."), pic.node, form, out);
  let shown = "";
  return {
    node,
    update(state) {
      pic.setPixel(state.pixel || null);
      const key = state.pixel ? state.pixel.join(",") : "";
      if (key === shown) return;
      shown = key;
      clear(out);
      if (!state.pixel) {
        out.append(note("note", "Click a pixel of any image (or type its column and row) to see every fragment that reached it."));
        return;
      }
      [iIn.value, jIn.value] = state.pixel.map(String);
      out.append(...history(trace, state.pixel, select).filter(Boolean));
    },
  };
}
