// accuracy.json (pipetrace bench --accuracy) checked as untrusted input, like a trace: every
// field the accuracy page uses must have the type pipetrace writes, and every picture it names
// must be a plain PNG name in the folder. Anything else refuses the whole file with a message,
// so nothing it names is read. The result holds only the checked fields.
import { isObj, isStr, isNum, isInt, isVec, own, need } from "./check.js";

const WHERE = "accuracy.json";
export const SETTING_ID = /^[a-z0-9-]{1,64}$/;
export const IMAGE = /^[a-z0-9-]{1,80}\.png$/;
const KNOB = /^[a-z][a-z0-9_-]{0,31}$/;
const MOST_SETTINGS = 2000;
const MOST_TEXT = 400;
export const METRICS = ["rmse", "max", "coverage_wrong", "depth_order_wrong", "highlight"];
// The stages timed, in pipeline order (load.js's STAGES; not imported, as load.js imports this file).
export const STAGES = ["world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"];

// A value from the file, short and as text, for a message.
function quote(v) {
  let s;
  try {
    s = JSON.stringify(v);
  } catch {
    s = String(v);
  }
  s = s === undefined ? String(v) : s;
  return s.length > 60 ? `${s.slice(0, 57)}…` : s;
}

const text = (v) => isStr(v) && v.length <= MOST_TEXT;
const nonNeg = (v) => isNum(v) && v >= 0;
const count = (v) => isInt(v) && v >= 0;
const pixel = (v) => isVec(v, 2) && v.every(isInt);

function needImage(name, at) {
  need(isStr(name) && IMAGE.test(name), `${WHERE}: ${at} must be a PNG file name of lower-case letters, digits and - (it is ${quote(name)}); the viewer reads no other file`);
  return name;
}

function checkReference(r) {
  const at = "reference";
  need(isObj(r), `${WHERE}: ${at} must be an object`);
  const method = own(r, "method"), rays = own(r, "rays_per_pixel"), seconds = own(r, "seconds");
  need(text(method), `${WHERE}: ${at}.method must be text`);
  need(isInt(rays) && rays > 0, `${WHERE}: ${at}.rays_per_pixel must be a whole number, 1 or more (it is ${quote(rays)})`);
  need(nonNeg(seconds), `${WHERE}: ${at}.seconds must be a number, 0 or more (it is ${quote(seconds)})`);
  return { method, rays, seconds, image: needImage(own(r, "image"), `${at}.image`) };
}

// The baseline's knobs: { knob: value }, kept in the file's order.
function checkBaseline(b) {
  need(isObj(b), `${WHERE}: baseline must be an object of knob: value`);
  return Object.keys(b).map((knob) => {
    const v = b[knob];
    need(KNOB.test(knob), `${WHERE}: baseline has a knob named ${quote(knob)}; knob names are lower-case words`);
    need(text(v) || isNum(v), `${WHERE}: baseline.${knob} must be text or a number (it is ${quote(v)})`);
    return { knob, value: v };
  });
}

function checkMetrics(m) {
  if (m === undefined) return {};
  need(isObj(m), `${WHERE}: metrics must be an object of name: what it means`);
  const out = {};
  for (const key of METRICS) {
    const v = own(m, key);
    need(v === undefined || text(v), `${WHERE}: metrics.${key} must be text`);
    if (v !== undefined) out[key] = v;
  }
  return out;
}

// A time's spread, [low, high] in ms, around its median (null when there is no median); a
// total's low end must be above 0, as the total is (the time axis is logarithmic).
function checkRange(r, median, at, positive = false) {
  need(isVec(r, 2) && r.every(nonNeg) && r[0] <= r[1] && (!positive || r[0] > 0),
    `${at} must be [low, high], two numbers ${positive ? "above 0" : "0 or more"} with low first (it is ${quote(r)}); run pipetrace bench --accuracy again`);
  need(median === null || (r[0] <= median && median <= r[1]),
    `${at} is ${quote(r)}, which does not hold the median ${quote(median)}; the median lies within its spread`);
  return [r[0], r[1]];
}

// time_ms (the medians) and time_range_ms (their spreads) of a setting or of the
// baseline timed last: the total is needed in both, a stage's time may be missing, and a stage's
// range is checked only against a median that is there.
function checkTime(owner, at) {
  const t = own(owner, "time_ms"), r = own(owner, "time_range_ms");
  need(isObj(t), `${at}.time_ms must be an object`);
  need(isObj(r), `${at}.time_range_ms must be an object of [low, high] per time (pipetrace_accuracy 2 writes one)`);
  const total = own(t, "total");
  need(isNum(total) && total > 0, `${at}.time_ms.total must be a number above 0 (it is ${quote(total)})`);
  const stages = {}, ranges = {};
  for (const s of STAGES) {
    const v = own(t, s), range = own(r, s);
    need(v === undefined || nonNeg(v), `${at}.time_ms.${s} must be a number, 0 or more (it is ${quote(v)})`);
    stages[s] = v === undefined ? null : v;
    ranges[s] = range === undefined ? null : checkRange(range, stages[s], `${at}.time_range_ms.${s}`);
  }
  need(own(r, "total") !== undefined, `${at}.time_range_ms.total is missing: every time needs its spread`);
  return { total, stages, range: checkRange(own(r, "total"), total, `${at}.time_range_ms.total`, true), ranges };
}

// How the times were taken: every field may be missing, those present have their type.
function checkTiming(t) {
  if (t === undefined) return {};
  need(isObj(t), `${WHERE}: timing must be an object (method, runs, warmups, threads, buffers, order)`);
  const out = {};
  for (const key of ["method", "buffers", "order"]) {
    const v = own(t, key);
    need(v === undefined || text(v), `${WHERE}: timing.${key} must be text (it is ${quote(v)})`);
    if (v !== undefined) out[key] = v;
  }
  for (const [key, least] of [["runs", 1], ["warmups", 0], ["threads", 1]]) {
    const v = own(t, key);
    need(v === undefined || (isInt(v) && v >= least), `${WHERE}: timing.${key} must be a whole number, ${least} or more (it is ${quote(v)})`);
    if (v !== undefined) out[key] = v;
  }
  return out;
}

function checkError(e, at) {
  need(isObj(e), `${at}.error must be an object`);
  const rmse = own(e, "rmse"), max = own(e, "max");
  need(isVec(rmse, 3) && rmse.every(nonNeg), `${at}.error.rmse must be 3 numbers (R, G, B), 0 or more (it is ${quote(rmse)})`);
  need(isVec(max, 3) && max.every(nonNeg), `${at}.error.max must be 3 numbers (R, G, B), 0 or more (it is ${quote(max)})`);
  const out = { rmse: [...rmse], max: [...max] };
  for (const key of ["rmse_mean", "max_mean"]) {
    const v = own(e, key);
    need(nonNeg(v), `${at}.error.${key} must be a number, 0 or more (it is ${quote(v)})`);
    out[key] = v;
  }
  for (const key of ["coverage_wrong", "depth_order_wrong"]) {
    const v = own(e, key);
    need(count(v), `${at}.error.${key} must be a whole number of pixels, 0 or more (it is ${quote(v)})`);
    out[key] = v;
  }
  const h = own(e, "highlight");
  need(isObj(h), `${at}.error.highlight must be an object`);
  out.highlight = {};
  for (const key of ["reference", "rendered", "difference"]) {
    const v = own(h, key);
    need(isNum(v), `${at}.error.highlight.${key} must be a number (it is ${quote(v)})`);
    out.highlight[key] = v;
  }
  for (const key of ["reference_at", "rendered_at"]) {
    const v = own(h, key);
    need(pixel(v), `${at}.error.highlight.${key} must be a pixel [i, j] (it is ${quote(v)})`);
    out.highlight[key] = [...v];
  }
  return out;
}

function checkSetting(s, k) {
  const at = `${WHERE}: settings[${k}]`;
  need(isObj(s), `${at} is not an object`);
  const id = own(s, "id"), knob = own(s, "knob"), value = own(s, "value"), baseline = own(s, "baseline");
  need(isStr(id) && SETTING_ID.test(id), `${at}.id must be lower-case letters, digits and - (it is ${quote(id)})`);
  need(isStr(knob) && KNOB.test(knob), `${at}.knob must be a lower-case word such as shading (it is ${quote(knob)})`);
  need(text(value) || isNum(value), `${at}.value must be text or a number (it is ${quote(value)})`);
  need(typeof baseline === "boolean", `${at}.baseline must be true or false`);
  need(baseline === (knob === "baseline"), `${at}: baseline is ${baseline} but knob is ${quote(knob)}; the baseline row, and only it, has knob "baseline"`);
  const polygons = own(s, "polygons");
  need(count(polygons), `${at}.polygons must be a whole number, 0 or more (it is ${quote(polygons)})`);
  const pareto = own(s, "pareto");
  need(typeof pareto === "boolean", `${at}.pareto must be true or false`);
  return {
    id, knob, value, baseline, polygons, pareto,
    time: checkTime(s, at),
    error: checkError(own(s, "error"), at),
    image: needImage(own(s, "image"), `settings[${k}].image`),
    errorImage: needImage(own(s, "error_image"), `settings[${k}].error_image`),
  };
}

// The baseline timed again after every other setting (the noise floor); null when not given.
function checkLast(b) {
  if (b === undefined) return null;
  const at = `${WHERE}: baseline_timed_last`;
  need(isObj(b), `${at} must be an object with time_ms and time_range_ms`);
  return checkTime(b, at);
}

export function checkAccuracy(a) {
  need(isObj(a), `${WHERE}: not a JSON object`);
  const version = own(a, "pipetrace_accuracy");
  need(version !== 1, `${WHERE}: pipetrace_accuracy is 1, a study made by an older pipetrace (it has no spreads of the runs); ` +
    "run pipetrace bench --accuracy again to make one the viewer reads");
  need(version === 2, `${WHERE}: not a pipetrace accuracy study of format version 2 (pipetrace_accuracy is ${quote(version)}); ` +
    "run pipetrace bench --accuracy again");
  const scene = own(a, "scene_file");
  need(text(scene), `${WHERE}: scene_file must be text`);
  const image = own(a, "image");
  need(isObj(image) && isInt(image.width) && isInt(image.height) && image.width > 0 && image.height > 0 && image.width * image.height <= 67108864,
    `${WHERE}: image.width and image.height must be positive whole numbers`);
  const runs = own(a, "runs");
  need(isInt(runs) && runs > 0, `${WHERE}: runs must be a whole number, 1 or more (it is ${quote(runs)})`);
  const list = own(a, "settings");
  need(Array.isArray(list) && list.length > 0, `${WHERE}: settings must be a list of at least one setting`);
  need(list.length <= MOST_SETTINGS, `${WHERE}: ${list.length} settings is more than the viewer shows`);
  const settings = list.map(checkSetting);
  const seen = new Set();
  settings.forEach((s, k) => {
    need(!seen.has(s.id), `${WHERE}: settings[${k}].id ${quote(s.id)} is used twice; each setting has its own id`);
    seen.add(s.id);
  });
  need(settings.filter((s) => s.baseline).length <= 1, `${WHERE}: more than one setting is the baseline`);
  return {
    sceneFile: scene, width: image.width, height: image.height, runs,
    reference: checkReference(own(a, "reference")),
    baseline: checkBaseline(own(a, "baseline")),
    metrics: checkMetrics(own(a, "metrics")),
    timing: checkTiming(own(a, "timing")),
    baselineLast: checkLast(own(a, "baseline_timed_last")),
    settings,
  };
}

// Is b faster than a, or as fast? Times are compared by their spreads, not their medians: b is
// faster only when its whole spread lies below a's, as fast when it is faster or the spreads
// meet. A median ahead inside the other's spread is noise, not a win.
export function compareTimes(b, a) {
  const faster = b.range[1] < a.range[0];
  return { faster, asFast: faster || (b.range[0] <= a.range[1] && a.range[0] <= b.range[1]) };
}

// The settings no other setting beats (one as fast and as right, and better in one: faster, or
// less error): what the pareto flags should say. Returns the ids of those whose flag disagrees.
export function paretoMismatches(settings) {
  const beats = (b, a) => {
    const { faster, asFast } = compareTimes(b.time, a.time);
    const ea = a.error.rmse_mean, eb = b.error.rmse_mean;
    return asFast && eb <= ea && (faster || eb < ea);
  };
  const beaten = (s) => settings.some((o) => o !== s && beats(o, s));
  return settings.filter((s) => s.pareto === beaten(s)).map((s) => s.id);
}
