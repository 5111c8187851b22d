#include "frame/image_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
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


namespace {
std::vector<unsigned char> to_8bit(const std::vector<float>& rgb) {
  std::vector<unsigned char> px(rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i) px[i] = (unsigned char)std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255.0f);
  return px;
}
}  // namespace

void write_rgb_png(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  write(path, OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8), to_8bit(rgb).data());
}

void write_rgb_gif(const std::string& path, int w, int h, const std::vector<std::vector<float>>& frames, double fps) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error(path + ": cannot create a GIF writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
  const int rate[2] = {int(std::lround(fps * 1000)), 1000};  // frames per second, as a fraction
  spec.attribute("FramesPerSecond", OIIO::TypeRational, rate);
  spec.attribute("gif:LoopCount", 0);  // loop for ever
  std::vector<OIIO::ImageSpec> specs(frames.size(), spec);
  if (!out->open(path, int(specs.size()), specs.data())) throw std::runtime_error(path + ": cannot open for writing: " + out->geterror());
  for (size_t f = 0; f < frames.size(); ++f) {
    if (f && !out->open(path, specs[f], OIIO::ImageOutput::AppendSubimage)) throw std::runtime_error(path + ": " + out->geterror());
    if (!out->write_image(OIIO::TypeDesc::UINT8, to_8bit(frames[f]).data())) throw std::runtime_error(path + ": write failed: " + out->geterror());
  }
  if (!out->close()) throw std::runtime_error(path + ": close failed: " + out->geterror());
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

std::string read_rgb_image(const std::string& path, long long max_pixels, int& w, int& h, std::vector<float>& rgb) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "is a folder, not an image file";
  if (!std::filesystem::is_regular_file(path, ec)) return "no such image file; the path is relative to the scene file";
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // PNG colours as stored, not divided by alpha
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) return "not an image OpenImageIO can read (PNG, JPEG, EXR): " + OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  // The header is checked before anything is allocated: a tiny file can claim a huge image.
  if (spec.width < 1 || spec.height < 1 || spec.depth != 1) return "has no pixels, or is a volume";
  if ((long long)spec.width * spec.height > max_pixels)
    return "is " + std::to_string(spec.width) + " x " + std::to_string(spec.height) + ", more than the limit of " +
           std::to_string(max_pixels) + " pixels; make it smaller";
  w = spec.width, h = spec.height;
  const int channels = spec.nchannels >= 3 ? 3 : 1;  // RGB(A), or grey (with alpha): alpha is not colour
  std::vector<float> px(size_t(w) * h * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, px.data()))
    return "could not be read whole (damaged or cut short?): " + in->geterror();
  rgb.resize(size_t(w) * h * 3);
  for (size_t p = 0; p < size_t(w) * h; ++p)
    for (int c = 0; c < 3; ++c) {
      const float v = px[p * channels + std::min(c, channels - 1)];
      if (!std::isfinite(v)) return "has a texel that is not a finite number (row " + std::to_string(p / w) + ")";
      rgb[p * 3 + c] = v;
    }
  return "";
}

}  // namespace pt
