// The accuracy study's table: one row per setting (its knob, value, time per stage, errors,
// whether it is on the Pareto front; the total with its spread beside it), and
// under them the baseline timed again after every other setting (the noise floor). Sorted by a click on a column's header (again: the other
// way). Each row starts with a button that selects the setting, so the keyboard reaches every row.
import { el } from "./dom.js";
import { num } from "./format.js";
import { STAGES } from "./accuracy-check.js";

const byValue = (a, b) => {
  if (a === null || a === undefined) return b === null || b === undefined ? 0 : 1;
  if (b === null || b === undefined) return -1;
  if (typeof a === "number" && typeof b === "number") return a - b;
  if (typeof a === "number") return -1;
  if (typeof b === "number") return 1;
  return String(a) < String(b) ? -1 : String(a) > String(b) ? 1 : 0;
};

const numberCell = (v) => num(v);
const textCell = (v) => (typeof v === "number" ? num(v) : el("span", {}, String(v)));
// The median, and beside it the range it comes from: "3 (2.85-3.3)".
const totalCell = (t) => [num(t.total), " (", num(t.range[0]), "-", num(t.range[1]), ")"];

// The columns: key (for data-col and sorting), head, group (the header row above), title, get(s).
function columns(study) {
  const m = study.metrics;
  const ms = `time per frame in ms, the median of ${study.runs} run${study.runs === 1 ? "" : "s"}`;
  const range = "; in brackets the spread of the runs (their range, from 5 runs on without the fastest and the slowest)";
  return [
    { key: "knob", head: "knob", get: (s) => s.knob, cell: textCell },
    { key: "value", head: "value", get: (s) => s.value, cell: textCell },
    { key: "polygons", head: "polygons", get: (s) => s.polygons, cell: numberCell, title: "polygons drawn" },
    { key: "total", head: "total", group: "time, ms", get: (s) => s.time.total, cell: (v, s) => totalCell(s.time), title: `total ${ms}${range}` },
    ...STAGES.map((st) => ({ key: `ms-${st}`, head: st, group: "time, ms", get: (s) => s.time.stages[st], cell: numberCell, title: `${st} stage: ${ms}` })),
    { key: "rmse", head: "mean", group: "RMSE", get: (s) => s.error.rmse_mean, cell: numberCell, title: m.rmse },
    ...["R", "G", "B"].map((c, k) => ({ key: `rmse-${c.toLowerCase()}`, head: c, group: "RMSE", get: (s) => s.error.rmse[k], cell: numberCell, title: m.rmse })),
    { key: "max", head: "max", get: (s) => s.error.max_mean, cell: numberCell, title: m.max },
    { key: "coverage", head: "coverage wrong", get: (s) => s.error.coverage_wrong, cell: numberCell, title: m.coverage_wrong },
    { key: "depth-order", head: "depth order wrong", get: (s) => s.error.depth_order_wrong, cell: numberCell, title: m.depth_order_wrong },
    { key: "highlight", head: "highlight Δ", get: (s) => s.error.highlight.difference, cell: numberCell, title: m.highlight },
    { key: "pareto", head: "Pareto", get: (s) => (s.pareto ? 0 : 1), cell: (v) => el("span", { class: v ? "" : "on-front" }, v ? "no" : "yes"),
      title: "on the Pareto front: no setting is both as fast and as accurate, and better at one" },
  ];
}

// The baseline timed last, as a row under the settings (not sorted with them, not selectable):
// its times in their columns, and in place of the errors what it is. Null when there is none.
function lastRow(study, cols) {
  const base = study.settings.find((s) => s.baseline);
  if (!study.baselineLast || !base) return null;
  const row = { ...base, value: "timed last", time: study.baselineLast };
  const timed = cols.filter((c) => c.group === "time, ms" || ["knob", "value", "polygons"].includes(c.key));
  return el("tfoot", {}, el("tr", { "data-key": "baseline-timed-last", class: "baseline-last" },
    el("th", { scope: "row" }, "baseline, timed last"),
    timed.map((c) => el("td", { "data-col": c.key }, c.cell(c.get(row), row))),
    el("td", { class: "range-note", colspan: String(cols.length - timed.length) },
      "the baseline timed again after every other setting: how far its two times differ is the noise")));
}

// study: checked accuracy.json; onSelect(id).
export function accuracyTable({ study, onSelect }) {
  const cols = columns(study);
  const rows = study.settings.map((s, order) => {
    const button = el("button", { type: "button", class: "rowsel", "data-key": s.id, "aria-pressed": "false" }, s.id);
    button.addEventListener("click", () => onSelect(s.id));
    const tr = el("tr", { "data-key": s.id, class: s.baseline ? "baseline" : null },
      el("th", { scope: "row" }, button),
      cols.map((c) => {
        const v = c.get(s);
        return el("td", { "data-col": c.key, class: c.key === "highlight" && v < 0 ? "negative" : null }, c.cell(v, s));
      }));
    tr.addEventListener("click", (e) => {
      if (!e.target.closest("button, a, input")) onSelect(s.id);
    });
    return { s, order, tr, button };
  });
  const tbody = el("tbody", {}, rows.map((r) => r.tr));
  const tfoot = lastRow(study, cols);

  // The sort: a column's key and +1 (up) or -1 (down); none at first (the file's order).
  let sort = { key: null, dir: 1 };
  const heads = new Map();
  const sortButton = (key, text, title) => {
    const b = el("button", { type: "button", class: "sort", "data-sort": key, title: title ? `${title} (click to sort)` : "click to sort" }, text);
    b.addEventListener("click", () => sortBy(key));
    const th = el("th", { scope: "col", "aria-sort": "none", "data-col": key }, b);
    heads.set(key, th);
    return th;
  };
  const groups = [];
  for (const c of cols) {
    const last = groups.at(-1);
    if (last && c.group && last.group === c.group) last.span += 1;
    else groups.push({ group: c.group, span: 1 });
  }
  const thead = el("thead", {},
    el("tr", { class: "groups" }, el("th", {}, ""), groups.map((g) => el("th", { colspan: String(g.span), scope: g.group ? "colgroup" : null }, g.group || ""))),
    el("tr", {}, sortButton("id", "setting", "the setting's id"), cols.map((c) => sortButton(c.key, c.head, c.title))));

  function sortBy(key) {
    sort = { key, dir: sort.key === key ? -sort.dir : 1 };
    const col = cols.find((c) => c.key === key);
    const get = col ? col.get : (s) => s.id;
    const ordered = [...rows].sort((a, b) => byValue(get(a.s), get(b.s)) * sort.dir || a.order - b.order);
    tbody.append(...ordered.map((r) => r.tr));
    for (const [k, th] of heads) th.setAttribute("aria-sort", k === key ? (sort.dir > 0 ? "ascending" : "descending") : "none");
  }

  const table = el("table", { class: "records accuracy-table", id: "acc-table" },
    el("caption", {}, "Every setting (click a header to sort, a row to select it)"), thead, tbody, tfoot);
  return {
    node: el("div", { class: "table-wrap" }, table),
    // The ids in the order the rows are shown.
    order: () => [...tbody.children].map((tr) => tr.dataset.key),
    button: (id) => rows.find((r) => r.s.id === id)?.button,
    select(id) {
      for (const r of rows) {
        r.tr.classList.toggle("selected", r.s.id === id);
        r.button.setAttribute("aria-pressed", r.s.id === id ? "true" : "false");
      }
    },
  };
}
