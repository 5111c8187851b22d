// Two traces side by side: `pipetrace view A B` serves lesson 01 traced with flat shading (A)
// and with --shading gouraud (B), and the viewer, opened at its #compare= address in chromium,
// marks the stages and cells that differ, blends or swaps the two final images, and shows both
// pixel histories. What must differ and what must not is worked out from the lecture: Gouraud
// shading lights each vertex (E24 in the world stage) and carries an intensity through clip,
// screen and raster (E20, E21), but moves no vertex (E6), turns no face (E9) and changes no
// depth (E18, E19). A compare address that names no trace, or another site, is said on the page.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";
import { ARTEFACTS, BIN, CHROMIUM_ARGS, ROOT, shot, startServer } from "./browser.mjs";

const SCENE = path.join(ROOT, "lessons/01-pipeline/scene.json");
const WINDOW = "20,12,44,30";
let tmp, flat, gouraud, server, browser, page;
const json = (dir, name) => JSON.parse(fs.readFileSync(path.join(dir, name), "utf8"));

before(async () => {
  fs.mkdirSync(ARTEFACTS, { recursive: true });
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), "pipetrace-compare-"));
  flat = path.join(tmp, "flat");
  gouraud = path.join(tmp, "gouraud");
  execFileSync(BIN, ["trace", SCENE, "-o", flat, "--window", WINDOW], { stdio: "ignore" });
  execFileSync(BIN, ["trace", SCENE, "-o", gouraud, "--window", WINDOW, "--shading", "gouraud"], { stdio: "ignore" });
  server = await startServer(flat, [gouraud]);
  browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: CHROMIUM_ARGS });
  page = await browser.newPage({ viewport: { width: 1440, height: 1400 } });
  page.setDefaultTimeout(20000);
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.child.kill();
  if (tmp) fs.rmSync(tmp, { recursive: true, force: true });
});

async function open(hash) {
  // From a blank page, so that each address loads the viewer afresh (a #compare= that changes
  // in place reloads the page itself).
  await page.goto("about:blank");
  await page.goto(`${server.url}#${hash}`);
  await page.waitForSelector("body[data-ready], #message:not([hidden])");
  assert.equal(await page.locator("#message").isHidden(), true, await page.locator("#message").textContent());
}

// The records of one stage file that differ between the two traces, compared here as JSON text.
function differing(name) {
  const a = json(flat, name).records, b = json(gouraud, name).records;
  let n = Math.abs(a.length - b.length);
  for (let k = 0; k < Math.min(a.length, b.length); k++) if (JSON.stringify(a[k]) !== JSON.stringify(b[k])) n++;
  return n;
}

test("view A B prints the compare address, and the strip marks the stages that differ", async () => {
  assert.equal(server.hash, "#compare=compare/");
  await open(`${server.hash.slice(1)}&stage=eye`);
  const marked = await page.locator("#strip button.stage.differs").evaluateAll((b) => b.map((n) => n.dataset.stage));
  // Lit per vertex (world), an intensity per vertex carried through clip, screen and raster
  // (the clipper makes one for each new vertex), and shaded per fragment: those differ.
  for (const s of ["world", "raster", "shade"]) assert.ok(marked.includes(s), `${s} is marked: ${marked}`);
  // No vertex moves (E6), no face turns (E9), no depth changes (E18, E19).
  for (const s of ["eye", "cull", "depth"]) assert.ok(!marked.includes(s), `${s} is not marked: ${marked}`);
  for (const [stage, file] of [["world", "01-world.json"], ["raster", "06-raster.json"], ["shade", "08-shade.json"]]) {
    const badge = await page.locator(`#strip button[data-stage="${stage}"] .badge.differs`).textContent();
    assert.equal(badge, `differs: ${differing(file)}`);
  }
  assert.match(await page.locator("#compare-summary").textContent(), /compare\/.*the stages .*world.*shade differ/);
  await shot(page, "compare-strip");
});

test("each table marks the cells that differ, with the compared value in the tooltip", async () => {
  await open("compare=compare/&stage=shade");
  // Every polygon is flat (E25) in A and Gouraud (E21) in B: the shading cell of each row differs.
  const records = json(flat, "08-shade.json").records;
  for (const r of records) {
    const cell = page.locator(`tr[data-key="polygon-${r.polygon}"] > td:nth-child(2)`);
    assert.equal(await cell.getAttribute("class"), "differs");
    assert.equal(await cell.getAttribute("title"), "compared trace: gouraud E21");
  }
  // The material colour C is the same in both.
  const cCells = await page.locator("table[data-table=shade] tbody > tr > td:nth-child(8)").evaluateAll((t) => t.map((n) => n.className));
  assert.ok(cCells.length === records.length && cCells.every((c) => !c.includes("differs")), cCells.join());

  // Culling is the same: no cell of the cull table differs.
  await open("compare=compare/&stage=cull");
  assert.equal(await page.locator("table[data-table=cull] td.differs").count(), 0);
  assert.ok(await page.locator("table[data-table=cull] tbody tr").count() > 0);

  // A raster span differs only in what the table does not show (the intensities along it): its
  // row names the fields.
  await open("compare=compare/&stage=raster");
  const a = json(flat, "06-raster.json").records[0], b = json(gouraud, "06-raster.json").records[0];
  const fields = Object.keys({ ...a, ...b }).filter((k) => JSON.stringify(a[k]) !== JSON.stringify(b[k]));
  assert.ok(fields.length > 0);
  const th = page.locator(`tr[data-key="span-${a.polygon}-${a.scanline}"] > th`);
  assert.equal(await th.getAttribute("data-differs"), fields.join(","));
  await shot(page, "compare-raster");
});

test("the two final images blend with a slider and swap, and the pixel inspector shows both histories", async () => {
  await open("compare=compare/&stage=shade&pixel=30,20");
  const under = page.locator("#blend-under"), over = page.locator("#blend-over");
  assert.match(await under.getAttribute("src"), /\/trace\/colour\.png$/);
  assert.match(await over.getAttribute("src"), /\/compare\/colour\.png$/);
  await page.locator("#blend").fill("0");
  assert.equal(await over.evaluate((n) => n.style.opacity), "0");
  await page.locator("#blend").fill("100");
  assert.equal(await over.evaluate((n) => n.style.opacity), "1");
  await page.click("#blend-swap");
  assert.match(await under.getAttribute("src"), /\/compare\/colour\.png$/);
  assert.match(await over.getAttribute("src"), /\/trace\/colour\.png$/);

  // Both histories of pixel (30, 20): as many fragments as each trace's depth stage recorded
  // there, the same polygons (shading moves none), shaded flat in one and Gouraud in the other.
  const at = (dir) => json(dir, "07-depth.json").records.flatMap((r) => (r.window_fragments || []).filter((f) => f.pixel[0] === 30 && f.pixel[1] === 20).map(() => r.polygon));
  const polygons = (id) => page.locator(`#${id} tr.fragment`).evaluateAll((rows) => rows.map((r) => Number(r.dataset.polygon)));
  await page.waitForSelector("#pixel-history-compared .pixel-title");
  assert.deepEqual(await polygons("pixel-history"), at(flat));
  assert.deepEqual(await polygons("pixel-history-compared"), at(gouraud));
  assert.ok(at(flat).length >= 1);
  assert.match(await page.locator("#pixel-history tr.fragment").first().textContent(), /flat/);
  assert.match(await page.locator("#pixel-history-compared tr.fragment").first().textContent(), /gouraud/);
  await shot(page, "compare-pixel");
});

test("a compare address that names no trace, or another site, is said on the page, which still shows the trace", async () => {
  for (const target of ["nowhere/", "https://example.com/trace/"]) {
    await open(`compare=${target}&stage=cull`);
    assert.match(await page.locator("#compare").textContent(), /The trace to compare with cannot be shown/);
    assert.equal(await page.locator("#strip button.stage.differs").count(), 0);
    assert.ok(await page.locator("table[data-table=cull] tbody tr").count() > 0);
  }
  const missing = spawnSync(BIN, ["view", flat, path.join(tmp, "nope")], { encoding: "utf8" });
  assert.equal(missing.status, 1);
  assert.match(missing.stderr, /nope: no such trace folder to compare with/);
  const notTrace = spawnSync(BIN, ["view", flat, tmp], { encoding: "utf8" });
  assert.equal(notTrace.status, 1);
  assert.match(notTrace.stderr, /has no trace\.json; the viewer compares two single traces/);
});
