// A trace carried inside the page (pipetrace export DIR FILE.html): its files are read from the
// page's data block instead of a folder. The block is written by pipetrace, but the file may have
// been edited since: it is checked like a folder's files are (load.js checks what it reads).
import { isObj, isStr, own, arr } from "./check.js";

// The base of the embedded trace's file names: new URL(name, base) works as for a folder.
const SCHEME = "pipetrace-embedded:";
const BASE = `${SCHEME}/trace/`;

let read = false;
let block = null;

// The data block, parsed once, or null when the page is the served viewer. A block that is not
// what pipetrace writes is an error the caller shows.
function embedded() {
  if (read) return block;
  read = true;
  const node = document.getElementById("pipetrace-embedded");
  if (!node) return null;
  let data;
  try {
    data = JSON.parse(node.textContent);
  } catch (e) {
    throw new Error(`the trace inside this file is not valid JSON (${e.message}); export the trace again`);
  }
  if (!isObj(data) || own(data, "pipetrace_export") !== 1 || !isObj(own(data, "files")) || !isObj(own(data, "pictures")))
    throw new Error("the trace inside this file is not one pipetrace export writes (format version 1); export the trace again");
  block = data;
  return block;
}

export const isEmbedded = () => embedded() !== null;
export const embeddedBase = () => new URL(BASE);
const nameIn = (url) => (url.protocol === SCHEME && url.pathname.startsWith("/trace/") ? url.pathname.slice(7) : null);
export const isEmbeddedURL = (url) => url.protocol === SCHEME;

// A JSON file of the embedded trace (its parsed value), or undefined when the file did not
// have it.
export function embeddedJSON(url) {
  const name = nameIn(url);
  return name === null ? undefined : own(embedded().files, name);
}

// A picture of the embedded trace as a data: URL, or null when the file does not hold it.
export function embeddedPicture(url) {
  const name = nameIn(url);
  const src = name === null ? undefined : own(embedded().pictures, name);
  return isStr(src) && /^data:image\/png;base64,[A-Za-z0-9+/=]*$/.test(src) ? src : null;
}

// Whether export left this picture out to keep the file within its size limit.
export function leftOut(name) {
  return isEmbedded() && arr(own(block, "left_out")).includes(name);
}

// explain --polygon's answers the file carries: { polygons: { N: answer } } or { why }.
export function embeddedAnswers() {
  const a = own(block, "explain");
  return isObj(a) ? a : { why: "this exported file carries no answers" };
}

// What the page says about where the trace came from: the folder pipetrace exported, its size
// limit, and how many pictures were left out.
export function embeddedSummary() {
  const source = own(block, "source"), limit = own(block, "limit_bytes");
  const missing = arr(own(block, "left_out")).length;
  return `exported from ${isStr(source) ? source : "a trace folder"}` +
    (missing ? ` · ${missing} picture${missing === 1 ? "" : "s"} left out to keep it under ${Number.isFinite(limit) ? Math.round(limit / 1048576) : "?"} MB` : "");
}
