// The lecture's equations as KaTeX source, numbered as in lessons/reference/equations.md and
// as the trace's "eq" fields name them. A trace's "eq" string is only ever used to look an
// entry up here; it never reaches KaTeX itself.

const BM = (rows) => `\\begin{bmatrix}${rows.map((r) => r.join(" & ")).join("\\\\")}\\end{bmatrix}`;

export const EQUATIONS = {
  E1: { title: "homogeneous point", tex: "(x, y, z, w) \\;\\text{means}\\; \\left(\\tfrac{x}{w}, \\tfrac{y}{w}, \\tfrac{z}{w}\\right), \\quad w = 1 \\text{ for a model vertex}" },
  E2: { title: "translation by t", tex: `T(t) = ${BM([[1, 0, 0, "t_x"], [0, 1, 0, "t_y"], [0, 0, 1, "t_z"], [0, 0, 0, 1]])}` },
  E3: { title: "scaling by s", tex: "S(s) = \\operatorname{diag}(s_x, s_y, s_z, 1)" },
  E4: {
    title: "rotation by θ degrees",
    tex: `R_x = ${BM([[1, 0, 0, 0], [0, "c", "-s", 0], [0, "s", "c", 0], [0, 0, 0, 1]])},\\; R_y = ${BM([["c", 0, "s", 0], [0, 1, 0, 0], ["-s", 0, "c", 0], [0, 0, 0, 1]])},\\; R_z = ${BM([["c", "-s", 0, 0], ["s", "c", 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])},\\quad c = \\cos\\theta,\\ s = \\sin\\theta`,
  },
  E5: { title: "composing a transform list", tex: "M = M_n \\cdots M_2 M_1, \\qquad M_{\\text{world}} = M_{\\text{parent world}}\\, M_{\\text{local}}" },
  E6: {
    title: "world to eye, camera at C",
    tex: `N = \\frac{\\text{target} - C}{\\lVert \\text{target} - C \\rVert},\\ U = \\frac{\\text{up} \\times N}{\\lVert \\text{up} \\times N \\rVert},\\ V = N \\times U,\\quad M_{\\text{view}} = ${BM([["U_x", "U_y", "U_z", "-C\\cdot U"], ["V_x", "V_y", "V_z", "-C\\cdot V"], ["N_x", "N_y", "N_z", "-C\\cdot N"], [0, 0, 0, 1]])}`,
  },
  E7: { title: "normals", tex: "n' = (M_3^{-1})^{T} n, \\quad t' = M_3\\, t, \\quad n' \\cdot t' = 0" },
  E8: { title: "3×3 inverse from cross products", tex: "M_3^{-1} = \\frac{1}{m_1 \\cdot (m_2 \\times m_3)} \\begin{bmatrix} m_2 \\times m_3 \\\\ m_3 \\times m_1 \\\\ m_1 \\times m_2 \\end{bmatrix}" },
  E9: { title: "backface test, in eye space", tex: "N_p = \\sum_i (P_i - P_0) \\times (P_{i+1} - P_0), \\quad V = E - P_0 \\;(E = 0), \\quad \\text{visible} \\iff N_p \\cdot V > 0" },
  E10: { title: "perspective matrix", tex: `P = ${BM([["1/a", 0, 0, 0], [0, 1, 0, 0], [0, 0, "\\frac{hF}{D(F-D)}", "-\\frac{hF}{F-D}"], [0, 0, "h/D", 0]])}, \\quad p_{\\text{clip}} = P\\, p_{\\text{eye}}` },
  E11: { title: "clip volume and boundary values", tex: "b = (w + x,\\ w - x,\\ w + y,\\ w - y,\\ z,\\ w - z), \\quad \\text{inside} \\iff \\text{every } b_k \\ge 0" },
  E12: { title: "trivial accept and reject", tex: "\\text{accept} \\iff \\text{every vertex has every } b_k \\ge 0, \\qquad \\text{reject} \\iff \\text{for one } k \\text{ every vertex has } b_k < 0" },
  E13: { title: "clipping one plane at a time (Sutherland-Hodgman)", tex: "P = P_0 + t\\,(P_1 - P_0), \\quad t = \\frac{b_0}{b_0 - b_1} \\quad (P_0 \\text{ the inside end}, b_0 > 0 > b_1)" },
  E14: { title: "perspective division", tex: "x_s = \\frac{x}{w}, \\quad y_s = \\frac{y}{w}, \\quad z_s = \\frac{z}{w}" },
  E15: { title: "viewport", tex: "p_x = \\frac{x_s + 1}{2}\\, W, \\quad p_y = \\frac{1 - y_s}{2}\\, H" },
  E16: { title: "an edge's x on a scanline", tex: "y = j + \\tfrac12, \\quad x = x_1 + (y - y_1)\\,\\frac{x_2 - x_1}{y_2 - y_1} \\quad (y_1 \\le y < y_2)" },
  E17: { title: "span and fill rule (top-left)", tex: "\\text{pixel } i \\in [x_{\\text{start}}, x_{\\text{end}}) \\iff x_{\\text{start}} \\le i + \\tfrac12 < x_{\\text{end}}" },
  E18: { title: "depth along a span", tex: "z_s = A + \\frac{B}{z_e} \\text{ is linear in screen space: interpolating it linearly is exact}" },
  E19: { title: "z-buffer", tex: "\\text{kept} \\iff z < Z[i, j]; \\text{ then } Z[i, j] \\leftarrow z \\text{ and the pixel is shaded}" },
  E20: { title: "Gouraud along the edges", tex: "I_a = \\frac{I_1 (y_s - y_2) + I_2 (y_1 - y_s)}{y_1 - y_2}, \\quad I_b = \\frac{I_1 (y_s - y_3) + I_3 (y_1 - y_s)}{y_1 - y_3}" },
  E21: { title: "Gouraud along the span", tex: "I_s = \\frac{I_a (x_b - x_s) + I_b (x_s - x_a)}{x_b - x_a}" },
  E22: { title: "Phong shading", tex: "N_s \\text{ by E20, E21 applied to } N, \\quad \\hat N_s = \\frac{N_s}{\\lVert N_s \\rVert}, \\text{ then E24 at every pixel}" },
  E23: { title: "vertex normal", tex: "N_v = \\frac{N_1 + \\cdots + N_k}{\\lVert N_1 + \\cdots + N_k \\rVert}" },
  E24: { title: "the Phong reflection model", tex: "I = k_a C I_{\\text{amb}} + \\sum_i I_i \\left[ k_d C \\max(0, N \\cdot L) + k_s \\max(0, R \\cdot V)^n \\right], \\quad R = 2 (N \\cdot L) N - L" },
  E25: { title: "flat shading", tex: "\\text{E24 once per polygon, at its centroid, with its face normal}" },
  E26: { title: "perspective-correct interpolation", tex: "a = \\frac{\\sum_i \\lambda_i a_i / w_i}{\\sum_i \\lambda_i / w_i}" },
};

// The entry a trace's "eq" names, or null for anything else.
export function equation(id) {
  return typeof id === "string" && /^E[0-9]{1,2}$/.test(id) && Object.prototype.hasOwnProperty.call(EQUATIONS, id) ? EQUATIONS[id] : null;
}
