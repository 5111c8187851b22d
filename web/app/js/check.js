// A trace is untrusted input: these tests say whether a value has the type pipetrace writes,
// and the accessors give a safe stand-in when it does not.

export class TraceError extends Error {}

export const isNum = (v) => typeof v === "number" && Number.isFinite(v);
export const isInt = (v) => Number.isInteger(v);
export const isObj = (v) => v !== null && typeof v === "object" && !Array.isArray(v);
export const isStr = (v) => typeof v === "string";
export const isVec = (v, n) => Array.isArray(v) && (n === undefined || v.length === n) && v.every(isNum);
export const isMat = (v, rows, cols) => Array.isArray(v) && v.length === rows && v.every((r) => isVec(r, cols));

export const arr = (v) => (Array.isArray(v) ? v : []);
export const obj = (v) => (isObj(v) ? v : {});
export const str = (v) => (isStr(v) ? v : "");

// The value at obj[key] if it is an own property: never a prototype's (a trace may say "__proto__").
export function own(o, key) {
  return isObj(o) && Object.prototype.hasOwnProperty.call(o, key) ? o[key] : undefined;
}

export function need(ok, message) {
  if (!ok) throw new TraceError(message);
}

// pixel [i, j] of a record, or null.
export function pixelOf(rec) {
  const p = own(rec, "pixel");
  return isVec(p, 2) && p.every(isInt) ? p : null;
}

// The trace's pixel window [x0, y0, x1, y1], or null when it has none ("all").
export function windowOf(manifest) {
  const w = own(own(manifest, "trace_filter"), "window");
  return isVec(w, 4) && w.every(isInt) ? w : null;
}

export function inWindow(w, i, j) {
  return w !== null && i >= w[0] && j >= w[1] && i < w[2] && j < w[3];
}
