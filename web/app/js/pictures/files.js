// The PNG pictures a stage drew of itself (the "pictures" of its header), shown as they are.
// Names come from the trace, so each must match the pattern of a stage picture (load.js).
import { el, note } from "../dom.js";
import { arr, obj, str } from "../check.js";
import { pictureURL } from "../load.js";
import { leftOut } from "../embedded.js";

export function stageFiles(trace, data) {
  const list = arr(obj(data).pictures);
  if (!list.length) return null;
  const figures = list.map((p) => {
    const name = str(obj(p).file), url = pictureURL(trace.base, name, "stage");
    if (!url && leftOut(name)) return note("warn", "Left out of this exported file to keep it under its size limit: ", el("code", {}, name));
    if (!url) return note("error", "A picture with a file name pipetrace does not write was not shown: ", el("code", {}, name));
    return el("figure", { class: "stage-file" },
      el("img", { src: url, alt: str(obj(p).shows), loading: "lazy" }),
      el("figcaption", {}, el("code", {}, name), " ", str(obj(p).shows)));
  });
  return el("section", { class: "stage-files" }, el("h3", {}, "Pictures pipetrace drew of this stage (PNG files in the trace)"), ...figures);
}
