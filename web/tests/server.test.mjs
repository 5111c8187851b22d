// `pipetrace view`'s server, without a browser: it answers only requests addressed to itself
// (the Host header: 127.0.0.1, localhost or [::1] with its port; anything else could be a page
// elsewhere reaching it through DNS rebinding), it keeps answering while many connections sit
// idle, closing them within a few seconds, and --port 0 asks the system for a free port.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import net from "node:net";
import os from "node:os";
import path from "node:path";
import { BIN, ROOT, startServer } from "./browser.mjs";

let tmp, traceDir, server, port;

before(async () => {
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), "pipetrace-view-server-"));
  traceDir = path.join(tmp, "trace");
  execFileSync(BIN, ["trace", path.join(ROOT, "lessons/01-pipeline/scene.json"), "-o", traceDir, "--no-pictures"], { stdio: "ignore" });
  server = await startServer(traceDir, ["--port", "0"]);
  port = Number(new URL(server.url).port);
});

after(() => {
  server?.child.kill();
  fs.rmSync(tmp, { recursive: true, force: true });
});

// One raw request (so that the Host header is ours to choose); resolves with the status code.
function request(lines) {
  return new Promise((resolve, reject) => {
    const s = net.connect(port, "127.0.0.1");
    let got = "";
    s.on("connect", () => s.write(lines.join("\r\n") + "\r\n\r\n"));
    s.on("data", (d) => {
      got += d;
      const m = /^HTTP\/1\.[01] (\d{3})/.exec(got);
      if (m) {
        s.destroy();
        resolve(Number(m[1]));
      }
    });
    s.on("error", reject);
    s.on("close", () => reject(new Error(`closed without a status line: ${JSON.stringify(got)}`)));
  });
}

const get = (host) => request(["GET /trace/trace.json HTTP/1.1", ...(host === undefined ? [] : [`Host: ${host}`]), "Connection: close"]);

test("--port 0 gets a free port from the system and prints it", () => {
  assert.ok(port > 0 && port < 65536, server.url);
});

test("requests addressed to 127.0.0.1, localhost or [::1] with the server's port are answered", async () => {
  for (const host of [`127.0.0.1:${port}`, `localhost:${port}`, `[::1]:${port}`]) assert.equal(await get(host), 200, host);
});

test("requests addressed to any other host, or another port, or to none, are refused (403)", async () => {
  for (const host of [`evil.example:${port}`, `127.0.0.1.evil.example:${port}`, `localhost:${port + 1}`, "localhost", `127.0.0.1:${port}x`, ""])
    assert.equal(await get(host), 403, JSON.stringify(host));
  assert.equal(await get(undefined), 403, "no Host header");
});

test("64 connections that send half a request and wait neither stall others nor stay open", async () => {
  const idle = [];
  const closed = [];
  for (let i = 0; i < 64; ++i) {
    // One after another, each connected and its line sent before the next: all are ahead of
    // the request below.
    const s = net.connect(port, "127.0.0.1");
    s.on("data", () => {}); // read what the server sends (its 400), so that its close is seen
    s.on("error", () => {});
    closed.push(new Promise((resolve) => s.on("close", resolve)));
    await new Promise((resolve) => s.on("connect", () => s.write("GET / HTTP/1.1\r\n", resolve)));
    idle.push(s);
  }
  await new Promise((r) => setTimeout(r, 200)); // let them all take a thread
  // Before the server timed them out, one such connection held one of its 8 threads for 5 s,
  // and 64 kept this request waiting 79 s. A second is the limit now; 10 s leaves room for a
  // slow machine and still fails the old server.
  const started = Date.now();
  assert.equal(await get(`127.0.0.1:${port}`), 200);
  assert.ok(Date.now() - started < 10000, `answered after ${Date.now() - started} ms`);
  const all = Promise.all(closed).then(() => "closed");
  let timer;
  const late = new Promise((r) => (timer = setTimeout(() => r("still open"), 10000)));
  const outcome = await Promise.race([all, late]);
  clearTimeout(timer); // else the test waits out the 10 s before it ends
  assert.equal(outcome, "closed", "the server closes idle connections");
  for (const s of idle) s.destroy();
});

test("/explain/ answers with pipetrace explain's JSON, and a question it refuses with its message", async () => {
  const base = `http://127.0.0.1:${port}/explain/`;
  const cli = (...args) => JSON.parse(execFileSync(BIN, ["explain", traceDir, ...args, "--json"], { encoding: "utf8" }));
  const polygon = await fetch(`${base}polygon/2`);
  assert.equal(polygon.status, 200);
  assert.deepEqual(await polygon.json(), JSON.parse(JSON.stringify(cli("--polygon", "2")).replaceAll(traceDir, fs.realpathSync(traceDir))));
  const pixel = await fetch(`${base}pixel/30,20`);
  assert.equal(pixel.status, 200);
  assert.equal((await pixel.json()).verdict, cli("--pixel", "30,20").verdict);
  const none = await fetch(`${base}polygon/99`);
  assert.equal(none.status, 422);
  assert.match((await none.json()).error, /no polygon 99 in this trace/);
  const outside = await fetch(`${base}pixel/640,1`);
  assert.equal(outside.status, 422);
  assert.match((await outside.json()).error, /outside the 64 x 48 image/);
  assert.equal((await fetch(`${base}polygon/-1`)).status, 404);
});
