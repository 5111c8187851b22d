// What each vertex carries besides its position, as the planner lays it out for the drawn
// objects' shading; the clip, raster and shade stages read and interpolate it.
#pragma once
#include "base/json.h"

namespace pt {

// Room for every slot at once (I 3, A 3, S 3, N 3, P 3, uv 2), and with E26's 1/w one more.
constexpr int kMaxAttributes = 17;
constexpr int kMaxValues = kMaxAttributes + 1;

// The values each vertex carries through clipping (E13) and rasterization (E20-E22, E26),
// packed one after another; a slot is -1 where no drawn object needs it, and then costs nothing.
struct Attributes {
  int I = -1;  // Gouraud, untextured: the intensity E24 gives at the vertex (3)
  // Gouraud, textured: E24's parts, I = C A + S with C the texel per pixel (3 + 3)
  int A = -1, S = -1;
  int N = -1, P = -1;  // Phong: the world-space normal and position (3 + 3), for E24 per pixel
  int uv = -1;         // textured objects: texture coordinates (2)
  int count = 0;
  int add(int size) { return (count += size) - size; }  // the planner keeps count <= kMaxAttributes
  ojson to_json() const;                                // the slots, for the plan
  // One vertex's (or span end's) values by name, {"I": [r, g, b], "uv": [u, v]}; with over_w,
  // values divided by w ("I/w") followed by "1/w", as perspective-correct interpolation holds them.
  ojson named(const double* v, bool over_w = false) const;
};

}  // namespace pt
