// Does a Node version run the viewer's npm packages? Every package in package-lock.json states the
// Node versions it accepts (`engines`), and so does web/package.json for the whole (the
// intersection of them all). tools/deps runs this on the Node in use after `npm ci`; the
// web.engines test runs it on Debian 12's own Node too, so that a dependency upgraded to one
// that needs a newer Node fails a test on any machine, not only on a fresh Debian 12.
//
//   node web/engines.mjs [VERSION]     (default: this Node) exit 0 if accepted, 1 with the fix
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";
import semver from "semver";

const here = path.dirname(fileURLToPath(import.meta.url));

// bookworm's nodejs is 18.20.4+dfsg-1~deb12u2 (and bookworm-security's ~deb12u3): the Node a
// fresh Debian 12 gets from `apt-get install nodejs`, which tools/deps runs when node is missing.
export const DEBIAN_12_NODE = "18.20.4";

export function readJson(file) {
  return JSON.parse(fs.readFileSync(file, "utf8"));
}

// The packages of `lock` (a package-lock.json, lockfileVersion 2 or 3) and the project itself
// ("" in the lock, named by `project`) whose engines.node does not accept `version`.
export function refusals(project, lock, version) {
  const out = [];
  const accepts = (range) => semver.satisfies(version, range, { includePrerelease: true });
  const own = project.engines?.node;
  if (!own) out.push({ name: `${project.name} (web/package.json)`, range: "(no engines.node stated)" });
  else if (!accepts(own)) out.push({ name: `${project.name} (web/package.json)`, range: own });
  for (const [where, pkg] of Object.entries(lock.packages ?? {})) {
    const range = pkg.engines?.node;
    if (where === "" || !range || accepts(range)) continue;
    out.push({ name: `${where.replace(/^.*node_modules\//, "")}@${pkg.version}`, range });
  }
  return out;
}

// The locked packages whose engines.node accepts fewer versions than web/package.json says the
// whole accepts: the project's own range would then promise a Node that some package refuses.
export function narrower(project, lock) {
  const own = project.engines?.node ?? "*";
  return Object.entries(lock.packages ?? {})
    .filter(([where, pkg]) => where !== "" && pkg.engines?.node && !semver.subset(own, pkg.engines.node))
    .map(([where, pkg]) => ({ name: `${where.replace(/^.*node_modules\//, "")}@${pkg.version}`, range: pkg.engines.node }));
}

function main(argv) {
  const version = semver.clean(argv[0] ?? process.version);
  if (!version) {
    console.error(`web/engines.mjs: '${argv[0]}' is not a Node version (say, 18.20.4)`);
    return 2;
  }
  const project = readJson(path.join(here, "package.json"));
  const bad = refusals(project, readJson(path.join(here, "package-lock.json")), version);
  if (bad.length === 0) {
    console.log(`pipetrace: Node ${version} runs the viewer's npm packages (they need ${project.engines.node})`);
    return 0;
  }
  console.error(`pipetrace: Node ${version} cannot run the viewer's npm packages (its tests would fail):`);
  for (const b of bad) console.error(`  ${b.name} needs Node ${b.range}`);
  console.error(`fix: use a Node that matches ${project.engines?.node ?? "them"}: on Debian 12, Debian's own ` +
    `(apt-get install nodejs, ${DEBIAN_12_NODE}) first on PATH, then run tools/deps again`);
  return 1;
}

const invoked = process.argv[1];
if (invoked && import.meta.url === pathToFileURL(path.resolve(invoked)).href) process.exitCode = main(process.argv.slice(2));
