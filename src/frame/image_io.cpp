#include "frame/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "frame/image_module.h"

namespace pt {
namespace {

void write(const std::string& path, const ImageFormat& format,
           const std::vector<const void*>& subimages) {
  const std::string error = image_module().write(path, format, subimages);
  if (!error.empty()) throw std::runtime_error(path + ": " + error);
}

ImageFormat format(int w, int h, int channels, PixelType type) {
  ImageFormat f;
  f.width = w, f.height = h, f.channels = channels, f.type = type;
  return f;
}

std::vector<unsigned char> to_8bit(const std::vector<float>& rgb) {
  std::vector<unsigned char> px(rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i)
    px[i] = (unsigned char)std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255.0f);
  return px;
}

}  // namespace

void write_rgb_png(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  write(path, format(w, h, 3, PixelType::UInt8), {to_8bit(rgb).data()});
}

void write_rgb_gif(const std::string& path, int w, int h,
                   const std::vector<std::vector<float>>& frames, double fps) {
  ImageFormat f = format(w, h, 3, PixelType::UInt8);
  f.frames_per_second = {int(std::lround(fps * 1000)), 1000};  // a fraction
  f.numbers = {{"gif:LoopCount", 0}};                          // loop for ever
  std::vector<std::vector<unsigned char>> px;
  std::vector<const void*> subimages;
  for (const auto& frame : frames) px.push_back(to_8bit(frame));
  for (const auto& p : px) subimages.push_back(p.data());
  write(path, f, subimages);
}

void write_depth_exr(const std::string& path, int w, int h, const std::vector<float>& z) {
  // FLOAT, not HALF: OIIO would otherwise store depth at 11 bits of precision.
  ImageFormat f = format(w, h, 1, PixelType::Float);
  f.channel_names = {"Z"};
  // OpenEXR stamps the time of writing unless told a date: a fixed one keeps traces byte-identical.
  f.text = {{"compression", "zip"}, {"DateTime", "2000:01:01 00:00:00"}};
  write(path, f, {z.data()});
}

void write_depth_png(const std::string& path, int w, int h, const std::vector<float>& z, double zlo,
                     double zhi) {
  std::vector<unsigned char> px(z.size());
  const double range = zhi > zlo ? zhi - zlo : 1.0;
  for (size_t i = 0; i < z.size(); ++i) {
    if (z[i] >= 1.0f) {
      px[i] = 0;
      continue;
    }
    double t = std::clamp((z[i] - zlo) / range, 0.0, 1.0);
    px[i] = (unsigned char)std::lround(255.0 - t * 191.0);  // 255 nearest .. 64 farthest
  }
  write(path, format(w, h, 1, PixelType::UInt8), {px.data()});
}

std::string read_rgb_image(const std::string& path, long long max_pixels, int& w, int& h,
                           std::vector<float>& rgb) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "is a folder, not an image file";
  if (!std::filesystem::is_regular_file(path, ec))
    return "no such image file; the path is relative to the scene file";
  std::string error;
  auto in = image_module().open(path, true, error);  // PNG colours as stored, not divided by alpha
  if (!in) return "not an image OpenImageIO can read (PNG, JPEG, EXR): " + error;
  const ImageFormat& spec = in->format();
  // The header is checked before anything is allocated: a tiny file can claim a huge image.
  if (spec.width < 1 || spec.height < 1 || spec.depth != 1) return "has no pixels, or is a volume";
  if ((long long)spec.width * spec.height > max_pixels)
    return "is " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
           ", more than the limit of " + std::to_string(max_pixels) + " pixels; make it smaller";
  w = spec.width, h = spec.height;
  // RGB(A), or grey (with alpha): alpha is not colour
  const int channels = spec.channels >= 3 ? 3 : 1;
  std::vector<float> px(size_t(w) * h * channels);
  error = in->read(channels, PixelType::Float, px.data());
  if (!error.empty()) return "could not be read whole (damaged or cut short?): " + error;
  rgb.resize(size_t(w) * h * 3);
  for (size_t p = 0; p < size_t(w) * h; ++p)
    for (int c = 0; c < 3; ++c) {
      const float v = px[p * channels + std::min(c, channels - 1)];
      if (!std::isfinite(v))
        return "has a texel that is not a finite number (row " + std::to_string(p / w) + ")";
      rgb[p * 3 + c] = v;
    }
  return "";
}

}  // namespace pt
