// Building the page. Every string reaches the DOM as a text node or through setAttribute:
// nothing here parses HTML, so a string from a trace can never become markup or script.

const SVG_NS = "http://www.w3.org/2000/svg";

function fill(node, attrs, children) {
  for (const [key, value] of Object.entries(attrs || {})) {
    if (value === undefined || value === null || value === false) continue;
    if (key === "text") node.textContent = String(value);
    else if (key.startsWith("on") && typeof value === "function") node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value === true ? "" : String(value));
  }
  for (const child of children.flat(Infinity)) {
    if (child === undefined || child === null || child === false) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

// el("td", {class: "num", title: "0.1"}, "0.1"): an HTML element with attributes and children.
export function el(tag, attrs, ...children) {
  return fill(document.createElement(tag), attrs, children);
}

// The same for SVG elements.
export function svg(tag, attrs, ...children) {
  return fill(document.createElementNS(SVG_NS, tag), attrs, children);
}

export function clear(node) {
  node.replaceChildren();
  return node;
}

// A short paragraph of a given kind: "note", "warn" or "error".
export function note(kind, ...children) {
  return el("p", { class: `note ${kind}` }, ...children);
}

export function code(text) {
  return el("code", {}, text);
}
