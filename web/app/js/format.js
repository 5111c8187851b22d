// Numbers as a student reads them: 6 significant digits on the page, the exact value (the
// shortest decimal that reads back to the same double, as the trace wrote it) in the title.
import { el } from "./dom.js";
import { isNum, isVec } from "./check.js";

export function fmt(x) {
  if (!isNum(x)) return "—";
  if (Number.isInteger(x) && Math.abs(x) < 1e15) return String(x);
  let s = x.toPrecision(6);
  if (s.includes("e")) {
    const [m, e] = s.split("e");
    s = `${trimZeros(m)}e${e}`;
  } else {
    s = trimZeros(s);
  }
  return s === "-0" ? "0" : s;
}

function trimZeros(s) {
  return s.includes(".") ? s.replace(/0+$/, "").replace(/\.$/, "") : s;
}

// One number as a span whose title holds its exact value.
export function num(x) {
  if (!isNum(x)) return el("span", { class: "num bad", title: "not a number in the trace" }, "—");
  return el("span", { class: "num", title: String(x) }, fmt(x));
}

// A vector "(a, b, c)", each component its own span.
export function vec(v) {
  if (!Array.isArray(v)) return el("span", { class: "num bad", title: "not a vector in the trace" }, "—");
  const parts = [];
  v.forEach((x, k) => parts.push(k ? ", " : "", num(x)));
  return el("span", { class: "vec" }, "(", parts, ")");
}

// A matrix as a small grid, row by row.
export function mat(m) {
  if (!Array.isArray(m) || !m.every(Array.isArray)) return el("span", { class: "num bad" }, "—");
  return el("table", { class: "matrix" }, el("tbody", {}, m.map((row) => el("tr", {}, row.map((x) => el("td", {}, num(x)))))));
}

// Any value: a number, a vector of numbers or a matrix, else its text.
export function value(v) {
  if (isNum(v)) return num(v);
  if (isVec(v)) return vec(v);
  if (Array.isArray(v) && v.length && v.every((r) => isVec(r))) return mat(v);
  if (typeof v === "string") return el("span", {}, v);
  if (typeof v === "boolean") return el("span", {}, v ? "yes" : "no");
  return el("span", { class: "num bad" }, "—");
}

// A swatch of a linear RGB colour, clamped and rounded as the PNG is (no gamma).
export function swatch(rgb) {
  if (!isVec(rgb, 3)) return el("span", { class: "swatch none" });
  const c = rgb.map((x) => Math.round(Math.min(1, Math.max(0, x)) * 255));
  return el("span", { class: "swatch", style: `background: rgb(${c[0]}, ${c[1]}, ${c[2]})` });
}

// --- the same numbers as KaTeX source: only digits, signs, a point and \times 10^{} ---------

export function tex(x) {
  if (!isNum(x)) return "\\text{?}";
  const s = fmt(x);
  const m = /^(-?[0-9.]+)e([+-])([0-9]+)$/.exec(s);
  if (m) return `${m[1]} \\times 10^{${m[2] === "-" ? "-" : ""}${m[3]}}`;
  return s;
}

// A number as a factor: negative ones in parentheses.
export function texf(x) {
  return isNum(x) && (x < 0 || Object.is(x, -0)) ? `(${tex(x)})` : tex(x);
}

export function texVec(v) {
  return Array.isArray(v) ? `\\left(${v.map(tex).join(",\\ ")}\\right)` : "\\text{?}";
}

export function texCol(v) {
  return Array.isArray(v) ? `\\begin{bmatrix}${v.map(tex).join("\\\\")}\\end{bmatrix}` : "\\text{?}";
}

export function texMat(m) {
  if (!Array.isArray(m) || !m.every(Array.isArray)) return "\\text{?}";
  return `\\begin{bmatrix}${m.map((r) => r.map(tex).join(" & ")).join("\\\\")}\\end{bmatrix}`;
}
