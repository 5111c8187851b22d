// The dev container (.devcontainer/) gives a student Debian 12, the system pipetrace and its
// kits are built on: its image must be Debian 12, and what it runs when created must be
// pipetrace's own install and build (tools/deps, tools/build), which exist and are executable.
import { test } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..", "..");
const dir = path.join(root, ".devcontainer");
const config = JSON.parse(fs.readFileSync(path.join(dir, "devcontainer.json"), "utf8"));

test("the container's image is Debian 12", () => {
  const dockerfile = fs.readFileSync(path.join(dir, config.build.dockerfile), "utf8");
  const from = dockerfile.split("\n").filter((l) => /^FROM\s/i.test(l));
  assert.deepEqual(from.map((l) => l.trim().split(/\s+/)[1]), ["debian:12"]);
});

test("creating the container runs tools/deps, then tools/build", () => {
  const steps = config.postCreateCommand.split("&&").map((s) => s.trim());
  assert.deepEqual(steps, ["tools/deps", "tools/build"]);
  for (const s of steps) fs.accessSync(path.join(root, s), fs.constants.X_OK);
});
