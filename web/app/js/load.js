// Where the trace is and how its files are read. Only names the viewer builds itself, or names
// from the trace that match a strict pattern, are ever fetched, and only under the trace's folder.
import { TraceError, isObj, isStr, isInt, arr, own, need } from "./check.js";

export const STAGES = ["world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"];

export const stageFile = (stage) => `${String(STAGES.indexOf(stage) + 1).padStart(2, "0")}-${stage}.json`;

const SNAPSHOT = /^07-depth\/[A-Za-z0-9_-]+\.png$/;
const FRAME = /^[A-Za-z0-9_-]+\.png$/;

// The trace folder: #trace=<url or path relative to this page>, else the server's /trace/.
export function traceBase(hashTrace) {
  const base = new URL(hashTrace || "trace/", document.baseURI);
  if (!base.pathname.endsWith("/")) base.pathname += "/";
  base.search = "";
  base.hash = "";
  return base;
}

// A picture the trace names (a z-buffer snapshot or the frame), as a URL inside the trace
// folder, or null when the name is not one pipetrace writes.
export function pictureURL(base, name, kind) {
  const pattern = kind === "snapshot" ? SNAPSHOT : FRAME;
  return isStr(name) && pattern.test(name) ? new URL(name, base).href : null;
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
  let text;
  try {
    text = await getText(new URL(name, base));
  } catch (e) {
    throw new TraceError(`${name}: missing or unreadable (${e.message}); is ${base.href} a finished trace, written by pipetrace trace?`);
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
export async function loadTrace(base) {
  const manifest = await getJSON(base, "trace.json");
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
