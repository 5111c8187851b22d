// The image module (frame/image_module.h): every call pipetrace makes to OpenImageIO. Built as
// libpipetrace_images.so, which a run loads the first time it reads or writes an image.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include "frame/image_module.h"

namespace pt {
namespace {

namespace IBA = OIIO::ImageBufAlgo;

OIIO::TypeDesc type_desc(PixelType t) {
  return t == PixelType::UInt8    ? OIIO::TypeDesc::UINT8
         : t == PixelType::UInt16 ? OIIO::TypeDesc::UINT16
                                  : OIIO::TypeDesc::FLOAT;
}

OIIO::ImageSpec spec_of(const ImageFormat& f) {
  OIIO::ImageSpec spec(f.width, f.height, f.channels, type_desc(f.type));
  if (!f.channel_names.empty()) spec.channelnames = f.channel_names;
  if (f.alpha_channel >= 0) spec.alpha_channel = f.alpha_channel;
  for (const auto& [name, value] : f.text) spec.attribute(name, value);
  for (const auto& [name, value] : f.numbers) spec.attribute(name, value);
  if (f.frames_per_second[1])
    spec.attribute("FramesPerSecond", OIIO::TypeRational, f.frames_per_second.data());
  return spec;
}

ImageFormat format_of(const OIIO::ImageSpec& s) {
  ImageFormat f;
  f.width = s.width, f.height = s.height, f.depth = s.depth, f.channels = s.nchannels;
  f.type = s.format == OIIO::TypeDesc::UINT8    ? PixelType::UInt8
           : s.format == OIIO::TypeDesc::UINT16 ? PixelType::UInt16
                                                : PixelType::Float;
  f.channel_names = s.channelnames;
  f.alpha_channel = s.alpha_channel;
  return f;
}

class OiioFile final : public ImageFile {
 public:
  explicit OiioFile(std::unique_ptr<OIIO::ImageInput> in)
      : in_(std::move(in)), format_(format_of(in_->spec())) {}
  const ImageFormat& format() const override { return format_; }
  bool seek(int subimage) override {
    if (!in_->seek_subimage(subimage, 0)) return false;
    subimage_ = subimage, format_ = format_of(in_->spec());
    return true;
  }
  std::string read(int channels, PixelType type, void* pixels) override {
    return in_->read_image(subimage_, 0, 0, channels, type_desc(type), pixels) ? ""
                                                                               : in_->geterror();
  }

 private:
  std::unique_ptr<OIIO::ImageInput> in_;
  ImageFormat format_;
  int subimage_ = 0;
};

OIIO::ROI roi_of(Roi r) { return OIIO::ROI(r.x0, r.x1, r.y0, r.y1, 0, 1, 0, 3); }

class OiioSurface final : public ImageSurface {
 public:
  OiioSurface(int w, int h, std::array<float, 3> fill)
      : buf_(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::UINT8)) {
    IBA::fill(buf_, fill, OIIO::ROI(), 1);
  }
  void box(int i0, int j0, int i1, int j1, std::array<float, 3> c, bool fill, Roi roi) override {
    IBA::render_box(buf_, i0, j0, i1, j1, c, fill, roi_of(roi), 1);
  }
  void line(int x0, int y0, int x1, int y1, std::array<float, 3> c, Roi roi) override {
    IBA::render_line(buf_, x0, y0, x1, y1, c, false, roi_of(roi), 1);
  }
  std::string text(int x, int y, const std::string& s, int size, const std::string& font,
                   std::array<float, 3> c, AlignX ax, AlignY ay, Roi roi) override {
    const auto tx = ax == AlignX::Left     ? IBA::TextAlignX::Left
                    : ax == AlignX::Center ? IBA::TextAlignX::Center
                                           : IBA::TextAlignX::Right;
    const auto ty = ay == AlignY::Baseline ? IBA::TextAlignY::Baseline : IBA::TextAlignY::Center;
    return IBA::render_text(buf_, x, y, s, size, font, c, tx, ty, 0, roi_of(roi), 1)
               ? ""
               : buf_.geterror();
  }
  void image(int x, int y, int w, int h, const float* rgb, int m) override {
    OIIO::ImageBuf src(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT), const_cast<float*>(rgb));
    // nearest: exact
    const OIIO::ImageBuf big =
        IBA::resample(src, false, OIIO::ROI(0, w * m, 0, h * m, 0, 1, 0, 3), 1);
    IBA::paste(buf_, x, y, 0, 0, big, OIIO::ROI(), 1);
  }
  // A fresh spec carries no time stamp, so the bytes depend on the pixels only.
  std::string save(const std::string& path) const override {
    OIIO::ImageSpec spec = buf_.spec();
    // no row filter: twice as fast to write, and flat pictures still compress well
    spec.attribute("png:filter", 8);
    auto out = OIIO::ImageOutput::create(path);
    if (!out || !out->open(path, spec) ||
        !out->write_image(OIIO::TypeDesc::UINT8, buf_.localpixels()) || !out->close())
      return out ? out->geterror() : OIIO::geterror();
    return "";
  }

 private:
  OIIO::ImageBuf buf_;
};

class Oiio final : public ImageModule {
 public:
  std::string write(const std::string& path, const ImageFormat& format,
                    const std::vector<const void*>& subimages) const override {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) return "cannot create an image writer: " + OIIO::geterror();
    const std::vector<OIIO::ImageSpec> specs(subimages.size(), spec_of(format));
    // An animation is opened with all its frames (GIF wants the count first); a still, as one.
    const bool animation = format.frames_per_second[1] != 0;
    const bool opened =
        animation ? out->open(path, int(specs.size()), specs.data()) : out->open(path, specs[0]);
    if (!opened) return "cannot open for writing: " + out->geterror();
    for (size_t k = 0; k < subimages.size(); ++k) {
      if (k && !out->open(path, specs[k], OIIO::ImageOutput::AppendSubimage))
        return out->geterror();
      if (!out->write_image(specs[k].format, subimages[k]))
        return "write failed: " + out->geterror();
    }
    if (!out->close()) return "close failed: " + out->geterror();
    return "";
  }
  std::unique_ptr<ImageFile> open(const std::string& path, bool unassociated,
                                  std::string& error) const override {
    OIIO::ImageSpec config;
    if (unassociated) config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, unassociated ? &config : nullptr);
    if (!in) {
      error = OIIO::geterror();
      return nullptr;
    }
    return std::make_unique<OiioFile>(std::move(in));
  }
  std::unique_ptr<ImageSurface> surface(int w, int h, std::array<float, 3> fill) const override {
    return std::make_unique<OiioSurface>(w, h, fill);
  }
  std::string base64(std::string_view bytes) const override {
    return OIIO::Strutil::base64_encode(bytes);
  }
};

}  // namespace
}  // namespace pt

extern "C" const pt::ImageModule* pipetrace_image_module() {
  static const pt::Oiio module;
  return &module;
}
