// Step 3: backface elimination in eye space (E9).
// A traced run fills a CullWitness; records/cull.cpp turns it into the records.
#include <array>

#include "base/parallel.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {
namespace {

// E9 for one polygon: Np . V, with Np its Newell normal and V = E - P0.
struct Facing {
  dvec3 P0, Np, V;
  double d;       // Np . V: the polygon faces the viewer iff d > 0
  double orient;  // -1 where Np was turned around
};

// E9: Newell's normal Np = Σ (Pi - P0) x (Pi+1 - P0). Written out here, not taken from
// base/newell.h as the other stages do: it is the formula the cull assignment grades, and
// the student kit for cull leaves that header out. The same sums in the same order, so the
// same bits as the world stage's.
inline dvec3 newell_normal(const dvec3* p, size_t n) {
  dvec3 sum(0.0);
  for (size_t i = 1; i + 1 < n; ++i) sum += glm::cross(p[i] - p[0], p[i + 1] - p[0]);
  return sum;
}

// `p` is room for the corners of a polygon with more than kCorners (polygon after polygon).
constexpr size_t kCorners = 8;
// Inlined by force: the traced witness calls it too, and a second caller made GCC keep it out
// of the untraced loop, a call per polygon (tools/bench-tracing-overhead shows the cost).
[[gnu::always_inline]] inline Facing facing(const WorldOut& world, const EyeOut& eye, double orient,
                                            uint32_t id, std::vector<dvec3>& p) {
  const Topology& t = world.topology;
  const std::span<const uint32_t> vertices = t.corners(id);
  const size_t n = vertices.size();
  // no corners: no area, never visible
  if (n == 0) return {dvec3(0.0), dvec3(0.0), dvec3(0.0), 0.0, orient};
  std::array<dvec3, kCorners> few;  // most polygons: no vector to fill
  if (n > kCorners) p.resize(n);
  dvec3* corner = n > kCorners ? p.data() : few.data();
  for (size_t k = 0; k < n; ++k) corner[k] = eye.positions[vertices[k]];
  const dvec3 Np = newell_normal(corner, n) * orient;
  const dvec3 V = -corner[0];  // E - P0 with the eye at the origin
  return {corner[0], Np, V, glm::dot(Np, V), orient};
}

// A mirrored object, or one whose front faces run counter-clockwise, turns Np around so that
// its outside stays its outside: per object, +1 or -1, and 0 where culling is off for it.
std::vector<double> orientations(const Scene& scene, const WorldOut& world) {
  std::vector<double> orient(scene.objects.size());
  for (size_t o = 0; o < orient.size(); ++o)
    orient[o] = scene.objects[o].cull
                    ? world.orientation[o] * (scene.objects[o].front_ccw ? -1.0 : 1.0)
                    : 0.0;
  return orient;
}

// What the trace shows of polygon id: E9's vectors again (the same bits), and the verdict.
CullFacing noted(const WorldOut& world, const EyeOut& eye, const std::vector<double>& orient,
                 uint32_t id, bool kept) {
  const double o = orient[world.topology.object[id]];
  if (o == 0) return {id, true, dvec3(0.0), dvec3(0.0), dvec3(0.0), 0.0, 0.0, true};
  std::vector<dvec3> p;
  const Facing f = facing(world, eye, o, id, p);
  return {id, false, f.P0, f.Np, f.V, f.d, f.orient, kept};
}

}  // namespace

CullOut cull_stage(const Scene& scene, const WorldOut& world, const EyeOut& eye,
                   CullWitness* witness, CullOut out) {
  // tracing compiled out: the traced branches below go too
  if constexpr (!kTracing) witness = nullptr;
  const Topology& t = world.topology;
  // One polygon's verdict does not depend on another's: find them on every thread, then list
  // the visible polygons in draw order.
  const std::vector<double> orient = orientations(scene, world);
  std::vector<uint8_t> kept(t.polygons());
  parallel_for(t.polygons(), 8192, witness != nullptr, [&](size_t b, size_t e) {
    std::vector<dvec3> p;
    for (size_t id = b; id < e; ++id) {
      const double o = orient[t.object[id]];
      kept[id] = o == 0 || facing(world, eye, o, uint32_t(id), p).d > 0;
    }
  });
  out.clear();
  out.visible.reserve(t.polygons());
  for (uint32_t id = 0; id < t.polygons(); ++id)
    if (kept[id]) out.visible.push_back(id);
  if (witness)
    for (uint32_t id = 0; id < t.polygons(); ++id)
      if (witness->filter.polygon(id))
        witness->polygons.push_back(noted(world, eye, orient, id, kept[id]));
  return out;
}

}  // namespace pt
