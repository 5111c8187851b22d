// The polygons in screen space, drawn from 05-screen.json: culled polygons (03-cull.json) are
// listed, clipped ones (04-clip.json) are outlined as they were before clipping, and in the
// shade stage the final image lies underneath.
import { el, svg, note } from "../dom.js";
import { pictureURL } from "../load.js";
import { arr, isObj, isInt, isVec, isMat, own } from "../check.js";

export const hue = (id) => (id * 137.508) % 360;

const records = (trace, stage) => arr(trace.files[stage] && trace.files[stage].records).filter((r) => isObj(r) && isInt(r.polygon));

// Clip coordinates to pixels (E14, E15); null where w <= 0.
function toPixel(p, W, H) {
  if (!isVec(p, 4) || !(p[3] > 1e-12)) return null;
  return [((p[0] / p[3] + 1) / 2) * W, ((1 - p[1] / p[3]) / 2) * H];
}

// The part of a clip-space polygon in front of the eye (z >= 0, E11's near plane), so that
// its outline before clipping can be drawn. The viewer computes this only for the picture.
function frontPart(poly) {
  const out = [];
  const pts = poly.filter((p) => isVec(p, 4));
  pts.forEach((a, k) => {
    const b = pts[(k + 1) % pts.length];
    if (a[2] >= 0) out.push(a);
    if ((a[2] >= 0) !== (b[2] >= 0)) {
      const t = a[2] / (a[2] - b[2]);
      out.push(a.map((x, c) => x + t * (b[c] - x)));
    }
  });
  return out;
}

const points = (pts) => pts.map((p) => `${p[0].toFixed(3)},${p[1].toFixed(3)}`).join(" ");

export function screenPicture({ trace, stage, select, fill }) {
  const { W, H } = trace;
  const screen = records(trace, "screen");
  if (!trace.files.screen) return { node: note("warn", "No screen picture: the screen stage is not in this trace."), update() {} };
  const clip = new Map(records(trace, "clip").map((r) => [r.polygon, r]));
  const culled = records(trace, "cull").filter((r) => r.verdict === "culled");
  const P = own(trace.files.clip, "P");
  const pickable = ["cull", "clip", "screen", "shade"].includes(stage);
  const m = 0.2;
  const root = svg("svg", { class: "screen", viewBox: `${-m * W} ${-m * H} ${W * (1 + 2 * m)} ${H * (1 + 2 * m)}`, role: "img",
    "aria-label": "the polygons in screen space", "font-size": String(Math.max(W, H) / 28) });
  root.append(svg("rect", { class: "viewport", x: 0, y: 0, width: W, height: H }));
  if (fill === "shade") {
    const url = pictureURL(trace.base, own(trace.manifest.frame, "colour"), "frame");
    if (url) root.append(svg("image", { href: url, x: 0, y: 0, width: W, height: H, preserveAspectRatio: "none", class: "pixelated" }));
  }
  const shapes = new Map();
  const before = svg("g", { class: "before" });
  root.append(before);
  for (const r of screen) {
    const pts = arr(r.vertices).map((v) => (isObj(v) && isVec(v.pixel, 2) ? v.pixel : null)).filter(Boolean);
    if (pts.length < 2) continue;
    const c = clip.get(r.polygon);
    if (c && c.verdict === "clipped") {
      const orig = frontPart(arr(c.clip)).map((p) => toPixel(p, W, H)).filter(Boolean);
      if (orig.length > 1) before.append(svg("polygon", { class: "unclipped", points: points(orig), "data-polygon": String(r.polygon), stroke: `hsl(${hue(r.polygon)} 70% 65%)` }));
    }
    const h = hue(r.polygon);
    const shape = svg("polygon", { class: "poly", points: points(pts), "data-polygon": String(r.polygon),
      fill: fill === "shade" ? "none" : `hsl(${h} 65% 55% / 0.35)`, stroke: `hsl(${h} 70% 65%)` });
    const cx = pts.reduce((s, p) => s + p[0], 0) / pts.length, cy = pts.reduce((s, p) => s + p[1], 0) / pts.length;
    const label = svg("text", { x: cx.toFixed(2), y: cy.toFixed(2), class: "poly-label", "text-anchor": "middle", "dominant-baseline": "middle" }, String(r.polygon));
    const g = svg("g", { class: `${pickable ? "pickable" : ""}${screen.length > 40 ? " many" : ""}` }, shape, label);
    if (pickable) g.addEventListener("click", () => select({ polygon: r.polygon }));
    root.append(g);
    shapes.set(r.polygon, g);
  }
  const marks = svg("g", {});
  root.append(marks);
  const legend = el("p", { class: "note legend" },
    el("span", { class: "key-unclipped" }, "dashed"), ": a clipped polygon before clipping (its part in front of the eye) · ",
    culled.length ? `culled, not drawn: ${culled.length > 24 ? `${culled.length} polygons` : culled.map((r) => r.polygon).join(", ")}` : "no polygon culled");
  const node = el("div", {}, el("h2", {}, "Screen space (pixels)"), root, legend);
  return {
    node,
    update(state) {
      for (const [id, g] of shapes) g.classList.toggle("selected", id === state.polygon);
      for (const u of before.children) u.classList.toggle("selected", Number(u.dataset.polygon) === state.polygon);
      marks.replaceChildren();
      const cr = culled.find((r) => r.polygon === state.polygon);
      if (cr && isVec(cr.P0, 3) && isMat(P, 4, 4)) {
        const p = P.map((row) => row[0] * cr.P0[0] + row[1] * cr.P0[1] + row[2] * cr.P0[2] + row[3]);
        const q = toPixel(p, W, H);
        if (q) marks.append(svg("g", { class: "culled-mark" }, svg("circle", { cx: q[0], cy: q[1], r: Math.max(W, H) / 80 }),
          svg("text", { x: q[0] + Math.max(W, H) / 50, y: q[1] }, `P0 of culled polygon ${cr.polygon}`)));
      }
      if (state.pixel) marks.append(svg("rect", { class: "pixel-mark", x: state.pixel[0], y: state.pixel[1], width: 1, height: 1 }));
    },
  };
}
