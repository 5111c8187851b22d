// A picture of the W x H image (the final colour, a z-buffer snapshot) drawn with one screen
// square per pixel, where a click picks the pixel under the pointer and a frame marks the
// chosen one.
import { el } from "../dom.js";

export function pixelImage({ W, H, alt, onPixel, width }) {
  const img = el("img", { class: "pixelated", alt, width: String(width), height: String(Math.round((width * H) / W)), draggable: "false" });
  const marker = el("div", { class: "pixel-marker", hidden: true });
  const missing = el("div", { class: "image-missing", hidden: true });
  const frame = el("div", { class: "pixel-frame", style: `width: ${width}px; aspect-ratio: ${W} / ${H}` }, img, marker, missing);
  img.addEventListener("click", (e) => {
    const box = img.getBoundingClientRect();
    const i = Math.floor(((e.clientX - box.left) / box.width) * W);
    const j = Math.floor(((e.clientY - box.top) / box.height) * H);
    if (i >= 0 && j >= 0 && i < W && j < H) onPixel([i, j]);
  });
  return {
    node: frame,
    img,
    // src: a URL the caller checked, or null with the words to show in its place.
    setSrc(src, words) {
      img.hidden = !src;
      missing.hidden = Boolean(src);
      missing.textContent = src ? "" : words || "";
      if (src && img.getAttribute("src") !== src) img.setAttribute("src", src);
      if (!src) img.removeAttribute("src");
    },
    setPixel(p) {
      marker.hidden = !p;
      if (!p) return;
      marker.style.left = `${(p[0] / W) * 100}%`;
      marker.style.top = `${(p[1] / H) * 100}%`;
      marker.style.width = `${100 / W}%`;
      marker.style.height = `${100 / H}%`;
    },
  };
}

// A width on screen for the image: a whole number of screen pixels per image pixel.
export function fitWidth(W, room) {
  return W * Math.max(1, Math.floor(room / W)) || room;
}
