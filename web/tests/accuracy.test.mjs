// The web viewer on an accuracy study (the folder `pipetrace bench --accuracy` writes), end to
// end: the hand-written fixture web/tests/fixtures/accuracy/ (8 settings, numbers chosen by hand,
// the pareto flags worked out by hand; its PNGs are lesson 01 rendered with each setting's knob,
// the reference lesson 01 with phong shading and 16 samples, the error images |setting −
// reference| × 4) is served by `pipetrace view` and opened in Debian's chromium through
// playwright-core. The plot's points and Pareto step line are read back from the SVG and compared
// with the JSON's numbers mapped through axes worked out by hand; the table with the JSON; sorting,
// selecting, the #setting= address, the arrow keys; and hostile accuracy.json files.
// Screenshots go to $PIPETRACE_ARTEFACTS (default: <tmp>/pipetrace-viewer-artefacts).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";
import { ARTEFACTS, CHROMIUM_ARGS, ROOT, shot, startServer } from "./browser.mjs";
import { checkAccuracy, paretoMismatches } from "../app/js/accuracy-check.js";

const FIXTURE = path.join(ROOT, "web/tests/fixtures/accuracy");
const study = JSON.parse(fs.readFileSync(path.join(FIXTURE, "accuracy.json"), "utf8"));
const byId = new Map(study.settings.map((s) => [s.id, s]));

// Worked out by hand from the fixture's numbers (see web/README.md for the axis rules):
// the bars run from 2.0 ms (shading-flat's fastest run) to 26 ms (samples-4's slowest), more
// than 10x apart, so time is on a log scale from 2 (the 1-2-5 number at or below 2.0) to 50 (at
// or above 26); errors up to 0.06 with a step of 0.02 (0.06 / 5 = 0.012, rounded up to 1-2-5)
// give 0 .. 0.06.
const X_LOG = { lo: 2, hi: 50 };
const Y_LIN = { lo: 0, hi: 0.06 };
const X_TICKS = ["2", "5", "10", "20", "50"];
const Y_TICKS = ["0", "0.02", "0.04", "0.06"];
// The front, by hand, by the range rule (b beats a when b is as fast, its range meeting a's or
// wholly before it, with no more error, and faster or with less error):
// - depth-unorm16 (median 2.9, runs 2.7-3.2, error 0.045): its median is ahead of the
//   baseline's (3.0, runs 2.85-3.3, 0.030), but the ranges meet (2.85 <= 3.2), so it is not
//   faster, only as fast, and the baseline has less error: beaten, pareto false. (By the medians
//   alone it would be on the front: nothing both faster and as right.)
// - interpolation-affine (3.1, 2.95-3.5, 0.041): meets the baseline's range; beaten by it.
// - arithmetic-float (3.4, 3.3-3.6, 0.031): its fastest run equals the baseline's slowest, 3.3:
//   the ranges meet at that end, so the baseline (0.030 < 0.031) beats it.
// - tessellation-16 (9.5, 9.1-10.4, 0.022): shading-phong's slowest run, 4.8, beats its fastest,
//   9.1, and 0.018 <= 0.022: beaten.
// - shading-flat (2.0-2.2) meets no range and nothing is faster; the baseline meets only
//   settings with more error; shading-phong is beaten by nothing with error <= 0.018 that is as
//   fast; samples-4 has the least error of all: these four are the front.
const FRONT = ["shading-flat", "baseline", "shading-phong", "samples-4"];
// By hand: the ids by RMSE mean, smallest first, and by total time.
const BY_RMSE = ["samples-4", "shading-phong", "tessellation-16", "baseline", "arithmetic-float", "interpolation-affine", "depth-unorm16", "shading-flat"];
const BY_TIME = ["shading-flat", "depth-unorm16", "baseline", "interpolation-affine", "arithmetic-float", "shading-phong", "tessellation-16", "samples-4"];

let tmp, dir, server, baseURL, browser, page, other;

const load = async (p, hash) => {
  await p.goto(`${baseURL}#${hash}`);
  await p.waitForSelector("body[data-ready], #message:not([hidden])");
};

// A fresh load (from about:blank: a new #hash alone would not reload the page).
async function open(p, hash) {
  await p.goto("about:blank");
  await load(p, hash);
}

// `other`, loaded afresh at a #hash, with the URLs it requests.
async function fresh(hash) {
  await other.goto("about:blank");
  const requests = [];
  other.removeAllListeners("request");
  other.on("request", (r) => requests.push(new URL(r.url())));
  await load(other, hash);
  return requests;
}

before(async () => {
  fs.mkdirSync(ARTEFACTS, { recursive: true });
  tmp = fs.mkdtempSync(path.join(os.tmpdir(), "pipetrace-viewer-accuracy-"));
  dir = path.join(tmp, "acc");
  fs.cpSync(FIXTURE, dir, { recursive: true });
  server = await startServer(dir);
  baseURL = server.url;
  browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: CHROMIUM_ARGS });
  page = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  page.setDefaultTimeout(20000);
  other = await browser.newPage({ viewport: { width: 1440, height: 960 } });
  other.setDefaultTimeout(20000);
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.child.kill();
  if (tmp) fs.rmSync(tmp, { recursive: true, force: true });
});

// The Pareto rule on made-up settings, worked out by hand. Each is [id, median, fastest,
// slowest, error, the flag the rule gives].
const ruleCase = ([id, median, lo, hi, e, pareto]) => ({ id, pareto, time: { total: median, range: [lo, hi] }, error: { rmse_mean: e } });
test("the Pareto rule compares times by their ranges, worked out by hand", () => {
  const flags = (list) => paretoMismatches(list.map(ruleCase));
  // a's median (1.0) is ahead of b's (1.1), but a's runs 0.9-1.3 meet b's 1.0-1.2: b is as fast
  // and has less error, so b beats a. c (1.4-1.6) is slower than b for certain (1.2 < 1.4) with
  // the same error: beaten. d meets a (1.25 <= 1.3) and c, with less error than either, so it
  // beats them too; b is faster than d (1.2 < 1.25) but has more error: d stays.
  const sets = [["a", 1.0, 0.9, 1.3, 0.02, false], ["b", 1.1, 1.0, 1.2, 0.01, true], ["c", 1.5, 1.4, 1.6, 0.01, false],
    ["d", 1.3, 1.25, 1.5, 0.005, true]];
  assert.deepEqual(flags(sets), []);
  // By the medians alone a would be on the front (nothing is faster): flagged so, it disagrees.
  assert.deepEqual(flags(sets.map((c) => (c[0] === "a" ? [...c.slice(0, 5), true] : c))), ["a"]);
  // Ranges that meet with the same error: neither beats the other, both stay; ranges that only
  // touch (2 = 2) meet too.
  assert.deepEqual(flags([["p", 1.5, 1, 2, 0.03, true], ["q", 2.2, 2, 2.5, 0.03, true]]), []);
  assert.deepEqual(flags([["p", 1.5, 1, 2, 0.03, false], ["q", 2.2, 2, 2.5, 0.02, true]]), []);
  // Apart (2 < 2.01): the faster one with the same error wins.
  assert.deepEqual(flags([["p", 1.5, 1, 2, 0.03, true], ["q", 2.2, 2.01, 2.5, 0.03, false]]), []);
});

const translate = (t) => {
  const m = /^translate\(([-0-9.e]+) ([-0-9.e]+)\)$/.exec(t);
  assert.ok(m, t);
  return [Number(m[1]), Number(m[2])];
};
const near = (a, b, what) => assert.ok(Math.abs(a[0] - b[0]) <= 0.02 && Math.abs(a[1] - b[1]) <= 0.02, `${what}: ${a} is not ${b}`);

test("the plot: one point per setting on the axes worked out by hand, the Pareto front a step line through exactly its points", async () => {
  const errors = [];
  page.on("pageerror", (e) => errors.push(e.message));
  await open(page, "");
  assert.equal(await page.locator("#message").isHidden(), true);
  assert.equal(await page.locator("#acc-plot").getAttribute("data-x-scale"), "log");

  // The fixture's flags say what the hand-worked front says, and the viewer's check agrees.
  assert.deepEqual(study.settings.filter((s) => s.pareto).map((s) => s.id).sort(), [...FRONT].sort());
  assert.deepEqual(paretoMismatches(checkAccuracy(study).settings), []);

  const area = await page.locator("#acc-plot rect.plot-area").evaluate((r) => ["x", "y", "width", "height"].map((k) => Number(r.getAttribute(k))));
  const [X0, Y0, W, H] = area;
  const at = (s) => [X0 + (W * Math.log(s.time_ms.total / X_LOG.lo)) / Math.log(X_LOG.hi / X_LOG.lo),
    Y0 + H - (H * (s.error.rmse_mean - Y_LIN.lo)) / (Y_LIN.hi - Y_LIN.lo)];

  const points = await page.locator("#acc-plot g.point").evaluateAll((n) => n.map((g) => ({ id: g.dataset.id, t: g.getAttribute("transform"),
    fill: g.querySelector(".marker").getAttribute("fill"), shape: g.querySelector(".marker > *").outerHTML.replace(/ fill="[^"]*"/, ""), knob: g.dataset.knob })));
  assert.equal(points.length, study.settings.length);
  assert.deepEqual(points.map((p) => p.id).sort(), [...byId.keys()].sort());
  for (const p of points) near(translate(p.t), at(byId.get(p.id)), p.id);
  // The extremes by hand: shading-flat (2.1 ms, 0.06) at the top, samples-4 (24 ms) near the right.
  near(translate(points.find((p) => p.id === "shading-flat").t), [X0 + (W * Math.log(1.05)) / Math.log(25), Y0], "shading-flat");

  // Each point's bar, over its spread, through the same axis, in the point's colour.
  const xAt = (ms) => X0 + (W * Math.log(ms / X_LOG.lo)) / Math.log(X_LOG.hi / X_LOG.lo);
  const bars = await page.locator("#acc-plot g.range").evaluateAll((n) => n.map((g) => ({ id: g.dataset.id, stroke: g.getAttribute("stroke"),
    lines: [...g.querySelectorAll("line")].map((l) => ["x1", "x2", "y1", "y2"].map((k) => Number(l.getAttribute(k)))) })));
  assert.equal(bars.length, study.settings.length);
  for (const b of bars) {
    const s = byId.get(b.id), [lo, hi] = s.time_range_ms.total, y = at(s)[1];
    const [bar, end0, end1] = b.lines;
    near([bar[0], bar[2]], [xAt(lo), y], `${b.id}'s bar starts at its fastest run`);
    near([bar[1], bar[3]], [xAt(hi), y], `${b.id}'s bar ends at its slowest run`);
    near([end0[0], end1[0]], [xAt(lo), xAt(hi)], `${b.id}'s end ticks`);
    assert.ok(end0[2] < y && end0[3] > y && end1[2] < y && end1[3] > y, `${b.id}'s end ticks cross the bar`);
    assert.equal(b.stroke, points.find((p) => p.id === b.id).fill, `${b.id}'s bar has its point's colour`);
    assert.ok(bar[0] >= X0 - 0.02 && bar[1] <= X0 + W + 0.02, `${b.id}'s bar is inside the axis`);
  }
  // Two bars by hand, with the plot area at x 84, width 612, y 22, height 330:
  // shading-flat from 2.0 ms, the axis's left end, to 2.2 ms: 84 + 612 ln(1.1) / ln(25) = 102.12,
  // at the top (0.06); samples-4 from 23 ms, 84 + 612 ln(11.5) / ln(25) = 548.36, to 26 ms,
  // 84 + 612 ln(13) / ln(25) = 571.67, at 22 + 330 (1 - 0.012 / 0.06) = 286.
  assert.deepEqual(area, [84, 22, 612, 330]);
  const bar = (id) => bars.find((b) => b.id === id).lines[0];
  near([bar("shading-flat")[0], bar("shading-flat")[1]], [84, 102.12], "shading-flat's bar");
  assert.equal(bar("shading-flat")[2], 22);
  near([bar("samples-4")[0], bar("samples-4")[1]], [548.36, 571.67], "samples-4's bar");
  assert.equal(bar("samples-4")[2], 286);
  // Under the marks: the bars come first in the SVG.
  assert.ok(await page.locator("#acc-plot").evaluate((p) =>
    p.querySelector(".ranges").compareDocumentPosition(p.querySelector(".points")) === 4)); // Node.DOCUMENT_POSITION_FOLLOWING
  // The baseline timed last: hollow, 2.8 to 3.4 ms with its median 3.05, just below the baseline.
  const last = await page.locator("#acc-plot g.baseline-last").evaluate((g) => ({
    bar: ["x1", "x2", "y1"].map((k) => Number(g.querySelector("line.bar").getAttribute(k))),
    median: ["cx", "cy"].map((k) => Number(g.querySelector("circle.median").getAttribute(k))), title: g.querySelector("title").textContent }));
  near([last.bar[0], last.bar[1]], [xAt(2.8), xAt(3.4)], "the baseline timed last's bar");
  near([last.median[0], last.median[1]], [xAt(3.05), last.bar[2]], "the baseline timed last's median");
  const baseY = at(byId.get("baseline"))[1];
  assert.ok(last.bar[2] > baseY && last.bar[2] < baseY + 20, `the baseline timed last sits just below the baseline (${last.bar[2]}, ${baseY})`);
  assert.match(last.title, /timed again after every other setting: 3\.05 ms \(2\.8-3\.4\)/);
  assert.match(await page.locator("#acc-plot .axis-title").first().textContent(), /the median .*bars: the spread of the runs; log scale/);

  // A colour and a shape per knob: the same within a knob, a different pair for every knob.
  const knobs = new Map();
  for (const p of points) {
    const style = `${p.fill} ${p.shape}`;
    if (knobs.has(p.knob)) assert.equal(knobs.get(p.knob), style, p.knob);
    knobs.set(p.knob, style);
  }
  assert.equal(new Set(knobs.values()).size, knobs.size);
  assert.deepEqual(await page.locator("#acc-legend li[data-knob]").evaluateAll((n) => n.map((li) => li.dataset.knob)),
    ["baseline", "shading", "interpolation", "arithmetic", "depth", "tessellation", "samples"]);
  assert.equal(await page.locator('#acc-plot g.point.baseline[data-id="baseline"] .baseline-ring').count(), 1);
  assert.equal(await page.locator("#acc-plot g.point.baseline").count(), 1);

  // The axes: ticks where the hand-worked scale puts them.
  const xt = await page.locator("#acc-plot .tick.x text").evaluateAll((n) => n.map((t) => [t.textContent, Number(t.getAttribute("x"))]));
  assert.deepEqual(xt.map((t) => t[0]), X_TICKS);
  xt.forEach(([v, x]) => assert.ok(Math.abs(x - (X0 + (W * Math.log(Number(v) / 2)) / Math.log(25))) <= 0.02, `x tick ${v}`));
  const yt = await page.locator("#acc-plot .tick.y text").evaluateAll((n) => n.map((t) => [t.textContent, Number(t.getAttribute("y"))]));
  assert.deepEqual(yt.map((t) => t[0]), Y_TICKS);
  yt.forEach(([v, y]) => assert.ok(Math.abs(y - 4 - (Y0 + H - (H * Number(v)) / 0.06)) <= 0.02, `y tick ${v}`));

  // The step line: the front's points in time order, and between two of them the corner at the
  // next one's time and the previous one's error. No other vertex.
  const line = (await page.locator("#acc-plot polyline.pareto-front").getAttribute("points")).trim().split(/\s+/).map((v) => v.split(",").map(Number));
  assert.equal(line.length, 2 * FRONT.length - 1);
  FRONT.forEach((id, k) => {
    near(line[2 * k], at(byId.get(id)), `front point ${k} (${id})`);
    if (k) near(line[2 * k - 1], [at(byId.get(id))[0], at(byId.get(FRONT[k - 1]))[1]], `corner before ${id}`);
  });
  for (const s of study.settings.filter((x) => !FRONT.includes(x.id)))
    assert.ok(line.every((v) => Math.hypot(v[0] - at(s)[0], v[1] - at(s)[1]) > 1), `${s.id} is not on the line`);

  // Hovering, or focusing, a point says its knob, value, time and errors.
  await page.hover('#acc-plot g.point[data-id="shading-flat"]');
  const hover = await page.locator("#acc-readout").textContent();
  for (const part of ["shading = flat", "2.1 ms (2-2.2)", "RMSE 0.06 (R 0.055, G 0.065, B 0.06)", "max 0.53", "coverage wrong 41 px", "highlight -0.33", "Pareto"])
    assert.ok(hover.includes(part), `${part} in ${hover}`);
  await page.focus('#acc-plot g.point[data-id="tessellation-16"]');
  const focus = await page.locator("#acc-readout").textContent();
  assert.ok(focus.includes("tessellation = 16: 9.5 ms") && !focus.includes("Pareto"), focus);
  assert.ok((await page.locator('#acc-plot g.point[data-id="tessellation-16"] title').textContent()).includes("depth order wrong 0 px"));
  await shot(page, "accuracy-plot");
  assert.deepEqual(errors, []);
});

test("the table shows every setting's numbers as the JSON has them and sorts by a header", async () => {
  await open(page, "");
  const rows = page.locator("#acc-table tbody tr");
  assert.equal(await rows.count(), study.settings.length);
  // Every cell at once: { id: { col: [title of its number, its text] } }.
  const cells = await page.locator("#acc-table tbody tr").evaluateAll((trs) => Object.fromEntries(trs.map((tr) => [tr.dataset.key,
    Object.fromEntries([...tr.querySelectorAll("td")].map((td) => [td.dataset.col, [td.querySelector(".num")?.getAttribute("title") ?? null, td.textContent]]))])));
  for (const s of study.settings) {
    const e = s.error;
    const numbers = { total: s.time_ms.total, rmse: e.rmse_mean, "rmse-r": e.rmse[0], "rmse-g": e.rmse[1], "rmse-b": e.rmse[2], max: e.max_mean,
      coverage: e.coverage_wrong, "depth-order": e.depth_order_wrong, highlight: e.highlight.difference, polygons: s.polygons };
    for (const st of ["world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"]) numbers[`ms-${st}`] = s.time_ms[st];
    const six = (v) => String(Number(v.toPrecision(6)));
    for (const [col, v] of Object.entries(numbers)) {
      // The total has its fastest and slowest run beside it: "3 (2.85-3.3)".
      const [lo, hi] = s.time_range_ms.total;
      const words = col === "total" ? `${six(v)} (${six(lo)}-${six(hi)})` : six(v);
      assert.deepEqual(cells[s.id][col], [String(v), words], `${s.id} ${col}`);
    }
    assert.equal(cells[s.id].knob[1], s.knob);
    assert.equal(cells[s.id].value[1], String(s.value));
    assert.equal(cells[s.id].pareto[1], s.pareto ? "yes" : "no");
    assert.equal(Object.keys(cells[s.id]).length, Object.keys(numbers).length + 3, s.id);
  }
  // Two by hand, and the baseline timed last in a row of its own under the settings.
  assert.equal(cells.baseline.total[1], "3 (2.85-3.3)");
  assert.equal(cells["samples-4"].total[1], "24 (23-26)");
  const last = page.locator('#acc-table tfoot tr[data-key="baseline-timed-last"]');
  assert.equal(await last.locator("th").textContent(), "baseline, timed last");
  assert.equal(await last.locator('td[data-col="total"]').textContent(), "3.05 (2.8-3.4)");
  assert.equal(await last.locator('td[data-col="ms-shade"]').textContent(), "1");
  assert.equal(await last.locator('td[data-col="value"]').textContent(), "timed last");

  // The facts: how the times were taken (the file's sentence and the threads), the baseline's
  // knobs by name, and its two timings.
  const fact = (k) => page.locator(`#acc-facts [data-fact="${k}"]`).textContent();
  const runs = await fact("runs");
  assert.ok(runs.startsWith(study.timing.method), runs);
  assert.match(runs, /; 1 thread;/);
  assert.equal(await fact("baseline"), "baseline: shading gouraud, interpolation perspective, arithmetic exact, samples 1, tessellation 8, depth float32");
  assert.equal(await fact("baseline-last"), "the baseline timed first 3 ms (2.85-3.3), timed again after every other setting 3.05 ms (2.8-3.4)");

  const order = () => page.locator("#acc-table tbody tr").evaluateAll((n) => n.map((tr) => tr.dataset.key));
  assert.deepEqual(await order(), study.settings.map((s) => s.id));

  await page.click('#acc-table button.sort[data-sort="rmse"]');
  assert.deepEqual(await order(), BY_RMSE);
  assert.equal(await page.locator('#acc-table th[data-col="rmse"]').getAttribute("aria-sort"), "ascending");
  await page.click('#acc-table button.sort[data-sort="rmse"]');
  assert.deepEqual(await order(), [...BY_RMSE].reverse());
  assert.equal(await page.locator('#acc-table th[data-col="rmse"]').getAttribute("aria-sort"), "descending");
  await page.click('#acc-table button.sort[data-sort="total"]');
  assert.deepEqual(await order(), BY_TIME);
  assert.equal(await page.locator('#acc-table th[data-col="rmse"]').getAttribute("aria-sort"), "none");

  // ↑ and ↓ move the selection through the rows as sorted (here by time).
  await page.focus('#acc-table button.rowsel[data-key="baseline"]');
  await page.keyboard.press("ArrowDown");
  await page.waitForSelector('body[data-setting="interpolation-affine"]');
  assert.equal(await page.evaluate("document.activeElement.dataset.key"), "interpolation-affine");
  await page.click('#acc-table button.sort[data-sort="rmse"]');
  await page.focus('#acc-table button.rowsel[data-key="interpolation-affine"]');
  await page.keyboard.press("ArrowUp");
  await page.waitForSelector('body[data-setting="arithmetic-float"]');
  await shot(page, "accuracy-table");
});

// What the right-hand panel shows, and that both the plot and the table agree on the selection.
async function expectSelected(p, id) {
  await p.waitForSelector(`body[data-setting="${id}"]`);
  const s = byId.get(id);
  assert.equal(await p.evaluate("location.hash"), `#setting=${id}`);
  assert.equal(await p.locator(`#acc-table button.rowsel[data-key="${id}"]`).getAttribute("aria-pressed"), "true");
  assert.equal(await p.locator('#acc-table button.rowsel[aria-pressed="true"]').count(), 1);
  assert.equal(await p.locator(`#acc-plot g.point[data-id="${id}"]`).getAttribute("aria-pressed"), "true");
  assert.equal(await p.locator("#acc-plot g.point.selected").count(), 1);
  assert.equal(new URL(await p.locator("#acc-image-setting").getAttribute("src")).pathname, `/trace/${s.image}`);
  assert.equal(new URL(await p.locator("#acc-image-reference").getAttribute("src")).pathname, `/trace/${study.reference.image}`);
  assert.equal(new URL(await p.locator("#acc-image-error").getAttribute("src")).pathname, `/trace/${s.error_image}`);
  // The pictures are there: each one decoded at the study's size.
  // Polled with evaluate: waitForFunction's in-page polling evaluates a string, which the
  // viewer's Content-Security-Policy (no unsafe-eval) rightly refuses.
  for (let tries = 0; ; tries++) {
    const complete = await Promise.all(["setting", "reference", "error"].map((k) => p.locator(`#acc-image-${k}`).evaluate((img) => img.complete)));
    const done = complete.every(Boolean);
    if (done) break;
    assert.ok(tries < 400, "the three pictures never finished loading");
    await new Promise((resolve) => setTimeout(resolve, 50));
  }
  for (const k of ["setting", "reference", "error"])
    assert.equal(await p.locator(`#acc-image-${k}`).evaluate((img) => img.naturalWidth), study.image.width, k);
  assert.equal(await p.locator("#acc-selected-title").textContent(), s.baseline ? "baseline" : `${s.knob} = ${s.value}`);
  assert.equal(await p.locator('#acc-selected-facts [data-fact="rmse"] .num').first().getAttribute("title"), String(s.error.rmse_mean));
  // The time with its range, and each stage's: "3 ms (2.85-3.3) ...; world 0.05 (0.045-0.06), ...".
  const time = await p.locator('#acc-selected-facts [data-fact="time"]').textContent();
  const six = (v) => String(Number(v.toPrecision(6)));
  const r = s.time_range_ms;
  assert.ok(time.startsWith(`${six(s.time_ms.total)} ms (${six(r.total[0])}-${six(r.total[1])})`), time);
  assert.ok(time.includes(`world ${six(s.time_ms.world)} (${six(r.world[0])}-${six(r.world[1])})`), time);
}

test("clicking a point or a row selects it: its picture beside the reference and its error picture, in the address and restored on load", async () => {
  await open(page, "");
  await expectSelected(page, "baseline");
  await page.click('#acc-plot g.point[data-id="shading-flat"]');
  await expectSelected(page, "shading-flat");
  await shot(page, "accuracy-selected");
  assert.doesNotMatch(await page.locator("#main").textContent(), /null|undefined|NaN/);
  await page.click('#acc-table tr[data-key="samples-4"] td[data-col="value"]');
  await expectSelected(page, "samples-4");

  // ← and → step by time: samples-4 is the slowest, tessellation-16 the one before it.
  await page.locator("body").press("ArrowLeft");
  await expectSelected(page, "tessellation-16");
  await page.locator("body").press("ArrowRight");
  await expectSelected(page, "samples-4");
  await page.locator("body").press("ArrowRight");
  await expectSelected(page, "samples-4");
  // From a focused point the focus follows the selection.
  await page.focus('#acc-plot g.point[data-id="baseline"]');
  await page.keyboard.press("Enter");
  await expectSelected(page, "baseline");
  await page.keyboard.press("ArrowLeft");
  await expectSelected(page, "depth-unorm16");
  assert.equal(await page.evaluate("document.activeElement.dataset.id"), "depth-unorm16");

  // Another address in the same page: the selection follows it.
  await page.evaluate('location.hash = "#setting=shading-phong"');
  await expectSelected(page, "shading-phong");

  await fresh("setting=interpolation-affine");
  await expectSelected(other, "interpolation-affine");
  assert.equal(await other.locator("#acc-warning").isHidden(), true);
  await other.reload();
  await other.waitForSelector("body[data-ready]");
  await expectSelected(other, "interpolation-affine");

  await fresh("setting=shading-none");
  await expectSelected(other, "baseline");
  assert.match(await other.locator("#acc-warning").textContent(), /no setting "shading-none" in this study; showing baseline/);
});

test("a hostile or broken accuracy.json shows a message, runs nothing and reads nothing else", async () => {
  const evil = '<img src=x onerror="window.__pwned=1">';
  const script = "<script>window.__pwned=1</script>";
  const variants = {
    passwd: (a) => { a.settings[1].image = "../../etc/passwd.png"; a.scene_file = evil; },
    errorimage: (a) => { a.settings[3].error_image = "/etc/passwd.png"; },
    reference: (a) => { a.reference.image = "https://example.com/x.png"; },
    scriptid: (a) => { a.settings[2].id = script; },
    duplicate: (a) => { a.settings[4].id = a.settings[0].id; },
    wrongtype: (a) => { a.settings[5].time_ms.total = "2.9"; },
    list: (a) => { a.settings = { 0: a.settings[0] }; },
    version: (a) => { a.pipetrace_accuracy = 1; },
    future: (a) => { a.pipetrace_accuracy = 3; },
    backwards: (a) => { a.settings[2].time_range_ms.total = [2, 1]; },
    rangetext: (a) => { a.settings[3].time_range_ms.total = "2.95-3.5"; },
    outside: (a) => { a.settings[1].time_range_ms.total = [2.15, 2.2]; },
    norange: (a) => { delete a.settings[0].time_range_ms; },
    stagerange: (a) => { a.settings[4].time_range_ms.raster = [1.3, "1.5"]; },
    zerolow: (a) => { a.settings[0].time_range_ms.total = [0, 3.3]; },
    last: (a) => { a.baseline_timed_last.time_range_ms.total = [3.1, 3.4]; },
    threads: (a) => { a.timing.threads = "1"; },
    method: (a) => { a.timing.method = { evil: true }; },
  };
  const expect = {
    passwd: /settings\[1\]\.image must be a PNG file name.*"\.\.\/\.\.\/etc\/passwd\.png"/, errorimage: /settings\[3\]\.error_image must be a PNG file name/,
    reference: /reference\.image must be a PNG file name/, scriptid: /settings\[2\]\.id must be lower-case letters/,
    duplicate: /settings\[4\]\.id "baseline" is used twice/, wrongtype: /settings\[5\]\.time_ms\.total must be a number above 0 \(it is "2\.9"\)/,
    list: /settings must be a list/, notjson: /accuracy\.json: not valid JSON/,
    version: /pipetrace_accuracy is 1, a study made by an older pipetrace.*run pipetrace bench --accuracy again/,
    future: /not a pipetrace accuracy study of format version 2 \(pipetrace_accuracy is 3\)/,
    backwards: /settings\[2\]\.time_range_ms\.total must be \[low, high\].*\(it is \[2,1\]\)/,
    rangetext: /settings\[3\]\.time_range_ms\.total must be \[low, high\].*\(it is "2\.95-3\.5"\)/,
    outside: /settings\[1\]\.time_range_ms\.total is \[2\.15,2\.2\], which does not hold the median 2\.1/,
    norange: /settings\[0\]\.time_range_ms must be an object/,
    stagerange: /settings\[4\]\.time_range_ms\.raster must be \[low, high\]/,
    // A total's spread starting at 0 would put 0 on the logarithmic time axis.
    zerolow: /settings\[0\]\.time_range_ms\.total must be \[low, high\], two numbers above 0.*\(it is \[0,3\.3\]\)/,
    last: /baseline_timed_last\.time_range_ms\.total is \[3\.1,3\.4\], which does not hold the median 3\.05/,
    threads: /timing\.threads must be a whole number, 1 or more \(it is "1"\)/, method: /timing\.method must be text/,
  };
  const write = (name, text) => {
    fs.mkdirSync(path.join(dir, "hostile", name), { recursive: true });
    fs.writeFileSync(path.join(dir, "hostile", name, "accuracy.json"), text);
  };
  for (const [name, edit] of Object.entries(variants)) {
    const a = structuredClone(study);
    edit(a);
    write(name, JSON.stringify(a));
  }
  write("notjson", '{ "settings": [');
  const app = (u) => u.pathname === "/" || /^\/(js\/[a-z/-]+\.js|style\.css|accuracy\.css|vendor\/katex\/.*)$/.test(u.pathname);
  for (const [name, pattern] of Object.entries(expect)) {
    const requests = await fresh(`trace=trace/hostile/${name}/&setting=baseline`);
    assert.equal(await other.locator("#message").isVisible(), true, name);
    assert.match(await other.locator("#message").textContent(), pattern, name);
    assert.equal(await other.locator("#main").isHidden(), true, name);
    // Only the files that say what the folder is were read from it; nothing else but the viewer's own.
    assert.deepEqual(requests.filter((u) => u.pathname.startsWith("/trace/")).map((u) => u.pathname),
      ["trace.json", "animation.json", "accuracy.json"].map((f) => `/trace/hostile/${name}/${f}`), name);
    assert.deepEqual(requests.filter((u) => u.origin !== new URL(baseURL).origin || (!u.pathname.startsWith("/trace/") && !app(u))).map(String), [], name);
    assert.equal(await other.evaluate("typeof window.__pwned"), "undefined");
    assert.equal(await other.locator("img[src='x'], script:not([src])").count(), 0);
    if (name === "passwd") await shot(other, "accuracy-hostile");
  }

  // Markup in every text the page shows is shown as text, and runs nothing; a pareto flag that
  // disagrees with the numbers is drawn as given, with a warning.
  const a = structuredClone(study);
  a.scene_file = evil;
  a.reference.method = script;
  a.metrics.rmse = evil;
  a.baseline.shading = evil;
  a.settings[1].value = script;
  a.settings[6].pareto = true;
  fs.mkdirSync(path.join(dir, "hostile", "markup"));
  for (const f of fs.readdirSync(dir).filter((n) => n.endsWith(".png"))) fs.copyFileSync(path.join(dir, f), path.join(dir, "hostile", "markup", f));
  fs.writeFileSync(path.join(dir, "hostile", "markup", "accuracy.json"), JSON.stringify(a));
  const requests = await fresh("trace=trace/hostile/markup/&setting=shading-flat");
  await other.waitForSelector('body[data-setting="shading-flat"]');
  assert.equal(await other.locator("#message").isHidden(), true);
  assert.equal(await other.locator('#acc-facts [data-fact="scene"]').textContent(), evil);
  assert.ok((await other.locator('#acc-facts [data-fact="reference"]').textContent()).startsWith(script));
  assert.equal(await other.locator("#acc-selected-title").textContent(), `shading = ${script}`);
  assert.equal(await other.locator('#acc-table tr[data-key="shading-flat"] td[data-col="value"]').textContent(), script);
  assert.match(await other.locator("#left .note.warn").first().textContent(), /pareto flags do not match its numbers for tessellation-16/);
  assert.equal(await other.evaluate("typeof window.__pwned"), "undefined");
  assert.equal(await other.locator("img[src='x'], script:not([src])").count(), 0);
  assert.deepEqual(requests.filter((u) => u.pathname.startsWith("/trace/")).map((u) => u.pathname).sort(),
    ["accuracy.json", "animation.json", "error-shading-flat.png", "reference.png", "shading-flat.png", "trace.json"].map((f) => `/trace/hostile/markup/${f}`));
});
