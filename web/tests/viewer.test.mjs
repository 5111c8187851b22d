// The web viewer, end to end: a real trace of the default lesson scene, served by
// `pipetrace view`, opened in Debian's chromium through playwright-core. Every stage is clicked
// through and the numbers on the page are compared with the trace's JSON; a pixel's history is
// compared with `pipetrace explain --json`; the z-buffer slider, #hash addresses, the keyboard,
// a hostile trace, broken traces and opening the page as a file are checked too.
// Screenshots go to $PIPETRACE_ARTEFACTS (default: <tmp>/pipetrace-viewer-artefacts).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";
import { ARTEFACTS, BIN, CHROMIUM_ARGS, ROOT, shot, startServer } from "./browser.mjs";

const WINDOW = [20, 12, 44, 30]; // x0, y0, x1, y1: the cube's front faces and the sail in front of them

let tmp, traceDir, server, baseURL, browser, page;
const json = (name, dir = traceDir) => JSON.parse(fs.readFileSync(path.join(dir, name), "utf8"));

// The viewer's number format: 6 significant digits.
const shown = (x) => Number(x.toPrecision(6));

function explain(i, j) {
  return JSON.parse(execFileSync(BIN, ["explain", traceDir, "--pixel", `${i},${j}`, "--json"], { encoding: "utf8" }));
}

// A pixel in the window that two polygons reach, the later one losing the depth test.
function twoFragmentPixel() {
  const count = new Map();
  for (const r of json("07-depth.json").records) {
    for (const f of r.window_fragments || []) {
      const k = f.pixel.join(",");
      const c = count.get(k) || { n: 0, rejected: 0 };
      c.n += 1;
      if (!f.kept) c.rejected += 1;
      count.set(k, c);
    }
  }
  for (const [k, c] of count) {
    if (c.n < 2 || c.rejected < 1) continue;
    const [i, j] = k.split(",").map(Number);
    const h = explain(i, j);
    if (h.fragments.length >= 2 && h.spans.length >= 2) return { pixel: [i, j], history: h };
  }
  throw new Error("no pixel of the window is reached by two polygons");
}

async function open(p, hash) {
  await p.goto(`${baseURL}#${hash}`);
  await p.waitForSelector("body[data-ready], #message:not([hidden])");
}

async function stage(name) {
  await page.click(`#strip button[data-stage="${name}"]`);
  await page.waitForSelector(`#strip button[data-stage="${name}"][aria-current="step"]`);
}

const titles = (selector) => page.locator(selector).evaluateAll((nodes) => nodes.map((n) => n.getAttribute("title")));
const texts = (selector) => page.locator(selector).evaluateAll((nodes) => nodes.map((n) => n.textContent));
// The TeX sources KaTeX rendered in the equation panel (it keeps them in MathML annotations).
const panelTex = (eq) => texts(`#equations .eq[data-eq="${eq}"] annotation`).then((t) => t.join("\n"));

function hostileCopy() {
  // Copied beside the trace, then moved into it: `pipetrace view` serves only the trace folder.
  const dir = path.join(traceDir, "hostile");
  fs.cpSync(traceDir, path.join(tmp, "hostile"), { recursive: true, filter: (src) => !/[/\\](hostile|broken)([/\\]|$)/.test(src) });
  fs.renameSync(path.join(tmp, "hostile"), dir);
  const edit = (name, f) => {
    const data = json(name, dir);
    f(data);
    fs.writeFileSync(path.join(dir, name), JSON.stringify(data));
  };
  const evil = '<img src=x onerror="window.__pwned=1">';
  edit("01-world.json", (d) => { d.objects[0].name = evil; });
  edit("trace.json", (d) => { d.scene.objects[0].name = evil; d.scene_file = evil; d.plan.stages[0].why = "<script>window.__pwned=1</script>"; });
  edit("07-depth.json", (d) => { d.records[0].snapshot.png = "../../etc/passwd"; });
  edit("03-cull.json", (d) => { d.pictures = [{ file: "../../etc/passwd.png", shows: evil }]; });
  edit("03-cull.json", (d) => {
    d.records[0].verdict = "<script>window.__pwned=1</script>";
    d.records[1].Np_dot_V = "<b>not a number</b>";
    d.records.at(-1).why = "<script>window.__pwned=1</script>";
  });
  return evil;
}

function brokenCopies() {
  const broken = path.join(traceDir, "broken");
  fs.mkdirSync(broken);
  fs.writeFileSync(path.join(broken, "trace.json"), "{ this is not JSON");
  const shapeless = path.join(traceDir, "broken", "shapeless");
  fs.mkdirSync(shapeless);
  for (const f of ["trace.json", "01-world.json", "02-eye.json", "03-cull.json", "05-screen.json", "07-depth.json", "08-shade.json"]) {
    fs.copyFileSync(path.join(traceDir, f), path.join(shapeless, f));
  }
  fs.writeFileSync(path.join(shapeless, "04-clip.json"), "[1, 2");
  fs.writeFileSync(path.join(shapeless, "06-raster.json"), JSON.stringify({ pipetrace_trace: 1, stage: "raster", records: { not: "a list" } }));
}

before(async () => {
  fs.mkdirSync(ARTEFACTS, { recursive: true });
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), "pipetrace-viewer-"));
  traceDir = path.join(tmp, "trace");
  execFileSync(BIN, ["trace", path.join(ROOT, "lessons/01-pipeline/scene.json"), "-o", traceDir, "--window", WINDOW.join(",")], { stdio: "ignore" });
  server = await startServer(traceDir);
  baseURL = server.url;
  browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: CHROMIUM_ARGS });
  page = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  page.setDefaultTimeout(20000);
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.child.kill();
  if (tmp) fs.rmSync(tmp, { recursive: true, force: true });
});

test("every stage shows the numbers of the trace", async () => {
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await open(page, "");
  assert.equal(await page.locator("#strip button.stage").count(), 8);

  await stage("world");
  const v = json("01-world.json").records[5];
  assert.deepEqual(await titles(`tr[data-key="vertex-${v.vertex}"] > td:nth-child(5) .num`), v.world.map(String));
  const names = json("01-world.json").objects.map((o) => o.name);
  assert.ok((await page.locator('tr[data-key="object-1"]').textContent()).includes(names[1]));
  await page.click('tr[data-key="object-1"] button.rowsel');
  assert.ok((await panelTex("E5")).includes("M_{\\text{local}}"));
  await shot(page, "stage-1-world");

  await stage("eye");
  const cam = json("02-eye.json").camera;
  assert.deepEqual(await titles('tr[data-key="camera"] > td:nth-child(6) .num'), cam.M_view.flat().map(String));
  const e = json("02-eye.json").records[3];
  await page.click(`tr[data-key="vertex-${e.vertex}"] button.rowsel`);
  assert.ok((await panelTex("E6")).includes(`= ${shown(e.eye[2])}`));
  // The stage's own PNG pictures, as its header names them.
  const eyePictures = json("02-eye.json").pictures.map((p) => p.file);
  assert.deepEqual(eyePictures, ["02-eye/top.png", "02-eye/side.png"]);
  const srcs = await page.locator("#left .stage-files img").evaluateAll((n) => n.map((i) => i.getAttribute("src")));
  assert.deepEqual(srcs.map((u) => u.slice(u.indexOf("/trace/") + 7)), eyePictures);
  await shot(page, "stage-2-eye");

  await stage("cull");
  const cull = json("03-cull.json").records;
  for (const r of cull.filter((x) => typeof x.Np_dot_V === "number")) {
    const cell = page.locator(`tr[data-key="polygon-${r.polygon}"] > td:nth-child(7) .num`);
    assert.equal(await cell.getAttribute("title"), String(r.Np_dot_V));
    assert.equal(Number(await cell.textContent()), shown(r.Np_dot_V));
  }
  const visible = cull.find((r) => r.verdict === "visible" && r.polygon > 0);
  await page.click(`tr[data-key="polygon-${visible.polygon}"] button.rowsel`);
  assert.ok((await panelTex("E9")).includes(`= ${String(shown(visible.Np_dot_V))}`));
  assert.match(await page.evaluate("location.hash"), new RegExp(`stage=cull&polygon=${visible.polygon}`));
  await shot(page, "stage-3-cull");

  await stage("clip");
  const clipped = json("04-clip.json").records.find((r) => r.verdict === "clipped");
  const plane = clipped.planes.find((p) => p.crossings.length);
  const c = plane.crossings[0];
  await page.click(`tr[data-key="polygon-${clipped.polygon}"] button.rowsel`);
  const tCell = page.locator(`table[data-plane="${plane.plane}"] tr[data-crossing="0"] > td:nth-child(5) .num`);
  assert.equal(await tCell.getAttribute("title"), String(c.t));
  await page.click(`table[data-plane="${plane.plane}"] tr[data-crossing="0"] button.rowsel`);
  const e13 = await panelTex("E13");
  assert.ok(e13.includes(`= ${shown(c.t)}`), e13);
  assert.ok(e13.includes(String(shown(c.b0))));
  await shot(page, "stage-4-clip");

  await stage("screen");
  const scr = json("05-screen.json").records[0];
  await page.click(`tr[data-key="polygon-${scr.polygon}"] button.rowsel`);
  assert.deepEqual(await titles("tr.detail tbody tr:nth-child(2) > td:nth-child(4) .num"), scr.vertices[1].pixel.map(String));
  assert.ok((await panelTex("E14")).includes(String(shown(scr.vertices[0].ndc[0]))));
  await shot(page, "stage-5-screen");

  await stage("raster");
  const sp = json("06-raster.json").records[3];
  const key = `span-${sp.polygon}-${sp.scanline}`;
  assert.equal(await page.locator(`tr[data-key="${key}"] > td:nth-child(5) .num`).getAttribute("title"), String(sp.xstart));
  assert.equal(await page.locator(`tr[data-key="${key}"] > td:nth-child(7) .num`).getAttribute("title"), String(sp.first));
  await page.click(`tr[data-key="${key}"] button.rowsel`);
  assert.ok((await panelTex("E16")).includes(`= ${shown(sp.edges[0].x)}`));
  await shot(page, "stage-6-raster");

  await stage("depth");
  const depth = json("07-depth.json");
  for (const r of depth.records) {
    assert.equal(await page.locator(`tr[data-key="polygon-${r.polygon}"] > td:nth-child(4) .num`).getAttribute("title"), String(r.kept));
  }
  // The slider steps polygon by polygon: cleared, after each polygon's snapshot, then the final one.
  const slider = page.locator("#zslider");
  const img = page.locator("#picture img");
  await slider.focus();
  await page.keyboard.press("Home");
  assert.equal(await img.isHidden(), true, "step 0 is the cleared buffer");
  await page.keyboard.press("ArrowRight");
  assert.ok((await img.getAttribute("src")).endsWith(`/trace/${depth.records[0].snapshot.png}`));
  await page.keyboard.press("ArrowRight");
  assert.ok((await img.getAttribute("src")).endsWith(`/trace/${depth.records[1].snapshot.png}`));
  assert.match(await page.evaluate("location.hash"), new RegExp(`polygon=${depth.records[1].polygon}`));
  await shot(page, "stage-7-depth-slider");
  await page.keyboard.press("End");
  assert.ok((await img.getAttribute("src")).endsWith(`/trace/${depth.final.png}`));
  assert.equal(await img.evaluate((n) => n.complete && n.naturalWidth), json("trace.json").image.width);

  await stage("shade");
  const sh = json("08-shade.json").records.find((r) => Array.isArray(r.I));
  assert.deepEqual(await titles(`tr[data-key="polygon-${sh.polygon}"] > td:nth-child(9) .num`), sh.I.map(String));
  await page.click(`tr[data-key="polygon-${sh.polygon}"] button.rowsel`);
  assert.ok((await panelTex("E24")).includes(`= ${shown(sh.I[0])}`));
  await shot(page, "stage-8-shade");
  assert.deepEqual(errors, []);
});

test("a pixel's history lists the fragments pipetrace explain gives", async () => {
  const { pixel: [i, j], history } = twoFragmentPixel();
  const W = json("trace.json").image.width, H = json("trace.json").image.height;
  // A click at the centre of pixel (i, j) of an image shown w x h on the page.
  const clickPixel = async (selector, ci, cj) => {
    const el = page.locator(selector);
    await el.scrollIntoViewIfNeeded();
    const box = await el.boundingBox();
    await el.click({ position: { x: ((ci + 0.5) * box.width) / W, y: ((cj + 0.5) * box.height) / H } });
  };
  await clickPixel("#final-image", i, j);
  await page.waitForSelector("#pixel-history .pixel-title");
  assert.match(await page.evaluate("location.hash"), new RegExp(`pixel=${i},${j}`));
  const rows = page.locator("#pixel-history table[data-table=pixel-fragments] tr.fragment");
  assert.equal(await rows.count(), history.fragments.length);
  for (const [k, f] of history.fragments.entries()) {
    const row = rows.nth(k);
    assert.equal(await row.getAttribute("data-polygon"), String(f.polygon));
    assert.equal(await row.locator("td.z .num").getAttribute("title"), String(f.z));
    assert.equal(await row.locator("td.Z .num").getAttribute("title"), String(f.Z_before));
    assert.equal((await row.locator("td.kept").textContent()).trim(), f.kept ? "kept" : "rejected");
    assert.deepEqual(await row.locator("td.colour .num").evaluateAll((n) => n.map((x) => x.title)), f.shade.colour.map(String));
    if (f.object) assert.ok((await row.textContent()).includes(f.object.name));
  }
  const spans = await page.locator("#pixel-history table[data-table=pixel-spans] tbody tr").evaluateAll((n) => n.map((r) => Number(r.dataset.polygon)));
  assert.deepEqual(spans, history.spans.map((s) => s.polygon));
  await page.locator("#pixel-history details").first().click();
  await shot(page, "pixel-history");

  // The same pixel from the span grid, and a pixel outside the window says how to record it.
  await stage("raster");
  await clickPixel("canvas.spans", WINDOW[0] + 1, WINDOW[1] + 2);
  assert.match(await page.evaluate("location.hash"), new RegExp(`pixel=${WINDOW[0] + 1},${WINDOW[1] + 2}`));
  await clickPixel("#final-image", 2, 1);
  assert.ok((await page.locator("#pixel-history").textContent()).includes("--window 2,1,3,2"));
});

test("the why panel shows pipetrace explain's answers for the selected polygon and pixel", async () => {
  const culled = json("03-cull.json").records.find((r) => r.verdict === "culled");
  const [i, j] = [30, 20];
  const ask = (...args) => JSON.parse(execFileSync(BIN, ["explain", traceDir, ...args, "--json"], { encoding: "utf8" }));
  await open(page, `stage=cull&polygon=${culled.polygon}&pixel=${i},${j}`);
  await page.waitForSelector("#why-polygon");
  assert.equal(await page.locator("#why-polygon").textContent(), ask("--polygon", String(culled.polygon)).verdict);
  assert.match(await page.locator("#why-polygon").textContent(), /faces away \(Np \. V = .* <= 0, E9\)/);
  assert.equal(await page.locator('#why .why-steps > li[data-stage="cull"]').count(), 1);
  await page.waitForSelector("#why-pixel");
  assert.equal(await page.locator("#why-pixel").textContent(), ask("--pixel", `${i},${j}`).verdict);
  // Another polygon: the panel follows the selection.
  const visible = json("03-cull.json").records.find((r) => r.verdict === "visible");
  await page.click('#strip button[data-stage="cull"]');
  await page.click(`tr[data-key="polygon-${visible.polygon}"] button.rowsel`);
  const verdict = ask("--polygon", String(visible.polygon)).verdict;
  await page.locator("#why-polygon", { hasText: verdict }).waitFor();
  assert.equal(await page.locator("#why-polygon").textContent(), verdict);
});

test("a #hash address restores the view, and the arrow keys step through the stages", async () => {
  const clipped = json("04-clip.json").records.find((r) => r.verdict === "clipped");
  const plane = clipped.planes.find((p) => p.crossings.length);
  const { pixel } = twoFragmentPixel();
  const p2 = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  await open(p2, `stage=clip&polygon=${clipped.polygon}&plane=${plane.plane}&crossing=0&pixel=${pixel.join(",")}`);
  await p2.waitForSelector('#strip button[data-stage="clip"][aria-current="step"]');
  assert.equal(await p2.locator(`tr[data-key="polygon-${clipped.polygon}"] button.rowsel`).getAttribute("aria-pressed"), "true");
  assert.equal(await p2.locator(`table[data-plane="${plane.plane}"] tr[data-crossing="0"] button.rowsel`).getAttribute("aria-pressed"), "true");
  const tex = (await p2.locator('#equations .eq[data-eq="E13"] annotation').allTextContents()).join("\n");
  assert.ok(tex.includes(`= ${shown(plane.crossings[0].t)}`));
  assert.ok((await p2.locator("#pixel-history .pixel-title").textContent()).includes(`(${pixel.join(", ")})`));
  await shot(p2, "hash-restored");
  await p2.locator("body").press("ArrowRight");
  await p2.waitForSelector('#strip button[data-stage="screen"][aria-current="step"]');
  assert.match(await p2.evaluate("location.hash"), /stage=screen/);
  await p2.locator("body").press("ArrowLeft");
  await p2.waitForSelector('#strip button[data-stage="clip"][aria-current="step"]');
  await p2.close();
});

test("a stage the plan reduced is marked reduced, with what was left out and why, and still shows its records", async () => {
  // Lesson 04's one cube: every object trivially accepted (clip only projects) and one closed
  // convex object with culling (no depth test). Traced into the served folder.
  const dir = path.join(traceDir, "one-cube");
  execFileSync(BIN, ["trace", path.join(ROOT, "lessons/04-culling/one-cube.json"), "-o", dir, "--no-pictures"], { stdio: "ignore" });
  const plan = json("trace.json", dir).plan.stages;
  const depth = plan.find((s) => s.stage === "depth");
  assert.equal(depth.work, "reduced");
  const p4 = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  await open(p4, "trace=trace/one-cube/&stage=depth");
  for (const name of ["clip", "depth"]) {
    const button = p4.locator(`#strip button[data-stage="${name}"]`);
    assert.match(await button.getAttribute("class"), /\breduced\b/);
    assert.equal((await button.locator(".badge.reduced").textContent()), "reduced by the plan");
  }
  assert.doesNotMatch(await p4.locator('#strip button[data-stage="raster"]').getAttribute("class"), /reduced/);
  const why = await p4.locator("#strip .reduced-why").textContent();
  assert.ok(why.includes(`depth reduced by the plan: left out: ${depth.left_out}, because ${depth.why}`), why);
  assert.ok(why.includes("clip reduced by the plan: left out: Sutherland-Hodgman clipping (E13)"), why);
  assert.doesNotMatch(await p4.locator("#strip").textContent(), /skipped/);
  assert.ok((await p4.locator(".stage-head").textContent()).includes("Reduced by the plan: left out: the depth test (E19)"));
  const first = json("07-depth.json", dir).records[0];
  assert.equal(first.eq, "E18");  // the depth test left out: E18's depths, written in draw order
  assert.equal(await p4.locator(`tr[data-key="polygon-${first.polygon}"]`).count(), 1);
  await p4.close();
});

test("a hostile trace: its strings stay text, a bad snapshot path is refused, nothing runs", async () => {
  const evil = hostileCopy();
  const p3 = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  const requests = [];
  p3.on("request", (r) => requests.push(r.url()));
  await open(p3, "trace=trace/hostile/&stage=world");
  assert.ok((await p3.locator('tr[data-key="object-0"]').textContent()).includes(evil));
  await p3.click('#strip button[data-stage="cull"]');
  assert.ok((await p3.locator('tr[data-key="polygon-0"]').textContent()).includes("<script>window.__pwned=1</script>"));
  assert.ok((await p3.locator("#left .stage-files").textContent()).includes("../../etc/passwd.png"));
  assert.equal(await p3.locator("#left .stage-files img").count(), 0);
  await p3.click('#strip button[data-stage="depth"]');
  assert.ok((await p3.locator("#left .bad-path").first().textContent()).includes("../../etc/passwd"));
  await p3.locator("#zslider").focus();
  await p3.keyboard.press("Home");
  await p3.keyboard.press("ArrowRight");
  assert.ok((await p3.locator("#picture .bad-path").textContent()).includes("../../etc/passwd"));
  await shot(p3, "hostile-trace");
  assert.equal(await p3.evaluate("typeof window.__pwned"), "undefined");
  assert.equal(await p3.locator("img[src='x'], script:not([src])").count(), 0);
  assert.deepEqual(requests.filter((u) => u.includes("passwd") || u.endsWith("/x")), []);
  await p3.close();
});

test("a broken trace shows a clear message instead of a blank page", async () => {
  brokenCopies();
  const p4 = await browser.newPage();
  await open(p4, "trace=trace/broken/");
  assert.equal(await p4.locator("#message").isVisible(), true);
  assert.match(await p4.locator("#message").textContent(), /trace\.json: not valid JSON/);
  await shot(p4, "broken-trace");
  await p4.close();
  // Broken stage files are reported on their own stage; the rest of the trace still shows.
  const p4b = await browser.newPage();
  await open(p4b, "trace=trace/broken/shapeless/&stage=clip");
  assert.match(await p4b.locator("#left .note.error").textContent(), /04-clip\.json: not valid JSON/);
  await p4b.click('#strip button[data-stage="raster"]');
  assert.match(await p4b.locator("#left .note.error").textContent(), /06-raster\.json: records must be a list/);
  await p4b.click('#strip button[data-stage="cull"]');
  assert.ok(await p4b.locator('tr[data-key="polygon-1"]').count());
  await shot(p4b, "broken-stage-files");
  await p4b.close();
});

test("the page opens as a file, with the trace given by #trace=file:///…", async () => {
  const fileBrowser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: [...CHROMIUM_ARGS, "--allow-file-access-from-files"] });
  try {
    const p5 = await fileBrowser.newPage();
    const index = pathToFileURL(path.join(ROOT, "web/app/index.html")).href;
    await p5.goto(`${index}#trace=${pathToFileURL(traceDir).href}/&stage=cull`);
    await p5.waitForSelector("body[data-ready], #message:not([hidden])");
    assert.equal(await p5.locator("#message").isHidden(), true, await p5.locator("#message").textContent());
    const r = json("03-cull.json").records[1];
    assert.equal(await p5.locator(`tr[data-key="polygon-${r.polygon}"] > td:nth-child(7) .num`).getAttribute("title"), String(r.Np_dot_V));
    await p5.click(`tr[data-key="polygon-${r.polygon}"] button.rowsel`);
    assert.equal(await p5.locator('#equations .eq[data-eq="E9"] .katex').count() > 0, true, "KaTeX loads from web/node_modules");
    await shot(p5, "file-url");
  } finally {
    await fileBrowser.close();
  }
});
