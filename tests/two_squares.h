// A scene two tests work out by hand (test_explain.cpp, test_diff.cpp): two unlit squares facing
// the eye, parallel to the view plane. The near one (ze = 3, red) is drawn first, the far one
// (ze = 5, blue) second, so in their overlap the far fragment fails E19. Camera: D = 1, F = 10,
// h = 1 on a 20 x 20 image; both squares cover the image centre. The near one's name holds
// markup, which no output may run.
#pragma once

namespace {

const char* kTwoSquares = R"({
  "pipetrace": 1,
  "image": { "width": 20, "height": 20 },
  "camera": { "eye": [0, 0, 0], "target": [0, 0, 1], "up": [0, 1, 0], "D": 1, "F": 10, "h": 1 },
  "shading": "none",
  "objects": [
    { "name": "near <b>red</b>", "material": { "color": [0.8, 0.1, 0.1] },
      "vertices": [[-1, -1, 3], [-1, 1, 3], [1, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2, 3]] },
    { "name": "far blue", "material": { "color": [0.1, 0.1, 0.8] },
      "vertices": [[-2, -2, 5], [-2, 2, 5], [2, 2, 5], [2, -2, 5]], "faces": [[0, 1, 2, 3]] }
  ]
})";

}  // namespace
