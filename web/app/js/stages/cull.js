// 03-cull.json: the backface test of each polygon in eye space (E9).
import { el } from "../dom.js";
import { vec } from "../format.js";
import { isObj } from "../check.js";
import { recordTable } from "../table.js";
import { cull } from "../substitute.js";
import { objectCell, verdictCell, byPolygon, section } from "./common.js";

export function cullView({ trace, data, select }) {
  const records = byPolygon(data.records).filter(isObj);
  const culled = records.filter((r) => r.verdict === "culled").length;
  const table = recordTable({
    name: "cull",
    rows: records,
    key: (r) => `polygon-${r.polygon}`,
    label: (r) => `polygon ${r.polygon}`,
    onSelect: (r) => select({ polygon: r.polygon }),
    columns: [
      { head: "object", cell: (r) => objectCell(trace, r.object) },
      { head: "face", cell: (r) => r.face },
      { head: "P0 (eye)", cell: (r) => (r.P0 ? vec(r.P0) : "—") },
      { head: "Np", cell: (r) => (r.Np ? vec(r.Np) : "—") },
      { head: "V = E − P0", cell: (r) => (r.V ? vec(r.V) : "—") },
      { head: "Np · V", cell: (r) => (r.Np_dot_V === undefined ? "—" : r.Np_dot_V), cls: "key" },
      { head: "verdict", cell: (r) => el("span", {}, verdictCell(r.verdict), r.orientation === -1 ? " (Np turned)" : "", typeof r.why === "string" ? el("span", { class: "why" }, ` ${r.why}`) : "") },
    ],
  });
  return {
    node: section(`Polygons (${records.length}, ${culled} culled)`, table.node),
    update(state) {
      table.setSelected(state.polygon !== undefined ? `polygon-${state.polygon}` : null);
    },
    equations(state) {
      const r = records.find((x) => x.polygon === state.polygon);
      return r ? { title: `polygon ${r.polygon}: is it facing the eye?`, items: cull(r) } : { title: "", items: [] };
    },
  };
}
