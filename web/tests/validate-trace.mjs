#!/usr/bin/env node
// Validates a pipetrace trace folder against the published schema, src/trace/trace.schema.json:
//
//   node web/tests/validate-trace.mjs TRACE_DIR
//
// Checks trace.json (the manifest), every stage file the manifest lists as traced, and that every
// file named in the manifest or in a stage file (frame images, z-buffer snapshots) exists inside
// the folder. Prints one line per file, "ok NAME" or "not ok NAME" followed by the reasons, and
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

function main(argv) {
  if (argv.length !== 1 || argv[0] === "-h" || argv[0] === "--help") {
    console.error("usage: node web/tests/validate-trace.mjs TRACE_DIR");
    console.error("  validates TRACE_DIR/trace.json and every stage file it lists against src/trace/trace.schema.json");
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
  const { passed, failed } = validateTrace(dir, validators);
  console.log(`validate-trace: ${passed} files valid, ${failed} invalid`);
  return failed === 0 && passed > 0 ? 0 : 1;
}

// Run as a command (not when imported by schema.test.mjs); realpath, in case it is run through a link.
const invoked = process.argv[1] && fs.existsSync(process.argv[1]) ? fs.realpathSync(process.argv[1]) : "";
if (invoked && import.meta.url === pathToFileURL(invoked).href) {
  process.exitCode = main(process.argv.slice(2));
}
