#!/usr/bin/env node
// Validates a pipetrace trace folder against the published schema, src/trace/trace.schema.json:
//
//   node web/tests/validate-trace.mjs TRACE_DIR
//
// Checks trace.json (the manifest), every stage file the manifest lists as traced, and that every
// file named in the manifest or in a stage file (frame images, z-buffer snapshots) exists inside
// the folder. A folder written by `pipetrace trace --frames` (it holds animation.json) is checked
// as animation.json and every frame's trace folder it lists; one written by `pipetrace render
// --frames` (it holds frames.json) as frames.json and the images it names. Prints one line per file, "ok NAME" or "not ok NAME" followed by the reasons, and
// exits 1 if anything failed (2 for a usage error). ajv is resolved from web/node_modules next to
// this script, whatever the current directory.
import fs from "node:fs";
import path from "node:path";
import { createRequire } from "node:module";
import { fileURLToPath, pathToFileURL } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(import.meta.url);

export const SCHEMA_PATH = path.resolve(here, "../../src/trace/trace.schema.json");
export const SCHEMA_ID = "urn:pipetrace:trace:1";

// Compiles the schema once. Returns validators for the whole schema (which picks the manifest or
// a stage file by the "stage" key) and for the manifest and stage files on their own.
export function compileSchema(schemaPath = SCHEMA_PATH) {
  const mod = require("ajv/dist/2020.js");
  const Ajv2020 = mod.default ?? mod;
  // ajv's default strict mode: unknown keywords in the schema are errors, so a typo in the schema
  // itself is caught too. allErrors: report every problem in a file, not just the first.
  const ajv = new Ajv2020({ allErrors: true });
  const schema = JSON.parse(fs.readFileSync(schemaPath, "utf8"));
  ajv.addSchema(schema);
  const get = (ref) => {
    const v = ajv.getSchema(ref);
    if (!v) throw new Error(`${schemaPath}: has no ${ref}`);
    return v;
  };
  return {
    any: get(SCHEMA_ID),
    manifest: get(`${SCHEMA_ID}#/$defs/manifest`),
    stage: get(`${SCHEMA_ID}#/$defs/stage_file`),
    animation: get(`${SCHEMA_ID}#/$defs/animation_index`),
    frames: get(`${SCHEMA_ID}#/$defs/frames_index`),
  };
}

// ajv's errors as lines "  /records/3/eq: must be equal to constant (allowed: "E9")". The
// summary errors of if/then ("must match "then" schema") add nothing to the errors beneath them.
export function formatErrors(errors, limit = 25) {
  const useful = errors.filter((e) => e.keyword !== "if");
  const list = useful.length ? useful : errors;
  const lines = list.slice(0, limit).map((e) => {
    const p = e.params ?? {};
    let extra = "";
    if (p.additionalProperty !== undefined) extra = ` (unknown key "${p.additionalProperty}")`;
    else if (p.allowedValue !== undefined) extra = ` (allowed: ${JSON.stringify(p.allowedValue)})`;
    else if (p.allowedValues !== undefined) extra = ` (allowed: ${p.allowedValues.map((v) => JSON.stringify(v)).join(", ")})`;
    return `  ${e.instancePath || "/"}: ${e.message}${extra}`;
  });
  if (list.length > limit) lines.push(`  ... and ${list.length - limit} more`);
  return lines;
}

// A path named in the trace must be relative and stay inside the trace folder.
function inside(dir, rel) {
  if (typeof rel !== "string" || rel === "" || path.isAbsolute(rel)) return null;
  const full = path.resolve(dir, rel);
  const root = path.resolve(dir) + path.sep;
  return full.startsWith(root) ? full : null;
}

function readJson(file) {
  try {
    return { value: JSON.parse(fs.readFileSync(file, "utf8")) };
  } catch (e) {
    return { error: e.code === "ENOENT" ? "missing" : `not readable JSON: ${e.message}` };
  }
}

export function validateTrace(dir, validators = compileSchema(), out = console.log) {
  let passed = 0;
  let failed = 0;
  const report = (name, problems) => {
    if (problems.length === 0) {
      out(`ok ${name}`);
      ++passed;
    } else {
      out(`not ok ${name}`);
      for (const p of problems) out(p.startsWith("  ") ? p : `  ${p}`);
      ++failed;
    }
  };
  const files = new Map();  // relative path -> who names it, for the existence checks
  const named = (rel, by) => {
    if (typeof rel === "string" && !files.has(rel)) files.set(rel, by);
  };

  const manifestFile = path.join(dir, "trace.json");
  const m = readJson(manifestFile);
  if (m.error) {
    report("trace.json", [m.error === "missing" ? `no trace.json in ${dir}: not a complete trace` : m.error]);
    return { passed, failed };
  }
  const manifest = m.value;
  report("trace.json", validators.manifest(manifest) ? [] : formatErrors(validators.manifest.errors));

  const listed = new Set();
  const stages = Array.isArray(manifest?.stages) ? manifest.stages : [];
  if (manifest?.frame && typeof manifest.frame === "object")
    for (const rel of Object.values(manifest.frame)) named(rel, "trace.json frame");

  for (const entry of stages) {
    if (!entry || entry.traced !== true || typeof entry.file !== "string") continue;
    const name = entry.file;
    listed.add(name);
    const full = inside(dir, name);
    if (!full) {
      report(name, [`the manifest names a file outside the trace folder`]);
      continue;
    }
    const s = readJson(full);
    if (s.error) {
      report(name, [s.error === "missing" ? "missing: the manifest lists it as traced" : s.error]);
      continue;
    }
    const doc = s.value;
    const problems = validators.stage(doc) ? [] : formatErrors(validators.stage.errors);
    if (doc?.stage !== entry.stage) problems.push(`/stage: is ${JSON.stringify(doc?.stage)} but the manifest lists this file for "${entry.stage}"`);
    if (Array.isArray(doc?.records) && doc.records.length !== entry.records)
      problems.push(`/records: has ${doc.records.length} records but the manifest says ${entry.records}`);
    report(name, problems);

    if (doc?.stage === "depth") {
      const snap = (x, where) => {
        if (x && typeof x === "object") named(x.exr, where), named(x.png, where);
      };
      snap(doc.final, `${name} final`);
      if (Array.isArray(doc.records))
        doc.records.forEach((r, i) => snap(r?.snapshot, `${name} /records/${i}/snapshot`));
    }
  }

  // A stage file in the folder that the manifest does not list is left over from something else.
  for (const f of fs.readdirSync(dir).sort())
    if (/^0[1-8]-[a-z]+\.json$/.test(f) && !listed.has(f))
      report(f, ["in the folder, but the manifest does not list it as traced"]);

  for (const [rel, by] of files) {
    const full = inside(dir, rel);
    if (!full) report(rel, [`named by ${by}: not a path inside the trace folder`]);
    else if (!fs.existsSync(full) || !fs.statSync(full).isFile()) report(rel, [`missing: named by ${by}`]);
    else if (fs.statSync(full).size === 0) report(rel, [`empty: named by ${by}`]);
    else report(rel, []);
  }
  return { passed, failed };
}

// A reporter as validateTrace takes one, for the files of a frame's folder: "ok frame-0006/trace.json".
function prefixed(prefix, out) {
  return (line) => out(line.replace(/^(ok|not ok) /, `$1 ${prefix}/`));
}

function reporter(out) {
  const counts = { passed: 0, failed: 0 };
  const report = (name, problems) => {
    if (problems.length === 0) {
      out(`ok ${name}`);
      ++counts.passed;
    } else {
      out(`not ok ${name}`);
      for (const p of problems) out(p.startsWith("  ") ? p : `  ${p}`);
      ++counts.failed;
    }
  };
  return { counts, report };
}

// frame-NNNN: the frame number in at least 4 digits, as pipetrace names a frame's files.
export function frameName(frame) {
  return `frame-${String(frame).padStart(4, "0")}`;
}

// What the schema cannot say about a list of frames: frame f is at t = f / fps, frames run one by
// one from the first, and each is named after its number.
function frameListProblems(doc, nameOf, key) {
  const problems = [];
  if (!Array.isArray(doc?.frames) || typeof doc?.fps !== "number") return problems;
  doc.frames.forEach((e, i) => {
    if (!e || typeof e.frame !== "number") return;
    if (typeof e.t === "number" && Math.abs(e.t - e.frame / doc.fps) > 1e-9 * Math.max(1, Math.abs(e.t)))
      problems.push(`/frames/${i}/t: is ${e.t} but frame ${e.frame} at ${doc.fps} fps is at t = ${e.frame / doc.fps}`);
    if (i > 0 && doc.frames[i - 1] && e.frame !== doc.frames[i - 1].frame + 1)
      problems.push(`/frames/${i}/frame: is ${e.frame} after frame ${doc.frames[i - 1].frame}; frames are listed one by one, in order`);
    if (typeof e[key] === "string" && e[key] !== nameOf(e.frame))
      problems.push(`/frames/${i}/${key}: is ${JSON.stringify(e[key])} but frame ${e.frame}'s is ${JSON.stringify(nameOf(e.frame))}`);
  });
  return problems;
}

// A folder written by `pipetrace trace --frames A:B`: animation.json, and one complete trace per
// frame in the folder it names, each checked as validateTrace checks a trace. Also: every frame
// folder is listed, and each frame's trace agrees with animation.json (the planner's decision per
// object, and the frame and t of every animated object in 01-world.json).
export function validateAnimation(dir, validators = compileSchema(), out = console.log) {
  const { counts, report } = reporter(out);
  const a = readJson(path.join(dir, "animation.json"));
  if (a.error) {
    report("animation.json", [a.error === "missing" ? `no animation.json in ${dir}` : a.error]);
    return counts;
  }
  const doc = a.value;
  const problems = validators.animation(doc) ? [] : formatErrors(validators.animation.errors);
  problems.push(...frameListProblems(doc, frameName, "trace"));
  const frames = Array.isArray(doc?.frames) ? doc.frames : [];
  const listed = new Set();
  frames.forEach((e, i) => {
    if (typeof e?.trace !== "string" || !inside(dir, e.trace)) return;
    listed.add(e.trace);
    const sub = path.join(dir, e.trace);
    if (!fs.existsSync(sub) || !fs.statSync(sub).isDirectory()) {
      problems.push(`/frames/${i}/trace: ${e.trace} is not a folder beside animation.json`);
      return;
    }
    const m = readJson(path.join(sub, "trace.json"));
    if (!m.error && Array.isArray(m.value?.plan?.objects) && Array.isArray(e.objects)) {
      const plan = m.value.plan.objects.map((o) => o?.clip);
      if (JSON.stringify(plan) !== JSON.stringify(e.objects))
        problems.push(`/frames/${i}/objects: is ${JSON.stringify(e.objects)} but ${e.trace}/trace.json plan.objects says ${JSON.stringify(plan)}`);
    }
    const w = readJson(path.join(sub, "01-world.json"));
    if (!w.error && Array.isArray(w.value?.objects))
      w.value.objects.forEach((o, k) => {
        if (o?.animation && (o.animation.frame !== e.frame || o.animation.t !== e.t))
          problems.push(`/frames/${i}: ${e.trace}/01-world.json object ${k} is at frame ${o.animation.frame}, t = ${o.animation.t}, not frame ${e.frame}, t = ${e.t}`);
      });
  });
  for (const f of fs.readdirSync(dir).sort())
    if (/^frame-[0-9]{4,}$/.test(f) && !listed.has(f)) problems.push(`${f}: in the folder, but animation.json does not list it`);
  report("animation.json", problems);
  for (const e of frames) {
    if (typeof e?.trace !== "string" || !listed.has(e.trace)) continue;
    const sub = path.join(dir, e.trace);
    if (!fs.existsSync(sub)) continue;
    const r = validateTrace(sub, validators, prefixed(e.trace, out));
    counts.passed += r.passed;
    counts.failed += r.failed;
  }
  return counts;
}

const SIGNATURES = { png: Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), gif: Buffer.from("GIF89a") };

function signed(file, kind) {
  const want = SIGNATURES[kind];
  const fd = fs.openSync(file, "r");
  try {
    const got = Buffer.alloc(want.length);
    return fs.readSync(fd, got, 0, want.length, 0) === want.length && got.equals(want);
  } finally {
    fs.closeSync(fd);
  }
}

// A folder written by `pipetrace render --frames A:B`: frames.json, every PNG it lists, the GIF.
export function validateFrames(dir, validators = compileSchema(), out = console.log) {
  const { counts, report } = reporter(out);
  const f = readJson(path.join(dir, "frames.json"));
  if (f.error) {
    report("frames.json", [f.error === "missing" ? `no frames.json in ${dir}` : f.error]);
    return counts;
  }
  const doc = f.value;
  const problems = validators.frames(doc) ? [] : formatErrors(validators.frames.errors);
  problems.push(...frameListProblems(doc, (n) => `${frameName(n)}.png`, "image"));
  report("frames.json", problems);
  const images = Array.isArray(doc?.frames) ? doc.frames.map((e) => [e?.image, "png"]) : [];
  images.push([doc?.animation, "gif"]);
  for (const [rel, kind] of images) {
    if (typeof rel !== "string") continue;
    const full = inside(dir, rel);
    if (!full) report(rel, ["named by frames.json: not a path inside the folder"]);
    else if (!fs.existsSync(full) || !fs.statSync(full).isFile()) report(rel, ["missing: named by frames.json"]);
    else if (!signed(full, kind)) report(rel, [`not a ${kind.toUpperCase()} file`]);
    else report(rel, []);
  }
  return counts;
}

function main(argv) {
  if (argv.length !== 1 || argv[0] === "-h" || argv[0] === "--help") {
    console.error("usage: node web/tests/validate-trace.mjs TRACE_DIR");
    console.error("  validates TRACE_DIR/trace.json and every stage file it lists against src/trace/trace.schema.json;");
    console.error("  a folder with animation.json (trace --frames): it and every frame's trace; with frames.json (render --frames): it and its images");
    return 2;
  }
  const dir = argv[0];
  if (!fs.existsSync(dir) || !fs.statSync(dir).isDirectory()) {
    console.error(`validate-trace: ${dir}: no such folder`);
    return 2;
  }
  let validators;
  try {
    validators = compileSchema();
  } catch (e) {
    console.error(`validate-trace: cannot load the schema: ${e.message}`);
    return 2;
  }
  const has = (name) => fs.existsSync(path.join(dir, name));
  const { passed, failed } = has("animation.json")
    ? validateAnimation(dir, validators)
    : has("frames.json") && !has("trace.json")
      ? validateFrames(dir, validators)
      : validateTrace(dir, validators);
  console.log(`validate-trace: ${passed} files valid, ${failed} invalid`);
  return failed === 0 && passed > 0 ? 0 : 1;
}

// Run as a command (not when imported by schema.test.mjs); realpath, in case it is run through a link.
const invoked = process.argv[1] && fs.existsSync(process.argv[1]) ? fs.realpathSync(process.argv[1]) : "";
if (invoked && import.meta.url === pathToFileURL(invoked).href) {
  process.exitCode = main(process.argv.slice(2));
}
