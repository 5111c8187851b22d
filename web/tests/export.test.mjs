// The exported file (pipetrace trace --html FILE, pipetrace export DIR FILE): one HTML file that
// opens from file:// in chromium with no server, no network and no file access beyond itself.
// All eight stages are stepped through and their numbers compared with the trace folder's JSON;
// KaTeX and the pictures come from inside the file; a #stage=...&polygon=... address opens that
// record; a hostile trace's strings stay text; the size limit leaves out snapshots and says so;
// folders that are not one trace are refused with the fix.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";
import { ARTEFACTS, BIN, CHROMIUM_ARGS, ROOT, shot } from "./browser.mjs";

const SCENE = path.join(ROOT, "lessons/01-pipeline/scene.json");
let tmp, traceDir, htmlFile, browser;
const json = (name, dir = traceDir) => JSON.parse(fs.readFileSync(path.join(dir, name), "utf8"));
const run = (args) => spawnSync(BIN, args, { encoding: "utf8" });

before(async () => {
  fs.mkdirSync(ARTEFACTS, { recursive: true });
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), "pipetrace-export-"));
  traceDir = path.join(tmp, "trace");
  htmlFile = path.join(tmp, "lesson01.html");
  execFileSync(BIN, ["trace", SCENE, "-o", traceDir, "--window", "20,12,44,30", "--html", htmlFile], { stdio: "ignore" });
  browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: CHROMIUM_ARGS });
});

after(async () => {
  if (browser) await browser.close();
  if (tmp) fs.rmSync(tmp, { recursive: true, force: true });
});

// A page on `file`, with every request it makes and every error it reports kept.
async function openFile(file, hash = "") {
  const p = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  p.setDefaultTimeout(20000);
  const requests = [], errors = [];
  p.on("request", (r) => requests.push(r.url()));
  p.on("pageerror", (e) => errors.push(e.message));
  p.on("console", (m) => m.type() === "error" && errors.push(m.text()));
  await p.goto(`${pathToFileURL(file).href}${hash ? `#${hash}` : ""}`);
  await p.waitForSelector("body[data-ready], #message:not([hidden])");
  return { p, requests, errors };
}

async function stage(p, name) {
  await p.click(`#strip button[data-stage="${name}"]`);
  await p.waitForSelector(`#strip button[data-stage="${name}"][aria-current="step"]`);
  assert.equal(await p.locator("#left .note.error").count(), 0, `${name}: ${await p.locator("#left .note.error").allTextContents()}`);
}

const title = (p, selector) => p.locator(selector).first().getAttribute("title");
// Every picture on the page is drawn from inside the file, and has loaded.
async function picturesLoaded(p) {
  return p.locator("img").evaluateAll((imgs) => imgs.filter((i) => !i.hidden && i.getAttribute("src"))
    .map((i) => ({ data: i.src.startsWith("data:image/png;base64,"), loaded: i.complete && i.naturalWidth > 0 })));
}

test("the exported file opens from file:// and steps through all eight stages with the trace's numbers", async () => {
  const { p, requests, errors } = await openFile(htmlFile);
  assert.equal(await p.locator("#message").isHidden(), true, await p.locator("#message").textContent());
  assert.equal(await p.locator("#strip button.stage").count(), 8);
  assert.match(await p.locator("#trace-info").textContent(), /exported from .*trace/);

  await stage(p, "world");
  const v = json("01-world.json").records[5];
  assert.equal(await title(p, `tr[data-key="vertex-${v.vertex}"] > td:nth-child(5) .num`), String(v.world[0]));

  await stage(p, "eye");
  const cam = json("02-eye.json").camera;
  assert.equal(await title(p, 'tr[data-key="camera"] > td:nth-child(6) .num'), String(cam.M_view[0][0]));
  const eyeImages = await picturesLoaded(p);
  assert.ok(eyeImages.length >= 2 && eyeImages.every((i) => i.data && i.loaded), JSON.stringify(eyeImages));

  await stage(p, "cull");
  const cull = json("03-cull.json").records.find((r) => typeof r.Np_dot_V === "number");
  assert.equal(await title(p, `tr[data-key="polygon-${cull.polygon}"] > td:nth-child(7) .num`), String(cull.Np_dot_V));
  await p.click(`tr[data-key="polygon-${cull.polygon}"] button.rowsel`);
  assert.ok(await p.locator('#equations .eq[data-eq="E9"] .katex').count() > 0, "KaTeX comes from inside the file");

  await stage(p, "clip");
  const clipped = json("04-clip.json").records.find((r) => r.verdict === "clipped");
  const plane = clipped.planes.find((q) => q.crossings.length);
  await p.click(`tr[data-key="polygon-${clipped.polygon}"] button.rowsel`);
  assert.equal(await title(p, `table[data-plane="${plane.plane}"] tr[data-crossing="0"] > td:nth-child(5) .num`), String(plane.crossings[0].t));

  await stage(p, "screen");
  const scr = json("05-screen.json").records[0];
  await p.click(`tr[data-key="polygon-${scr.polygon}"] button.rowsel`);
  assert.equal(await title(p, "tr.detail tbody tr:nth-child(2) > td:nth-child(4) .num"), String(scr.vertices[1].pixel[0]));

  await stage(p, "raster");
  const sp = json("06-raster.json").records[3];
  assert.equal(await title(p, `tr[data-key="span-${sp.polygon}-${sp.scanline}"] > td:nth-child(5) .num`), String(sp.xstart));

  await stage(p, "depth");
  for (const r of json("07-depth.json").records)
    assert.equal(await title(p, `tr[data-key="polygon-${r.polygon}"] > td:nth-child(4) .num`), String(r.kept));
  const zbuffer = p.locator("#picture img");
  assert.match(await zbuffer.getAttribute("src"), /^data:image\/png;base64,/);

  await stage(p, "shade");
  const frame = await picturesLoaded(p);
  assert.ok(frame.length && frame.every((i) => i.data && i.loaded), JSON.stringify(frame));
  await shot(p, "export-shade");

  // Nothing but the file itself was asked for, and nothing failed (a CSP refusal is an error).
  assert.deepEqual(requests.filter((u) => !u.startsWith("data:") && !u.startsWith("blob:")), [pathToFileURL(htmlFile).href]);
  assert.deepEqual(errors, []);
  await p.close();
});

test("an address such as #stage=clip&polygon=N&pixel=I,J opens that record and pixel in the exported file", async () => {
  const clipped = json("04-clip.json").records.find((r) => r.verdict === "clipped");
  const { p } = await openFile(htmlFile, `stage=clip&polygon=${clipped.polygon}&pixel=30,20`);
  await p.waitForSelector('#strip button[data-stage="clip"][aria-current="step"]');
  assert.equal(await p.locator(`tr[data-key="polygon-${clipped.polygon}"].selected`).count(), 1);
  // The pixel's history: one row per fragment the depth stage traced at (30, 20).
  const fragments = json("07-depth.json").records.flatMap((r) => r.window_fragments || []).filter((f) => f.pixel[0] === 30 && f.pixel[1] === 20);
  assert.ok(fragments.length >= 1);
  await p.waitForSelector("#pixel-history .pixel-title");
  assert.equal(await p.locator("#pixel-history table[data-table=pixel-fragments] tr.fragment").count(), fragments.length);
  await p.close();
});

test("the exported file carries explain's answer for each polygon, and says what to run for a pixel", async () => {
  const culled = json("03-cull.json").records.find((r) => r.verdict === "culled");
  const answer = JSON.parse(execFileSync(BIN, ["explain", traceDir, "--polygon", String(culled.polygon), "--json"], { encoding: "utf8" }));
  const { p } = await openFile(htmlFile, `stage=cull&polygon=${culled.polygon}&pixel=30,20`);
  await p.waitForSelector("#why-polygon");
  assert.equal(await p.locator("#why-polygon").textContent(), answer.verdict);
  assert.match(await p.locator("#why").textContent(), /this exported file carries no answers for pixels\. Run pipetrace explain DIR --pixel 30,20/);
  await p.close();
});

test("a hostile trace's strings stay text in the exported file, and nothing runs", async () => {
  const dir = path.join(tmp, "hostile");
  fs.cpSync(traceDir, dir, { recursive: true });
  const edit = (name, f) => {
    const data = json(name, dir);
    f(data);
    fs.writeFileSync(path.join(dir, name), JSON.stringify(data));
  };
  const evil = '</script><script>window.__pwned=1</script><!--<script><img src=x onerror="window.__pwned=1">';
  edit("01-world.json", (d) => { d.objects[0].name = evil; });
  edit("trace.json", (d) => { d.scene_file = evil; });
  const file = path.join(tmp, "hostile.html");
  execFileSync(BIN, ["export", dir, file], { stdio: "ignore" });
  const { p, errors } = await openFile(file, "stage=world");
  assert.equal(await p.locator("#message").isHidden(), true, await p.locator("#message").textContent());
  assert.ok((await p.locator('tr[data-key="object-0"]').textContent()).includes(evil));
  assert.equal(await p.evaluate("window.__pwned"), undefined);
  assert.deepEqual(errors, []);
  await p.close();
});

test("under a small --limit-mb the snapshots are left out first, and the page says so", async () => {
  // The lesson's trace without its snapshots fits in 2 MB; with them it does not once the
  // snapshots are made large (a copy whose snapshots are padded, as a big image's would be).
  const dir = path.join(tmp, "big");
  fs.cpSync(traceDir, dir, { recursive: true });
  const snaps = fs.readdirSync(path.join(dir, "07-depth")).filter((n) => /^after-polygon-\d+\.png$/.test(n));
  assert.ok(snaps.length >= 2);
  for (const n of snaps) fs.appendFileSync(path.join(dir, "07-depth", n), Buffer.alloc(400 * 1024));
  const file = path.join(tmp, "small.html");
  const r = run(["export", dir, file, "--limit-mb", "2"]);
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stdout, new RegExp(`${snaps.length} left out to stay under 2 MB`));
  assert.ok(fs.statSync(file).size <= 2 * 1048576);
  const { p } = await openFile(file, "stage=depth&snap=1");
  assert.match(await p.locator("#trace-info").textContent(), new RegExp(`${snaps.length} pictures left out`));
  assert.match(await p.locator("#picture").textContent(), /left out of the exported file/);
  // The frame and each stage's own pictures are still there.
  await stage(p, "eye");
  assert.ok((await picturesLoaded(p)).every((i) => i.data && i.loaded));
  await p.close();
});

test("export refuses what is not one finished trace, naming the folder and the fix", () => {
  const missing = run(["export", path.join(tmp, "nowhere"), path.join(tmp, "x.html")]);
  assert.equal(missing.status, 1);
  assert.match(missing.stderr, /nowhere: no such trace folder/);

  const anim = path.join(tmp, "anim");
  fs.mkdirSync(anim);
  fs.writeFileSync(path.join(anim, "animation.json"), "{}");
  const a = run(["export", anim, path.join(tmp, "x.html")]);
  assert.equal(a.status, 1);
  assert.match(a.stderr, /an animation's folder .* export one frame, e\.g\. pipetrace export .*frame-0000/);

  const broken = path.join(tmp, "broken");
  fs.cpSync(traceDir, broken, { recursive: true });
  fs.writeFileSync(path.join(broken, "03-cull.json"), "{ not json");
  const b = run(["export", broken, path.join(tmp, "x.html")]);
  assert.equal(b.status, 1);
  assert.match(b.stderr, /03-cull\.json: not valid JSON/);

  // A trace whose JSON alone is over the limit (a long note in its manifest, as a big trace's
  // records would be).
  const big = path.join(tmp, "bigjson");
  fs.cpSync(traceDir, big, { recursive: true });
  const manifest = json("trace.json", big);
  manifest.padding = "x".repeat(600000);
  fs.writeFileSync(path.join(big, "trace.json"), JSON.stringify(manifest));
  // A stage file that is a link (to a device that never ends) is refused, not followed.
  const linked = path.join(tmp, "linked");
  fs.cpSync(traceDir, linked, { recursive: true });
  fs.rmSync(path.join(linked, "06-raster.json"));
  fs.symlinkSync("/dev/zero", path.join(linked, "06-raster.json"));
  const l = run(["export", linked, path.join(tmp, "x.html")]);
  assert.equal(l.status, 1);
  assert.match(l.stderr, /06-raster\.json: not a regular file \(a link\?\)/);
  // Nor is the file written inside the trace folder.
  const inside = run(["export", traceDir, path.join(traceDir, "trace.html")]);
  assert.equal(inside.status, 1);
  assert.match(inside.stderr, /inside the trace folder/);

  const tooSmall = run(["export", big, path.join(tmp, "x.html"), "--limit-mb", "1"]);
  assert.equal(tooSmall.status, 1);
  assert.match(tooSmall.stderr, /without its pictures, more than the file's limit of 1 MB; trace fewer stages/);

  const frames = run(["trace", SCENE, "-o", path.join(tmp, "f"), "--frames", "all", "--html", path.join(tmp, "x.html")]);
  assert.equal(frames.status, 1);
  assert.match(frames.stderr, /one file holds one trace/);
  assert.equal(fs.existsSync(path.join(tmp, "x.html")), false);
});
