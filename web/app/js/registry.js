// Which table view and which picture each stage gets.
import { worldView } from "./stages/world.js";
import { eyeView } from "./stages/eye.js";
import { cullView } from "./stages/cull.js";
import { clipView } from "./stages/clip.js";
import { screenView } from "./stages/screen.js";
import { rasterView } from "./stages/raster.js";
import { depthView } from "./stages/depth.js";
import { shadeView } from "./stages/shade.js";
import { screenPicture } from "./pictures/screen.js";
import { spanPicture } from "./pictures/spans.js";
import { zbufferPicture } from "./pictures/zbuffer.js";

export const VIEWS = {
  world: worldView, eye: eyeView, cull: cullView, clip: clipView,
  screen: screenView, raster: rasterView, depth: depthView, shade: shadeView,
};

export const PICTURES = {
  world: screenPicture, eye: screenPicture, cull: screenPicture, clip: screenPicture, screen: screenPicture,
  raster: spanPicture, depth: zbufferPicture, shade: (ctx) => screenPicture({ ...ctx, fill: "shade" }),
};
