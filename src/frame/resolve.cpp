#include "frame/resolve.h"

#include <algorithm>

namespace pt {

Frame resolve(const Frame& grid, int side) {
  Frame out;
  out.width = grid.width / side, out.height = grid.height / side;
  out.rgb.assign(size_t(out.width) * out.height * 3, 0.0f);
  out.depth.assign(size_t(out.width) * out.height, 1.0f);
  const float weight = 1.0f / float(side * side);
  for (int y = 0; y < grid.height; ++y)
    for (int x = 0; x < grid.width; ++x) {
      const size_t g = size_t(y) * grid.width + x, p = size_t(y / side) * out.width + x / side;
      for (int c = 0; c < 3; ++c)
        out.rgb[3 * p + c] += std::clamp(grid.rgb[3 * g + c], 0.0f, 1.0f) * weight;
      out.depth[p] = std::min(out.depth[p], grid.depth[g]);
    }
  return out;
}

}  // namespace pt
