#include "frame/image_io.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <OpenImageIO/imageio.h>

namespace pt {
namespace {

void write(const std::string& path, const OIIO::ImageSpec& spec, const void* data) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error(path + ": cannot create image writer: " + OIIO::geterror());
  if (!out->open(path, spec)) throw std::runtime_error(path + ": cannot open for writing: " + out->geterror());
  if (!out->write_image(spec.format, data)) throw std::runtime_error(path + ": write failed: " + out->geterror());
  if (!out->close()) throw std::runtime_error(path + ": close failed: " + out->geterror());
}

}  // namespace

void write_rgb_png(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  std::vector<unsigned char> px(rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i) px[i] = (unsigned char)std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255.0f);
  write(path, OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8), px.data());
}

void write_depth_exr(const std::string& path, int w, int h, const std::vector<float>& z) {
  // FLOAT, not HALF: OIIO would otherwise store depth at 11 bits of precision.
  OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"Z"};
  spec.attribute("compression", "zip");
  // OpenEXR stamps the time of writing unless told a date: a fixed one keeps traces byte-identical.
  spec.attribute("DateTime", "2000:01:01 00:00:00");
  write(path, spec, z.data());
}

void write_depth_png(const std::string& path, int w, int h, const std::vector<float>& z, double zlo, double zhi) {
  std::vector<unsigned char> px(z.size());
  const double range = zhi > zlo ? zhi - zlo : 1.0;
  for (size_t i = 0; i < z.size(); ++i) {
    if (z[i] >= 1.0f) { px[i] = 0; continue; }
    double t = std::clamp((z[i] - zlo) / range, 0.0, 1.0);
    px[i] = (unsigned char)std::lround(255.0 - t * 191.0);  // 255 nearest .. 64 farthest
  }
  write(path, OIIO::ImageSpec(w, h, 1, OIIO::TypeDesc::UINT8), px.data());
}

}  // namespace pt
