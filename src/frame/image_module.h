// OpenImageIO, loaded only when a run reads or writes an image. Debian's libOpenImageIO links
// about 260 libraries (OpenCV, OpenVDB, FFmpeg, GDAL through them, ...) whose loading costs each
// process about 0.3 s and 116 MB of resident memory at start, before main. A render that writes
// no file (bench, the tests of the stages, `--help`) never needs them, so every use of OpenImageIO
// is in one module, frame/oiio_module.cpp, which image_module() opens the first time it is asked.
// The interface is the few calls pipetrace makes, in OpenImageIO's own terms.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pt {

enum class PixelType { UInt8, UInt16, Float };

// What an image file holds (one subimage), or is to hold when written.
struct ImageFormat {
  int width = 0, height = 0, depth = 1, channels = 0;
  PixelType type = PixelType::UInt8;
  std::vector<std::string> channel_names;  // empty when written: the format's own
  int alpha_channel = -1;                  // when written: -1 for the format's own
  // Written with the file: OpenImageIO attributes ("compression", "png:filter", ...).
  std::vector<std::pair<std::string, std::string>> text;
  std::vector<std::pair<std::string, int>> numbers;
  std::array<int, 2> frames_per_second{0, 0};  // a rational, for an animation; {0, 0}: none
};

// An open image file, read a subimage at a time.
class ImageFile {
 public:
  virtual ~ImageFile() = default;
  virtual const ImageFormat& format() const = 0;
  virtual bool seek(int subimage) = 0;  // false when there is no such subimage
  // The first `channels` channels of the current subimage as `type`, into `pixels`
  // (width x height x channels values, row 0 at the top). Returns "" or what went wrong.
  virtual std::string read(int channels, PixelType type, void* pixels) = 0;
};

struct Roi {
  int x0, x1, y0, y1;  // pixels x0 .. x1 - 1 across, y0 .. y1 - 1 down
};
enum class AlignX { Left, Center, Right };
enum class AlignY { Baseline, Center };

// An 8-bit RGB picture drawn on with ImageBufAlgo: colours are floats in [0, 1].
class ImageSurface {
 public:
  virtual ~ImageSurface() = default;
  virtual void box(int i0, int j0, int i1, int j1, std::array<float, 3> c, bool fill, Roi roi) = 0;
  virtual void line(int x0, int y0, int x1, int y1, std::array<float, 3> c, Roi roi) = 0;
  // Returns "" or why the text could not be drawn.
  virtual std::string text(int x, int y, const std::string& s, int size, const std::string& font,
                           std::array<float, 3> c, AlignX ax, AlignY ay, Roi roi) = 0;
  // w x h linear RGB floats, each pixel an m x m square (nearest), top-left corner at (x, y).
  virtual void image(int x, int y, int w, int h, const float* rgb, int m) = 0;
  // Returns "" or what went wrong. The PNG carries no time stamp: its bytes are the pixels'.
  virtual std::string save(const std::string& path) const = 0;
};

class ImageModule {
 public:
  virtual ~ImageModule() = default;
  // One image, or the frames of an animation (each of `format`): "" or what went wrong.
  virtual std::string write(const std::string& path, const ImageFormat& format,
                            const std::vector<const void*>& subimages) const = 0;
  // `unassociated`: colours as stored, not divided by alpha. Null, with `error` set, when the
  // file cannot be opened as an image.
  virtual std::unique_ptr<ImageFile> open(const std::string& path, bool unassociated,
                                          std::string& error) const = 0;
  virtual std::unique_ptr<ImageSurface> surface(int w, int h, std::array<float, 3> fill) const = 0;
  // Bytes in base64 (Strutil::base64_encode), for the data: URLs of pipetrace export's file.
  virtual std::string base64(std::string_view bytes) const = 0;
};

// The module, loaded on first use (from pipetrace's own folder, else where the build put it).
// Throws with the path tried and what the loader said when it cannot be loaded.
const ImageModule& image_module();

}  // namespace pt

// The module's one entry point, extern "C" pipetrace_image_module(), returns its ImageModule.
