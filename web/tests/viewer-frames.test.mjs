// The web viewer on an animation, end to end: lesson 12 traced with --frames all (animation.json
// and one trace per frame-NNNN/), served by `pipetrace view`, opened in Debian's chromium through
// playwright-core. The clip stage is opened with the sail's polygon selected and the frames are
// stepped with the keyboard, the buttons and the strip; on every frame the verdict shown must be
// that frame's 04-clip.json verdict, with the stage and the selection kept. The #frame= address
// is restored on load, and hostile or broken animation.json files show a message and load nothing.
// Screenshots go to $PIPETRACE_ARTEFACTS (default: <tmp>/pipetrace-viewer-artefacts).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";
import { ARTEFACTS, BIN, CHROMIUM_ARGS, ROOT, shot, startServer } from "./browser.mjs";

const SAIL = 6; // lesson 12's tilted triangle, the polygon that flies through the near plane

let tmp, animDir, server, baseURL, browser, page, other;
const json = (name, dir = animDir) => JSON.parse(fs.readFileSync(path.join(dir, name), "utf8"));

async function open(p, hash) {
  await p.goto(`${baseURL}#${hash}`);
  await p.waitForSelector("body[data-ready], #message:not([hidden])");
}

// The sail's record in a frame's 04-clip.json.
const clipRecord = (entry) => json(path.join(entry.trace, "04-clip.json")).records.find((r) => r.polygon === SAIL);

// Waits until frame f's trace is on the page, then checks what the clip stage shows for the sail.
async function expectFrame(p, entry) {
  await p.waitForSelector(`body[data-frame="${entry.frame}"]:not([data-loading])`);
  assert.equal(await p.locator("#message").isHidden(), true, await p.locator("#message").textContent());
  assert.match(await p.evaluate("location.hash"), new RegExp(`^#frame=${entry.frame}&stage=clip&polygon=${SAIL}(&|$)`));
  await p.waitForSelector('#strip button[data-stage="clip"][aria-current="step"]');
  const row = p.locator(`tr[data-key="polygon-${SAIL}"]`);
  assert.equal(await row.locator("button.rowsel").getAttribute("aria-pressed"), "true", `polygon ${SAIL} stays selected in frame ${entry.frame}`);
  assert.equal(await row.locator(".verdict").textContent(), clipRecord(entry).verdict, `frame ${entry.frame}`);
  assert.ok((await p.locator("#frame-label").textContent()).startsWith(`frame ${entry.frame} `));
  assert.equal(await p.locator(`#frames button.fcell[data-frame="${entry.frame}"]`).getAttribute("aria-current"), "step");
  assert.ok((await p.locator("#final-image").getAttribute("src")).endsWith(`/trace/${entry.trace}/colour.png`));
}

before(async () => {
  fs.mkdirSync(ARTEFACTS, { recursive: true });
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), "pipetrace-viewer-frames-"));
  animDir = path.join(tmp, "anim");
  execFileSync(BIN, ["trace", path.join(ROOT, "lessons/12-animation/scene.json"), "-o", animDir, "--frames", "all"], { stdio: "ignore" });
  server = await startServer(animDir);
  baseURL = server.url;
  browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: CHROMIUM_ARGS });
  page = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  page.setDefaultTimeout(20000);
  // A second page for fresh loads (cheaper than a new page each time on a slow machine).
  other = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  other.setDefaultTimeout(20000);
});

// `other`, loaded afresh at a #hash, with the paths it requests.
async function fresh(hash) {
  await other.goto("about:blank");
  const requests = [];
  const listen = (r) => requests.push(new URL(r.url()).pathname);
  other.removeAllListeners("request");
  other.on("request", listen);
  await open(other, hash);
  return requests;
}

after(async () => {
  if (browser) await browser.close();
  if (server) server.child.kill();
  if (tmp) fs.rmSync(tmp, { recursive: true, force: true });
});

test("stepping the frames keeps the clip stage and polygon 6, showing each frame's verdict", async () => {
  const frames = json("animation.json").frames;
  // The lesson's story, from the trace itself: accepted, clipped by the near plane, clipped away, rejected.
  const verdicts = frames.map((e) => clipRecord(e).verdict);
  assert.deepEqual(verdicts.slice(5), ["accept", "clipped", "clipped away", "reject"], verdicts.join(", "));
  assert.ok(clipRecord(frames[6]).planes.some((pl) => pl.plane === "near" && pl.crossings.length));

  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await open(page, "stage=clip");
  await page.click(`tr[data-key="polygon-${SAIL}"] button.rowsel`);
  await expectFrame(page, frames[0]);

  // The strip marks the planner's decision for each object in each frame, as animation.json says.
  for (const e of frames) {
    const marks = await page.locator(`#frames button.fcell[data-frame="${e.frame}"] .fmark`).evaluateAll((n) => n.map((x) => x.className));
    assert.deepEqual(marks, e.objects.map((d) => `fmark m-${d}`), `frame ${e.frame}`);
  }

  // Forward with ] from the page, one frame at a time, to the last.
  for (const e of frames.slice(1)) {
    await page.locator("body").press("]");
    await expectFrame(page, e);
    if (e.frame === 6) await shot(page, "frames-clip-frame-6");
  }
  await page.locator("body").press("]"); // nothing after the last frame
  await expectFrame(page, frames.at(-1));
  assert.equal(await page.locator("#frame-next").isDisabled(), true);

  // Back with Page Up, the "previous" button, a cell of the strip and the slider.
  await page.locator("body").press("PageUp");
  await expectFrame(page, frames.at(-2));
  await page.click("#frame-prev");
  await expectFrame(page, frames.at(-3));
  await page.click(`#frames button.fcell[data-frame="${frames[6].frame}"]`);
  await expectFrame(page, frames[6]);
  await page.locator("#frame-slider").focus();
  await page.keyboard.press("ArrowLeft"); // the slider's own keys
  await expectFrame(page, frames[5]);
  await page.keyboard.press("]");
  await expectFrame(page, frames[6]);

  // The stage stays too: the world stage shows frame 6's animation record for each object.
  await page.click('#strip button[data-stage="world"]');
  await page.waitForSelector('#strip button[data-stage="world"][aria-current="step"]');
  const world = json(path.join(frames[6].trace, "01-world.json"));
  for (const o of world.objects.filter((x) => x.animation)) {
    const cell = page.locator(`tr[data-key="object-${o.object}"] .anim`);
    assert.equal(await cell.getAttribute("data-frame"), String(o.animation.frame));
    assert.equal(await cell.locator(".num").first().getAttribute("title"), String(o.animation.t));
  }
  const sail = world.objects[1];
  await page.click(`tr[data-key="object-${sail.object}"] button.rowsel`);
  const detail = page.locator("tr.detail .anim-detail");
  assert.deepEqual(await detail.locator(".anim-m > span").first().locator(".num").evaluateAll((n) => n.map((x) => x.title)),
    sail.animation.M_anim.flat().map(String));
  assert.ok((await detail.locator('li[data-track="translate"]').textContent()).includes(`u = ${Number(sail.animation.tracks.translate.u.toPrecision(6))}`));
  assert.match(await page.evaluate("location.hash"), /^#frame=6&stage=world&object=1$/);
  await shot(page, "frames-world-frame-6");
  assert.deepEqual(errors, []);
});

test("#frame=6&stage=clip&polygon=6 is restored on load; a frame not listed says so", async () => {
  const frames = json("animation.json").frames;
  const p2 = other;
  await fresh(`frame=6&stage=clip&polygon=${SAIL}`);
  await expectFrame(p2, frames[6]);
  assert.ok((await p2.locator("#trace-info").textContent()).includes(`frame 6 (t = ${frames[6].t} s)`));
  await shot(p2, "frames-hash-restored");
  // Another address in the same page: the frame and the stage follow it.
  await p2.evaluate(`location.hash = "#frame=8&stage=clip&polygon=${SAIL}"`);
  await expectFrame(p2, frames[8]);

  await fresh(`frame=99&stage=clip&polygon=${SAIL}`);
  await expectFrame(other, frames[0]);
  assert.match(await other.locator("#frame-warning").textContent(), /Frame 99 is not in this animation/);
});

test("a hostile or broken animation.json shows a message and loads nothing", async () => {
  const evil = "<script>window.__pwned=1</script>";
  const variants = {
    // A frame folder outside the animation: never requested.
    escape: (a) => { a.frames[0].trace = "../../etc"; },
    // Markup where a folder name belongs, and in the scene's name.
    script: (a) => { a.frames[2].trace = evil; a.scene_file = `<img src=x onerror="window.__pwned=1">`; },
    // A listed folder named after another frame.
    mismatch: (a) => { a.frames[1].trace = a.frames[3].trace; },
    wrongtype: (a) => { a.frames = { 0: a.frames[0] }; },
  };
  const index = json("animation.json");
  for (const [name, edit] of Object.entries(variants)) {
    const a = structuredClone(index);
    edit(a);
    fs.mkdirSync(path.join(animDir, "hostile", name), { recursive: true });
    fs.writeFileSync(path.join(animDir, "hostile", name, "animation.json"), JSON.stringify(a));
  }
  fs.mkdirSync(path.join(animDir, "hostile", "notjson"));
  fs.writeFileSync(path.join(animDir, "hostile", "notjson", "animation.json"), "{ \"frames\": [");

  const expect = { escape: /frames\[0\]\.trace must be a frame folder.*"\.\.\/\.\.\/etc"/, script: /frames\[2\]\.trace must be a frame folder/,
    mismatch: /frames\[1\]\.trace is "frame-0003", which is not frame 1's folder/, wrongtype: /frames must be a list/, notjson: /animation\.json: not valid JSON/ };
  for (const [name, pattern] of Object.entries(expect)) {
    const p = other;
    const requests = await fresh(`trace=trace/hostile/${name}/&frame=0&stage=clip`);
    assert.equal(await p.locator("#message").isVisible(), true, name);
    assert.match(await p.locator("#message").textContent(), pattern, name);
    assert.equal(await p.locator("#frames").isHidden(), true, name);
    assert.equal(await p.locator("#main").isHidden(), true, name);
    // Only the two files that say what the folder is were read from it.
    assert.deepEqual(requests.filter((u) => u.startsWith("/trace/")), [`/trace/hostile/${name}/trace.json`, `/trace/hostile/${name}/animation.json`], name);
    assert.equal(await p.evaluate("typeof window.__pwned"), "undefined");
    assert.equal(await p.locator("img[src='x'], script:not([src])").count(), 0);
    if (name === "escape") await shot(p, "frames-hostile");
  }

  // A folder with neither file says both are expected; a frame listed but missing is reported on
  // its own, and the strip still steps to a frame that is there.
  await fresh("trace=trace/hostile/");
  assert.match(await other.locator("#message").textContent(), /neither trace\.json nor animation\.json/);
  const gap = path.join(animDir, "hostile", "gap");
  fs.mkdirSync(gap);
  fs.cpSync(path.join(animDir, index.frames[1].trace), path.join(gap, index.frames[1].trace), { recursive: true });
  fs.writeFileSync(path.join(gap, "animation.json"), JSON.stringify({ ...index, frames: index.frames.slice(0, 2) }));
  const p = other;
  await fresh("trace=trace/hostile/gap/&stage=clip");
  assert.match(await p.locator("#message").textContent(), /Frame 0 cannot be shown\. trace\.json: missing or unreadable/);
  await p.click("#frame-next");
  await p.waitForSelector('body[data-frame="1"]:not([data-loading])');
  assert.equal(await p.locator("#message").isHidden(), true);
  assert.ok(await p.locator(`tr[data-key="polygon-${SAIL}"]`).count());
});
