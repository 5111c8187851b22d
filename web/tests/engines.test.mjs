// The viewer's npm packages against the Node versions that must run them: Debian 12's own (what a
// fresh Debian 12 gets) and the Node running this test. A dependency upgraded to a release that
// needs a newer Node fails here on every machine, not only on a fresh Debian 12.
import { test } from "node:test";
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import path from "node:path";
import { fileURLToPath } from "node:url";
import { DEBIAN_12_NODE, narrower, readJson, refusals } from "../engines.mjs";

const web = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const project = readJson(path.join(web, "package.json"));
const lock = readJson(path.join(web, "package-lock.json"));

test("every locked package accepts Debian 12's Node", () => {
  assert.deepEqual(refusals(project, lock, DEBIAN_12_NODE), []);
});

test("every locked package accepts the Node running this test", () => {
  assert.deepEqual(refusals(project, lock, process.version), []);
});

test("web/package.json's engines promise no Node that a locked package refuses", () => {
  assert.deepEqual(narrower(project, lock), []);
});

test("the lock holds what package.json asks for", () => {
  const root = lock.packages[""];
  assert.deepEqual(root.dependencies, project.dependencies);
  assert.deepEqual(root.devDependencies, project.devDependencies);
  assert.deepEqual(root.engines, project.engines);
});

// The check itself: playwright-core 1.66 (engines >=20) refused on Debian's 18.20.4, as a fresh
// Debian 12 refused it; eslint 10's range leaves out Node 20.18 and 21.
test("a package that needs a newer Node is named", () => {
  const stale = { packages: { "": {}, "node_modules/playwright-core": { version: "1.66.0", engines: { node: ">=20" } },
    "node_modules/eslint": { version: "10.17.0", engines: { node: "^20.19.0 || ^22.13.0 || >=24" } } } };
  const own = { name: "w", engines: { node: ">=18" } };
  assert.deepEqual(refusals(own, stale, "18.20.4").map((r) => r.name), ["playwright-core@1.66.0", "eslint@10.17.0"]);
  assert.deepEqual(refusals(own, stale, "20.18.0").map((r) => r.name), ["eslint@10.17.0"]);
  assert.deepEqual(refusals(own, stale, "22.13.0"), []);
  assert.deepEqual(refusals(own, stale, "16.20.2").map((r) => r.name), ["w (web/package.json)", "playwright-core@1.66.0", "eslint@10.17.0"]);
  assert.deepEqual(narrower(own, stale).map((r) => r.name), ["playwright-core@1.66.0", "eslint@10.17.0"]);
  assert.deepEqual(refusals({ name: "w" }, { packages: {} }, "18.20.4").map((r) => r.range), ["(no engines.node stated)"]);
});

// What tools/deps prints: the version it checked, each refusing package, and the fix.
test("node web/engines.mjs VERSION refuses an old Node with the fix", () => {
  const run = (...args) => spawnSync(process.execPath, [path.join(web, "engines.mjs"), ...args], { encoding: "utf8" });
  const old = run("16.20.2");
  assert.equal(old.status, 1);
  assert.match(old.stderr, /Node 16\.20\.2 cannot run the viewer's npm packages/);
  assert.match(old.stderr, /playwright-core@[\d.]+ needs Node >=18/);
  assert.match(old.stderr, /fix: .*apt-get install nodejs/);
  const debian = run(DEBIAN_12_NODE);
  assert.equal(debian.status, 0, debian.stderr);
  assert.match(debian.stdout, /Node 18\.20\.4 runs the viewer's npm packages/);
  assert.equal(run("not-a-version").status, 2);
});
