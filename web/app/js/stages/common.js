// Small pieces the stage views share.
import { el } from "../dom.js";
import { isInt, arr } from "../check.js";

export function objectName(trace, id) {
  return isInt(id) && id >= 0 && id < trace.names.length ? trace.names[id] : "";
}

// "3 cube": an object's index and its name, the name as text.
export function objectCell(trace, id) {
  return el("span", { class: "obj" }, isInt(id) ? String(id) : "—", " ", el("span", { class: "obj-name" }, objectName(trace, id)));
}

// A word the trace uses for an outcome, shown as text with a colour for the known ones.
export function verdictCell(v) {
  const known = ["visible", "culled", "kept", "accept", "reject", "clipped", "clipped away", "rejected"];
  const text = typeof v === "string" ? v : v === true ? "kept" : v === false ? "rejected" : "—";
  const cls = known.includes(text) ? `verdict v-${text.replace(" ", "-")}` : "verdict";
  return el("span", { class: cls }, text);
}

export function section(title, ...children) {
  return el("section", { class: "block" }, el("h3", {}, title), ...children);
}

// The records whose "polygon" is a whole number, in order.
export function byPolygon(records) {
  return arr(records).filter((r) => r && isInt(r.polygon));
}
