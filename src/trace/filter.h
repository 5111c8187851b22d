// What a trace is narrowed to: which stages, polygons and pixels it shows. Plain data, with no
// JSON: a stage asks it which polygons to witness (pipeline/witness.h).
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <set>

#include "base/stage.h"

namespace pt {

struct TraceFilter {
  std::array<bool, kStageCount> stages{true, true, true, true, true, true, true, true};
  std::optional<std::set<uint32_t>> polygons;  // only these polygon ids
  std::optional<std::array<int, 4>> window;    // pixels x0 <= i < x1, y0 <= j < y1
  // z-buffer snapshot every k polygons; 0: only the last
  int snapshot_every = 1;

  bool polygon(uint32_t id) const { return !polygons || polygons->count(id); }
  bool pixel(int i, int j) const {  // is pixel (i, j) in the window
    return !window ||
           (i >= (*window)[0] && i < (*window)[2] && j >= (*window)[1] && j < (*window)[3]);
  }
  bool window_overlaps(int x0, int x1, int j) const {  // does [x0, x1] on row j meet the window
    return !window ||
           (j >= (*window)[1] && j < (*window)[3] && x1 >= (*window)[0] && x0 < (*window)[2]);
  }
};

}  // namespace pt
