// Writing buffers as image files with OpenImageIO: colour and z-buffer snapshots as PNG for
// people, depth as 32-bit float EXR (channel "Z") for programs.
#pragma once
#include <string>
#include <vector>

namespace pt {

// Linear RGB in [0, 1] (clamped), rounded to 8 bits; no gamma: the lecture's values as they are.
void write_rgb_png(const std::string& path, int w, int h, const std::vector<float>& rgb);
void write_depth_exr(const std::string& path, int w, int h, const std::vector<float>& z);
// Grey levels a person can read: zlo is white, zhi dark grey, the empty far plane (z = 1) black.
void write_depth_png(const std::string& path, int w, int h, const std::vector<float>& z, double zlo,
                     double zhi);

// An animated GIF of RGB frames (each w x h, linear [0, 1] clamped to 8 bits), at fps frames per
// second.
void write_rgb_gif(const std::string& path, int w, int h,
                   const std::vector<std::vector<float>>& frames, double fps);

// Reads an image's first three channels (a grey image is repeated into three) as float RGB,
// row 0 at the top, values as stored. Returns "" or what is wrong, for the caller to place.
std::string read_rgb_image(const std::string& path, long long max_pixels, int& w, int& h,
                           std::vector<float>& rgb);

}  // namespace pt
