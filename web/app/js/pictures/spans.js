// The spans of 06-raster.json over the pixel grid: each span [xstart, xend) on its scanline
// y = j + 1/2, the pixels it covers (E17), and every pixel centre as a dot. Zoomable; a click
// picks a pixel (and the span there).
import { el, note } from "../dom.js";
import { arr, isObj, isInt, isNum, isVec, windowOf } from "../check.js";
import { hue } from "./screen.js";

const MIN = 1;

export function spanPicture({ trace, select }) {
  const { W, H } = trace;
  if (!trace.files.raster) return { node: note("warn", "No span picture: the raster stage is not in this trace."), update() {} };
  const spans = arr(trace.files.raster.records).filter((r) => isObj(r) && isInt(r.polygon) && isInt(r.scanline) && isNum(r.xstart) && isNum(r.xend));
  const outlines = arr(trace.files.screen && trace.files.screen.records).filter((r) => isObj(r) && isInt(r.polygon))
    .map((r) => ({ polygon: r.polygon, pts: arr(r.vertices).map((v) => (isObj(v) && isVec(v.pixel, 2) ? v.pixel : null)).filter(Boolean) }));
  // Zoom: screen pixels per image pixel, keeping the canvas within what browsers draw.
  const MAX = Math.max(MIN, Math.min(48, Math.floor(16000 / Math.max(W, H))));
  const fit = Math.max(MIN, Math.min(MAX, Math.floor(540 / W)));
  const canvas = el("canvas", { class: "spans", tabindex: "-1" });
  const scroller = el("div", { class: "scroller" }, canvas);
  let state = {};
  let s = fit;

  const zoomButton = (text, label, f) => {
    const b = el("button", { type: "button", "aria-label": label, "data-focus": `zoom-${label}` }, text);
    b.addEventListener("click", () => select({ zoom: f() }));
    return b;
  };
  const zoomText = el("span", { class: "muted" });
  const node = el("div", {},
    el("h2", {}, "Spans over the pixel grid"),
    el("div", { class: "toolbar" }, zoomButton("−", "zoom out", () => Math.max(MIN, Math.round(s / 1.5))),
      zoomButton("+", "zoom in", () => Math.min(MAX, Math.round(s * 1.5) + 1)), zoomButton("fit", "fit", () => undefined), zoomText),
    scroller,
    el("p", { class: "note" }, "Dots are pixel centres (i + ½, j + ½); a line is a span [xstart, xend) on its scanline; shaded squares are the pixels it covers; the dashed frame is the trace's --window. Click a pixel to see its history."));

  canvas.addEventListener("click", (e) => {
    const box = canvas.getBoundingClientRect();
    const i = Math.floor((e.clientX - box.left) / s), j = Math.floor((e.clientY - box.top) / s);
    if (i < 0 || j < 0 || i >= W || j >= H) return;
    const here = spans.filter((r) => r.scanline === j && r.first <= i && i <= r.last);
    const sp = here.find((r) => r.polygon === state.polygon) || here[0];
    select(sp ? { pixel: [i, j], polygon: sp.polygon, scanline: sp.scanline } : { pixel: [i, j] });
  });

  function draw() {
    const dpr = window.devicePixelRatio || 1;
    canvas.width = Math.round(W * s * dpr);
    canvas.height = Math.round(H * s * dpr);
    canvas.style.width = `${W * s}px`;
    canvas.style.height = `${H * s}px`;
    const g = canvas.getContext("2d");
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = "#10131a";
    g.fillRect(0, 0, W * s, H * s);
    for (const r of spans) {
      g.fillStyle = `hsl(${hue(r.polygon)} 65% 50% / 0.35)`;
      if (isInt(r.first) && isInt(r.last) && r.last >= r.first) g.fillRect(r.first * s, r.scanline * s, (r.last - r.first + 1) * s, s);
    }
    if (s >= 6) {
      g.strokeStyle = "rgba(255,255,255,0.08)";
      g.lineWidth = 1;
      g.beginPath();
      for (let i = 0; i <= W; i++) { g.moveTo(i * s + 0.5, 0); g.lineTo(i * s + 0.5, H * s); }
      for (let j = 0; j <= H; j++) { g.moveTo(0, j * s + 0.5); g.lineTo(W * s, j * s + 0.5); }
      g.stroke();
    }
    for (const o of outlines) {
      if (o.pts.length < 2) continue;
      g.strokeStyle = `hsl(${hue(o.polygon)} 70% 70% / 0.8)`;
      g.lineWidth = 1;
      g.beginPath();
      o.pts.forEach((p, k) => (k ? g.lineTo(p[0] * s, p[1] * s) : g.moveTo(p[0] * s, p[1] * s)));
      g.closePath();
      g.stroke();
    }
    for (const r of spans) {
      const selected = r.polygon === state.polygon && r.scanline === state.scanline;
      const y = (r.scanline + 0.5) * s;
      g.strokeStyle = selected ? "#ffd84a" : `hsl(${hue(r.polygon)} 80% 70%)`;
      g.lineWidth = selected ? 3 : 1.5;
      g.beginPath();
      g.moveTo(r.xstart * s, y);
      g.lineTo(r.xend * s, y);
      g.moveTo(r.xstart * s, y - s * 0.3);
      g.lineTo(r.xstart * s, y + s * 0.3);
      g.moveTo(r.xend * s, y - s * 0.3);
      g.lineTo(r.xend * s, y + s * 0.3);
      g.stroke();
      if (selected && isInt(r.first) && isInt(r.last)) {
        g.strokeStyle = "#ffd84a";
        g.lineWidth = 1;
        g.strokeRect(r.first * s + 0.5, r.scanline * s + 0.5, (r.last - r.first + 1) * s - 1, s - 1);
      }
    }
    if (s >= 4) {
      g.fillStyle = "rgba(255,255,255,0.55)";
      const d = Math.max(1, s / 10);
      for (let j = 0; j < H; j++) for (let i = 0; i < W; i++) g.fillRect((i + 0.5) * s - d / 2, (j + 0.5) * s - d / 2, d, d);
    }
    const w = windowOf(trace.manifest);
    if (w) {
      g.setLineDash([6, 4]);
      g.strokeStyle = "#ffffffb0";
      g.lineWidth = 1.5;
      g.strokeRect(w[0] * s, w[1] * s, (w[2] - w[0]) * s, (w[3] - w[1]) * s);
      g.setLineDash([]);
    }
    if (state.pixel) {
      g.strokeStyle = "#ffffff";
      g.lineWidth = 2;
      g.strokeRect(state.pixel[0] * s + 1, state.pixel[1] * s + 1, s - 2, s - 2);
    }
  }

  let last = "";
  return {
    node,
    update(next) {
      state = next;
      s = isInt(next.zoom) && next.zoom >= MIN && next.zoom <= MAX ? next.zoom : fit;
      zoomText.textContent = ` ${s} screen pixels per pixel`;
      draw();
      // Bring the selected span or pixel into view when the selection changes.
      const target = spans.find((r) => r.polygon === next.polygon && r.scanline === next.scanline);
      const key = `${next.polygon}/${next.scanline}/${next.pixel}/${s}`;
      if (key !== last && (target || next.pixel)) {
        const x = next.pixel ? next.pixel[0] * s : target.xstart * s, y = (next.pixel ? next.pixel[1] : target.scanline) * s;
        if (x < scroller.scrollLeft || x > scroller.scrollLeft + scroller.clientWidth - s) scroller.scrollLeft = x - scroller.clientWidth / 3;
        if (y < scroller.scrollTop || y > scroller.scrollTop + scroller.clientHeight - s) scroller.scrollTop = y - scroller.clientHeight / 3;
      }
      last = key;
    },
  };
}
