// KaTeX, loaded once: from pipetrace view's /vendor/katex/, from web/node_modules when the
// page is opened as a file, or from the exported file's own script. Without it, equations are
// shown as their TeX source.
import { el } from "./dom.js";

let katex = null;

export async function loadKatex() {
  // An exported file carries KaTeX and its styles itself (web/export/).
  if (globalThis.pipetraceKatex) {
    katex = globalThis.pipetraceKatex;
    return true;
  }
  const root = location.protocol === "file:" ? "../node_modules/katex/dist/" : "vendor/katex/";
  document.head.append(el("link", { rel: "stylesheet", href: new URL(`${root}katex.min.css`, document.baseURI).href }));
  try {
    katex = (await import(new URL(`${root}katex.mjs`, document.baseURI).href)).default;
  } catch {
    katex = null;
  }
  return katex !== null;
}

// A formula. `source` is built by the viewer from its own templates and numbers it formatted.
export function math(source, display = false) {
  const node = el(display ? "div" : "span", { class: display ? "math display" : "math" });
  if (katex) {
    try {
      katex.render(source, node, { displayMode: display, throwOnError: false, trust: false, strict: "ignore", output: "htmlAndMathml" });
      return node;
    } catch {
      // fall through to the source
    }
  }
  node.append(el("code", {}, source));
  return node;
}
