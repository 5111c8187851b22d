// "Why": pipetrace explain's answers for the selected polygon and pixel, in the viewer. The
// answers are explain's own (one place for its rules): asked of `pipetrace view`'s server
// (/explain/polygon/N, /explain/pixel/I,J), or, in an exported file, carried in it for each
// polygon. Opened as a file from a folder, there is no one to ask: the panel says what to run.
import { el, clear, note, code } from "./dom.js";
import { arr, isObj, isStr, isInt, own } from "./check.js";
import { isEmbeddedURL, embeddedAnswers } from "./embedded.js";
import { show } from "./about.js";

const cache = new Map();

// The answer to one question, or { unavailable: why }.
async function ask(trace, kind, arg) {
  const key = `${kind}/${arg}`;
  if (cache.has(key)) return cache.get(key);
  let answer;
  if (isEmbeddedURL(trace.base)) {
    const polygons = embeddedAnswers();
    answer = kind === "polygon" && isObj(own(polygons.polygons, arg)) ? polygons.polygons[arg]
      : { unavailable: kind === "pixel" ? "this exported file carries no answers for pixels" : polygons.why || `no answer for polygon ${arg} in this file` };
  } else if (location.protocol !== "http:") {
    answer = { unavailable: "no server to ask (the page was opened as a file)" };
  } else if (trace.base.href !== new URL("trace/", document.baseURI).href) {
    answer = { unavailable: "the server explains only the trace it serves (not an animation's frames)" };
  } else {
    try {
      const res = await fetch(new URL(`explain/${key}`, document.baseURI), { cache: "no-store" });
      const body = await res.json();
      answer = res.ok && isObj(body) ? body : { unavailable: isObj(body) && isStr(body.error) ? body.error : `the server answered ${res.status}` };
      if (res.status === 422) cache.set(key, answer);  // explain's own refusal stands
    } catch (e) {
      answer = { unavailable: `the server could not be asked (${e.message})` };
    }
    if (!answer.unavailable) cache.set(key, answer);
    return answer;
  }
  if (isObj(answer) && isStr(answer.error)) answer = { unavailable: answer.error };
  cache.set(key, answer);
  return answer;
}

// One step of a polygon's chain: its stage and equation, then each of its fields.
function step(s) {
  const fields = Object.keys(s).filter((k) => k !== "stage" && k !== "eq");
  return el("li", { "data-stage": String(s.stage) }, el("strong", {}, String(s.stage)), " ", el("span", { class: "chip" }, Array.isArray(s.eq) ? s.eq.join(", ") : String(s.eq)),
    el("dl", { class: "kv" }, fields.map((k) => [el("dt", {}, k), el("dd", {}, show(s[k]))])));
}

function polygonAnswer(a) {
  return [el("p", { class: "why-verdict", id: "why-polygon" }, el("strong", {}, String(a.verdict))),
    el("ol", { class: "why-steps" }, arr(a.steps).filter(isObj).map(step))];
}

function pixelAnswer(a) {
  const near = arr(a.near).filter(isObj);
  return [el("p", { class: "why-verdict", id: "why-pixel" }, el("strong", {}, String(a.verdict))),
    isStr(a.replayed) ? note("note", a.replayed) : null,
    near.length ? el("ul", { class: "why-near" }, near.map((n) => el("li", {}, `polygon ${n.polygon}: `, String(n.why)))) : null];
}

const unavailable = (what, why, command) => note("warn", `${what}: ${why}. Run `, code(command), ".");

export function createWhy({ trace }) {
  const node = el("div", {}, el("h2", {}, "Why (pipetrace explain)"));
  const body = el("div", { id: "why" });
  node.append(body);
  let token = 0;
  let shown = "";
  return {
    node,
    async update(state) {
      const polygon = isInt(state.polygon) && state.polygon >= 0 ? state.polygon : null;
      const pixel = state.pixel || null;
      const key = `${polygon}|${pixel}`;
      if (key === shown) return;
      shown = key;
      const mine = ++token;
      const parts = [];
      if (polygon === null && !pixel) {
        clear(body).append(note("note", "Select a polygon (any stage) or a pixel to see why it is drawn, or not, step by step."));
        return;
      }
      const [p, q] = await Promise.all([polygon === null ? null : ask(trace, "polygon", polygon), pixel ? ask(trace, "pixel", pixel.join(",")) : null]);
      if (mine !== token) return;
      if (p) parts.push(p.unavailable ? unavailable(`Polygon ${polygon}`, p.unavailable, `pipetrace explain DIR --polygon ${polygon}`) : polygonAnswer(p));
      if (q) parts.push(q.unavailable ? unavailable(`Pixel (${pixel.join(", ")})`, q.unavailable, `pipetrace explain DIR --pixel ${pixel.join(",")}`) : pixelAnswer(q));
      clear(body).append(...parts.flat().filter(Boolean));
    },
  };
}
