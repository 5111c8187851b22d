// A table of records. Each row starts with a <button> that selects it (so the keyboard can
// reach every row); the selected row may open a detail row beneath it.
import { el } from "./dom.js";
import { value } from "./format.js";
import { differingFields, toNine } from "./compare.js";

const PAGE = 300;

// Comparing two traces (compare.js): the compared trace's view is built first, off the page,
// while `collecting` keeps each of its tables' rows by key; the shown trace's view is built
// next, each of its tables finding its counterpart by the same name and order in
// `counterparts`, and each row its counterpart by key. A cell whose text or exact values
// (the titles of its numbers) differ is marked, the compared value in its tooltip.
let collecting = null;
let counterparts = null;
let made = 0;

export function collectTables(build) {
  collecting = new Map();
  made = 0;
  try {
    build();
    return collecting;
  } finally {
    collecting = null;
  }
}

export function withCounterparts(tables, build) {
  counterparts = tables;
  made = 0;
  try {
    return build();
  } finally {
    counterparts = null;
  }
}

// What a cell shows: its text and the values its numbers carry in their titles, each number to
// 9 significant digits, as compare.js compares records (the text shows 6).
const nine = (t) => (t !== "" && Number.isFinite(Number(t)) ? String(toNine(Number(t))) : t);
function signature(v) {
  if (!(v instanceof Node)) return typeof v === "number" ? nine(String(v)) : JSON.stringify(v);
  const titled = v.nodeType === 1 ? [v, ...v.querySelectorAll("[title]")].filter((n) => n.hasAttribute("title")) : [];
  const titles = titled.map((n) => nine(n.getAttribute("title")));
  return `${v.textContent}|${titles.join("|")}`;
}

// counterpart: { row, columns } of the compared trace's table, whose cells are its own view's (a cell
// may read its view's other rows).
function compareCells(tr, columns, counterpart) {
  if (counterpart === undefined) {
    tr.classList.add("only-here");
    tr.title = "not in the compared trace";
    return;
  }
  const { row: other, columns: theirColumns } = counterpart;
  columns.forEach((c, k) => {
    // By heading: one trace's table may have a column the other's has not (an animation's).
    const their = theirColumns.find((t) => t.head === c.head);
    if (!their) return;
    const mine = c.cell(tr.record), theirs = their.cell(other);
    if (signature(mine) === signature(theirs)) return;
    const td = tr.children[k + 1];
    td.classList.add("differs");
    td.title = `compared trace: ${theirs instanceof Node ? theirs.textContent : String(theirs)}`;
    tr.classList.add("differs");
  });
  // Fields the table does not show may differ too: the row names them.
  const fields = differingFields(tr.record, other);
  if (!fields.length) return;
  tr.classList.add("differs");
  const th = tr.children[0];
  th.title = `differs from the compared trace in: ${fields.join(", ")}`;
  th.dataset.differs = fields.join(",");
}

// columns: [{ head, cell(row) -> Node | number | array | string, title? }]
// rows: the records; key(row) -> string; label(row) -> the button's text
// onSelect(row); detail(row) -> Node | null
export function recordTable({ caption, columns, rows, key, label, onSelect, detail, name }) {
  const id = `${name || ""}#${made++}`;
  if (collecting) collecting.set(id, { columns, rows: new Map(rows.map((r) => [key(r), r])) });
  const others = counterparts ? counterparts.get(id) || { columns: [], rows: new Map() } : null;
  const tbody = el("tbody");
  const byKey = new Map();
  let shown = 0;
  let selectedKey = null;
  let detailRow = null;

  const more = el("button", { class: "more", type: "button" });
  more.addEventListener("click", () => showMore());

  function makeRow(row) {
    const k = key(row);
    const button = el("button", { type: "button", class: "rowsel", "data-key": k, "aria-pressed": "false" }, label(row));
    button.addEventListener("click", () => onSelect(row));
    const tr = el("tr", { "data-key": k },
      el("th", { scope: "row" }, button),
      columns.map((c) => {
        const v = c.cell(row);
        return el("td", { class: c.cls || "" }, v instanceof Node ? v : value(v));
      }));
    tr.addEventListener("click", (e) => {
      if (!e.target.closest("button, a, input")) onSelect(row);
    });
    if (others) {
      tr.record = row;
      const theirs = others.rows.get(k);
      compareCells(tr, columns, theirs === undefined ? undefined : { row: theirs, columns: others.columns });
    }
    byKey.set(k, tr);
    return tr;
  }

  function showMore(upTo = shown + PAGE) {
    const end = Math.min(rows.length, Math.max(upTo, shown + 1));
    for (; shown < end; shown++) tbody.append(makeRow(rows[shown]));
    more.hidden = shown >= rows.length;
    more.textContent = `show ${Math.min(PAGE, rows.length - shown)} more of ${rows.length - shown}`;
  }
  showMore(PAGE);

  const table = el("table", { class: "records", "data-table": name || "" },
    caption ? el("caption", {}, caption) : null,
    el("thead", {}, el("tr", {}, el("th", { scope: "col" }, ""), columns.map((c) => el("th", { scope: "col", title: c.title || null }, c.head)))),
    tbody);

  // Select the row with this key (or none), opening its detail row.
  function setSelected(k) {
    if (detailRow) detailRow.remove();
    detailRow = null;
    if (selectedKey !== null && byKey.has(selectedKey)) mark(byKey.get(selectedKey), false);
    selectedKey = k;
    if (k === null || k === undefined) return;
    const index = rows.findIndex((r) => key(r) === k);
    if (index < 0) return;
    if (index >= shown) showMore(index + 1);
    const tr = byKey.get(k);
    mark(tr, true);
    if (!tr.closest("tr.detail")) tr.scrollIntoView({ block: "nearest" });
    const d = detail ? detail(rows[index]) : null;
    if (d) {
      detailRow = el("tr", { class: "detail" }, el("td", { colspan: String(columns.length + 1) }, d));
      tr.after(detailRow);
    }
  }

  return { node: el("div", { class: "table-wrap" }, table, more), setSelected, rowOf: (k) => byKey.get(k) };
}

function mark(tr, on) {
  tr.classList.toggle("selected", on);
  const b = tr.querySelector("button.rowsel");
  if (b) b.setAttribute("aria-pressed", on ? "true" : "false");
}
