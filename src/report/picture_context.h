// What every picture is drawn from (the run's stage outputs, the plan, the trace's filter), the
// few projections several pictures share, and each group of stages' picture functions, one file
// per group: eye_pictures.cpp, screen_pictures.cpp, pixel_pictures.cpp, shade_pictures.cpp.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "report/canvas.h"
#include "run/pipeline.h"

namespace pt::pictures {

// ---------------------------------------------------------------------------------- context

struct Context {
  const Scene& scene;
  const Plan& plan;
  const StageOutputs& s;
  const Frame& frame;
  const TraceFilter& filter;
  std::string dir;
  dmat4 P;  // E10, as clip_stage builds it

  bool drawn(uint32_t id) const { return !filter.polygons || filter.polygons->count(id); }
  std::vector<uint32_t> polygons() const {
    std::vector<uint32_t> ids;
    for (uint32_t id = 0; id < s.world.topology.polygons(); ++id)
      if (drawn(id)) ids.push_back(id);
    return ids;
  }
  // Polygon id's corners in eye space.
  std::vector<dvec3> eye_corners(uint32_t id) const {
    const Topology& t = s.world.topology;
    std::vector<dvec3> p;
    for (uint32_t v : t.corners(id)) p.push_back(s.eye.positions[v]);
    return p;
  }
};

inline ojson save(const Canvas& canvas, const Context& c, const std::string& folder,
                  const std::string& name, const std::string& shows) {
  canvas.save(c.dir + "/" + folder + "/" + name);
  return {{"file", folder + "/" + name}, {"shows", shows}};
}

// E10, E14, E15: an eye-space point's pixel position (w > 0).
inline dvec2 to_pixel(const Context& c, const dvec3& e) {
  const dvec4 p = c.P * dvec4(e, 1.0);
  const double inv_w = 1.0 / p.w;
  return {(p.x * inv_w + 1) / 2 * c.scene.width, (1 - p.y * inv_w) / 2 * c.scene.height};
}

// An eye-space edge on the screen, cut where it passes behind the eye: only its part with
// w = (h / D) z > 0 projects (z >= D / 1000 here; the canvas clips what lands far outside).
inline bool project_edge(const Context& c, dvec3 a, dvec3 b, dvec2& pa, dvec2& pb) {
  const double zc = c.scene.camera.D * 1e-3;
  if (!(a.z >= zc) && !(b.z >= zc)) return false;
  if (!(a.z >= zc))
    a += (b - a) * ((zc - a.z) / (b.z - a.z));
  else if (!(b.z >= zc))
    b += (a - b) * ((zc - b.z) / (a.z - b.z));
  pa = to_pixel(c, a), pb = to_pixel(c, b);
  return true;
}

// For every corner the clipper wrote: the scene vertex it is (its clip coordinates are P times
// that vertex's eye position, bit for bit, as clip_stage computed them), or -1: a new vertex (E13).
inline std::vector<int64_t> corner_sources(const Context& c) {
  const ClipOut& clip = c.s.clip;
  const Topology& t = c.s.world.topology;
  std::vector<int64_t> src(clip.vertices.size(), -1);
  for (size_t k = 0; k < clip.size(); ++k)
    for (uint32_t i : clip.corners(k))
      for (uint32_t v : t.corners(clip.ids[k]))
        if (src[i] < 0 && c.P * dvec4(c.s.eye.positions[v], 1.0) == clip.vertices[i].p) src[i] = v;
  return src;
}

// A clipped corner back in eye space: the scene vertex's own position, or P^-1 times a new one.
inline dvec3 clip_to_eye(const Context& c, const dvec4& p, int64_t source) {
  if (source >= 0) return c.s.eye.positions[size_t(source)];
  const dvec4 e = glm::inverse(c.P) * p;
  return dvec3(e) / e.w;
}

// Objects drawn, with their colour, for a legend (at most 8 lines).
inline void object_keys(const Context& c, std::vector<Key>& keys, Key::Kind kind,
                        const std::string& suffix) {
  std::vector<bool> seen(c.scene.objects.size());
  for (uint32_t id : c.polygons()) seen[c.s.world.topology.object[id]] = true;
  int shown = 0, more = 0;
  for (uint32_t o = 0; o < seen.size(); ++o) {
    if (!seen[o]) continue;
    if (shown++ < 8)
      keys.push_back({kind, object_colour(o),
                      "object " + std::to_string(o) + ": " + c.scene.objects[o].name + suffix});
    else
      ++more;
  }
  if (more)
    keys.push_back(
        {Key::Note, kWhite, "and " + std::to_string(more) + " more objects (the colours repeat)"});
}

// The line width of polygon outlines: thin lines for a dense mesh.
inline int outline_width(size_t polygons) { return polygons <= kMaxLabels ? 2 : 1; }

// Image pixels [x0, x1) x [y0, y1), for a cell picture.
struct Area {
  int x0, y0, x1, y1;
};

// Each picture: drawn into the trace folder's `folder`, and named with what it shows.
ojson eye_picture(const Context& c, const std::string& folder, EyeAxis axis);       // 02-eye
ojson clip_eye_picture(const Context& c, const std::string& folder, EyeAxis axis);  // 04-clip
ojson cull_picture(const Context& c, const std::string& folder);                    // 03-cull
ojson clip_picture(const Context& c, const std::string& folder);                    // 04-clip
ojson screen_picture(const Context& c, const std::string& folder);                  // 05-screen
ojson raster_picture(const Context& c, const std::string& folder);                  // 06-raster
bool window_area(const Context& c, Area& a);  // the --window close-up's pixels, if there is one
ojson window_picture(const Context& c, const std::string& folder, const Area& a);  // 06-raster
ojson depth_picture(const Context& c, const std::string& folder);                  // 07-depth
ojson shade_picture(const Context& c, const std::string& folder);                  // 08-shade

}  // namespace pt::pictures
