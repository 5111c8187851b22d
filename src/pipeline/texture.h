// Texture lookup: the surface colour C that E24 multiplies, per polygon, vertex or pixel.
#pragma once
#include "scene/scene.h"

namespace pt {

// The texel colour at (u, v): nearest takes the texel whose square holds the point; bilinear
// weighs the four texels whose centres surround it. The image repeats outside [0, 1].
dvec3 sample(const Texture& t, dvec2 uv);

// The colour C that E24 multiplies: the texture's at uv, else the material's.
inline dvec3 surface_colour(const Material& m, dvec2 uv) {
  return m.texture ? sample(*m.texture, uv) : m.colour;
}

}  // namespace pt
