// Step 4: project to clip coordinates (E10) and clip against the view volume in homogeneous
// coordinates, before any division (E11-E13), so vertices behind the eye come out right.
// A traced run fills a ClipWitness as it goes; records/clip.cpp turns it into the records.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>

#include "base/boundaries.h"
#include "base/parallel.h"
#include "pipeline/stages.h"
#include "scene/transforms.h"

namespace pt {
namespace {

// A corner being clipped: its position and the attributes that go with it (E13).
struct Corner {
  dvec4 p;
  std::array<double, kMaxAttributes> a;
};

// The new vertex lies on the plane; rounding in P0 + t (P1 - P0) can leave it a hair outside
// (w - z = -7e-15, so zs = 1.0000000000000002). Put it exactly on.
void onto_plane(int plane, dvec4& p) {
  switch (plane) {
    case 0: p.x = -p.w; break;  // left: w + x = 0
    case 1: p.x = p.w; break;   // right: w - x = 0
    case 2: p.y = -p.w; break;  // bottom
    case 3: p.y = p.w; break;   // top
    case 4: p.z = 0; break;     // near: z = 0
    case 5: p.z = p.w; break;   // far: w - z = 0
  }
}

// E13 against one plane: keep vertices with b >= 0, add one where an edge strictly crosses.
// Each crossing goes into `crossings`, when given.
void clip_plane(int plane, const Attributes& layout, const std::vector<Corner>& in,
                std::vector<Corner>& out, std::vector<ClipCrossing>* crossings) {
  const int stride = layout.count;
  out.clear();
  const size_t n = in.size();
  for (size_t i = 0; i < n; ++i) {
    const Corner& a = in[i];
    const Corner& b = in[(i + 1) % n];
    double b0 = boundaries(a.p).b[plane], b1 = boundaries(b.p).b[plane];
    if (b0 >= 0) out.push_back(a);
    if ((b0 > 0 && b1 < 0) || (b0 < 0 && b1 > 0)) {
      // Always from the inside end to the outside one: a neighbour that walks this edge the
      // other way computes the very same vertex, bit for bit, so shared edges stay shared.
      const bool forward = b0 > 0;
      const Corner &from = forward ? a : b, &to = forward ? b : a;
      const double bf = forward ? b0 : b1, bt = forward ? b1 : b0;
      const double t = bf / (bf - bt);
      Corner v{from.p + t * (to.p - from.p), {}};
      // the same t (E13)
      for (int k = 0; k < stride; ++k) v.a[k] = from.a[k] + t * (to.a[k] - from.a[k]);
      onto_plane(plane, v.p);
      out.push_back(v);
      if (crossings) {
        const uint32_t fi = uint32_t(forward ? i : (i + 1) % n),
                       ti = uint32_t(forward ? (i + 1) % n : i);
        crossings->push_back(
            {fi, ti, bf, bt, t, v.p, std::vector<double>(v.a.begin(), v.a.begin() + stride)});
      }
    }
  }
}

// E10 once per vertex, not once per polygon corner: every polygon that shares a vertex sees
// the same clip coordinates, and E11's signs (one bit per plane, set where b < 0).
void project_vertices(const Plan& plan, const dmat4& P, const WorldOut& world, const EyeOut& eye,
                      std::vector<ClipVertex>& clip, std::vector<uint8_t>& outside) {
  const Topology& topo = world.topology;
  const size_t n = eye.positions.size();  // every vertex of every object (topo.vertices)
  clip.resize(n);
  outside.resize(n);
  for (size_t o = 0; o < topo.first_vertex.size(); ++o) {
    const size_t first = topo.first_vertex[o],
                 end = o + 1 < topo.first_vertex.size() ? topo.first_vertex[o + 1] : n;
    if (plan.object_clip[o] == ObjectClip::Reject) {  // none of its polygons is drawn
      std::fill(clip.begin() + first, clip.begin() + end, ClipVertex{dvec4(0, 0, 0, 1)});
      continue;
    }
    parallel_for(end - first, 8192, false, [&](size_t b, size_t e) {
      for (size_t v = first + b; v < first + e; ++v) {
        clip[v].p = P * dvec4(eye.positions[v], 1.0);
        outside[v] = outside_bits(clip[v].p);
      }
    });
  }
}

// Every polygon is drawn and passes whole: none was culled (E9), no object was rejected, and
// each object was trivially accepted or has no vertex outside any plane (E12). The clipper's
// polygons are then the world's, one for one.
bool every_polygon_whole(const Plan& plan, const Topology& t, const std::vector<uint8_t>& outside,
                         const CullOut& cull) {
  if (cull.visible.size() != t.polygons()) return false;
  for (size_t o = 0; o < t.first_vertex.size(); ++o) {
    const size_t first = t.first_vertex[o],
                 end = o + 1 < t.first_vertex.size() ? t.first_vertex[o + 1] : outside.size();
    const bool has_faces =
        t.first_polygon[o] <
        (o + 1 < t.first_polygon.size() ? t.first_polygon[o + 1] : uint32_t(t.polygons()));
    if (!has_faces || plan.object_clip[o] == ObjectClip::Accept) continue;
    if (plan.object_clip[o] == ObjectClip::Reject) return false;
    for (size_t v = first; v < end; ++v)
      if (outside[v]) return false;
  }
  return true;
}

// A number to 4 significant digits, for a message.
std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// Clips polygon after polygon into a ClipOut, reusing its corner buffers.
class Clipper {
 public:
  Clipper(const Scene& scene, const Plan& plan, const WorldOut& world, const ClipOut& projection,
          ClipWitness* witness)
      : scene_(scene),
        plan_(plan),
        topo_(world.topology),
        attributes_(world.attributes),
        clip_(projection.vertices),
        outside_(projection.outside),
        stride_(plan.attributes.count),
        witness_(witness) {}

  // E11-E13 for polygon id: appended to `out` unless rejected or clipped away.
  void polygon(uint32_t id, ClipOut& out) {
    const uint32_t object = topo_.object[id];
    const ObjectClip decision = plan_.object_clip[object];
    ClipPolygon* seen =
        witness_ && witness_->filter.polygon(id) ? &witness_->polygons.emplace_back(id) : nullptr;
    if (decision == ObjectClip::Reject) {
      if (seen) seen->verdict = ClipVerdict::Reject, seen->by_object = true;
      return;
    }
    // E12 for this polygon: the planes that have every vertex outside, and those that have any.
    int all_out = 0x3f, any_out = 0;
    for (uint32_t v : topo_.corners(id)) all_out &= outside_[v], any_out |= outside_[v];
    if (seen)
      for (uint32_t v : topo_.corners(id)) seen->clip.push_back(clip_[v].p);
    if (decision == ObjectClip::Accept || !any_out) {
      if (seen) seen->by_object = decision == ObjectClip::Accept;  // otherwise E12's trivial accept
      return out.add(id, topo_.corners(id));  // inside every plane: its own vertices, shared
    }
    if (all_out) {
      if (seen) seen->verdict = ClipVerdict::Reject, seen->outside = all_out;
      return;
    }
    clip(id, any_out, seen);
    if (poly_.size() >= 3) check_precision(id, any_out), emit(id, out);
  }

 private:
  // A new corner of E13 is P0 + t (P1 - P0), rounded: off by a few rounding steps of the
  // edge's largest coordinate, about eps max|P| (eps = 2^-52; P the edge's ends, no larger than
  // the polygon's own corners), once for every plane it was cut by. After the division (E14)
  // and the viewport (E15) that is 2 err / w times half the image: a pixel or more once the
  // corners are ~1e14 times their depth away (a huge polygon seen close by), and at 1e16 whole
  // rows come out wrong (tests/test_end_to_end.cpp). Refused, rather than drawn wrong.
  void check_precision(uint32_t id, int any_out) const {
    double far = 0, near_w = INFINITY;
    for (uint32_t v : topo_.corners(id)) {
      const dvec4& p = clip_[v].p;
      far = std::max({far, std::abs(p.x), std::abs(p.y), std::abs(p.z), std::abs(p.w)});
    }
    for (const Corner& v : poly_) near_w = std::min(near_w, v.p.w);
    const double err = 0x1p-52 * far * std::popcount(unsigned(any_out));
    const double pixels = err / near_w * std::max(scene_.width, scene_.height);
    if (!(pixels > 1)) return;
    const uint32_t o = topo_.object[id];
    throw InputError(
        scene_.file + ": " + scene_.objects[o].path + ", face " + std::to_string(topo_.face(id)) +
        " (polygon " + std::to_string(id) +
        "): clipping it (E13) in double precision puts its new corners only within about " +
        short_number(pixels) + " pixels of the true ones: its corners are up to " +
        short_number(far) +
        " from the eye in clip coordinates, where the clipped polygon's nearest w is " +
        short_number(near_w) + "; split it into smaller polygons, or bring it within about " +
        short_number(far / pixels) + " of the eye");
  }

  // E13 against each plane some vertex is outside of; the result is left in poly_.
  void clip(uint32_t id, int any_out, ClipPolygon* seen) {
    poly_.clear();
    for (uint32_t v : topo_.corners(id)) {
      poly_.push_back({clip_[v].p, {}});
      std::copy_n(attributes_.begin() + size_t(v) * stride_, stride_, poly_.back().a.begin());
    }
    for (int plane = 0; plane < 6 && poly_.size() >= 3; ++plane) {
      if (!(any_out >> plane & 1)) continue;  // no vertex was ever outside this plane
      ClipPlane* step = seen ? &seen->planes.emplace_back(plane) : nullptr;
      clip_plane(plane, plan_.attributes, poly_, next_, step ? &step->crossings : nullptr);
      poly_.swap(next_);
      if (step)
        for (const Corner& v : poly_) step->after.push_back(v.p);
    }
    if (seen) seen->verdict = poly_.size() >= 3 ? ClipVerdict::Clipped : ClipVerdict::ClippedAway;
  }

  // A clipped polygon's corners are new vertices, even those it kept: a corner E13 did not
  // move is the same value as its world vertex's, and is stored again.
  void emit(uint32_t id, ClipOut& out) const {
    for (const Corner& v : poly_) {
      out.vertices.push_back({v.p});
      out.attributes.insert(out.attributes.end(), v.a.begin(), v.a.begin() + stride_);
    }
    out.close(id);
  }

  const Scene& scene_;
  const Plan& plan_;
  const Topology& topo_;
  const std::vector<double>& attributes_;
  const std::vector<ClipVertex>& clip_;
  const std::vector<uint8_t>& outside_;
  const int stride_;
  ClipWitness* witness_;
  std::vector<Corner> poly_, next_;
};

}  // namespace

ClipOut clip_stage(const Scene& scene, const Plan& plan, const WorldOut& world, const EyeOut& eye,
                   const CullOut& cull, ClipWitness* witness, ClipOut out) {
  // tracing compiled out: the traced branches below go too
  if constexpr (!kTracing) witness = nullptr;
  const dmat4 P = perspective(scene.camera, double(scene.width) / scene.height);  // E10
  if (witness) witness->P = P;
  out.clear();
  out.layout = plan.attributes;
  project_vertices(plan, P, world, eye, out.vertices, out.outside);
  // The world vertices' values are viewed, not copied; the clipped ones' are appended.
  out.shared = world.attributes;
  out.first_own = out.fresh = uint32_t(out.vertices.size());
  if (!witness && every_polygon_whole(plan, world.topology, out.outside, cull)) {
    // Its polygons are the world's, in the cull's order: viewed, not copied (IndexList).
    const Topology& t = world.topology;
    out.view_polygons(t.corner_vertex, t.offsets, cull.visible);
    return out;
  }
  // One thread: most polygons pass whole and only their corners' indices are copied; the
  // projection above is split.
  const size_t n = cull.visible.size();
  out.corner_vertex.reserve(world.topology.corner_vertex.size());
  out.ids.reserve(n), out.offsets.reserve(n + 1);
  Clipper clipper(scene, plan, world, out, witness);
  for (uint32_t id : cull.visible) clipper.polygon(id, out);
  return out;
}

}  // namespace pt
