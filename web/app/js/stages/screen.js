// 05-screen.json: each corner's perspective division (E14) and viewport position (E15).
import { el } from "../dom.js";
import { vec, num } from "../format.js";
import { arr, isObj, obj } from "../check.js";
import { recordTable } from "../table.js";
import { screenCorner } from "../substitute.js";
import { byPolygon, section } from "./common.js";

export function screenView({ trace, data, select }) {
  const records = byPolygon(data.records).filter(isObj);
  const vp = obj(data.viewport);
  let state = {};
  const corners = (r) => arr(r.vertices).filter(isObj);
  const table = recordTable({
    name: "screen",
    rows: records,
    key: (r) => `polygon-${r.polygon}`,
    label: (r) => `polygon ${r.polygon}`,
    onSelect: (r) => select({ polygon: r.polygon, corner: undefined }),
    columns: [
      { head: "corners", cell: (r) => corners(r).length },
      { head: "pixel positions (px, py)", cell: (r) => el("span", { class: "corners" }, corners(r).map((v) => vec(v.pixel))) },
    ],
    detail: (r) => el("table", { class: "records inner" },
      el("thead", {}, el("tr", {}, ["corner", "clip (x, y, z, w)", "ndc (xs, ys, zs)", "pixel (px, py)", "1/w"].map((h) => el("th", { scope: "col" }, h)))),
      el("tbody", {}, corners(r).map((v, k) => {
        const on = (state.corner ?? 0) === k;
        const b = el("button", { type: "button", class: "rowsel", "data-focus": `screen-corner-${k}`, "aria-pressed": on ? "true" : "false" }, `corner ${k}`);
        b.addEventListener("click", () => select({ corner: k }));
        return el("tr", { class: on ? "selected" : "" }, el("th", {}, b), el("td", {}, vec(v.clip)), el("td", {}, vec(v.ndc)),
          el("td", { class: "key" }, vec(v.pixel)), el("td", {}, num(v.inv_w)));
      }))),
  });
  return {
    node: section(`Polygons after clipping (${records.length}), viewport ${vp.width ?? trace.W} × ${vp.height ?? trace.H}`, table.node),
    update(s) {
      state = s;
      table.setSelected(s.polygon !== undefined ? `polygon-${s.polygon}` : null);
    },
    equations(s) {
      const r = records.find((x) => x.polygon === s.polygon);
      if (!r) return { title: "", items: [] };
      const k = s.corner ?? 0;
      const v = corners(r)[k];
      return v ? { title: `polygon ${r.polygon}, corner ${k}`, items: screenCorner(v, trace.W, trace.H, k) } : { title: "", items: [] };
    },
  };
}
