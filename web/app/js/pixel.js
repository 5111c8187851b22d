// One pixel's history, gathered as `pipetrace explain --json` gathers it: the spans covering
// it (06-raster.json), every fragment in draw order with its depth test (07-depth.json window
// fragments) and its shading (08-shade.json window fragments), and what the pixel shows.
import { arr, isObj, isInt, own, pixelOf } from "./check.js";

const at = (f, i, j) => {
  const p = pixelOf(f);
  return p !== null && p[0] === i && p[1] === j;
};

export function pixelHistory(trace, i, j) {
  const { files } = trace;
  const notTraced = [];
  const spans = [];
  if (files.raster) {
    for (const r of arr(files.raster.records)) {
      if (isObj(r) && r.scanline === j && isInt(r.first) && isInt(r.last) && r.first <= i && i <= r.last) spans.push(r);
    }
  } else notTraced.push("raster");

  const fragments = [];
  if (files.depth) {
    for (const r of arr(files.depth.records)) {
      if (!isObj(r)) continue;
      for (const f of arr(r.window_fragments)) {
        if (at(f, i, j)) fragments.push({ polygon: r.polygon, eq: r.eq === "E18" ? "E18" : "E19", z: f.z, Z_before: f.Z_before, kept: f.kept });
      }
    }
  } else notTraced.push("depth");

  if (files.shade) {
    for (const f of arr(own(files.shade, "window_fragments"))) {
      if (!at(f, i, j)) continue;
      let match = null;
      for (const d of fragments) if (d.polygon === f.polygon && !d.shade) match = d;
      if (match) match.shade = f;
      else fragments.push({ polygon: f.polygon, shade: f });
    }
  } else notTraced.push("shade");

  for (const f of fragments) {
    const o = own(f.shade, "object");
    if (isInt(o) && o >= 0 && o < trace.names.length) f.object = { index: o, name: trace.names[o] };
  }

  let final = { colour: "background" };
  for (const f of fragments) if (f.shade && f.shade.visible === true) final = { polygon: f.polygon, colour: f.shade.colour };
  for (const f of fragments) if (f.kept === true) final.depth = f.z;
  return { pixel: [i, j], spans, fragments, final, notTraced };
}
