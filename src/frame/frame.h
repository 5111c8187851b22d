// The image the shade stage makes: linear RGB, row 0 at the top, 3 floats per pixel, and the
// depth of each pixel as the z-buffer left it (1: background).
#pragma once
#include <vector>

namespace pt {

struct Frame {
  int width = 0, height = 0;
  std::vector<float> rgb;
  std::vector<float> depth;
};

}  // namespace pt
