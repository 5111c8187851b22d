// The exported file's script: KaTeX first (katex.js takes it from here instead of loading it),
// then the viewer itself. Modules run in the order they are imported, so KaTeX is in place
// before main.js boots.
import "./katex-global.js";
import "../app/js/main.js";
