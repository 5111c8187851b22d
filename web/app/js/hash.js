// The view's address: #stage=clip&polygon=4&plane=left&crossing=0, #pixel=12,7, #trace=URL,
// #compare=URL (a second trace to compare with), and for an animation #frame=6&stage=clip&polygon=6. Reading it back restores the view, so a teacher
// can send a link to one step.

const INTS = ["polygon", "vertex", "object", "scanline", "crossing", "corner", "snap", "zoom"];
const NAMES = { stage: /^[a-z]{2,8}$/, plane: /^[a-z]{2,8}$/, table: /^[a-z]{2,12}$/ };

export function readHash(hash = location.hash) {
  const params = new URLSearchParams(hash.replace(/^#/, ""));
  const state = {};
  for (const key of INTS) {
    const v = params.get(key);
    if (v !== null && /^-?[0-9]{1,9}$/.test(v)) state[key] = Number(v);
  }
  for (const [key, pattern] of Object.entries(NAMES)) {
    const v = params.get(key);
    if (v !== null && pattern.test(v)) state[key] = v;
  }
  const frame = params.get("frame");
  if (frame !== null && /^[0-9]{1,9}$/.test(frame)) state.frame = Number(frame);
  const px = /^([0-9]{1,5}),([0-9]{1,5})$/.exec(params.get("pixel") || "");
  if (px) state.pixel = [Number(px[1]), Number(px[2])];
  if (params.get("trace")) state.trace = params.get("trace");
  if (params.get("compare")) state.compare = params.get("compare");
  return state;
}

export function writeHash(state) {
  const params = new URLSearchParams();
  if (state.trace) params.set("trace", state.trace);
  if (state.compare) params.set("compare", state.compare);
  if (state.frame !== undefined) params.set("frame", String(state.frame));
  if (state.stage) params.set("stage", state.stage);
  for (const key of [...INTS, "plane", "table"]) if (state[key] !== undefined) params.set(key, String(state[key]));
  if (state.pixel) params.set("pixel", state.pixel.join(","));
  // Commas, slashes and colons read better unescaped, and URLSearchParams reads them back.
  const text = params.toString().replace(/%2C/g, ",").replace(/%2F/g, "/").replace(/%3A/g, ":");
  history.replaceState(null, "", `#${text}`);
  return text;
}
