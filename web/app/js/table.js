// A table of records. Each row starts with a <button> that selects it (so the keyboard can
// reach every row); the selected row may open a detail row beneath it.
import { el } from "./dom.js";
import { value } from "./format.js";

const PAGE = 300;

// columns: [{ head, cell(row) -> Node | number | array | string, title? }]
// rows: the records; key(row) -> string; label(row) -> the button's text
// onSelect(row); detail(row) -> Node | null
export function recordTable({ caption, columns, rows, key, label, onSelect, detail, name }) {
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
