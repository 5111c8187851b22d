// 08-shade.json: how each polygon is shaded, with every term of E24 for flat polygons.
import { el } from "../dom.js";
import { vec, num, swatch } from "../format.js";
import { arr, isObj, isVec, str, own, pixelOf } from "../check.js";
import { recordTable } from "../table.js";
import { shadeRecord, interpolation, reflection } from "../substitute.js";
import { byPolygon, section } from "./common.js";

const lightsOf = (r) => arr(r.lights).filter(isObj);

// The fragment of this polygon at the chosen pixel, when the trace's window holds it.
function fragmentAt(data, polygon, pixel) {
  if (!pixel) return null;
  return arr(own(data, "window_fragments")).find((f) => isObj(f) && f.polygon === polygon && pixelOf(f) && pixelOf(f)[0] === pixel[0] && pixelOf(f)[1] === pixel[1]) || null;
}

export function shadeView({ trace, data, select }) {
  const records = byPolygon(data.records).filter(isObj);
  const table = recordTable({
    name: "shade",
    rows: records,
    key: (r) => `polygon-${r.polygon}`,
    label: (r) => `polygon ${r.polygon}`,
    onSelect: (r) => select({ polygon: r.polygon }),
    columns: [
      { head: "shading", cell: (r) => el("span", {}, str(r.shading), " ", el("span", { class: "muted" }, str(r.eq))) },
      { head: "N", cell: (r) => (isVec(r.N) ? vec(r.N) : "—") },
      { head: "N · L", cell: (r) => el("span", {}, lightsOf(r).map((l, k) => [k ? ", " : "", num(l.N_dot_L)])) },
      { head: "R · V", cell: (r) => el("span", {}, lightsOf(r).map((l, k) => [k ? ", " : "", num(l.R_dot_V)])) },
      { head: "A", cell: (r) => (isVec(r.A) ? vec(r.A) : "—") },
      { head: "S", cell: (r) => (isVec(r.S) ? vec(r.S) : "—") },
      { head: "C", cell: (r) => (isVec(r.C) ? el("span", {}, swatch(r.C), vec(r.C)) : el("span", { class: "muted" }, str(r.C) || "—")) },
      { head: "I", cell: (r) => (isVec(r.I) ? el("span", {}, swatch(r.I), vec(r.I)) : "per pixel"), cls: "key" },
    ],
    detail: (r) => (lightsOf(r).length ? el("table", { class: "records inner" },
      el("thead", {}, el("tr", {}, ["light", "L", "N · L", "R", "R · V", "kd Ii max(0, N·L)", "specular"].map((h) => el("th", { scope: "col" }, h)))),
      el("tbody", {}, lightsOf(r).map((l, k) => el("tr", {}, el("td", {}, `${k + 1} (${str(l.type)})`), el("td", {}, vec(l.L)), el("td", {}, num(l.N_dot_L)),
        el("td", {}, vec(l.R)), el("td", {}, num(l.R_dot_V)), el("td", {}, vec(l.kd_Ii_max0_NL)), el("td", {}, vec(l.specular))))))
      : (typeof r.why === "string" ? el("p", { class: "note" }, r.why) : null)),
  });
  return {
    node: el("div", {},
      section("Shading", el("p", { class: "note" }, [str(data.shading), str(data.interpolation), str(data.space), str(data.colour)].filter(Boolean).join(" · "))),
      section(`Polygons (${records.length})`, table.node)),
    update(s) {
      table.setSelected(s.polygon !== undefined ? `polygon-${s.polygon}` : null);
    },
    equations(s) {
      const r = records.find((x) => x.polygon === s.polygon);
      if (!r) return { title: "", items: [] };
      const f = r.shading === "flat" ? null : fragmentAt(data, r.polygon, s.pixel);
      if (!f) return { title: `polygon ${r.polygon}: ${str(r.shading)} shading`, items: shadeRecord(r) };
      const spanRec = arr(trace.files.raster && trace.files.raster.records).find((x) => isObj(x) && x.polygon === r.polygon && x.scanline === s.pixel[1]);
      const items = [...interpolation(f, spanRec)];
      if (isObj(f.reflection)) items.push(...reflection(f.reflection, r.C, f.colour));
      return { title: `polygon ${r.polygon}: ${str(r.shading)} shading at pixel (${s.pixel.join(", ")})`, items };
    },
  };
}
