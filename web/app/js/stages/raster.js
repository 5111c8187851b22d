// 06-raster.json: each polygon's spans, scanline by scanline (E16), and the pixels each span
// covers by the top-left rule (E17).
import { el } from "../dom.js";
import { num, vec } from "../format.js";
import { arr, isObj, isInt, obj, str } from "../check.js";
import { recordTable } from "../table.js";
import { span } from "../substitute.js";
import { byPolygon, section } from "./common.js";

export const spanKey = (r) => `span-${r.polygon}-${r.scanline}`;

export function rasterView({ data, select }) {
  const spans = byPolygon(data.records).filter((r) => isObj(r) && isInt(r.scanline));
  const edgeX = (r, k) => (isObj(arr(r.edges)[k]) ? num(r.edges[k].x) : "—");
  const table = recordTable({
    name: "raster",
    rows: spans,
    key: spanKey,
    label: (r) => `polygon ${r.polygon}, row ${r.scanline}`,
    onSelect: (r) => select({ polygon: r.polygon, scanline: r.scanline }),
    columns: [
      { head: "y", cell: (r) => r.y },
      { head: "left edge x", cell: (r) => edgeX(r, 0) },
      { head: "right edge x", cell: (r) => edgeX(r, 1) },
      { head: "xstart", cell: (r) => r.xstart, cls: "key" },
      { head: "xend", cell: (r) => r.xend },
      { head: "first", cell: (r) => r.first },
      { head: "last", cell: (r) => r.last },
      { head: "z at the ends", cell: (r) => (Array.isArray(r.z) ? vec(r.z) : "—") },
    ],
  });
  const a = obj(data.arithmetic);
  const polys = arr(data.polygons).filter((p) => isObj(p) && isInt(p.polygon));
  return {
    node: el("div", {},
      section("Arithmetic", el("p", { class: "note" }, [str(a.mode), str(a.snap), str(a.coverage)].filter(Boolean).join(" · ")),
        polys.length ? el("details", {}, el("summary", {}, `Snapped polygons (${polys.length}): area and winding`), el("table", { class: "records plain" },
          el("thead", {}, el("tr", {}, ["polygon", "twice the signed area", "winding"].map((h) => el("th", { scope: "col" }, h)))),
          el("tbody", {}, polys.map((p) => el("tr", {}, el("td", {}, num(p.polygon)), el("td", {}, num(p.area2)), el("td", {}, str(p.winding))))))) : null),
      section(`Spans (${spans.length})`, table.node)),
    update(s) {
      const r = spans.find((x) => x.polygon === s.polygon && x.scanline === s.scanline);
      table.setSelected(r ? spanKey(r) : null);
    },
    equations(s) {
      const r = spans.find((x) => x.polygon === s.polygon && x.scanline === s.scanline);
      return r ? { title: `polygon ${r.polygon}, scanline ${r.scanline}`, items: span(r) } : { title: "", items: [] };
    },
  };
}
