// The depth test replayed from a trace's spans (depth_replay.h).
#include "cli/depth_replay.h"

#include <algorithm>
#include <cmath>

#include "cli/trace_files.h"
#include "scene/scene.h"

namespace pt::trace_files {
namespace {

double number(const ojson& v) { return v.is_number() ? v.get<double>() : std::nan(""); }

// The buffer's value of a depth: a float, or the nearest level of a unorm format (E19's Z).
struct Quantizer {
  double levels;
  explicit Quantizer(const std::string& format)
      : levels(format == "unorm16"   ? 65535.0
               : format == "unorm24" ? 16777215.0
                                     : 0.0) {}
  float operator()(double z) const {
    return levels == 0 ? float(z)
                       : float(std::nearbyint(std::clamp(z, 0.0, 1.0) * levels) / levels);
  }
};

}  // namespace

std::pair<int, int> replay_image_size(const ojson& manifest, const std::string& dir) {
  const ojson image = manifest.value("image", ojson::object());
  const int W = image.value("width", 0), H = image.value("height", 0);
  if (W < 1 || H < 1 || W > 65536 || H > 65536 || std::int64_t(W) * H > (std::int64_t(1) << 25))
    throw InputError(dir + "/trace.json: its image size is missing or larger than explain reads " +
                     "(at most 2^25 pixels)");
  return {W, H};
}

DepthReplay replay_depth(const ojson& spans, const ojson& depth, int W, int H, ReplayFocus focus) {
  const bool test = depth.value("depth_test", true);
  const Quantizer quantize(depth.value("format", "float32"));
  std::vector<float> Z(size_t(W) * H, 1.0f);
  std::vector<std::int64_t> owner(Z.size(), -1);  // the polygon each pixel shows; -1: none
  const bool probe = focus.i >= 0 && focus.j >= 0 && focus.i < W && focus.j < H;
  const size_t probed = probe ? size_t(focus.j) * W + focus.i : 0;
  DepthReplay r;
  for (const ojson& s : spans) {
    const ojson& z = get(s, "z");
    const ojson &y = get(s, "scanline"), &f = get(s, "first"), &l = get(s, "last");
    if (!z.is_array() || z.size() != 2 || !get(s, "polygon").is_number_integer() ||
        !y.is_number_integer() || !f.is_number_integer() || !l.is_number_integer())
      continue;
    const std::int64_t p = get(s, "polygon").get<std::int64_t>();
    const int yy = y.get<int>();
    if (yy < 0 || yy >= H) continue;
    // E18: z linear along the span from its start to its end, held within them.
    const double xa = number(get(s, "xstart")), xb = number(get(s, "xend"));
    const double za = number(z[0]), zb = number(z[1]), slope = (zb - za) / (xb - xa);
    const double lo = std::min(za, zb), hi = std::max(za, zb);
    auto& [fragments, kept] = r.counts[p];
    for (int i = std::max(0, f.get<int>()); i <= std::min(W - 1, l.get<int>()); ++i) {
      const double at = za + (i + 0.5 - xa) * slope;
      const float zf = quantize(at < lo ? lo : hi < at ? hi : at);
      const size_t q = size_t(yy) * W + i;
      const bool keep = zf < (test ? Z[q] : 1.0f);  // E19
      ++fragments;
      kept += keep;
      if (p == focus.polygon && !keep) ++r.lost_to[owner[q]];
      if (p != focus.polygon && keep && owner[q] == focus.polygon && focus.polygon >= 0)
        ++r.drawn_over_by[p];
      if (probe && q == probed) r.at_pixel.push_back({p, zf, Z[q], keep});
      if (keep) Z[q] = zf, owner[q] = p;
    }
  }
  if (focus.polygon >= 0) r.shown = std::count(owner.begin(), owner.end(), focus.polygon);
  return r;
}

bool reproduces(const DepthReplay& r, const ojson& depth, std::int64_t p) {
  const auto it = r.counts.find(p);
  const auto [fragments, kept] =
      it == r.counts.end() ? std::pair<std::int64_t, std::int64_t>{0, 0} : it->second;
  for (const ojson& d : depth.value("records", ojson::array()))
    if (get(d, "polygon").is_number_integer() && get(d, "polygon").get<std::int64_t>() == p)
      return number(get(d, "fragments")) == double(fragments) &&
             number(get(d, "kept")) == double(kept);
  return false;
}

}  // namespace pt::trace_files
