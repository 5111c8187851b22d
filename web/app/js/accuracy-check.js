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

function checkTime(t, at) {
  need(isObj(t), `${at}.time_ms must be an object`);
  const total = own(t, "total");
  need(isNum(total) && total > 0, `${at}.time_ms.total must be a number above 0 (it is ${quote(total)})`);
  const stages = {};
  for (const s of STAGES) {
    const v = own(t, s);
    need(v === undefined || nonNeg(v), `${at}.time_ms.${s} must be a number, 0 or more (it is ${quote(v)})`);
    stages[s] = v === undefined ? null : v;
  }
  return { total, stages };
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
    time: checkTime(own(s, "time_ms"), at),
    error: checkError(own(s, "error"), at),
    image: needImage(own(s, "image"), `settings[${k}].image`),
    errorImage: needImage(own(s, "error_image"), `settings[${k}].error_image`),
  };
}

export function checkAccuracy(a) {
  need(isObj(a), `${WHERE}: not a JSON object`);
  need(own(a, "pipetrace_accuracy") === 1, `${WHERE}: not a pipetrace accuracy study of format version 1 (pipetrace_accuracy is not 1)`);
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
    settings,
  };
}

// The settings no other setting beats on both time and error (one at least as good on both and
// better on one): what the pareto flags should say. Returns the ids of those whose flag disagrees.
export function paretoMismatches(settings) {
  const beaten = (s) => settings.some((o) => o !== s && o.time.total <= s.time.total && o.error.rmse_mean <= s.error.rmse_mean &&
    (o.time.total < s.time.total || o.error.rmse_mean < s.error.rmse_mean));
  return settings.filter((s) => s.pareto === beaten(s)).map((s) => s.id);
}
