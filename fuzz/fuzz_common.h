// Shared by the fuzz targets: where scenes may not reach, and the checks every rendered frame
// must pass. A failed check prints what and where, then aborts: libFuzzer records the input.
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pipeline/stages.h"
#include "plan/plan.h"
#include "run/pipeline.h"
#include "scene/load.h"

namespace fuzz {

// Relative mesh paths resolve under a folder that does not exist; scenes naming a mesh at all
// are skipped before parsing (see names_a_mesh), so no fuzz input ever opens a file.
inline const std::string kNoDir = "/nonexistent/pipetrace-fuzz";

// Does this text name a mesh key, also when spelt with JSON escapes ("m\u0065sh")?
inline bool names_a_mesh(const std::string& text) {
  if (text.find("mesh") != std::string::npos) return true;
  if (text.find("\\u") == std::string::npos) return false;
  const pt::ojson j = pt::ojson::parse(text, nullptr, /*allow_exceptions=*/false);
  std::vector<const pt::ojson*> todo{&j};  // iterative: the document may be deeply nested
  while (!todo.empty()) {
    const pt::ojson* v = todo.back();
    todo.pop_back();
    if (v->is_object()) {
      for (auto it = v->begin(); it != v->end(); ++it) {
        if (it.key().find("mesh") != std::string::npos) return true;
        todo.push_back(&it.value());
      }
    } else if (v->is_array()) {
      for (const pt::ojson& e : *v) todo.push_back(&e);
    }
  }
  return false;
}

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "\n==pipetrace-fuzz== FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

inline std::string pixel_name(const pt::Frame& f, size_t p) {
  return "pixel (" + std::to_string(p % size_t(f.width)) + ", " +
         std::to_string(p / size_t(f.width)) + ")";
}

// The frame's invariants: its size, no NaN in colour or depth, every depth in [0, 1].
inline void check_frame(const pt::Scene& scene, const pt::Frame& f) {
  if (f.width != scene.width || f.height != scene.height)
    finding("frame is " + std::to_string(f.width) + " x " + std::to_string(f.height) +
            ", scene asks for " + std::to_string(scene.width) + " x " +
            std::to_string(scene.height));
  const size_t n = size_t(f.width) * size_t(f.height);
  if (f.rgb.size() != 3 * n || f.depth.size() != n)
    finding("frame buffers have the wrong size: rgb " + std::to_string(f.rgb.size()) + ", depth " +
            std::to_string(f.depth.size()) + " for " + std::to_string(n) + " pixels");
  for (size_t p = 0; p < n; ++p) {
    for (int c = 0; c < 3; ++c)
      if (std::isnan(f.rgb[3 * p + c]))
        finding("NaN in Frame.rgb at " + pixel_name(f, p) + " channel " + std::to_string(c));
    const float z = f.depth[p];
    if (std::isnan(z)) finding("NaN in Frame.depth at " + pixel_name(f, p));
    if (!(z >= 0.0f && z <= 1.0f)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.9g", double(z));
      finding("Frame.depth at " + pixel_name(f, p) + " is " + buf + ", outside [0, 1]");
    }
  }
}

// Stricter checks, off by default (PIPETRACE_FUZZ_STRICT=1), for the findings not yet fixed:
// - every vertex the clipper emits is finite with w > 0, and every screen vertex is finite (the
//   rasterizer skips a polygon with a non-finite vertex: it would silently not be drawn);
// - the reduced plan draws what the full plan draws, for the exact arithmetic (the float ones
//   may differ where culling stands in for the z-buffer).
inline bool strict() {
  static const bool on = [] {
    const char* e = std::getenv("PIPETRACE_FUZZ_STRICT");
    return e && std::string(e) == "1";
  }();
  return on;
}

inline std::string numbers(std::initializer_list<double> v) {
  std::string s;
  char buf[32];
  for (double d : v) std::snprintf(buf, sizeof buf, "%s%.17g", s.empty() ? "" : ", ", d), s += buf;
  return "(" + s + ")";
}

inline void check_stages(const pt::Scene& scene, const pt::Plan& plan) {
  const pt::WorldOut world = pt::world_stage(scene, plan, nullptr);
  const pt::EyeOut eye = pt::eye_stage(scene, world);
  const pt::CullOut cull = pt::cull_stage(scene, world, eye, nullptr);
  const pt::ClipOut clip = pt::clip_stage(scene, plan, world, eye, cull, nullptr);
  for (size_t k = 0; k < clip.size(); ++k)
    for (uint32_t i : clip.corners(k)) {
      const pt::dvec4& p = clip.vertices[i].p;
      if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w) &&
            p.w > 0))
        finding("the clip stage emitted the vertex " + numbers({p.x, p.y, p.z, p.w}) +
                " for polygon " + std::to_string(clip.ids[k]) + " (expected finite, w > 0)");
    }
  const pt::ScreenOut screen = pt::screen_stage(scene, clip);
  for (size_t k = 0; k < screen.size(); ++k)
    for (uint32_t i : screen.corners(k)) {
      const pt::ScreenVertex& v = screen.vertices[i];
      if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
        finding("the screen stage made the vertex " + numbers({v.x, v.y, v.z}) + " of polygon " +
                std::to_string(screen.ids[k]) + " from clip " +
                numbers({clip.vertices[i].p.x, clip.vertices[i].p.y, clip.vertices[i].p.z,
                         clip.vertices[i].p.w}) +
                "; the rasterizer skips such a polygon, so it is not drawn");
    }
}

inline pt::Frame render_checked(const pt::Scene& scene) {
  pt::Recorder none;
  const pt::Plan plan = pt::make_plan(scene);
  pt::RunResult r = pt::run_pipeline(scene, plan, none);
  check_frame(scene, r.frame);
  if (!strict()) return std::move(r.frame);
  check_stages(scene, plan);
  if (scene.arithmetic == pt::Arithmetic::Exact) {
    const pt::Plan full = pt::make_plan(scene, pt::PlanOptions{true});
    pt::RunResult ref = pt::run_pipeline(scene, full, none);
    check_frame(scene, ref.frame);
    const size_t n = size_t(scene.width) * size_t(scene.height);
    for (size_t p = 0; p < n; ++p)
      for (int c = 0; c < 3; ++c)
        if (r.frame.rgb[3 * p + c] != ref.frame.rgb[3 * p + c])
          finding("the reduced plan and the full plan draw different colours at " +
                  pixel_name(r.frame, p));
  }
  return std::move(r.frame);
}

}  // namespace fuzz
