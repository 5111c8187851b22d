// Many samples per pixel: the stages draw on a grid `side` times the image each way, and each
// pixel of the image is then the mean of its side x side samples (a box filter).
#pragma once
#include "frame/frame.h"

namespace pt {

// Colour: the mean of the samples, each clamped to [0, 1] first (what a picture of the sample
// grid would show). Depth: the nearest of the samples.
Frame resolve(const Frame& grid, int side);

}  // namespace pt
