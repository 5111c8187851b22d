#include "accuracy/metrics.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace pt {
namespace {

float clamp01(float v) { return std::clamp(v, 0.f, 1.f); }

// The part a polygon shows: its patch for a Bezier surface, 0 for a sphere, else its face.
int32_t part_of(const Object& o, uint32_t face) {
  if (o.surface && o.surface->kind == Surface::Sphere) return 0;
  if (o.surface && o.surface->kind == Surface::Bezier && face < o.surface->face_patch.size())
    return int32_t(o.surface->face_patch[face]);
  return int32_t(face);
}

// The image's colours: the frame itself, or its s x s samples averaged, each clamped first.
std::vector<float> colours(const Frame& f, int W, int H, int s) {
  if (f.width == W && f.height == H) return f.rgb;
  if (f.width != s * W || f.height != s * H)
    throw std::invalid_argument("rendered_from: the frame is " + std::to_string(f.width) + " x " +
                                std::to_string(f.height) + ", neither the image (" +
                                std::to_string(W) + " x " + std::to_string(H) +
                                ") nor its sample grid");
  std::vector<float> rgb(size_t(W) * H * 3, 0.f);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i)
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (int b = 0; b < s; ++b)
          for (int a = 0; a < s; ++a)
            sum += clamp01(f.rgb[(size_t(s * j + b) * f.width + s * i + a) * 3 + c]);
        rgb[(size_t(j) * W + i) * 3 + c] = float(sum / (s * s));
      }
  return rgb;
}

Brightest brightest(const std::vector<float>& rgb, int W) {
  Brightest b;
  for (size_t p = 0; p < rgb.size() / 3; ++p) {
    const double v =
        (double(clamp01(rgb[3 * p])) + clamp01(rgb[3 * p + 1]) + clamp01(rgb[3 * p + 2])) / 3;
    if (b.x < 0 || v > b.value) b.value = v, b.x = int(p % W), b.y = int(p / W);
  }
  return b;
}

// Did the pipeline draw a fragment of (object, part) at pixel p's sample?
bool drew(const Rendered& r, size_t p, int32_t object, int32_t part) {
  for (uint32_t k = r.fragment_offsets[p]; k < r.fragment_offsets[p + 1]; ++k)
    if (r.fragments[k][0] == object && r.fragments[k][1] == part) return true;
  return false;
}

ojson to_json(const Brightest& b) { return {{"value", b.value}, {"pixel", {b.x, b.y}}}; }

}  // namespace

Rendered rendered_from(const Scene& scene, const RunResult& run, int s) {
  const DepthOut& depth = run.stages.depth;
  if (s < 1 || depth.width % s || depth.height % s)
    throw std::invalid_argument("rendered_from: a " + std::to_string(depth.width) + " x " +
                                std::to_string(depth.height) + " sample grid is not " +
                                std::to_string(s) + " samples per side of an image");
  Rendered r;
  r.width = depth.width / s, r.height = depth.height / s;
  r.rgb = colours(run.output(), r.width, r.height, s);
  const size_t n = size_t(r.width) * r.height;
  r.coverage.assign(n, 0.f), r.object.assign(n, -1), r.part.assign(n, -1);
  const Topology& topo = run.stages.world.topology;
  auto shown_by = [&](uint32_t span) {  // the (object, part) of the polygon a span belongs to
    const uint32_t id = run.stages.screen.ids[run.stages.raster.spans[span].polygon];
    const uint32_t object = topo.object[id];
    return std::pair<int32_t, int32_t>{int32_t(object),
                                       part_of(scene.objects[object], topo.face(id))};
  };
  for (int j = 0; j < r.height; ++j)
    for (int i = 0; i < r.width; ++i) {
      const size_t p = size_t(j) * r.width + i;
      int covered = 0;
      for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a)
          covered += depth.owner[size_t(s * j + b) * depth.width + s * i + a] >= 0;
      r.coverage[p] = float(covered / double(s * s));
      // Sample (s/2, s/2): the pixel itself for s = 1, the one just right of and below the centre
      // otherwise.
      const int32_t span = depth.owner[size_t(s * j + s / 2) * depth.width + s * i + s / 2];
      if (span < 0) continue;
      const auto [object, part] = shown_by(uint32_t(span));
      r.object[p] = object, r.part[p] = part;
    }
  // Every fragment at each pixel's sample (s/2, s/2): counted, then filled in span order.
  const std::vector<Span>& spans = run.stages.raster.spans;
  r.fragment_offsets.assign(n + 1, 0);
  auto each_fragment = [&](auto&& f) {
    for (uint32_t si = 0; si < spans.size(); ++si) {
      const Span& sp = spans[si];
      if (sp.y % s != s / 2) continue;
      for (int32_t x = sp.first; x <= sp.last; ++x)
        if (x % s == s / 2) f(size_t(sp.y / s) * r.width + x / s, si);
    }
  };
  each_fragment([&](size_t p, uint32_t) { ++r.fragment_offsets[p + 1]; });
  for (size_t p = 0; p < n; ++p) r.fragment_offsets[p + 1] += r.fragment_offsets[p];
  r.fragments.resize(r.fragment_offsets[n]);
  std::vector<uint32_t> next(r.fragment_offsets.begin(), r.fragment_offsets.end() - 1);
  each_fragment([&](size_t p, uint32_t si) {
    const auto [object, part] = shown_by(si);
    r.fragments[next[p]++] = {object, part};
  });
  return r;
}

AccuracyError compare(const ReferenceImage& ref, const Rendered& ren, const Scene& scene) {
  if (ref.width != ren.width || ref.height != ren.height)
    throw std::invalid_argument("compare: the reference is " + std::to_string(ref.width) + " x " +
                                std::to_string(ref.height) + " but the rendered image " +
                                std::to_string(ren.width) + " x " + std::to_string(ren.height));
  const size_t n = size_t(ref.width) * ref.height;
  const bool ref_ok = ref.rgb.size() == 3 * n && ref.coverage.size() == n &&
                      ref.object.size() == n && ref.part.size() == n && ref.t.size() == n;
  const bool ren_ok =
      ren.rgb.size() == 3 * n && ren.coverage.size() == n && ren.object.size() == n &&
      ren.part.size() == n &&
      (ren.fragment_offsets.empty() ||
       (ren.fragment_offsets.size() == n + 1 && ren.fragment_offsets[n] == ren.fragments.size()));
  if (!ref_ok || !ren_ok)
    throw std::invalid_argument(std::string("compare: the ") +
                                (ref_ok ? "rendered image's" : "reference's") +
                                " arrays do not match its size of " + std::to_string(ref.width) +
                                " x " + std::to_string(ref.height));
  AccuracyError e;
  e.width = ref.width, e.height = ref.height;
  std::array<double, 3> sq{};
  for (size_t p = 0; p < n; ++p)
    for (int c = 0; c < 3; ++c) {
      const double d =
          std::abs(double(clamp01(ren.rgb[3 * p + c])) - double(clamp01(ref.rgb[3 * p + c])));
      sq[c] += d * d, e.max_abs[c] = std::max(e.max_abs[c], d);
    }
  for (int c = 0; c < 3; ++c) {
    e.rmse[c] = n ? std::sqrt(sq[c] / double(n)) : 0.0;
    e.rmse_mean += e.rmse[c] / 3, e.max_abs_mean += e.max_abs[c] / 3;
  }
  for (size_t p = 0; p < n; ++p)
    e.coverage_wrong += std::abs(double(ren.coverage[p]) - double(ref.coverage[p])) > 0.5;
  e.highlight.reference = brightest(ref.rgb, ref.width);
  e.highlight.rendered = brightest(ren.rgb, ren.width);
  e.highlight.difference = e.highlight.rendered.value - e.highlight.reference.value;

  // built only if some pixel shows another surface than the reference
  std::unique_ptr<RayCaster> caster;
  for (size_t p = 0; p < n; ++p) {
    if (ren.object[p] < 0 || ref.object[p] < 0 ||
        (ren.object[p] == ref.object[p] && ren.part[p] == ref.part[p]))
      continue;
    // a gap, not an order
    if (!ren.fragment_offsets.empty() && !drew(ren, p, ref.object[p], ref.part[p])) continue;
    if (!caster) caster = std::make_unique<RayCaster>(scene);
    const int x = int(p % ref.width), y = int(p / ref.width);
    const Hit shown =
        caster->on_part(caster->pixel_ray(x + 0.5, y + 0.5), ren.object[p], ren.part[p]);
    if (!shown.hit() || !(shown.t > ref.t[p] * (1 + 1e-6))) continue;
    ++e.depth_order_wrong;
    if (e.depth_order_examples.size() < 8) e.depth_order_examples.push_back({x, y});
  }
  return e;
}

ojson AccuracyError::to_json() const {
  ojson examples = ojson::array();
  for (const auto& p : depth_order_examples) examples.push_back({p[0], p[1]});
  return {{"width", width},
          {"height", height},
          {"rmse", {rmse[0], rmse[1], rmse[2]}},
          {"rmse_mean", rmse_mean},
          {"max_abs", {max_abs[0], max_abs[1], max_abs[2]}},
          {"max_abs_mean", max_abs_mean},
          {"coverage_wrong", coverage_wrong},
          {"highlight",
           {{"reference", pt::to_json(highlight.reference)},
            {"rendered", pt::to_json(highlight.rendered)},
            {"difference", highlight.difference}}},
          {"depth_order_wrong", depth_order_wrong},
          {"depth_order_examples", examples}};
}

}  // namespace pt
