// The equation panel: for the selected record, each equation it names, first as the lecture
// writes it, then with the record's numbers put in.
import { el, clear } from "./dom.js";
import { equation } from "./equations.js";
import { math } from "./katex.js";

// One equation block. `it` is { eq, lines, notes } from substitute.js.
export function equationBlock(it, again = false) {
  const e = equation(it.eq);
  return el("div", { class: "eq", "data-eq": e ? it.eq : "" },
    el("h3", {}, el("span", { class: "eq-id" }, e ? it.eq : "?"), " ", e ? e.title : "an equation this viewer does not know"),
    e && !again ? el("div", { class: "eq-line general" }, math(`\\displaystyle ${e.tex}`)) : null,
    // Inline mode with \displaystyle: KaTeX may then break a long line after an = or a +.
    it.lines.length ? el("div", { class: "eq-numbers" }, it.lines.map((line) => el("div", { class: "eq-line" }, math(`\\displaystyle ${line}`)))) : null,
    it.notes.map((n) => el("p", { class: "eq-note" }, n)));
}

export function renderEquations(node, title, items, hint) {
  clear(node);
  node.append(el("h2", {}, "Equations"));
  if (title) node.append(el("p", { class: "eq-what" }, title));
  if (!items.length) {
    node.append(el("p", { class: "note" }, hint || "Select a row of a table to see its equations with its numbers."));
    return;
  }
  // An equation applied several times in a row is written out in general only once.
  items.forEach((it, k) => node.append(equationBlock(it, k > 0 && items[k - 1].eq === it.eq)));
}

// The equations a stage file says it applies, without numbers.
export function stageEquations(ids) {
  return ids.filter((id) => equation(id)).map((eq) => ({ eq, lines: [], notes: [] }));
}
