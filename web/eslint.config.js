// ESLint (flat config) for the viewer (browser ES modules) and its tests (Node). Besides
// catching mistakes it enforces the viewer's safety rule: no HTML parsing of any string.
const browser = Object.fromEntries(["window", "document", "location", "history", "fetch", "URL", "URLSearchParams", "XMLHttpRequest",
  "Node", "CSS", "console", "setTimeout", "clearTimeout", "requestAnimationFrame"].map((g) => [g, "readonly"]));
const node = Object.fromEntries(["process", "console", "setTimeout", "clearTimeout", "URL", "Buffer", "fetch", "structuredClone"].map((g) => [g, "readonly"]));

const rules = {
  "no-undef": "error",
  "no-unused-vars": ["error", { args: "after-used", caughtErrors: "none" }],
  "no-redeclare": "error",
  "no-dupe-keys": "error",
  "no-unreachable": "error",
  "no-constant-condition": ["error", { checkLoops: false }],
  "no-self-assign": "error",
  "no-shadow-restricted-names": "error",
  "no-var": "error",
  "prefer-const": "error",
  eqeqeq: ["error", "always"],
  "no-eval": "error",
  "no-implied-eval": "error",
  "no-new-func": "error",
  "no-script-url": "error",
};

// Nothing in the viewer may parse a string as HTML: build DOM with createElement and textContent.
const noHtml = {
  "no-restricted-properties": ["error",
    { property: "innerHTML", message: "build DOM with el() / textContent" },
    { property: "outerHTML", message: "build DOM with el() / textContent" },
    { property: "insertAdjacentHTML", message: "build DOM with el() / textContent" },
    { object: "document", property: "write", message: "build DOM with el() / textContent" },
    { property: "createContextualFragment", message: "build DOM with el() / textContent" }],
  "no-restricted-globals": ["error", { name: "DOMParser", message: "no HTML parsing" }],
};

export default [
  { files: ["app/**/*.js"], languageOptions: { ecmaVersion: "latest", sourceType: "module", globals: browser }, rules: { ...rules, ...noHtml } },
  { files: ["export/**/*.js"], languageOptions: { ecmaVersion: "latest", sourceType: "module", globals: browser }, rules: { ...rules, ...noHtml } },
  { files: ["tests/**/*.mjs", "export/**/*.mjs", "engines.mjs", "eslint.config.js"], languageOptions: { ecmaVersion: "latest", sourceType: "module", globals: node }, rules },
];
