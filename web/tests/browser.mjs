// What the viewer's browser tests share: where things are, chromium's flags, `pipetrace view`
// started on a folder (resolving with its printed address), and screenshots as artefacts.
import { spawn } from "node:child_process";
import os from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
export const ROOT = path.resolve(here, "../..");
export const BIN = process.env.PIPETRACE_BIN || path.join(ROOT, "build/pipetrace");
export const ARTEFACTS = process.env.PIPETRACE_ARTEFACTS || path.join(os.tmpdir(), "pipetrace-viewer-artefacts");
export const CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
  "--disable-sync", "--no-first-run"];

export function startServer(dir, args = []) {
  return new Promise((resolve, reject) => {
    const child = spawn(BIN, ["view", dir, ...args], { stdio: ["ignore", "pipe", "pipe"] });
    let out = "";
    child.stdout.on("data", (d) => {
      out += d;
      const m = /viewer: (http:\/\/127\.0\.0\.1:\d+\/)(\S*)\n/.exec(out);
      if (m) resolve({ child, url: m[1], hash: m[2] });
    });
    child.stderr.on("data", (d) => (out += d));
    child.on("exit", (code) => reject(new Error(`pipetrace view exited (${code}): ${out}`)));
  });
}

export async function shot(p, name) {
  await p.screenshot({ path: path.join(ARTEFACTS, `${name}.png`) });
}
