// 01-world.json: each object's transform (E2-E5, E7) and each vertex placed in the world.
import { el, note } from "../dom.js";
import { vec, mat, num } from "../format.js";
import { arr, isObj, isInt, isNum, isVec, isStr, own } from "../check.js";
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

// Where t is in a track's keys: held at an end key, or between keys i and i + 1 at fraction u.
function trackWhere(tr) {
  const keys = own(tr, "keys"), t = own(tr, "t");
  if (isStr(own(tr, "held"))) return [`held ${tr.held}`, isInt(own(tr, "key")) ? ` (key ${tr.key})` : ""];
  if (isVec(keys, 2) && isVec(t, 2)) return [`keys ${keys[0]} → ${keys[1]} (t `, num(t[0]), " → ", num(t[1]), " s), u = ", num(own(tr, "u"))];
  return ["—"];
}

const TRACKS = [["translate", "T(t)"], ["rotate", "R(t)"], ["scale", "S(t)"]];

// An animated object's record at this trace's frame: frame, t, M_anim = T(t) R(t) S(t), and each
// track where t falls in its keys (E5, with M_local = M_anim M_still). In the table a summary;
// in the selected object's detail row all of it.
const animOf = (o) => (isObj(own(o, "animation")) ? o.animation : null);
const tracksOf = (a) => TRACKS.filter(([name]) => isObj(own(own(a, "tracks"), name)));
const frameText = (a) => [`frame ${isInt(own(a, "frame")) ? a.frame : "—"}, t = `, num(own(a, "t")), " s"];

function animationCell(o) {
  const a = animOf(o);
  if (!a) return el("span", { class: "muted" }, "not animated");
  return el("div", { class: "anim", "data-frame": isInt(own(a, "frame")) ? String(a.frame) : "" },
    el("div", { class: "anim-t" }, frameText(a)),
    el("div", { class: "muted" }, tracksOf(a).map(([name, what]) => `${name} ${what}`).join(", ") || "no tracks"));
}

function animationDetail(o) {
  const a = animOf(o);
  if (!a) return null;
  const rows = tracksOf(a).map(([name, what]) => {
    const tr = a.tracks[name];
    const at = name === "rotate"
      ? [", q = ", vec(own(tr, "quaternion")), own(tr, "eased") === true ? " (slerp by smoothstep(u))" : " (slerp by u)"]
      : [", value ", vec(own(tr, "value"))];
    return el("li", { "data-track": name }, el("strong", {}, `${name} ${what}`), ": ", trackWhere(tr), at);
  });
  return el("div", { class: "anim-detail" },
    el("h4", {}, "Animation at this frame: ", frameText(a)),
    el("div", { class: "anim-m" },
      el("span", {}, "M_anim = T(t) R(t) S(t) = ", mat(own(a, "M_anim"))),
      el("span", {}, "M_still = ", mat(own(a, "M_still"))),
      el("span", {}, "M_local = M_anim M_still = ", mat(own(o, "M_local")))),
    rows.length ? el("ul", { class: "tracks" }, rows) : note("warn", "No tracks listed."));
}

export function worldView({ trace, data, select }) {
  const objects = arr(data.objects).filter((o) => isObj(o) && isInt(o.object));
  const vertices = arr(data.records).filter((r) => isObj(r) && isInt(r.vertex));
  const lit = vertices.some((r) => isObj(r.light));
  const animated = objects.some((o) => isObj(own(o, "animation")));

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
      ...(animated ? [{ head: "animation (E5)", cls: "anim-cell", title: "M_local = M_anim(t) M_still; select the object for M_anim", cell: animationCell }] : []),
      { head: "M_world (E5)", cell: (o) => mat(o.M_world) },
      { head: "det", cell: (o) => o.det },
      { head: "normal matrix (E7)", cell: (o) => (isObj(o.normal_matrix) ? mat(o.normal_matrix.matrix) : "—") },
    ],
    detail: animated ? animationDetail : undefined,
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
