// 02-eye.json: the camera's frame and every vertex seen from it (E6).
import { el } from "../dom.js";
import { vec, mat } from "../format.js";
import { arr, isObj, isInt, obj } from "../check.js";
import { recordTable } from "../table.js";
import { eyeCamera, eyeVertex } from "../substitute.js";
import { section } from "./common.js";

export function eyeView({ data, select }) {
  const cam = obj(data.camera);
  const vertices = arr(data.records).filter((r) => isObj(r) && isInt(r.vertex));
  const camTable = recordTable({
    name: "camera",
    rows: [cam],
    key: () => "camera",
    label: () => "camera",
    onSelect: () => select({ table: "camera", vertex: undefined }),
    columns: [
      { head: "C (eye)", cell: (c) => vec(c.C) },
      { head: "U (right)", cell: (c) => vec(c.U) },
      { head: "V (up)", cell: (c) => vec(c.V) },
      { head: "N (forward)", cell: (c) => vec(c.N) },
      { head: "M_view (E6)", cell: (c) => mat(c.M_view) },
    ],
  });
  const vTable = recordTable({
    name: "vertices",
    rows: vertices,
    key: (r) => `vertex-${r.vertex}`,
    label: (r) => `vertex ${r.vertex}`,
    onSelect: (r) => select({ vertex: r.vertex, table: undefined }),
    columns: [
      { head: "world (x, y, z)", cell: (r) => vec(r.world) },
      { head: "eye (xe, ye, ze)", cell: (r) => vec(r.eye) },
    ],
  });
  return {
    node: el("div", {}, section("Camera", camTable.node), section(`Vertices (${vertices.length})`, vTable.node)),
    update(state) {
      camTable.setSelected(state.table === "camera" ? "camera" : null);
      vTable.setSelected(state.vertex !== undefined ? `vertex-${state.vertex}` : null);
    },
    equations(state) {
      if (state.table === "camera") return { title: "the camera's frame", items: eyeCamera(cam) };
      const v = vertices.find((x) => x.vertex === state.vertex);
      return v ? { title: `vertex ${v.vertex}: world → eye`, items: eyeVertex(v, cam) } : { title: "", items: [] };
    },
  };
}
