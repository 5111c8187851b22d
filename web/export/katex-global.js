// KaTeX bundled into the exported file: the page may load nothing, so katex.js finds it here.
import katex from "katex";

globalThis.pipetraceKatex = katex;
