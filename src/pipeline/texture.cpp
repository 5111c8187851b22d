#include "pipeline/texture.h"

#include <cmath>

namespace pt {

dvec3 sample(const Texture& t, dvec2 uv) {
  // (u, v) -> continuous texel coordinates, column from the left and row from the *top*,
  // since v = 0 is the bottom of the image.
  const double x = uv.x * t.width, y = (1.0 - uv.y) * t.height;
  auto wrap = [](long long i, int n) { return int(((i % n) + n) % n); };
  auto texel = [&](long long c, long long r) {
    const float* p = &t.rgb[(size_t(wrap(r, t.height)) * t.width + wrap(c, t.width)) * 3];
    return dvec3(p[0], p[1], p[2]);
  };
  if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > 1e15 || std::abs(y) > 1e15)
    return texel(0, 0);
  // Nearest: the texel whose square holds (u, v), a boundary belonging to the texel above it
  // in u and in v alike (u = 0 is the first column, v = 0 the bottom row).
  if (t.sampling == Sampling::Nearest)
    return texel((long long)std::floor(x), t.height - 1 - (long long)std::floor(uv.y * t.height));
  // Texel (c, r) has its centre at (c + 1/2, r + 1/2).
  const double fx = x - 0.5, fy = y - 0.5;
  const long long c0 = (long long)std::floor(fx), r0 = (long long)std::floor(fy);
  const double s = fx - double(c0), q = fy - double(r0);
  return (1 - s) * (1 - q) * texel(c0, r0) + s * (1 - q) * texel(c0 + 1, r0) +
         (1 - s) * q * texel(c0, r0 + 1) + s * q * texel(c0 + 1, r0 + 1);
}

}  // namespace pt
