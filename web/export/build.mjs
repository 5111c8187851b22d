// Builds the template of `pipetrace export`: the viewer as one HTML file (its page, its scripts
// bundled by esbuild into one classic script, its styles and KaTeX's, KaTeX's fonts as data:
// URLs), with a marker where pipetrace puts the trace. The page then loads nothing: it opens
// from file:// with no server and no network.
//
//   node web/export/build.mjs OUT.html
//
// CMake runs it when the viewer's files change (web/CMakeLists.txt).
import { createHash } from "node:crypto";
import { readFileSync, writeFileSync, mkdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error("usage: node web/export/build.mjs OUT.html");
  process.exit(2);
}

let esbuild;
try {
  esbuild = await import("esbuild");
} catch {
  console.error("web/export/build.mjs: esbuild is not installed; run tools/deps (it runs npm ci in web/)");
  process.exit(1);
}

// Where pipetrace puts the trace (exactly once, before the script that reads it).
const MARKER = "<!--pipetrace:trace-->";

const common = { bundle: true, write: false, minify: true, logLevel: "error", absWorkingDir: join(here, "..") };
const [script, style] = await Promise.all([
  esbuild.build({ ...common, entryPoints: [join(here, "entry.js")], format: "iife", target: "es2022", charset: "utf8" }),
  // KaTeX's fonts in woff2 only, which every browser reads (below).
  esbuild.build({ ...common, entryPoints: [join(here, "viewer.css")], loader: { ".woff2": "dataurl" },
    external: ["*.woff", "*.ttf"], charset: "utf8" }),
]);
const js = script.outputFiles[0].text.trimEnd();
// KaTeX lists each font as woff2, woff and ttf. Chromium still asks for the other two (and the
// page's policy refuses them, with an error each), so they are taken out instead of tripling the
// file's size with fonts no browser of today needs.
const css = style.outputFiles[0].text.trimEnd().replace(/,url\(fonts\/KaTeX_[A-Za-z0-9_-]+\.(woff|ttf)\) format\("(woff|truetype)"\)/g, "");
if (css.includes("url(fonts/")) throw new Error("a KaTeX font is neither inlined nor taken out; see web/export/build.mjs");
// Both go inside the page: neither may close its element early.
for (const [what, text, tag] of [["script", js, "</script"], ["styles", css, "</style"]])
  if (text.toLowerCase().includes(tag)) throw new Error(`the bundled ${what} contain ${tag}, which would end the element`);

// The page's body is the viewer's own (web/app/index.html) without its module script.
const index = readFileSync(join(here, "../app/index.html"), "utf8");
const body = /<body>([\s\S]*)<\/body>/.exec(index)[1];

// Only the bundled script may run: the trace is a data block, and its text only ever reaches
// the page as text. Nothing is fetched: pictures are data: URLs inside the trace.
const hash = createHash("sha256").update(js).digest("base64");
const policy = ["default-src 'none'", `script-src 'sha256-${hash}'`, "style-src 'unsafe-inline'",
  "img-src data: blob:", "font-src data:", "base-uri 'none'", "form-action 'none'"].join("; ");

const page = `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="${policy}">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>pipetrace trace</title>
<style>${css}</style>
</head>
<body>${body}${MARKER}
<script>${js}</script>
</body>
</html>
`;
mkdirSync(dirname(out), { recursive: true });
writeFileSync(out, page);
