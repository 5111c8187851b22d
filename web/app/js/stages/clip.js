// 04-clip.json: clip coordinates (E10), boundary values (E11), trivial accept / reject (E12),
// and for clipped polygons each plane's crossings and the polygon after it (E13).
import { el, note } from "../dom.js";
import { vec, mat, num } from "../format.js";
import { arr, isObj, isNum, isVec, str } from "../check.js";
import { recordTable } from "../table.js";
import { projection, boundaries, verdict, crossing } from "../substitute.js";
import { verdictCell, byPolygon, section } from "./common.js";

const BOUNDARY_HEADS = ["w+x", "w−x", "w+y", "w−y", "z", "w−z"];

const planesOf = (r) => arr(r.planes).filter((p) => isObj(p));
const beforePlane = (r, k) => (k === 0 ? arr(r.clip) : arr(planesOf(r)[k - 1].after));

function pick(label, focus, selected, onClick) {
  const b = el("button", { type: "button", class: "rowsel", "data-focus": focus, "aria-pressed": selected ? "true" : "false" }, label);
  b.addEventListener("click", onClick);
  return b;
}

function cornersTable(r, state, select) {
  const clip = arr(r.clip), bounds = arr(r.boundaries);
  return el("table", { class: "records inner" },
    el("thead", {}, el("tr", {}, el("th", {}, "corner"), ["x", "y", "z", "w"].map((h) => el("th", { scope: "col" }, h)),
      BOUNDARY_HEADS.map((h) => el("th", { scope: "col", title: "boundary value (E11): inside iff >= 0" }, h)))),
    el("tbody", {}, clip.map((p, k) => el("tr", { class: (state.corner ?? 0) === k && state.crossing === undefined ? "selected" : "" },
      el("th", {}, pick(`corner ${k}`, `clip-corner-${k}`, (state.corner ?? 0) === k, () => select({ corner: k, plane: undefined, crossing: undefined }))),
      arr(p).map((x) => el("td", {}, num(x))),
      arr(bounds[k]).map((b) => el("td", { class: isNum(b) && b < 0 ? "negative" : "" }, num(b)))))));
}

function planeBlock(r, plane, k, state, select) {
  const name = str(plane.plane);
  const crossings = arr(plane.crossings).filter(isObj);
  return el("div", { class: "plane" },
    el("h4", {}, `${k + 1}. plane ${name}: ${crossings.length} crossing${crossings.length === 1 ? "" : "s"}`),
    crossings.length ? el("table", { class: "records inner", "data-plane": name },
      el("thead", {}, el("tr", {}, ["", "edge (in → out)", "b0", "b1", "t", "new vertex (x, y, z, w)"].map((h) => el("th", { scope: "col" }, h)))),
      el("tbody", {}, crossings.map((c, n) => {
        const on = state.plane === name && state.crossing === n;
        return el("tr", { class: on ? "selected" : "", "data-crossing": String(n) },
          el("th", {}, pick(`crossing ${n}`, `clip-cross-${name}-${n}`, on, () => select({ plane: name, crossing: n, corner: undefined }))),
          el("td", {}, isVec(c.edge, 2) ? `${c.edge[0]} → ${c.edge[1]}` : "—"),
          el("td", {}, num(c.b0)), el("td", {}, num(c.b1)), el("td", { class: "key" }, num(c.t)), el("td", {}, vec(c.vertex)));
      }))) : null,
    el("p", { class: "after" }, `after: ${arr(plane.after).length} corners `, el("span", { class: "corners" }, arr(plane.after).map((p) => vec(p)))));
}

export function clipView({ trace, data, select }) {
  const records = byPolygon(data.records).filter(isObj);
  let state = {};
  const table = recordTable({
    name: "clip",
    rows: records,
    key: (r) => `polygon-${r.polygon}`,
    label: (r) => `polygon ${r.polygon}`,
    onSelect: (r) => select({ polygon: r.polygon, corner: undefined, plane: undefined, crossing: undefined }),
    columns: [
      { head: "corners", cell: (r) => arr(r.clip).length },
      { head: "verdict", cell: (r) => el("span", {}, verdictCell(r.verdict), r.by === "object" ? " (whole object)" : "") },
      { head: "outside", cell: (r) => arr(r.outside).filter((x) => typeof x === "string").join(", ") || "—" },
      { head: "planes that cut it", cell: (r) => planesOf(r).filter((p) => arr(p.crossings).length).map((p) => str(p.plane)).join(", ") || "—" },
      { head: "corners after", cell: (r) => (planesOf(r).length ? arr(planesOf(r).at(-1).after).length : arr(r.clip).length) },
    ],
    detail: (r) => el("div", {},
      r.clip ? cornersTable(r, state, select) : note("note", typeof r.why === "string" ? r.why : "No clip coordinates: rejected for the whole object."),
      planesOf(r).map((p, k) => planeBlock(r, p, k, state, select))),
  });
  return {
    node: el("div", {},
      section("Projection P (E10)", mat(data.P), el("p", { class: "note" }, arr(data.planes).filter((p) => typeof p === "string").join(" · "))),
      section(`Polygons (${records.length} after culling)`, table.node)),
    update(s) {
      state = s;
      table.setSelected(s.polygon !== undefined ? `polygon-${s.polygon}` : null);
    },
    equations(s) {
      const r = records.find((x) => x.polygon === s.polygon);
      if (!r) return { title: "", items: [] };
      const planes = planesOf(r);
      const k = planes.findIndex((p) => p.plane === s.plane);
      if (k >= 0 && s.crossing !== undefined) {
        const c = arr(planes[k].crossings)[s.crossing];
        if (isObj(c)) return { title: `polygon ${r.polygon}, crossing ${s.crossing} of its plane ${k + 1}`, items: crossing(c, beforePlane(r, k), planes[k].plane) };
      }
      const corner = s.corner ?? 0;
      const cullRec = byPolygon(trace.files.cull && trace.files.cull.records).find((x) => x.polygon === r.polygon);
      const items = [...projection(data.P, arr(r.clip)[0], cullRec && cullRec.P0), ...boundaries(r, corner), ...verdict(r)];
      planes.forEach((p, n) => arr(p.crossings).filter(isObj).forEach((c) => items.push(...crossing(c, beforePlane(r, n), p.plane))));
      return { title: `polygon ${r.polygon}`, items };
    },
  };
}
