// 07-depth.json: the z-buffer test (E19) polygon by polygon: how many fragments were kept or
// rejected, the snapshot after each, and with --window every fragment in the window.
import { el } from "../dom.js";
import { num } from "../format.js";
import { pictureURL } from "../load.js";
import { leftOut } from "../embedded.js";
import { arr, isObj, pixelOf, str, obj, own } from "../check.js";
import { recordTable } from "../table.js";
import { depthRecord, depthFragment } from "../substitute.js";
import { verdictCell, byPolygon, section } from "./common.js";

// The snapshot's name as text, with a warning when the name is not one pipetrace writes.
export function snapshotCell(trace, snap) {
  if (!isObj(snap)) return el("span", { class: "muted" }, "none");
  const name = own(snap, "png");
  if (pictureURL(trace.base, name, "snapshot")) return el("code", {}, name);
  if (leftOut(name)) return el("span", { class: "muted" }, el("code", {}, name), " (left out of this exported file)");
  return el("span", { class: "bad-path" }, "refused: ", el("code", {}, typeof name === "string" ? name : "(not a string)"),
    " is not a snapshot name pipetrace writes (07-depth/NAME.png)");
}

export function depthView({ trace, data, select }) {
  const records = byPolygon(data.records).filter(isObj);
  let state = {};
  const fragmentsOf = (r) => arr(r.window_fragments).filter((f) => pixelOf(f));
  const table = recordTable({
    name: "depth",
    rows: records,
    key: (r) => `polygon-${r.polygon}`,
    label: (r) => `polygon ${r.polygon}`,
    onSelect: (r) => select({ polygon: r.polygon, snap: records.indexOf(r) + 1 }),
    columns: [
      { head: "test", cell: (r) => (r.eq === "E18" ? "none (E18)" : "z < Z (E19)") },
      { head: "fragments", cell: (r) => r.fragments },
      { head: "kept", cell: (r) => r.kept, cls: "key" },
      { head: "rejected", cell: (r) => r.rejected },
      { head: "in the window", cell: (r) => fragmentsOf(r).length },
      { head: "snapshot after it", cell: (r) => (r.snapshot === undefined && r === records.at(-1) ? el("span", { class: "muted" }, "the final one") : snapshotCell(trace, r.snapshot)) },
    ],
    detail: (r) => {
      const frags = fragmentsOf(r);
      if (!frags.length) return el("p", { class: "note" }, "No fragment of this polygon fell inside the trace's pixel window.");
      const t = recordTable({
        name: "fragments",
        rows: frags,
        key: (f) => `fragment-${pixelOf(f).join("-")}`,
        label: (f) => `pixel ${pixelOf(f).join(", ")}`,
        onSelect: (f) => select({ pixel: pixelOf(f) }),
        columns: [
          { head: "z", cell: (f) => f.z },
          { head: "Z before", cell: (f) => f.Z_before },
          { head: "outcome", cell: (f) => verdictCell(f.kept) },
        ],
      });
      if (state.pixel) t.setSelected(`fragment-${state.pixel.join("-")}`);
      return el("div", {}, el("h4", {}, `Fragments in the window (${frags.length})`), t.node);
    },
  });
  const grey = obj(data.grey_scale);
  return {
    node: el("div", {},
      section("Z-buffer", el("p", { class: "note" },
        `depth test ${data.depth_test === true ? "on" : data.depth_test === false ? "off" : "?"} · format ${str(data.format)} · cleared to Z = 1 · in the pictures white is z = `,
        num(grey.white), ", dark is z = ", num(grey.dark), ", black is empty (z = 1)"),
      el("p", { class: "note" }, "Final z-buffer: ", snapshotCell(trace, data.final))),
      section(`Polygons in draw order (${records.length})`, table.node)),
    update(s) {
      state = s;
      table.setSelected(s.polygon !== undefined ? `polygon-${s.polygon}` : null);
    },
    equations(s) {
      const r = records.find((x) => x.polygon === s.polygon);
      if (!r) return { title: "", items: [] };
      const items = depthRecord(r);
      const f = s.pixel && fragmentsOf(r).find((x) => pixelOf(x)[0] === s.pixel[0] && pixelOf(x)[1] === s.pixel[1]);
      if (f) items.push(...depthFragment(f, s.pixel));
      return { title: `polygon ${r.polygon}${f ? `, at pixel (${s.pixel.join(", ")})` : ""}`, items };
    },
  };
}
