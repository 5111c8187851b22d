// Reading and writing image files in the tests, through OpenImageIO (pipetrace's image module,
// frame/image_module.h) and nothing of pipetrace's own: a test checks the files pipetrace wrote
// as any other program would read them.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "frame/image_module.h"

namespace pt::test {

template <class T>
constexpr PixelType pixel_type() {
  return sizeof(T) == 1 ? PixelType::UInt8 : sizeof(T) == 2 ? PixelType::UInt16 : PixelType::Float;
}

template <class T>
struct Subimage {
  ImageFormat format;
  std::vector<T> px;
};

// Every subimage of the file in order (the frames of a GIF, each as composed on the last), each
// channel (or the first `channels`) as T. Fails the test when the file cannot be read.
template <class T>
std::vector<Subimage<T>> read_subimages(const std::string& path, int channels = 0) {
  std::string error;
  auto in = image_module().open(path, false, error);
  REQUIRE_MESSAGE(in, path << ": " << error);
  std::vector<Subimage<T>> out;
  for (int k = 0; in->seek(k); ++k) {
    Subimage<T>& s = out.emplace_back();
    s.format = in->format();
    if (channels) s.format.channels = channels;
    s.px.resize(size_t(s.format.width) * s.format.height * s.format.channels);
    error = in->read(s.format.channels, pixel_type<T>(), s.px.data());
    REQUIRE_MESSAGE(error.empty(), path << " (subimage " << k << "): " << error);
  }
  return out;
}

// The first subimage; `format` gets its width, height, channels and channel names.
template <class T>
std::vector<T> read_image(const std::string& path, ImageFormat& format, int channels = 0) {
  std::vector<Subimage<T>> all = read_subimages<T>(path, channels);
  REQUIRE_MESSAGE(!all.empty(), path << ": no image in it");
  format = all[0].format;
  return std::move(all[0].px);
}

// Writes w x h pixels of nch channels of T, row 0 at the top; `alpha`: which channel is alpha.
template <class T>
void write_image(const std::string& path, int w, int h, int nch, const T* px,
                 std::vector<std::string> names = {}, int alpha = -1) {
  ImageFormat f;
  f.width = w, f.height = h, f.channels = nch, f.type = pixel_type<T>();
  f.channel_names = std::move(names), f.alpha_channel = alpha;
  const std::string error = image_module().write(path, f, {px});
  REQUIRE_MESSAGE(error.empty(), path << ": " << error);
}

}  // namespace pt::test
