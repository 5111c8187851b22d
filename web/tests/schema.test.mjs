// The trace schema (src/trace/trace.schema.json) must accept what pipetrace writes and refuse
// what it must not. These documents are written by hand, in the shape the C++ writer produces,
// so this suite needs no pipetrace binary; CTest validates a real trace separately.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { compileSchema } from "./validate-trace.mjs";

const v = compileSchema();
const here = path.dirname(fileURLToPath(import.meta.url));
const CLI = path.join(here, "validate-trace.mjs");

const I4 = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
const STAGES = ["world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"];

// --- valid documents -------------------------------------------------------------------------

const cullFile = {
  pipetrace_trace: 1,
  stage: "cull",
  eq: ["E9"],
  records: [
    { polygon: 0, object: 0, face: 0, eq: "E9", P0: [-1, -1, 4], Np: [0, 0, -8], V: [1, 1, -4], Np_dot_V: 32, verdict: "visible" },
    { polygon: 1, object: 0, face: 1, eq: "E9", P0: [-1, -1, 6], Np: [0, 0, 8], V: [1, 1, -6], Np_dot_V: -48, verdict: "culled" },
    { polygon: 2, object: 1, face: 0, eq: "E9", P0: [1.1, -0.5, 6], Np: [0, 0, -1], V: [-1.1, 0.5, -6], Np_dot_V: 6, verdict: "visible", orientation: -1 },
    { polygon: 3, object: 2, face: 0, verdict: "kept", why: "culling is off for this object" },
  ],
};

const clippedRecord = {
  polygon: 4,
  eq: "E11",
  clip: [[-3, -1.85, -3.09, -2.44], [-3, -0.43, 7.4, 7.53], [3, -0.43, 7.4, 7.53]],
  boundaries: [
    [-5.44, 0.56, -4.29, -0.59, -3.09, 0.65],
    [4.53, 10.53, 7.11, 7.96, 7.4, 0.13],
    [10.53, 4.53, 7.11, 7.96, 7.4, 0.13],
  ],
  verdict: "clipped",
  planes: [
    {
      plane: "left",
      eq: "E13",
      crossings: [
        { edge: [0, 1], b0: -5.44, b1: 4.53, t: 0.5456, vertex: [-3, -1.08, 2.63, 3] },
        { edge: [2, 0], b0: 10.53, b1: -5.44, t: 0.6594, vertex: [-1.98, -1.37, 0.48, 0.96] },
      ],
      after: [[-3, -1.08, 2.63, 3], [-3, -0.43, 7.4, 7.53], [3, -0.43, 7.4, 7.53], [-1.98, -1.37, 0.48, 0.96]],
    },
  ],
};

const clipFile = {
  pipetrace_trace: 1,
  stage: "clip",
  eq: ["E10", "E11", "E12", "E13"],
  P: [[0.75, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0.526, -0.526], [0, 0, 0.5, 0]],
  planes: ["left: w+x", "right: w-x", "bottom: w+y", "top: w-y", "near: z", "far: w-z"],
  records: [
    { polygon: 0, eq: "E12", verdict: "reject", by: "object", why: "trivial reject (E12): its bounding box lies outside the near plane" },
    { polygon: 1, eq: "E11", clip: clippedRecord.clip, boundaries: clippedRecord.boundaries, verdict: "accept", by: "object" },
    { polygon: 2, eq: "E11", clip: clippedRecord.clip, boundaries: clippedRecord.boundaries, verdict: "reject", eq_verdict: "E12", outside: ["left"] },
    { polygon: 3, eq: "E11", clip: clippedRecord.clip, boundaries: clippedRecord.boundaries, verdict: "accept", eq_verdict: "E12" },
    clippedRecord,
    { ...clippedRecord, polygon: 5, verdict: "clipped away", planes: [{ ...clippedRecord.planes[0], after: [] }] },
  ],
};

const span = {
  polygon: 0,
  scanline: 25,
  y: 25.5,
  eq: "E16",
  edges: [
    { from: [19.2578125, 25.36328125], to: [0, 32.6015625], x: 18.894065366972477, x_num: 8962740, x_den: 474368 },
    { from: [44.7421875, 25.36328125], to: [64, 32.6015625], x: 45.10593463302752, x_num: 21396812, x_den: 474368 },
  ],
  xstart: 18.894065366972477,
  xend: 45.10593463302752,
  first: 19,
  last: 44,
  fill: "E17",
  z: [0.980782026771702, 0.980782026771702],
  eq_z: "E18",
};

const rasterFile = {
  pipetrace_trace: 1,
  stage: "raster",
  eq: ["E16", "E17"],
  arithmetic: { mode: "exact", subpixel_bits: 8, snap: "nearest 1/256 pixel, ties to even", coverage: "64-bit integers" },
  polygons: [
    { polygon: 0, eq: "E17", snapped: [[0, 8346], [4930, 6493], [11454, 6493]], area2: 171619980, winding: "cw" },
    { polygon: 1, eq: "E17", snapped: [[5120, 256], [5120, 3840], [5120, 7424]], area2: 0, winding: "zero area" },
  ],
  records: [span],
};

const worldFile = {
  pipetrace_trace: 1,
  stage: "world",
  eq: ["E1", "E2", "E3", "E4", "E5", "E7", "E8"],
  objects: [
    {
      object: 0, name: "cube", path: "objects[0]", parent: -1,
      transform: [
        { eq: "E3", step: "scale", value: 0.8, matrix: [[0.8, 0, 0, 0], [0, 0.8, 0, 0], [0, 0, 0.8, 0], [0, 0, 0, 1]] },
        { eq: "E4", step: "rotate_y", value: 90, matrix: [[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]] },
        { eq: "E2", step: "translate", value: [0, 0, 2], matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 2], [0, 0, 0, 1]] },
      ],
      eq: "E5", M_local: I4, M_world: I4, det: 1,
    },
  ],
  records: [{ vertex: 0, object: 0, index: 0, eq: "E1", model: [1, 0, 0], world: [0, 0, 3] }],
};

const shadeUnlit = {
  pipetrace_trace: 1,
  stage: "shade",
  eq: [],
  shading: "unlit",
  records: [{ polygon: 0, colour: [0.8, 0.8, 0.8], why: "unlit: the material colour as it is" }],
};

function manifest(traced = STAGES) {
  return {
    pipetrace_trace: 1,
    scene_file: "scene.json",
    scene: { pipetrace: 1, objects: [] },
    image: { width: 64, height: 48 },
    conventions: Object.fromEntries(
      ["eye", "matrices", "clip", "screen", "pixel", "rows", "front_faces", "fill", "arithmetic", "depth_buffer", "colour"].map((k) => [k, "..."])),
    defaults_applied: { cull: true, front_face: "cw" },
    overrides: {},
    plan: {
      full: false,
      stages: STAGES.map((stage) => ({ stage, run: true, why: "needed" })),
      effects: ["depth_test", "lighting", "normals"].map((effect) => ({ effect, on: true, why: "needed" })),
      objects: [{ object: 0, clip: "accept", why: "trivial accept (E12)" }],
    },
    trace_filter: { stages: traced, polygons: "all", window: "all", snapshot_every: 1 },
    stages: STAGES.map((stage, i) =>
      traced.includes(stage)
        ? { stage, ran: true, traced: true, file: `0${i + 1}-${stage}.json`, records: 1 }
        : { stage, ran: true, traced: false }),
    frame: { colour: "colour.png", depth: "depth.exr", depth_picture: "depth.png" },
  };
}

// --- helpers ---------------------------------------------------------------------------------

function mutate(doc, change) {
  const copy = structuredClone(doc);
  change(copy);
  return copy;
}

function accepts(validate, doc) {
  const ok = validate(doc);
  assert.ok(ok, `expected valid, got:\n${JSON.stringify(validate.errors, null, 1)}`);
}

// Refused, and one of the errors is at `where` (an instancePath) and mentions `what`.
function refuses(validate, doc, where, what) {
  assert.equal(validate(doc), false, `expected invalid at ${where}`);
  const hit = validate.errors.some((e) => e.instancePath === where && (!what || JSON.stringify(e).includes(what)));
  assert.ok(hit, `no error at ${where} mentioning ${what}; got:\n${JSON.stringify(validate.errors, null, 1)}`);
}

// --- documents that must pass ----------------------------------------------------------------

test("hand-written valid documents pass, through the stage and top-level schemas", () => {
  for (const doc of [cullFile, clipFile, rasterFile, worldFile, shadeUnlit]) {
    accepts(v.stage, doc);
    accepts(v.any, doc);
  }
  accepts(v.manifest, manifest());
  accepts(v.any, manifest(["cull", "clip"]));
});

test("a cull record with verdict kept (culling off) carries no eq, and that alone is allowed", () => {
  accepts(v.stage, mutate(cullFile, (d) => (d.records = [d.records[3]])));
  refuses(v.stage, mutate(cullFile, (d) => (d.records[3].eq = "E9")), "/records/3", "eq");
});

// --- documents that must fail ----------------------------------------------------------------

test("a tested cull record without eq fails", () => {
  refuses(v.stage, mutate(cullFile, (d) => delete d.records[0].eq), "/records/0", "eq");
});

test("an eq outside E1..E26 fails", () => {
  refuses(v.stage, mutate(rasterFile, (d) => (d.records[0].eq = "E99")), "/records/0/eq", "pattern");
  refuses(v.stage, mutate(rasterFile, (d) => (d.records[0].eq_z = "E0")), "/records/0/eq_z", "pattern");
  refuses(v.stage, mutate(clipFile, (d) => (d.records[4].planes[0].eq = "E27")), "/records/4/planes/0/eq", "pattern");
  refuses(v.stage, mutate(clipFile, (d) => (d.eq[0] = "e10")), "/eq/0", "pattern");
});

test("an eq that is well formed but cites the wrong equation fails", () => {
  refuses(v.stage, mutate(cullFile, (d) => (d.records[0].eq = "E8")), "/records/0/eq", "E9");
  refuses(v.stage, mutate(worldFile, (d) => (d.objects[0].transform[0].eq = "E2")), "/objects/0/transform/0/eq", "E3");
});

test("an unknown key fails, in a record and in nested parts of it", () => {
  refuses(v.stage, mutate(clipFile, (d) => (d.records[4].verdit = "clipped")), "/records/4", "verdit");
  refuses(v.stage, mutate(clipFile, (d) => (d.records[4].planes[0].crossings[0].tt = 0.5)), "/records/4/planes/0/crossings/0", "tt");
  refuses(v.stage, mutate(rasterFile, (d) => (d.records[0].edges[1].x_denom = 1)), "/records/0/edges/1", "x_denom");
  refuses(v.stage, mutate(cullFile, (d) => (d.note = "hi")), "", "note");
  refuses(v.manifest, mutate(manifest(), (d) => (d.stages[0].fiel = "x")), "/stages/0", "fiel");
});

test("a verdict not in the enum fails", () => {
  refuses(v.stage, mutate(cullFile, (d) => (d.records[0].verdict = "hidden")), "/records/0/verdict", "allowedValues");
  refuses(v.stage, mutate(clipFile, (d) => (d.records[4].verdict = "clip")), "/records/4/verdict", "allowedValues");
  refuses(v.stage, mutate(clipFile, (d) => (d.records[2].outside = ["middle"])), "/records/2/outside/0", "allowedValues");
  refuses(v.stage, mutate(rasterFile, (d) => (d.polygons[0].winding = "clockwise")), "/polygons/0/winding", "allowedValues");
});

test("a clip record must have the fields of its verdict and no others", () => {
  // Rejected by the planner for the whole object: no clip coordinates.
  refuses(v.stage, mutate(clipFile, (d) => (d.records[0].clip = clippedRecord.clip)), "/records/0", "clip");
  // Rejected by E12 on the polygon: must say which planes.
  refuses(v.stage, mutate(clipFile, (d) => delete d.records[2].outside), "/records/2", "outside");
  // Clipped: must list its planes; and a plane pass has its crossings.
  refuses(v.stage, mutate(clipFile, (d) => delete d.records[4].planes), "/records/4", "planes");
  refuses(v.stage, mutate(clipFile, (d) => delete d.records[4].planes[0].crossings), "/records/4/planes/0", "crossings");
  refuses(v.stage, mutate(clipFile, (d) => (d.records[4].planes[0].crossings[0].edge = [0])), "/records/4/planes/0/crossings/0/edge");
});

test("verdicts and signs agree: E9 and the winding", () => {
  refuses(v.stage, mutate(cullFile, (d) => (d.records[0].Np_dot_V = -1)), "/records/0/Np_dot_V");
  refuses(v.stage, mutate(cullFile, (d) => (d.records[1].Np_dot_V = 0.5)), "/records/1/Np_dot_V");
  refuses(v.stage, mutate(rasterFile, (d) => (d.polygons[0].area2 = -5)), "/polygons/0/area2");
});

test("a matrix must be 4 rows of 4 numbers", () => {
  refuses(v.stage, mutate(clipFile, (d) => d.P.pop()), "/P", "fewer than 4");
  refuses(v.stage, mutate(clipFile, (d) => d.P.push([0, 0, 0, 1])), "/P", "more than 4");
  refuses(v.stage, mutate(clipFile, (d) => d.P[1].pop()), "/P/1", "fewer than 4");
  refuses(v.stage, mutate(worldFile, (d) => (d.objects[0].M_world = I4.slice(0, 3))), "/objects/0/M_world", "fewer than 4");
  refuses(v.stage, mutate(worldFile, (d) => (d.objects[0].M_local[2][2] = "1")), "/objects/0/M_local/2/2", "number");
});

test("pipetrace_trace other than 1 fails, in the manifest and in a stage file", () => {
  refuses(v.manifest, mutate(manifest(), (d) => (d.pipetrace_trace = 2)), "/pipetrace_trace", "const");
  refuses(v.stage, mutate(cullFile, (d) => (d.pipetrace_trace = 2)), "/pipetrace_trace", "const");
  refuses(v.any, mutate(rasterFile, (d) => (d.pipetrace_trace = "1")), "/pipetrace_trace", "const");
  refuses(v.manifest, mutate(manifest(), (d) => delete d.pipetrace_trace), "", "pipetrace_trace");
});

test("the manifest lists the eight stages in order, with a file exactly when traced", () => {
  refuses(v.manifest, mutate(manifest(), (d) => d.stages.reverse()), "/stages/0/stage", "world");
  refuses(v.manifest, mutate(manifest(), (d) => d.stages.pop()), "/stages", "fewer than 8");
  refuses(v.manifest, mutate(manifest(), (d) => (d.stages[2].file = "03-cul.json")), "/stages/2/file", "03-cull.json");
  refuses(v.manifest, mutate(manifest(), (d) => delete d.stages[3].records), "/stages/3", "records");
  refuses(v.manifest, mutate(manifest(["cull"]), (d) => (d.stages[0].file = "01-world.json")), "/stages/0/file", "boolean schema");
  refuses(v.any, mutate(cullFile, (d) => (d.stage = "culling")), "/stage", "allowedValues");
});

test("an unlit shade file has unlit records and no equations; a lit one needs E24 and E25", () => {
  refuses(v.stage, mutate(shadeUnlit, (d) => (d.eq = ["E25"])), "/eq", "more than 0");
  refuses(v.stage, mutate(shadeUnlit, (d) => (d.shading = "flat")), "/records/0", "eq");
});

// --- the command line, on a small hand-made trace folder -------------------------------------

test("validate-trace.mjs passes a complete folder and names what is missing or wrong", () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "pipetrace-schema-"));
  try {
    const m = manifest(["cull", "raster"]);
    m.stages[2].records = cullFile.records.length;
    m.stages[5].records = rasterFile.records.length;
    fs.writeFileSync(path.join(dir, "trace.json"), JSON.stringify(m, null, 2));
    fs.writeFileSync(path.join(dir, "03-cull.json"), JSON.stringify(cullFile));
    fs.writeFileSync(path.join(dir, "06-raster.json"), JSON.stringify(rasterFile));
    for (const f of ["colour.png", "depth.exr", "depth.png"]) fs.writeFileSync(path.join(dir, f), "x");

    // Run from another folder: ajv must still be found next to the script.
    const run = () => {
      try {
        return { code: 0, out: execFileSync(process.execPath, [CLI, dir], { cwd: os.tmpdir(), encoding: "utf8" }) };
      } catch (e) {
        return { code: e.status, out: e.stdout };
      }
    };
    let r = run();
    assert.equal(r.code, 0, r.out);
    for (const line of ["ok trace.json", "ok 03-cull.json", "ok 06-raster.json", "ok colour.png"])
      assert.ok(r.out.split("\n").includes(line), `no line "${line}" in:\n${r.out}`);

    fs.rmSync(path.join(dir, "depth.exr"));
    r = run();
    assert.equal(r.code, 1);
    assert.match(r.out, /^not ok depth\.exr$/m);

    fs.writeFileSync(path.join(dir, "depth.exr"), "x");
    fs.writeFileSync(path.join(dir, "03-cull.json"), JSON.stringify(mutate(cullFile, (d) => delete d.records[1].eq)));
    r = run();
    assert.equal(r.code, 1);
    assert.match(r.out, /^not ok 03-cull\.json$/m);
    assert.match(r.out, /\/records\/1: must have required property 'eq'/);

    fs.writeFileSync(path.join(dir, "03-cull.json"), JSON.stringify(cullFile));
    fs.writeFileSync(path.join(dir, "04-clip.json"), JSON.stringify(clipFile));  // not in the manifest
    r = run();
    assert.equal(r.code, 1);
    assert.match(r.out, /^not ok 04-clip\.json$/m);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
