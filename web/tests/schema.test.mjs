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
  vertices: [7, 8, 9],
  eye: [[-3, -1.85, -2.44], [-3, -0.43, 7.53], [3, -0.43, 7.53]],
  eq_clip: "E10",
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

const E10_INPUTS = { vertices: clippedRecord.vertices, eye: clippedRecord.eye, eq_clip: "E10" };

const clipFile = {
  pipetrace_trace: 1,
  stage: "clip",
  eq: ["E10", "E11", "E12", "E13"],
  P: [[0.75, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0.526, -0.526], [0, 0, 0.5, 0]],
  planes: ["left: w+x", "right: w-x", "bottom: w+y", "top: w-y", "near: z", "far: w-z"],
  records: [
    { polygon: 0, eq: "E12", verdict: "reject", by: "object", why: "trivial reject (E12): its bounding box lies outside the near plane" },
    { ...E10_INPUTS, polygon: 1, eq: "E11", clip: clippedRecord.clip, boundaries: clippedRecord.boundaries, verdict: "accept", by: "object" },
    { ...E10_INPUTS, polygon: 2, eq: "E11", clip: clippedRecord.clip, boundaries: clippedRecord.boundaries, verdict: "reject", eq_verdict: "E12", outside: ["left"] },
    { ...E10_INPUTS, polygon: 3, eq: "E11", clip: clippedRecord.clip, boundaries: clippedRecord.boundaries, verdict: "accept", eq_verdict: "E12" },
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

const SPACE = "world: P, N, L, V and R are world-space vectors; the eye is the camera's position";
const COLOUR = "I = C * A + S per channel (E24); C is the material colour, or the texel colour where there is a texture";

const shadeUnlit = {
  pipetrace_trace: 1,
  stage: "shade",
  eq: [],
  shading: ["unlit"],
  interpolation: "affine",
  space: SPACE,
  colour: COLOUR,
  records: [
    { polygon: 0, shading: "unlit", why: "unlit: the material (or texel) colour as it is", C: [0.8, 0.8, 0.8], I: [0.8, 0.8, 0.8] },
    { polygon: 1, shading: "unlit", why: "unlit: the material (or texel) colour as it is", C: "the texel colour, per pixel (nearest sampling)" },
  ],
};

// --- Gouraud, Phong, textures, perspective-correct interpolation -----------------------------

// E24's terms, as the world stage (Gouraud, at a vertex) and the shade stage (flat, Phong) write them.
const pointLight = {
  type: "point", Ii: [0.7, 0.7, 0.7], L: [0.127, 0.635, 0.762], L_from: "light position - P, normalised", N_dot_L: 0.635,
  R: [-0.127, 0.635, -0.762], R_from: "2 (N.L) N - L", R_dot_V: -0.633, kd_Ii_max0_NL: [0.4445, 0.4445, 0.4445], specular: [0, 0, 0],
};
const backLight = {
  type: "directional", Ii: [0.5, 0.5, 0.5], L: [0, -0.7071, -0.7071], L_from: "-(light direction)", N_dot_L: -0.7071,
  R: [0, -0.7071, 0.7071], R_from: "2 (N.L) N - L", R_dot_V: 0.3, kd_Ii_max0_NL: [0, 0, 0], specular: [0, 0, 0],
};
const e24 = {
  P: [-4, -1, -10], N: [0, 1, 0], V: [0.6235, 0.0623, 0.7793], V_from: "eye - P, normalised",
  material: { ka: 1, kd: 0.8, ks: 0, n: 10 }, I_amb: [0.25, 0.25, 0.25], ka_I_amb: [0.25, 0.25, 0.25],
  lights: [pointLight, backLight], A: [0.6945, 0.6945, 0.6945], S: [0, 0, 0], I_is: "C * A + S (E24)",
};

const worldLit = {
  pipetrace_trace: 1,
  stage: "world",
  eq: ["E1", "E2", "E3", "E4", "E5", "E7", "E8", "E23", "E24"],
  objects: [{
    ...worldFile.objects[0],
    normal_matrix: { eq: "E7", via: "E8", matrix: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], glm_inverse_transpose: [[1, -0, 0], [-0, 1, -0], [0, -0, 1]], max_difference: 0 },
  }],
  face_normals: [{ polygon: 0, eq: "E7", normal: [0, 1, 0], centroid: [0, -1, 0] }],
  records: [
    // Gouraud, untextured: E23's normal and E24 at the vertex, with its intensity I.
    { vertex: 0, object: 0, index: 0, eq: "E1", model: [-4, -1, -10], world: [-4, -1, -10], normal: [0, 1, 0],
      normal_from: { eq: "E23", polygons: [0, 1] }, eq_light: "E24",
      light: { ...e24, N_from: "the vertex normal (E23)", C: [0.35, 0.6, 0.35], I: [0.243, 0.4167, 0.243] } },
    // Gouraud, textured: no I, the texel takes C's place per pixel.
    { vertex: 1, object: 0, index: 1, eq: "E1", model: [-4, -1, 10], world: [-4, -1, 10], normal: [0, 1, 0],
      normal_from: { eq: "E23", polygons: [0] }, eq_light: "E24", light: { ...e24, N_from: "the vertex normal (E23)", C: "the texel colour, per pixel" }, uv: [0, 1] },
    // Phong, with the mesh's own normal (E7).
    { vertex: 2, object: 0, index: 2, eq: "E1", model: [1, 1, 0], world: [1, 1, 0], normal: [0, 0, -1],
      normal_from: { eq: "E7", from: "the scene's normal, by the normal matrix", model: [0, 0, -2] } },
  ],
};

const screenFile = {
  pipetrace_trace: 1,
  stage: "screen",
  eq: ["E14", "E15"],
  viewport: { width: 40, height: 30 },
  records: [{
    polygon: 1, eq: "E14", eq_viewport: "E15",
    vertices: [
      { clip: [-3, -0.287, 2.564, 3], ndc: [-1, -0.0957, 0.8547], pixel: [0, 16.44], inv_w: 0.3333, attributes: { N: [0, 1, 0], P: [-4, 0, -1], uv: [0, 0.187] } },
      { clip: [-1.5, 0.832, 3.572, 3.994], ndc: [-0.3756, 0.2083, 0.8945], pixel: [12.49, 11.87], inv_w: 0.2504, attributes: { N: [0, 1, 0], P: [-4, 0, 20], uv: [0, 1] } },
      { clip: [1.5, 0.832, 3.572, 3.994], ndc: [0.3756, 0.2083, 0.8945], pixel: [27.51, 11.87], inv_w: 0.2504, attributes: { N: [0, 1, 0], P: [0, 0, 20], uv: [1, 1] } },
    ],
  }],
};

const SLOTS = [{ name: "N", offset: 0, size: 3 }, { name: "P", offset: 3, size: 3 }, { name: "uv", offset: 6, size: 2 }];

const rasterAffine = {
  ...rasterFile,
  attributes: { slots: SLOTS, interpolation: "affine", eq: ["E20"], along_edges: "E20" },
  records: [{
    ...span,
    eq_attributes: ["E20"],
    at_xstart: { N: [0, 1, 0], P: [-1.96, 0, 2], uv: [0.02, 0.97] },
    at_xend: { N: [0, 1, 0], P: [1.96, 0, 2], uv: [0.98, 0.97] },
  }],
};

const rasterPerspective = {
  ...rasterFile,
  attributes: { slots: SLOTS, interpolation: "perspective", eq: ["E20", "E26"], along_edges: "E20 applied to each value divided by w, and to 1/w" },
  records: [{
    ...span,
    eq_attributes: ["E20", "E26"],
    at_xstart: { "N/w": [0, 0.2504, 0], "P/w": [-0.5008, 0, 0.5008], "uv/w": [0.005, 0.243], "1/w": 0.2504 },
    at_xend: { "N/w": [0, 0.2504, 0], "P/w": [0.5008, 0, 0.5008], "uv/w": [0.245, 0.243], "1/w": 0.2504 },
  }],
};

const phongFragment = {
  polygon: 2, object: 1, shading: "phong", eq: "E22", eq_interpolation: ["E21", "E26"],
  xs: 20.5, xa: 20, xb: 22.9, values: { N: [0.0035, 0.9997, 0], P: [0.0709, 0, 1.1655], uv: [0.0177, 0.1031] },
  texel: [0.9, 0.9, 0.9], uv: [0.0177, 0.1031],
  reflection: { ...e24, P: [0.0709, 0, 1.1655], N: [0.0035, 1, 0], N_interpolated: [0.0035, 0.9997, 0], N_length: 0.9997, N_from: "interpolated (E22), normalised" },
  colour: [1.38, 1.38, 1.38], pixel: [20, 18], visible: true,
};

const FLAT_N = "the polygon's face normal (E9's Newell normal, carried by E7)";

const shadeLit = {
  pipetrace_trace: 1,
  stage: "shade",
  eq: ["E24", "E25", "E21", "E22", "E26"],
  shading: ["unlit", "flat", "gouraud", "phong"],
  interpolation: "perspective",
  space: SPACE,
  colour: COLOUR,
  records: [
    { polygon: 0, shading: "flat", eq: "E25", model: "E24", at: "centroid", ...e24, N_from: FLAT_N, C: [0.9, 0.45, 0.2], I: [0.625, 0.3125, 0.139] },
    { polygon: 1, shading: "flat", eq: "E25", model: "E24", at: "centroid", ...e24, N_from: FLAT_N, C: "the texel colour, per pixel (bilinear sampling)" },
    { polygon: 2, shading: "gouraud", eq: "E21", why: "E24 at each vertex (world stage), I interpolated along edges (E20) and spans (E21)", C: [0.9, 0.45, 0.2] },
    { polygon: 3, shading: "phong", eq: "E22", why: "N and P interpolated (E20, E21 applied to them), N normalised, E24 at each pixel (E22)", C: "the texel colour, per pixel (nearest sampling)" },
    { polygon: 4, shading: "unlit", why: "unlit: the material (or texel) colour as it is", C: [0.8, 0.8, 0.8], I: [0.8, 0.8, 0.8] },
  ],
  window_fragments: [
    phongFragment,
    // Flat and untextured: one colour for the polygon, nothing interpolated.
    { polygon: 0, object: 0, shading: "flat", eq: "E25", colour: [0.625, 0.3125, 0.139], pixel: [6, 5], visible: false },
    // Flat and textured: only uv is interpolated; E24's A and S are the polygon's.
    { polygon: 1, object: 0, shading: "flat", eq: "E25", eq_interpolation: ["E21", "E26"], xs: 7.5, xa: 6.1, xb: 9.7,
      values: { uv: [0.25, 0.5] }, texel: [0.9, 0.9, 0.9], uv: [0.25, 0.5], colour: [0.625, 0.625, 0.625], pixel: [7, 5], visible: true },
    // Unlit: no equation gives the colour, so no eq.
    { polygon: 4, object: 2, shading: "unlit", colour: [0.8, 0.8, 0.8], pixel: [8, 5], visible: true },
  ],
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
      stages: STAGES.map((stage) => ({ stage, work: "full", why: "needed" })),
      effects: [
        ...["depth_test", "lighting", "normals", "vertex_normals", "vertex_lighting"].map((effect) => ({ effect, on: true, why: "needed" })),
        { effect: "interpolated_attributes", on: true, why: "I: Gouraud interpolates the vertex intensities (E20, E21)", slots: [{ name: "I", offset: 0, size: 3 }] },
      ],
      objects: [{ object: 0, clip: "accept", why: "trivial accept (E12)" }],
    },
    trace_filter: { stages: traced, polygons: "all", window: "all", snapshot_every: 1 },
    stages: STAGES.map((stage, i) =>
      traced.includes(stage)
        ? { stage, work: "full", traced: true, file: `0${i + 1}-${stage}.json`, records: 1 }
        : { stage, work: "full", traced: false }),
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
  for (const doc of [cullFile, clipFile, rasterFile, worldFile, shadeUnlit, worldLit, screenFile, rasterAffine, rasterPerspective, shadeLit]) {
    accepts(v.stage, doc);
    accepts(v.any, doc);
  }
  accepts(v.manifest, manifest());
  accepts(v.any, manifest(["cull", "clip"]));
  // Nothing interpolated: the effect is off, with no slots and one reason.
  accepts(v.manifest, mutate(manifest(), (d) => (d.plan.effects[5] = { effect: "interpolated_attributes", on: false, why: "flat or unlit, untextured: a polygon's colour is one value", slots: [] })));
  accepts(v.manifest, mutate(manifest(), (d) => (d.overrides = { "raster.arithmetic": "float", shading: "phong (every object)", interpolation: "perspective" })));
  // A clipped corner carries its attributes by name, interpolated with the same t (E13).
  accepts(v.stage, mutate(clipFile, (d) => (d.records[4].planes[0].crossings[0].attributes = { N: [0, 1, 0], P: [-4, 0, -1], uv: [0, 0.19] })));
  // Only flat polygons drawn: E24 and E25.
  accepts(v.stage, mutate(shadeLit, (d) => { d.shading = ["flat"]; d.eq = ["E24", "E25"]; d.records = [d.records[0]]; d.window_fragments = [d.window_fragments[1]]; }));
  // An unlit textured scene interpolated perspective-correct: uv by E21, perspective-correct (E26).
  accepts(v.stage, mutate(shadeUnlit, (d) => { d.eq = ["E21", "E26"]; d.interpolation = "perspective"; }));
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

test("a stage the plan reduced says what was left out; a full one does not; no stage is skipped", () => {
  const reduced = (d) => {
    d.plan.stages[6] = { stage: "depth", work: "reduced", why: "one closed convex object with culling", left_out: "the depth test (E19)" };
    d.stages[6].work = "reduced";
  };
  accepts(v.manifest, mutate(manifest(), reduced));
  refuses(v.manifest, mutate(manifest(), (d) => { reduced(d); delete d.plan.stages[6].left_out; }), "/plan/stages/6", "left_out");
  refuses(v.manifest, mutate(manifest(), (d) => (d.plan.stages[3].left_out = "clipping (E13)")), "/plan/stages/3/left_out", "boolean schema");
  refuses(v.manifest, mutate(manifest(), (d) => (d.plan.stages[3].work = "skipped")), "/plan/stages/3/work", "allowedValues");
  refuses(v.manifest, mutate(manifest(), (d) => (d.stages[3].work = false)), "/stages/3/work", "allowedValues");
  refuses(v.manifest, mutate(manifest(), (d) => { d.plan.stages[3].run = true; }), "/plan/stages/3", "run");
});

test("the manifest lists the eight stages in order, with a file exactly when traced", () => {
  refuses(v.manifest, mutate(manifest(), (d) => d.stages.reverse()), "/stages/0/stage", "world");
  refuses(v.manifest, mutate(manifest(), (d) => d.stages.pop()), "/stages", "fewer than 8");
  refuses(v.manifest, mutate(manifest(), (d) => (d.stages[2].file = "03-cul.json")), "/stages/2/file", "03-cull.json");
  refuses(v.manifest, mutate(manifest(), (d) => delete d.stages[3].records), "/stages/3", "records");
  refuses(v.manifest, mutate(manifest(["cull"]), (d) => (d.stages[0].file = "01-world.json")), "/stages/0/file", "boolean schema");
  refuses(v.any, mutate(cullFile, (d) => (d.stage = "culling")), "/stage", "allowedValues");
});

test("an unlit shade file has unlit records and no E24; a lit one needs E24", () => {
  refuses(v.stage, mutate(shadeUnlit, (d) => (d.eq = ["E24"])), "/eq", '"keyword":"not"');
  refuses(v.stage, mutate(shadeUnlit, (d) => (d.eq = ["E25"])), "/eq", '"keyword":"not"');
  refuses(v.stage, mutate(shadeUnlit, (d) => (d.shading = ["flat"])), "/eq", "contain");
  refuses(v.stage, mutate(shadeUnlit, (d) => (d.shading = ["flat"])), "/records/0/shading", '"keyword":"not"');
  refuses(v.stage, mutate(shadeLit, (d) => (d.shading = ["unlit"])), "/records/0/shading", '"keyword":"not"');
  // Every model drawn is in the header, and its equation with it.
  refuses(v.stage, mutate(shadeLit, (d) => (d.shading = ["flat", "gouraud", "phong"])), "/records/4/shading", '"keyword":"not"');
  refuses(v.stage, mutate(shadeLit, (d) => (d.eq = ["E24", "E21", "E22", "E26"])), "/eq", "contain");
  refuses(v.stage, mutate(shadeLit, (d) => (d.eq = ["E24", "E25", "E22", "E26"])), "/eq", "contain");
  refuses(v.stage, mutate(shadeLit, (d) => (d.shading = ["unlit", "unlit"])), "/shading", "duplicate");
  // E26 only where values are interpolated perspective-correct.
  refuses(v.stage, mutate(shadeUnlit, (d) => (d.eq = ["E26"])), "/eq/0", "allowedValues");
  refuses(v.stage, mutate(shadeLit, (d) => { d.interpolation = "affine"; d.window_fragments = []; }), "/eq/4", "allowedValues");
});

// --- Gouraud, Phong, textures, perspective: what must be refused -----------------------------

test("an unknown shading name fails, in a shade record, a fragment and the file", () => {
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[2].shading = "smooth")), "/records/2/shading", "allowedValues");
  refuses(v.stage, mutate(shadeLit, (d) => (d.window_fragments[0].shading = "Phong")), "/window_fragments/0/shading", "allowedValues");
  refuses(v.stage, mutate(shadeLit, (d) => (d.shading = ["lit"])), "/shading/0", "allowedValues");
  refuses(v.stage, mutate(shadeLit, (d) => (d.shading = "flat")), "/shading", "array");
  refuses(v.stage, mutate(shadeLit, (d) => (d.interpolation = "linear")), "/interpolation", "allowedValues");
  refuses(v.manifest, mutate(manifest(), (d) => (d.overrides = { shading: "smooth (every object)" })), "/overrides/shading", "pattern");
  refuses(v.manifest, mutate(manifest(), (d) => (d.overrides = { interpolation: "linear" })), "/overrides/interpolation", "allowedValues");
  refuses(v.manifest, mutate(manifest(), (d) => (d.overrides = { shadng: "flat (every object)" })), "/overrides", '"additionalProperty":"shadng"');
});

test("a shading model cites its own equation", () => {
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[2].eq = "E22")), "/records/2/eq", "E21");
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[3].eq = "E21")), "/records/3/eq", "E22");
  refuses(v.stage, mutate(shadeLit, (d) => (d.window_fragments[1].eq = "E22")), "/window_fragments/1/eq", "E25");
  // Unlit: no equation, so no eq, in a record or a fragment; every other model names its own.
  refuses(v.stage, mutate(shadeUnlit, (d) => (d.records[0].eq = "E25")), "/records/0", '"additionalProperty":"eq"');
  refuses(v.stage, mutate(shadeLit, (d) => (d.window_fragments[3].eq = "E25")), "/window_fragments/3/eq", "boolean schema");
  refuses(v.stage, mutate(shadeLit, (d) => delete d.window_fragments[1].eq), "/window_fragments/1", '"missingProperty":"eq"');
});

test("an unknown attribute slot name fails, wherever attributes are named", () => {
  refuses(v.stage, mutate(rasterAffine, (d) => (d.records[0].at_xstart.Q = [0, 0, 0])), "/records/0/at_xstart", '"additionalProperty":"Q"');
  refuses(v.stage, mutate(screenFile, (d) => (d.records[0].vertices[1].attributes.n = [0, 1, 0])), "/records/0/vertices/1/attributes", '"additionalProperty":"n"');
  refuses(v.stage, mutate(shadeLit, (d) => (d.window_fragments[0].values.UV = [0, 0])), "/window_fragments/0/values", '"additionalProperty":"UV"');
  refuses(v.stage, mutate(rasterAffine, (d) => (d.attributes.slots[2].name = "st")), "/attributes/slots/2/name", "allowedValues");
  refuses(v.manifest, mutate(manifest(), (d) => (d.plan.effects[5].slots[0].name = "colour")), "/plan/effects/5/slots/0/name", "allowedValues");
  refuses(v.manifest, mutate(manifest(), (d) => (d.plan.effects[5].slots[0].size = 2)), "/plan/effects/5/slots/0/size", "const");
});

test("span ends are named as their interpolation holds them: a/w and 1/w only for E26", () => {
  refuses(v.stage, mutate(rasterAffine, (d) => (d.records[0].at_xend["uv/w"] = [0, 0])), "/records/0/at_xend", '"additionalProperty":"uv/w"');
  refuses(v.stage, mutate(rasterPerspective, (d) => delete d.records[0].at_xstart["1/w"]), "/records/0/at_xstart", '"missingProperty":"1/w"');
  refuses(v.stage, mutate(rasterPerspective, (d) => (d.records[0].at_xstart.uv = [0, 0])), "/records/0/at_xstart", '"additionalProperty":"uv"');
  refuses(v.stage, mutate(rasterPerspective, (d) => (d.records[0].eq_attributes = ["E20"])), "/records/0/eq_attributes", "E26");
  refuses(v.stage, mutate(rasterPerspective, (d) => (d.records[0].eq_attributes = "E20 on a/w and 1/w (E26)")), "/records/0/eq_attributes", "allowedValues");
  refuses(v.stage, mutate(rasterAffine, (d) => (d.attributes.eq = ["E20", "E26"])), "/attributes/eq", "const");
  // Attributes in the header, so on every span; none in the header, none on a span.
  refuses(v.stage, mutate(rasterAffine, (d) => delete d.records[0].at_xend), "/records/0", '"missingProperty":"at_xend"');
  refuses(v.stage, mutate(rasterFile, (d) => (d.records[0].eq_attributes = ["E20"])), "/records/0/eq_attributes", "boolean schema");
});

test("a new field that is always written is required", () => {
  refuses(v.stage, mutate(clipFile, (d) => delete d.records[4].eye), "/records/4", '"missingProperty":"eye"');
  refuses(v.stage, mutate(clipFile, (d) => (d.records[1].eq_clip = "E11")), "/records/1/eq_clip", "E10");
  refuses(v.stage, mutate(shadeLit, (d) => delete d.records[0].material), "/records/0", '"missingProperty":"material"');
  refuses(v.stage, mutate(shadeLit, (d) => delete d.records[0].lights[0].Ii), "/records/0/lights/0", '"missingProperty":"Ii"');
  refuses(v.stage, mutate(screenFile, (d) => delete d.records[0].vertices[0].inv_w), "/records/0/vertices/0", '"missingProperty":"inv_w"');
  refuses(v.stage, mutate(worldLit, (d) => delete d.objects[0].normal_matrix.max_difference), "/objects/0/normal_matrix", '"missingProperty":"max_difference"');
  refuses(v.stage, mutate(shadeLit, (d) => delete d.records[0].lights), "/records/0", '"missingProperty":"lights"');
  refuses(v.stage, mutate(shadeLit, (d) => delete d.records[2].C), "/records/2", '"missingProperty":"C"');
  refuses(v.stage, mutate(shadeLit, (d) => delete d.interpolation), "", '"missingProperty":"interpolation"');
  refuses(v.stage, mutate(shadeLit, (d) => delete d.window_fragments[0].reflection), "/window_fragments/0", '"missingProperty":"reflection"');
  refuses(v.stage, mutate(worldLit, (d) => delete d.records[0].light.lights[0].L_from), "/records/0/light/lights/0", '"missingProperty":"L_from"');
  refuses(v.manifest, mutate(manifest(), (d) => d.plan.effects.pop()), "/plan/effects", "fewer than 6");
  refuses(v.manifest, mutate(manifest(), (d) => delete d.plan.effects[5].slots), "/plan/effects/5", '"missingProperty":"slots"');
});

test("fields that come in pairs come together: normal and normal_from, eq_light and light", () => {
  refuses(v.stage, mutate(worldLit, (d) => delete d.records[0].normal_from), "/records/0", '"missingProperty":"normal_from"');
  refuses(v.stage, mutate(worldLit, (d) => delete d.records[0].eq_light), "/records/0", '"missingProperty":"eq_light"');
  refuses(v.stage, mutate(worldLit, (d) => (d.records[0].eq_light = "E25")), "/records/0/eq_light", "E24");
  // E23's record lists polygons; E7's names the model-space normal; not a mixture.
  refuses(v.stage, mutate(worldLit, (d) => (d.records[2].normal_from.polygons = [0])), "/records/2/normal_from", '"additionalProperty":"polygons"');
  refuses(v.stage, mutate(worldLit, (d) => (d.records[0].normal_from.polygons = [])), "/records/0/normal_from/polygons", "fewer than 1");
  // A vertex normal or E24 at a vertex means the stage lists E23 or E24.
  refuses(v.stage, mutate(worldLit, (d) => (d.eq = ["E1", "E2", "E3", "E4", "E5", "E7", "E8", "E24"])), "/eq", "contain");
});

test("E24's terms agree: a colour I only beside a colour C, nothing from a light behind the surface", () => {
  // Textured: C is words and the colour is per pixel, so there is no single I.
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[1].I = [1, 1, 1])), "/records/1/I", "boolean schema");
  refuses(v.stage, mutate(worldLit, (d) => (d.records[1].light.I = [1, 1, 1])), "/records/1/light/I", "boolean schema");
  refuses(v.stage, mutate(worldLit, (d) => delete d.records[0].light.I), "/records/0/light", '"missingProperty":"I"');
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[2].C = "the texel colour at each pixel (trilinear)")), "/records/2/C", "anyOf");
  // N.L <= 0: no diffuse and no specular; R.V <= 0: no specular.
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[0].lights[1].specular = [0.1, 0.1, 0.1])), "/records/0/lights/1/specular", "const");
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[0].lights[1].kd_Ii_max0_NL = [0.1, 0.1, 0.1])), "/records/0/lights/1/kd_Ii_max0_NL", "const");
  refuses(v.stage, mutate(worldLit, (d) => (d.records[0].light.lights[0].specular = [0.1, 0.1, 0.1])), "/records/0/light/lights/0/specular", "const");
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[0].lights[0].type = "spot")), "/records/0/lights/0/type", "allowedValues");
  refuses(v.stage, mutate(shadeLit, (d) => (d.records[0].lights[0].L_from = "-(light direction)")), "/records/0/lights/0/L_from", "const");
  refuses(v.stage, mutate(shadeLit, (d) => (d.window_fragments[0].reflection.N_length = -1)), "/window_fragments/0/reflection/N_length", "minimum");
});

test("a fragment has Phong's reflection only when Phong, and its interpolation says E26 only when perspective", () => {
  refuses(v.stage, mutate(shadeLit, (d) => (d.window_fragments[1].reflection = d.window_fragments[0].reflection)), "/window_fragments/1/reflection", "boolean schema");
  refuses(v.stage, mutate(shadeLit, (d) => (d.interpolation = "affine")), "/window_fragments/0/eq_interpolation", "const");
  refuses(v.stage, mutate(shadeLit, (d) => delete d.window_fragments[0].xs), "/window_fragments/0", '"missingProperty":"xs"');
  refuses(v.stage, mutate(shadeLit, (d) => delete d.window_fragments[0].texel), "/window_fragments/0", '"missingProperty":"texel"');
  // A fragment shows only the values its shading reads.
  refuses(v.stage, mutate(shadeLit, (d) => (d.window_fragments[0].values.I = [1, 1, 1])), "/window_fragments/0/values/I", "boolean schema");
  refuses(v.stage, mutate(shadeLit, (d) => (d.window_fragments[2].values.N = [0, 1, 0])), "/window_fragments/2/values/N", "boolean schema");
  refuses(v.stage, mutate(shadeLit, (d) => delete d.window_fragments[0].values.P), "/window_fragments/0/values", '"missingProperty":"P"');
});

// --- animation: M(t) in 01-world.json and 02-eye.json, animation.json, frames.json -----------

// An object animated at frame 6 of 4 fps (t = 1.5 s): translate between keys 0 and 1 (u = 0.75),
// a smooth rotation about y, a scale held after its last key; M_anim = T R S.
const RY90 = [[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]];
const objectAnimation = {
  frame: 6, t: 1.5, M_anim: RY90, is: "M_anim = T(t) R(t) S(t); M_local = M_anim * M_still", M_still: I4,
  tracks: {
    translate: { keys: [0, 1], t: [0, 2], u: 0.75, value: [0.4, 0, -3.75] },
    rotate: { keys: [0, 1], t: [0, 2], u: 0.75, quaternion: [0.7071, 0, 0.7071, 0], eased: true },
    scale: { held: "after the last key", key: 1, value: [2, 2, 2] },
  },
};
const worldAnimated = mutate(worldFile, (d) => (d.objects[0].animation = objectAnimation));
const eyeAnimated = {
  pipetrace_trace: 1,
  stage: "eye",
  eq: ["E6"],
  camera: { C: [2, 0, -2], U: [0.7071, 0, 0.7071], V: [0, 1, 0], N: [-0.7071, 0, 0.7071], M_view: I4 },
  animation: {
    frame: 2, t: 0.5,
    tracks: {
      eye: { keys: [0, 1], t: [0, 1], u: 0.5, value: [2, 0, -2] },
      target: { held: "before the first key", key: 0, value: [0, 0, 0] },
    },
  },
  records: [{ vertex: 0, eq: "E6", world: [0, 0, 0], eye: [0, 0, 2.83] }],
};
const animationIndex = {
  pipetrace_animation: 1,
  scene_file: "scene.json",
  fps: 4,
  frames: [
    { frame: 5, t: 1.25, trace: "frame-0005", objects: ["accept", "clip"] },
    { frame: 6, t: 1.5, trace: "frame-0006", objects: ["accept", "clip"] },
    { frame: 8, t: 2, trace: "frame-0008", objects: ["accept", "reject"] },
  ],
};
const framesIndex = {
  pipetrace_frames: 1,
  fps: 4,
  frames: [{ frame: 0, t: 0, image: "frame-0000.png" }, { frame: 1, t: 0.25, image: "frame-0001.png" }],
  animation: "animation.gif",
};

test("animation: M(t) in the world and eye stages, animation.json and frames.json pass", () => {
  accepts(v.stage, worldAnimated);
  accepts(v.any, worldAnimated);
  accepts(v.stage, eyeAnimated);
  accepts(v.animation, animationIndex);
  accepts(v.any, animationIndex);
  accepts(v.frames, framesIndex);
  accepts(v.any, framesIndex);
  // One track is enough; a held rotation still says whether it is eased.
  accepts(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks = { rotate: { held: "before the first key", key: 0, quaternion: [1, 0, 0, 0], eased: false } })));
  // A still (unanimated) camera has no animation in 02-eye.json.
  accepts(v.stage, mutate(eyeAnimated, (d) => delete d.animation));
});

test("animation: bad animation fields are refused", () => {
  const at = "/objects/0/animation";
  refuses(v.stage, mutate(worldAnimated, (d) => delete d.objects[0].animation.M_still), at, '"missingProperty":"M_still"');
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.M_anim = I4.slice(0, 3))), `${at}/M_anim`, "fewer than 4");
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.frame = -1)), `${at}/frame`, "minimum");
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.is = "M_anim = S R T")), `${at}/is`, "const");
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks = {})), `${at}/tracks`, "fewer than 1");
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks.shear = d.objects[0].animation.tracks.scale)), `${at}/tracks`, '"additionalProperty":"shear"');
  // A track is held at an end key or between two keys, never both; held before the first is key 0.
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks.scale.u = 0.5)), `${at}/tracks/scale`, "oneOf");
  refuses(v.stage, mutate(worldAnimated, (d) => delete d.objects[0].animation.tracks.translate.u), `${at}/tracks/translate`, "oneOf");
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks.scale = { held: "before the first key", key: 2, value: [1, 1, 1] })), `${at}/tracks/scale/key`, "const");
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks.scale.held = "after the end")), `${at}/tracks/scale/held`, "allowedValues");
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks.translate.u = 1.5)), `${at}/tracks/translate/u`, "maximum");
  // A vector track has a value, a rotation a quaternion and eased: not each other's.
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks.translate.quaternion = [1, 0, 0, 0])), `${at}/tracks/translate`, "unevaluated");
  refuses(v.stage, mutate(worldAnimated, (d) => delete d.objects[0].animation.tracks.rotate.eased), `${at}/tracks/rotate`, '"missingProperty":"eased"');
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks.rotate.value = [0, 90, 0])), `${at}/tracks/rotate`, "unevaluated");
  refuses(v.stage, mutate(worldAnimated, (d) => (d.objects[0].animation.tracks.rotate.quaternion = [1, 0, 0])), `${at}/tracks/rotate/quaternion`, "fewer than 4");
  // The camera animates its eye and target only.
  refuses(v.stage, mutate(eyeAnimated, (d) => (d.animation.tracks.up = d.animation.tracks.eye)), "/animation/tracks", '"additionalProperty":"up"');
  refuses(v.stage, mutate(eyeAnimated, (d) => delete d.animation.t), "/animation", '"missingProperty":"t"');
});

test("animation: animation.json and frames.json are strict", () => {
  refuses(v.animation, mutate(animationIndex, (d) => (d.pipetrace_animation = 2)), "/pipetrace_animation", "const");
  refuses(v.any, mutate(animationIndex, (d) => (d.frames[0].trace = "frame-5")), "/frames/0/trace", "pattern");
  refuses(v.animation, mutate(animationIndex, (d) => (d.frames[1].objects = ["accept", "clipped"])), "/frames/1/objects/1", "allowedValues");
  refuses(v.animation, mutate(animationIndex, (d) => delete d.frames[2].objects), "/frames/2", '"missingProperty":"objects"');
  refuses(v.animation, mutate(animationIndex, (d) => (d.frames = [])), "/frames", "fewer than 1");
  refuses(v.animation, mutate(animationIndex, (d) => (d.fps = 0)), "/fps", "exclusiveMinimum");
  refuses(v.any, mutate(framesIndex, (d) => (d.frames[1].image = "frame-0001.jpg")), "/frames/1/image", "pattern");
  refuses(v.frames, mutate(framesIndex, (d) => (d.animation = "movie.gif")), "/animation", "const");
  refuses(v.frames, mutate(framesIndex, (d) => (d.frames[0].fram = 0)), "/frames/0", '"additionalProperty":"fram"');
});

test("validate-trace.mjs checks an animation folder: animation.json, every frame's trace, and that they agree", () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "pipetrace-schema-anim-"));
  const run = () => {
    try {
      return { code: 0, out: execFileSync(process.execPath, [CLI, dir], { cwd: os.tmpdir(), encoding: "utf8" }) };
    } catch (e) {
      return { code: e.status, out: e.stdout };
    }
  };
  try {
    // Frames 3 and 4 at 4 fps, each a small complete trace (the cull and raster stages only).
    const index = { pipetrace_animation: 1, scene_file: "scene.json", fps: 4, frames: [] };
    for (const f of [3, 4]) {
      const name = `frame-000${f}`;
      const sub = path.join(dir, name);
      fs.mkdirSync(sub);
      const m = manifest(["cull", "raster"]);
      m.stages[2].records = cullFile.records.length;
      m.stages[5].records = rasterFile.records.length;
      fs.writeFileSync(path.join(sub, "trace.json"), JSON.stringify(m));
      fs.writeFileSync(path.join(sub, "03-cull.json"), JSON.stringify(cullFile));
      fs.writeFileSync(path.join(sub, "06-raster.json"), JSON.stringify(rasterFile));
      for (const img of ["colour.png", "depth.exr", "depth.png"]) fs.writeFileSync(path.join(sub, img), "x");
      index.frames.push({ frame: f, t: f / 4, trace: name, objects: ["accept"] });
    }
    const write = (doc) => fs.writeFileSync(path.join(dir, "animation.json"), JSON.stringify(doc));
    write(index);
    let r = run();
    assert.equal(r.code, 0, r.out);
    for (const line of ["ok animation.json", "ok frame-0003/trace.json", "ok frame-0004/06-raster.json"])
      assert.ok(r.out.split("\n").includes(line), `no line "${line}" in:\n${r.out}`);

    // t must be frame / fps.
    write(mutate(index, (d) => (d.frames[1].t = 1.2)));
    r = run();
    assert.equal(r.code, 1);
    assert.match(r.out, /^not ok animation\.json$/m);
    assert.match(r.out, /\/frames\/1\/t: is 1\.2 but frame 4 at 4 fps is at t = 1/);
    // The planner's decisions must be the frame's own.
    write(mutate(index, (d) => (d.frames[0].objects = ["reject"])));
    r = run();
    assert.equal(r.code, 1);
    assert.match(r.out, /\/frames\/0\/objects: is \["reject"\] but frame-0003\/trace\.json plan\.objects says \["accept"\]/);
    // A frame's trace that is broken is named with its folder.
    write(index);
    fs.writeFileSync(path.join(dir, "frame-0004", "03-cull.json"), JSON.stringify(mutate(cullFile, (d) => delete d.records[1].eq)));
    r = run();
    assert.equal(r.code, 1);
    assert.match(r.out, /^not ok frame-0004\/03-cull\.json$/m);
    fs.writeFileSync(path.join(dir, "frame-0004", "03-cull.json"), JSON.stringify(cullFile));
    // A frame folder animation.json does not list is left over from something else.
    fs.mkdirSync(path.join(dir, "frame-0009"));
    r = run();
    assert.equal(r.code, 1);
    assert.match(r.out, /frame-0009: in the folder, but animation\.json does not list it/);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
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
