// "About this trace": the manifest's conventions, defaults, overrides, filter and plan effects,
// as nested lists of text (every string from the trace is shown as text, never as markup).
import { el } from "./dom.js";
import { isObj, own, arr } from "./check.js";
import { fmt } from "./format.js";

export function show(v, depth = 0) {
  if (typeof v === "number") return el("span", { class: "num", title: String(v) }, fmt(v));
  if (typeof v === "string" || typeof v === "boolean" || v === null) return el("span", {}, String(v));
  if (depth > 4) return el("span", { class: "muted" }, "…");
  if (Array.isArray(v)) {
    if (v.every((x) => typeof x !== "object" || x === null)) return el("span", {}, v.map((x, k) => [k ? ", " : "", show(x, depth + 1)]));
    return el("ul", {}, v.map((x) => el("li", {}, show(x, depth + 1))));
  }
  if (isObj(v)) {
    const keys = Object.keys(v);
    if (!keys.length) return el("span", { class: "muted" }, "none");
    return el("dl", { class: "kv" }, keys.map((k) => [el("dt", {}, k), el("dd", {}, show(v[k], depth + 1))]));
  }
  return el("span", {}, "");
}

export function aboutTrace(manifest) {
  const part = (title, key) => (own(manifest, key) === undefined ? null : [el("h4", {}, title), show(manifest[key])]);
  const effects = arr(own(own(manifest, "plan"), "effects")).filter(isObj);
  return el("details", { class: "about" }, el("summary", {}, "About this trace: conventions, defaults, overrides, filter, plan"),
    part("Conventions", "conventions"),
    part("Defaults the scene left out", "defaults_applied"),
    part("Overrides from the command line", "overrides"),
    part("Trace filter", "trace_filter"),
    effects.length ? [el("h4", {}, "Plan: effects"), el("ul", {}, effects.map((e) => el("li", {}, el("strong", {}, String(e.effect)), e.on === true ? " on: " : " off: ",
      Array.isArray(e.why) ? e.why.map(String).join("; ") : String(e.why ?? ""))))] : null,
    own(own(manifest, "plan"), "objects") ? [el("h4", {}, "Plan: objects (E12)"), show(manifest.plan.objects)] : null);
}
