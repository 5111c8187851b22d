// Where the trace is and how its files are read. Only names the viewer builds itself, or names
// from the trace that match a strict pattern, are ever fetched, and only under the trace's folder.
import { TraceError, isObj, isStr, isInt, arr, own, need } from "./check.js";
import { checkAccuracy } from "./accuracy-check.js";
import { isEmbedded, embeddedBase, isEmbeddedURL, embeddedJSON, embeddedPicture } from "./embedded.js";

export const STAGES = ["world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"];

export const stageFile = (stage) => `${String(STAGES.indexOf(stage) + 1).padStart(2, "0")}-${stage}.json`;

const SNAPSHOT = /^07-depth\/[A-Za-z0-9_-]+\.png$/;
const FRAME = /^[A-Za-z0-9_-]+\.png$/;
const STAGE_PICTURE = /^0[2-8]-[a-z]+\/[A-Za-z0-9_-]+\.png$/;

// The trace folder: the one inside the page (an exported file), else #trace=<url or path
// relative to this page>, else the server's /trace/.
export function traceBase(hashTrace) {
  if (isEmbedded()) return embeddedBase();
  const base = new URL(hashTrace || "trace/", document.baseURI);
  if (!base.pathname.endsWith("/")) base.pathname += "/";
  base.search = "";
  base.hash = "";
  return base;
}

// A picture the trace names (a z-buffer snapshot or the frame), as a URL inside the trace
// folder, or null when the name is not one pipetrace writes.
export function pictureURL(base, name, kind) {
  const pattern = kind === "snapshot" ? SNAPSHOT : kind === "stage" ? STAGE_PICTURE : FRAME;
  if (!isStr(name) || !pattern.test(name)) return null;
  return isEmbeddedURL(base) ? embeddedPicture(new URL(name, base)) : new URL(name, base).href;
}

// Text of a URL. fetch() refuses file: URLs, so those go through XMLHttpRequest, which a
// browser started with --allow-file-access-from-files lets a file: page use.
async function getText(url) {
  if (url.protocol === "file:") {
    return new Promise((resolve, reject) => {
      const xhr = new XMLHttpRequest();
      xhr.open("GET", url.href);
      xhr.onload = () => (xhr.status === 0 || xhr.status === 200 ? resolve(xhr.responseText) : reject(new Error(`status ${xhr.status}`)));
      xhr.onerror = () => reject(new Error("the browser refused to read it (open it with --allow-file-access-from-files, see web/README.md)"));
      xhr.send();
    });
  }
  const res = await fetch(url, { cache: "no-store" });
  if (!res.ok) throw new Error(`HTTP ${res.status}`);
  return res.text();
}

export async function getJSON(base, name) {
  if (isEmbeddedURL(base)) {
    const value = embeddedJSON(new URL(name, base));
    if (value !== undefined) return value;
    const err = new TraceError(`${name}: not in this exported file; export the trace folder again`);
    err.missing = true;
    throw err;
  }
  let text;
  try {
    text = await getText(new URL(name, base));
  } catch (e) {
    const err = new TraceError(`${name}: missing or unreadable (${e.message}); is ${base.href} a finished trace, written by pipetrace trace?`);
    err.missing = true;
    throw err;
  }
  try {
    return JSON.parse(text);
  } catch (e) {
    throw new TraceError(`${name}: not valid JSON (${e.message}); trace the scene again`);
  }
}

// The manifest, checked enough that the rest of the viewer can rely on its shape.
function checkManifest(m) {
  need(isObj(m), "trace.json: not a JSON object");
  need(own(m, "pipetrace_trace") === 1, "trace.json: not a pipetrace trace of format version 1 (pipetrace_trace is not 1)");
  const image = own(m, "image");
  need(isObj(image) && isInt(image.width) && isInt(image.height) && image.width > 0 && image.height > 0,
    "trace.json: image.width and image.height must be positive whole numbers");
  need(image.width * image.height <= 67108864, "trace.json: the image is larger than pipetrace allows");
  need(Array.isArray(own(m, "stages")), "trace.json: stages must be a list");
  need(isObj(own(m, "plan")) && Array.isArray(own(m.plan, "stages")), "trace.json: plan.stages must be a list");
}

// Everything the viewer shows: the manifest and each traced stage file. A stage file that is
// missing or broken is reported on its own stage; a broken manifest stops everything.
export async function loadTrace(base, manifestRead) {
  const manifest = manifestRead === undefined ? await getJSON(base, "trace.json") : manifestRead;
  checkManifest(manifest);
  const files = {};
  const errors = {};
  await Promise.all(STAGES.map(async (stage) => {
    const entry = arr(manifest.stages).find((s) => isObj(s) && s.stage === stage);
    if (!entry || entry.traced !== true) return;
    try {
      const data = await getJSON(base, stageFile(stage));
      need(isObj(data), `${stageFile(stage)}: not a JSON object`);
      need(Array.isArray(own(data, "records")), `${stageFile(stage)}: records must be a list`);
      need(data.stage === stage, `${stageFile(stage)}: its stage is not "${stage}"`);
      files[stage] = data;
    } catch (e) {
      if (!(e instanceof TraceError)) throw e;
      errors[stage] = e.message;
    }
  }));
  return { base, manifest, files, errors, W: manifest.image.width, H: manifest.image.height };
}

// --- an animation: animation.json and one trace folder per frame (pipetrace trace --frames) ---

const FRAME_DIR = /^frame-[0-9]{4,}$/;
const DECISIONS = ["accept", "reject", "clip"];
const MOST_FRAMES = 10000;
const MOST_OBJECTS = 10000;

// A value from the file, short and as text, for a message.
const quote = (v) => {
  let s;
  try {
    s = JSON.stringify(v);
  } catch {
    s = String(v);
  }
  s = s === undefined ? String(v) : s;
  return s.length > 80 ? `${s.slice(0, 77)}…` : s;
};

// animation.json, checked as untrusted: every field the viewer uses has the type pipetrace
// writes, every frame folder is named frame-NNNN after its own frame number, frames go up.
// Anything else refuses the whole file, so no folder it names is ever read.
export function checkAnimation(a) {
  const where = "animation.json";
  need(isObj(a), `${where}: not a JSON object`);
  need(own(a, "pipetrace_animation") === 1, `${where}: not a pipetrace animation of format version 1 (pipetrace_animation is not 1)`);
  const fps = own(a, "fps");
  need(typeof fps === "number" && Number.isFinite(fps) && fps > 0, `${where}: fps must be a positive number`);
  const frames = own(a, "frames");
  need(Array.isArray(frames) && frames.length > 0, `${where}: frames must be a list of at least one frame`);
  need(frames.length <= MOST_FRAMES, `${where}: ${frames.length} frames is more than pipetrace writes`);
  const out = [];
  frames.forEach((e, k) => {
    const at = `${where}: frames[${k}]`;
    need(isObj(e), `${at} is not an object`);
    const frame = own(e, "frame"), t = own(e, "t"), dir = own(e, "trace"), objects = own(e, "objects");
    need(isInt(frame) && frame >= 0, `${at}.frame must be a whole number, 0 or more (it is ${quote(frame)})`);
    need(typeof t === "number" && Number.isFinite(t) && t >= 0, `${at}.t must be a number, 0 or more (it is ${quote(t)})`);
    need(isStr(dir) && FRAME_DIR.test(dir), `${at}.trace must be a frame folder named frame-NNNN (it is ${quote(dir)}); the viewer reads no other folder`);
    need(dir === `frame-${String(frame).padStart(4, "0")}`, `${at}.trace is ${quote(dir)}, which is not frame ${frame}'s folder`);
    need(!out.length || frame > out.at(-1).frame, `${at}.frame is ${frame}: the frames must be listed in order, each once`);
    need(Array.isArray(objects) && objects.length <= MOST_OBJECTS && objects.every((d) => DECISIONS.includes(d)),
      `${at}.objects must be a list of accept, reject or clip (one per object)`);
    out.push({ frame, t, trace: dir, objects: [...objects] });
  });
  const scene = own(a, "scene_file");
  return { fps, sceneFile: isStr(scene) ? scene : "", frames: out };
}

// The folder given: a trace (trace.json), an animation (animation.json, tried when there is no
// trace.json) or an accuracy study (accuracy.json, tried last). { trace },
// { animation: { base, fps, sceneFile, frames } } or { accuracy: { base, ...checkAccuracy } }.
export async function loadLocation(base) {
  let manifest;
  try {
    manifest = await getJSON(base, "trace.json");
  } catch (e) {
    if (!(e instanceof TraceError) || !e.missing) throw e;
    let index;
    try {
      index = await getJSON(base, "animation.json");
    } catch (e2) {
      if (!(e2 instanceof TraceError) || !e2.missing) throw e2;
      let study;
      try {
        study = await getJSON(base, "accuracy.json");
      } catch (e3) {
        if (!(e3 instanceof TraceError) || !e3.missing) throw e3;
        throw new TraceError(`neither trace.json nor animation.json nor accuracy.json could be read at ${base.href} (${e.message.replace(/;.*$/, "")}); ` +
          "give the folder written by pipetrace trace SCENE -o DIR (with --frames for an animation) or by pipetrace bench --accuracy SCENE -o DIR");
      }
      return { accuracy: { base, ...checkAccuracy(study) } };
    }
    return { animation: { base, ...checkAnimation(index) } };
  }
  return { trace: await loadTrace(base, manifest) };
}

// The trace folder of one frame the animation lists (never a name from anywhere else).
export function frameBase(animation, frame) {
  const entry = animation.frames.find((f) => f.frame === frame);
  if (!entry || !FRAME_DIR.test(entry.trace)) return null;
  return new URL(`${entry.trace}/`, animation.base);
}
