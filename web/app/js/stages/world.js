// 01-world.json: each object's transform (E2-E5, E7) and each vertex placed in the world.
import { el, note } from "../dom.js";
import { vec, mat, num } from "../format.js";
import { arr, isObj, isInt, isNum, isVec, own } from "../check.js";
import { recordTable } from "../table.js";
import { worldObject, worldVertex, reflection } from "../substitute.js";
import { equation } from "../equations.js";
import { objectCell, section } from "./common.js";

function stepText(s) {
  if (!isObj(s)) return "";
  const v = own(s, "value");
  const shown = isNum(v) ? String(v) : isVec(v) ? `(${v.join(", ")})` : "";
  return `${typeof s.step === "string" ? s.step : "?"} ${shown}`.trim();
}

export function worldView({ trace, data, select }) {
  const objects = arr(data.objects).filter((o) => isObj(o) && isInt(o.object));
  const vertices = arr(data.records).filter((r) => isObj(r) && isInt(r.vertex));
  const lit = vertices.some((r) => isObj(r.light));

  const objTable = recordTable({
    name: "objects",
    rows: objects,
    key: (o) => `object-${o.object}`,
    label: (o) => `object ${o.object}`,
    onSelect: (o) => select({ object: o.object, vertex: undefined }),
    columns: [
      { head: "name", cell: (o) => el("span", { class: "obj-name" }, typeof o.name === "string" ? o.name : "") },
      { head: "parent", cell: (o) => (o.parent === -1 ? "—" : o.parent) },
      { head: "transform (in order)", cell: (o) => el("span", {}, arr(o.transform).map(stepText).join(", ") || "none") },
      { head: "M_world (E5)", cell: (o) => mat(o.M_world) },
      { head: "det", cell: (o) => o.det },
      { head: "normal matrix (E7)", cell: (o) => (isObj(o.normal_matrix) ? mat(o.normal_matrix.matrix) : "—") },
    ],
  });

  const columns = [
    { head: "object", cell: (r) => objectCell(trace, r.object) },
    { head: "index", cell: (r) => r.index },
    { head: "model (x, y, z)", cell: (r) => vec(r.model) },
    { head: "world (x, y, z)", cell: (r) => vec(r.world) },
  ];
  if (vertices.some((r) => isVec(r.normal, 3))) columns.push({ head: "normal (E23)", cell: (r) => (isVec(r.normal) ? vec(r.normal) : "—") });
  if (lit) columns.push({ head: "I at the vertex (E24)", cell: (r) => (isObj(r.light) && isVec(r.light.I) ? vec(r.light.I) : "—") });
  const vTable = recordTable({
    name: "vertices",
    rows: vertices,
    key: (r) => `vertex-${r.vertex}`,
    label: (r) => `vertex ${r.vertex}`,
    onSelect: (r) => select({ vertex: r.vertex, object: undefined }),
    columns,
  });

  const normals = arr(data.face_normals).filter((f) => isObj(f) && isInt(f.polygon));
  const nTable = normals.length ? el("table", { class: "records plain" },
    el("thead", {}, el("tr", {}, ["polygon", "normal", "centroid"].map((h) => el("th", { scope: "col" }, h)))),
    el("tbody", {}, normals.slice(0, 500).map((f) => el("tr", {}, el("td", {}, num(f.polygon)), el("td", {}, vec(f.normal)), el("td", {}, vec(f.centroid)))))) : null;

  const node = el("div", {},
    section("Objects: model → world matrices", objTable.node),
    section(`Vertices (${vertices.length})`, vTable.node),
    nTable ? section("Face normals (world space, E7)", nTable) : null,
    objects.length || vertices.length ? null : note("warn", "This file lists no objects and no vertices."));

  return {
    node,
    update(state) {
      objTable.setSelected(state.object !== undefined ? `object-${state.object}` : null);
      vTable.setSelected(state.vertex !== undefined ? `vertex-${state.vertex}` : null);
    },
    equations(state) {
      const o = objects.find((x) => x.object === state.object);
      if (o) return { title: `object ${o.object}: its transform`, items: worldObject(o) };
      const v = vertices.find((x) => x.vertex === state.vertex);
      if (!v) return { title: "", items: [] };
      const items = worldVertex(v, objects.find((x) => x.object === v.object));
      if (isObj(v.normal_from) && equation(v.normal_from.eq)) items.push({ eq: v.normal_from.eq, lines: [], notes: [`The vertex normal of the polygons around it (${arr(v.normal_from.polygons).filter(isInt).join(", ")}).`] });
      if (isObj(v.light)) items.push(...reflection(v.light, v.light.C));
      return { title: `vertex ${v.vertex} (object ${v.object}, index ${v.index})`, items };
    },
  };
}
