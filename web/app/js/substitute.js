// Each record's equations with its own numbers put in. Every function returns a list of
// { eq, lines, notes }: eq names an entry of equations.js, lines are KaTeX source built only
// from the viewer's templates and numbers formatted by format.js, notes are the viewer's words.
import { tex, texf, texVec, texCol, texMat } from "./format.js";
import { isNum, isInt, isVec, isMat, isObj, arr, own } from "./check.js";

const item = (eq, lines, notes = []) => ({ eq, lines: lines.filter(Boolean), notes });
const AXES = ["x", "y", "z"];
const RGB = ["r", "g", "b"];
// The attribute names the schema allows, each with the viewer's own TeX for it.
const ATTRIBUTE = { I: "I", A: "A", S: "S", N: "N", P: "P", uv: "\\mathit{uv}" };

// (a)(b) + (c)(d) + ... : the terms of a dot product.
const dotTerms = (a, b) => a.map((x, k) => `${texf(x)} \\cdot ${texf(b[k])}`).join(" + ");

// --- world (E5, E2-E4, E7) ------------------------------------------------------------------

export function worldVertex(rec, object) {
  const M = own(object, "M_world");
  if (!isVec(rec.model, 3) || !isVec(rec.world, 3) || !isMat(M, 4, 4)) return [item("E5", [])];
  return [item("E5", [`\\begin{bmatrix}x_w\\\\y_w\\\\z_w\\\\1\\end{bmatrix} = M_{\\text{world}} \\begin{bmatrix}x\\\\y\\\\z\\\\1\\end{bmatrix} = ${texMat(M)} ${texCol([...rec.model, 1])} = ${texCol([...rec.world, 1])}`],
    ["M_world is the object's matrix (its row in the objects table)."])];
}

const STEP_NAME = { translate: "T", scale: "S", rotate_x: "R_x", rotate_y: "R_y", rotate_z: "R_z", matrix: "M" };

const TRACK_FACTOR = [["translate", "T(t)"], ["rotate", "R(t)"], ["scale", "S(t)"]];

export function worldObject(o) {
  const steps = arr(own(o, "transform")).filter(isObj);
  const names = steps.map((s) => own(STEP_NAME, s.step) || "M");
  const out = [];
  const product = names.length ? [...names].reverse().join("\\,") : "I";
  // An animated object (its record has "animation"): M_local = M_anim(t) M_still, E5 at time t.
  const anim = own(o, "animation");
  const animated = isObj(anim) && isMat(own(anim, "M_anim"), 4, 4);
  if (isMat(o.M_local, 4, 4)) {
    const lines = [];
    const notes = ["The first step in the list acts first, so it stands rightmost."];
    if (animated) {
      const factors = TRACK_FACTOR.filter(([k]) => isObj(own(own(anim, "tracks"), k))).map(([, f]) => f);
      lines.push(`M_{\\text{local}} = M_{\\text{anim}}(t)\\, M_{\\text{still}} = ${texMat(o.M_local)}`,
        `t = ${tex(own(anim, "t"))}\\ \\text{s}: \\quad M_{\\text{anim}}(t) = ${factors.length ? factors.join("\\,") : "I"} = ${texMat(anim.M_anim)}`,
        isMat(own(anim, "M_still"), 4, 4) ? `M_{\\text{still}} = ${product} = ${texMat(anim.M_still)}` : "");
      notes.push(`Frame ${isInt(own(anim, "frame")) ? anim.frame : "?"}: the animation's keys give T(t), R(t) and S(t) at t (a track the object does not animate is the identity); they act after the transform list.`);
    } else {
      lines.push(`M_{\\text{local}} = ${product} = ${texMat(o.M_local)}`);
    }
    if (isMat(o.M_world, 4, 4)) lines.push(`M_{\\text{world}} = ${texMat(o.M_world)}, \\quad \\det M_{\\text{world}} = ${tex(o.det)}`);
    out.push(item("E5", lines, notes));
  }
  for (const [k, s] of steps.entries()) {
    if (!isMat(s.matrix, 4, 4)) continue;
    const eq = own({ translate: "E2", scale: "E3", rotate_x: "E4", rotate_y: "E4", rotate_z: "E4" }, s.step) || "E5";
    const lines = [];
    if (eq === "E4" && isNum(s.value)) {
      const r = (s.value * Math.PI) / 180;
      lines.push(`c = \\cos ${tex(s.value)}^\\circ = ${tex(Math.cos(r))}, \\quad s = \\sin ${tex(s.value)}^\\circ = ${tex(Math.sin(r))}`);
    }
    lines.push(`M_${k + 1} = ${names[k]} = ${texMat(s.matrix)}`);
    out.push(item(eq, lines));
  }
  const nm = own(own(o, "normal_matrix"), "matrix");
  if (isMat(nm, 3, 3)) out.push(item("E7", [`(M_3^{-1})^T = ${texMat(nm)}`], ["Computed with E8's cross products."]));
  return out;
}

// --- eye (E6) ---------------------------------------------------------------------------------

export function eyeCamera(cam) {
  const lines = ["C", "U", "V", "N"].filter((k) => isVec(own(cam, k), 3)).map((k) => `${k} = ${texVec(cam[k])}`);
  if (isMat(own(cam, "M_view"), 4, 4)) lines.push(`M_{\\text{view}} = ${texMat(cam.M_view)}`);
  return [item("E6", lines)];
}

export function eyeVertex(rec, cam) {
  const M = own(cam, "M_view");
  if (!isMat(M, 4, 4) || !isVec(rec.world, 3) || !isVec(rec.eye, 3)) return [item("E6", [])];
  const lines = ["x_e", "y_e", "z_e"].map((name, k) =>
    `${name} = ${dotTerms(M[k].slice(0, 3), rec.world)} + ${texf(M[k][3])} = ${tex(rec.eye[k])}`);
  return [item("E6", lines, ["Row k of M_view times (x, y, z, 1) of the world point."])];
}

// --- cull (E9) --------------------------------------------------------------------------------

export function cull(rec) {
  if (!isVec(rec.Np, 3) || !isVec(rec.V, 3) || !isNum(rec.Np_dot_V)) {
    return [item("E9", [], rec.verdict === "kept" ? ["Not tested: culling is off for this object."] : [])];
  }
  const verdict = own({ visible: "\\Rightarrow \\text{visible}", culled: "\\Rightarrow \\text{culled}" }, rec.verdict) || "";
  const sign = rec.Np_dot_V > 0 ? ">" : "\\le";
  return [item("E9", [
    isVec(rec.P0, 3) ? `V = E - P_0 = -${texVec(rec.P0)} = ${texVec(rec.V)}` : "",
    `N_p = ${texVec(rec.Np)}`,
    `N_p \\cdot V = ${dotTerms(rec.Np, rec.V)} = ${tex(rec.Np_dot_V)}`,
    `${tex(rec.Np_dot_V)} ${sign} 0 \\; ${verdict}`,
  ], rec.orientation === -1 ? ["Np was turned round (orientation −1): the object is mirrored or its front faces run counter-clockwise."] : [])];
}

// --- clip (E10-E13) ---------------------------------------------------------------------------

const PLANES = ["w + x", "w - x", "w + y", "w - y", "z", "w - z"];
const boundaryTerms = (p) => [`${tex(p[3])} + ${texf(p[0])}`, `${tex(p[3])} - ${texf(p[0])}`, `${tex(p[3])} + ${texf(p[1])}`,
  `${tex(p[3])} - ${texf(p[1])}`, tex(p[2]), `${tex(p[3])} - ${texf(p[2])}`];

// E10 for the polygon's first corner, whose eye position the cull stage recorded as P0.
export function projection(P, clip0, P0) {
  if (!isMat(P, 4, 4)) return [];
  const lines = [`P = ${texMat(P)}`];
  const notes = [];
  if (isVec(P0, 3) && isVec(clip0, 4)) {
    const p = [...P0, 1];
    const mine = P.map((row) => row.reduce((s, x, k) => s + x * p[k], 0));
    if (mine.every((x, k) => Math.abs(x - clip0[k]) <= 1e-9 * Math.max(1, Math.abs(x)))) {
      lines.push(`P\\,P_0 = ${texMat(P)} ${texCol(p)} = ${texCol(clip0)}`);
      notes.push("P0 is the polygon's first corner in eye space (03-cull.json).");
    }
  }
  return [item("E10", lines, notes)];
}

export function boundaries(rec, corner) {
  const p = arr(rec.clip)[corner];
  const b = arr(rec.boundaries)[corner];
  if (!isVec(p, 4) || !isVec(b, 6)) return [item("E11", [])];
  const terms = boundaryTerms(p);
  const lines = PLANES.map((name, k) => `b_{${k + 1}} = ${name} = ${terms[k]} = ${tex(b[k])} \\; ${b[k] >= 0 ? "\\ge 0" : "< 0"}`);
  return [item("E11", [`\\text{corner } ${corner}: (x, y, z, w) = ${texVec(p)}`, ...lines],
    [b.every((x) => x >= 0) ? "Inside every plane." : "Outside the planes whose value is negative."])];
}

export function verdict(rec) {
  const words = { accept: "accepted unclipped", reject: "rejected", clipped: "clipped", "clipped away": "clipped away: nothing is left" };
  const word = own(words, rec.verdict);
  const note = word ? `Verdict: ${word}${rec.by === "object" ? ", decided for the whole object by the planner" : ""}.` : "";
  return [item("E12", [], [note].filter(Boolean))];
}

// E13 for one crossing; `before` is the polygon the plane pass started from.
export function crossing(c, before, plane) {
  if (!isNum(c.b0) || !isNum(c.b1) || !isNum(c.t)) return [item("E13", [])];
  const lines = [`t = \\frac{b_0}{b_0 - b_1} = \\frac{${tex(c.b0)}}{${tex(c.b0)} - ${texf(c.b1)}} = ${tex(c.t)}`];
  const e = arr(c.edge);
  const p0 = arr(before)[e[0]], p1 = arr(before)[e[1]];
  if (isVec(p0, 4) && isVec(p1, 4) && isVec(c.vertex, 4)) {
    lines.push(`P = P_0 + t\\,(P_1 - P_0) = ${texVec(p0)} + ${tex(c.t)}\\,\\left(${texVec(p1)} - ${texVec(p0)}\\right)`);
    lines.push(`P = ${texVec(c.vertex)}`);
  }
  return [item("E13", lines, [`Plane ${own(PLANE_WORDS, plane) || "?"}; the edge runs from corner ${e[0]} (inside) to corner ${e[1]} (outside) of the polygon before this plane.`])];
}

// The grader's and the lessons' names: "right (w-x)".
const PLANE_WORDS = { left: "left (w+x)", right: "right (w-x)", bottom: "bottom (w+y)", top: "top (w-y)", near: "near (z)", far: "far (w-z)" };

// --- screen (E14, E15) ------------------------------------------------------------------------

export function screenCorner(v, W, H, corner) {
  if (!isVec(v.clip, 4) || !isVec(v.ndc, 3) || !isVec(v.pixel)) return [item("E14", [])];
  const [x, y, z, w] = v.clip;
  return [
    item("E14", [`\\text{corner } ${corner}: (x, y, z, w) = ${texVec(v.clip)}`,
      `x_s = \\frac{x}{w} = \\frac{${tex(x)}}{${tex(w)}} = ${tex(v.ndc[0])}`,
      `y_s = \\frac{y}{w} = \\frac{${tex(y)}}{${tex(w)}} = ${tex(v.ndc[1])}`,
      `z_s = \\frac{z}{w} = \\frac{${tex(z)}}{${tex(w)}} = ${tex(v.ndc[2])}`]),
    item("E15", [`p_x = \\frac{x_s + 1}{2}\\, W = \\frac{${tex(v.ndc[0])} + 1}{2} \\cdot ${W} = ${tex(v.pixel[0])}`,
      `p_y = \\frac{1 - y_s}{2}\\, H = \\frac{1 - ${texf(v.ndc[1])}}{2} \\cdot ${H} = ${tex(v.pixel[1])}`]),
  ];
}

// --- raster (E16-E18) -------------------------------------------------------------------------

export function span(rec) {
  const out = [];
  const lines = [`y = j + \\tfrac12 = ${tex(rec.scanline)} + \\tfrac12 = ${tex(rec.y)}`];
  for (const [k, e] of arr(rec.edges).entries()) {
    if (!isObj(e) || !isVec(e.from, 2) || !isVec(e.to, 2) || !isNum(e.x)) continue;
    const [x1, y1] = e.from, [x2, y2] = e.to;
    const exact = isNum(e.x_num) && isNum(e.x_den) ? ` = \\frac{${tex(e.x_num)}}{${tex(e.x_den)}}` : "";
    lines.push(`x_{\\text{${k ? "right" : "left"}}} = ${tex(x1)} + (${tex(rec.y)} - ${texf(y1)})\\,\\frac{${tex(x2)} - ${texf(x1)}}{${tex(y2)} - ${texf(y1)}} = ${tex(e.x)}${exact}`);
  }
  out.push(item("E16", lines, ["Each edge runs from (x1, y1) to (x2, y2), y1 ≤ y < y2; coordinates snapped to 1/256 pixel in exact arithmetic."]));
  if (isNum(rec.xstart) && isNum(rec.xend) && isInt(rec.first) && isInt(rec.last)) {
    out.push(item("E17", [
      `x_{\\text{start}} = ${tex(rec.xstart)} \\le ${rec.first} + \\tfrac12 \\quad\\text{and}\\quad ${rec.first - 1} + \\tfrac12 < x_{\\text{start}}`,
      `${rec.last} + \\tfrac12 < x_{\\text{end}} = ${tex(rec.xend)} \\le ${rec.last + 1} + \\tfrac12`,
      `\\text{pixels } i = ${rec.first} \\ldots ${rec.last}`,
    ]));
  }
  if (isVec(rec.z, 2)) out.push(item("E18", [`z_s(x_{\\text{start}}) = ${tex(rec.z[0])}, \\quad z_s(x_{\\text{end}}) = ${tex(rec.z[1])}`]));
  return out;
}

// --- depth (E19) ------------------------------------------------------------------------------

export function depthRecord(rec) {
  const lines = isInt(rec.fragments) && isInt(rec.kept) && isInt(rec.rejected)
    ? [`\\text{fragments} = \\text{kept} + \\text{rejected}: \\quad ${rec.fragments} = ${rec.kept} + ${rec.rejected}`] : [];
  return [item(rec.eq === "E18" ? "E18" : "E19", lines, rec.eq === "E18" ? ["The plan left the depth test (E19) out: every fragment is kept."] : [])];
}

export function depthFragment(f, pixel) {
  if (!isNum(f.z) || !isNum(f.Z_before)) return [item("E19", [])];
  const where = pixel ? `[${pixel[0]}, ${pixel[1]}]` : "";
  const line = f.kept === true
    ? `z = ${tex(f.z)} < Z${where} = ${tex(f.Z_before)} \\;\\Rightarrow\\; \\text{kept}, \\; Z${where} \\leftarrow ${tex(f.z)}`
    : `z = ${tex(f.z)} \\ge Z${where} = ${tex(f.Z_before)} \\;\\Rightarrow\\; \\text{rejected}`;
  return [item("E19", [line])];
}

// --- shade (E24, E21) -------------------------------------------------------------------------

// E24 with every term, for a flat record, a Phong pixel's reflection or a Gouraud vertex.
// I, when given, is the colour the trace gives for the result (a Phong pixel's fragment colour).
export function reflection(r, C, shownI) {
  const lines = [];
  for (const k of ["P", "N", "V"]) if (isVec(own(r, k), 3)) lines.push(`${k} = ${texVec(r[k])}`);
  for (const [n, l] of arr(own(r, "lights")).entries()) {
    if (!isObj(l)) continue;
    const i = arr(own(r, "lights")).length > 1 ? `_{${n + 1}}` : "";
    if (isVec(l.L, 3)) lines.push(`L${i} = ${texVec(l.L)}`);
    if (isVec(r.N, 3) && isVec(l.L, 3) && isNum(l.N_dot_L)) lines.push(`N \\cdot L${i} = ${dotTerms(r.N, l.L)} = ${tex(l.N_dot_L)}`);
    if (isVec(l.R, 3) && isNum(l.N_dot_L)) lines.push(`R${i} = 2 (N \\cdot L${i}) N - L${i} = 2 \\cdot ${texf(l.N_dot_L)}\\, N - L${i} = ${texVec(l.R)}`);
    if (isVec(r.V, 3) && isVec(l.R, 3) && isNum(l.R_dot_V)) lines.push(`R${i} \\cdot V = ${dotTerms(l.R, r.V)} = ${tex(l.R_dot_V)}`);
    if (isVec(l.kd_Ii_max0_NL, 3)) lines.push(`k_d I${i} \\max(0, N \\cdot L${i}) = ${texVec(l.kd_Ii_max0_NL)}`);
    if (isVec(l.specular, 3)) lines.push(`k_s I${i} \\max(0, R${i} \\cdot V)^n = ${texVec(l.specular)}${isNum(l.N_dot_L) && l.N_dot_L <= 0 ? " \\;(N \\cdot L \\le 0)" : ""}`);
  }
  const A = own(r, "A"), S = own(r, "S"), I = isVec(own(r, "I"), 3) ? r.I : shownI;
  const amb = own(r, "ka_I_amb");
  if (isVec(A, 3) && isVec(amb, 3)) {
    const diffuse = arr(own(r, "lights")).filter((l) => isObj(l) && isVec(l.kd_Ii_max0_NL, 3));
    lines.push(`A = k_a I_{\\text{amb}} + \\textstyle\\sum_i k_d I_i \\max(0, N \\cdot L_i) = ${[amb, ...diffuse.map((l) => l.kd_Ii_max0_NL)].map(texVec).join(" + ")} = ${texVec(A)}`);
  }
  if (isVec(S, 3)) lines.push(`S = \\textstyle\\sum_i k_s I_i \\max(0, R_i \\cdot V)^n = ${texVec(S)}`);
  if (isVec(A, 3) && isVec(S, 3) && isVec(C, 3)) {
    for (let k = 0; k < 3; k++) {
      const result = isVec(I, 3) ? ` = ${tex(I[k])}` : "";
      lines.push(`I_${RGB[k]} = C_${RGB[k]} A_${RGB[k]} + S_${RGB[k]} = ${tex(C[k])} \\cdot ${tex(A[k])} + ${tex(S[k])}${result}`);
    }
  }
  return [item("E24", lines, isVec(C, 3) ? [] : ["C is the texel colour at each pixel, so I = C A + S is formed per pixel."])];
}

export function shadeRecord(rec) {
  if (rec.shading === "flat") return [item("E25", []), ...reflection(rec, rec.C)];
  if (rec.shading === "unlit") return [item("E24", isVec(rec.C, 3) ? [`I = C = ${texVec(rec.C)}`] : [], ["Unlit: the material (or texel) colour as it is."])];
  const eq = rec.shading === "phong" ? "E22" : "E21";
  return [item(eq, [], ["Each pixel has its own value: pick a pixel inside the trace's window to see it worked out."])];
}

// E21 at one pixel: the shade fragment's values between the span ends' values (06-raster.json);
// perspective-correct (E26): a/w and 1/w between the ends, then divided.
export function interpolation(f, spanRec) {
  const values = own(f, "values");
  if (!isObj(values) || !isNum(f.xs) || !isNum(f.xa) || !isNum(f.xb)) return [];
  const perspective = typeof f.eq_interpolation === "string" && f.eq_interpolation.includes("E26");
  const ends = [own(spanRec, "at_xstart"), own(spanRec, "at_xend")];
  const { xa, xs, xb } = f;
  const lerp = (a, b) => (a * (xb - xs) + b * (xs - xa)) / (xb - xa);
  const lerpTex = (a, b) => `\\frac{${texf(a)} \\cdot (${tex(xb)} - ${tex(xs)}) + ${texf(b)} \\cdot (${tex(xs)} - ${tex(xa)})}{${tex(xb)} - ${tex(xa)}}`;
  const lines = [`x_a = ${tex(xa)}, \\quad x_s = ${tex(xs)}, \\quad x_b = ${tex(xb)}`];
  const w = ends.map((e) => own(e, "1/w"));
  if (perspective && isNum(w[0]) && isNum(w[1])) lines.push(`(1/w)_s = ${lerpTex(w[0], w[1])} = ${tex(lerp(w[0], w[1]))}`);
  for (const name of Object.keys(values)) {
    const label = own(ATTRIBUTE, name);
    const v = values[name];
    const [a, b] = ends.map((e) => own(e, perspective ? `${name}/w` : name));
    if (!label || !isVec(v) || v.length > 3 || !isVec(a, v.length) || !isVec(b, v.length)) continue;
    const comps = v.length === 2 ? ["u", "v"] : ["I", "A", "S"].includes(name) ? RGB : AXES;
    v.forEach((x, k) => {
      const sub = `${label}_{${comps[k]}}`;
      if (!perspective) lines.push(`${sub} = ${lerpTex(a[k], b[k])} = ${tex(x)}`);
      else if (isNum(w[0]) && isNum(w[1])) {
        const over = lerp(a[k], b[k]);
        lines.push(`(${sub}/w)_s = ${lerpTex(a[k], b[k])} = ${tex(over)}`);
        lines.push(`${sub} = \\frac{(${sub}/w)_s}{(1/w)_s} = \\frac{${tex(over)}}{${tex(lerp(w[0], w[1]))}} = ${tex(x)}`);
      }
    });
  }
  return [item(perspective ? "E26" : "E21", lines, [perspective
    ? "a/w and 1/w at xa and xb are the span's ends (06-raster.json at_xstart, at_xend, from E20); both are linear in screen space."
    : "The values at xa and xb are the span's ends (06-raster.json at_xstart, at_xend), themselves from E20."])];
}
