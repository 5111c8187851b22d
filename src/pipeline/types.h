// The plain values handed from one stage to the next. A stage reads its inputs and returns
// its output; it never reaches into another stage. Polygons are known everywhere by their id:
// their index in draw order (objects in file order, parents before children, faces in order).
//
// A stage may be handed the output it made in the previous run, to refill: each output's
// clear() empties it but keeps its buffers, so that a frame after the first allocates nothing
// and touches no fresh pages (run_pipeline with a RunResult to reuse). clear() names every
// vector of its struct: a new field must be added there too.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "base/index_list.h"
#include "base/index_range.h"
#include "frame/frame.h"
#include "plan/attributes.h"
#include "scene/scene.h"

namespace pt {

// Which object and face a polygon came from, and its corners in the shared vertex arrays. For
// a scene of one object the corner list and the offsets are the object's own, viewed (the
// caller keeps the scene beside the run's output, as every caller of run_pipeline does).
struct Topology {
  IndexList corner_vertex;              // corner by corner, polygon by polygon: its vertex
  IndexList offsets;                    // polygon p: corner_vertex[offsets[p] .. offsets[p+1])
  std::vector<uint32_t> object;         // per polygon
  std::vector<uint32_t> first_polygon;  // per object: its first polygon
  std::vector<uint32_t> first_vertex;   // per object: where its vertices start
  size_t vertices = 0;                  // all objects' vertices together
  size_t polygons() const { return object.size(); }
  // Polygon p's index among its object's faces.
  uint32_t face(uint32_t p) const { return p - first_polygon[object[p]]; }
  // Polygon p's vertices, corner by corner (each an index into a stage's vertex arrays).
  std::span<const uint32_t> corners(uint32_t p) const {
    return {corner_vertex.data() + offsets[p], corner_vertex.data() + offsets[p + 1]};
  }
  void clear() {
    corner_vertex.clear(), offsets.clear(), object.clear(), first_polygon.clear(),
        first_vertex.clear(), vertices = 0;
  }
};

// world: model -> world (E5), normals (E7, E8).
struct WorldOut {
  Topology topology;
  std::vector<dvec3> positions;     // world space, one per model vertex
  std::vector<dmat4> matrices;      // per object, M_world
  std::vector<double> orientation;  // per object: +1, or -1 where det(M_world) < 0 (a mirror)
  // Per polygon, world space: the unit normal and the centroid (E25). Empty when unlit, and in
  // an untraced run when no drawn object needs them (all Gouraud or Phong with the mesh's normals).
  std::vector<dvec3> face_normals;
  std::vector<dvec3> centroids;
  // Per vertex, unit, world space (E23 or the mesh's, E7). Empty unless needed, and in an
  // untraced run unless E23 sums them: a mesh's own are then made where they are used.
  std::vector<dvec3> vertex_normals;
  std::vector<double> attributes;  // per vertex, the plan's Attributes slots one after another
  void clear() {
    topology.clear(), positions.clear(), matrices.clear(), orientation.clear(),
        face_normals.clear(), centroids.clear();
    vertex_normals.clear(), attributes.clear();
  }
};

// eye: world -> eye (E6). Same vertices, same topology.
struct EyeOut {
  std::vector<dvec3> positions;
  void clear() { positions.clear(); }
};

// cull: the polygons that face the viewer (E9), in draw order.
struct CullOut {
  std::vector<uint32_t> visible;
  void clear() { visible.clear(); }
};

// Polygons whose corners refer to shared vertices. The clipper's list starts with one vertex per
// world vertex (E10 once per vertex, not once per corner), and a polygon it passes whole keeps
// referring to those; only clipping makes new vertices (E13), each stored once with its
// attributes.
template <class Vertex>
struct PolygonList {
  std::vector<Vertex> vertices;
  // A vertex's values (layout.count of them) are stored once: those of vertices below
  // `first_own` are the world stage's (a view of WorldOut::attributes, which run_pipeline keeps
  // beside this list), `attributes` holds the rest, from vertex first_own on.
  std::vector<double> attributes;
  std::span<const double> shared;
  uint32_t first_own = 0;
  Attributes layout;
  // The polygons: their own lists, or views of the lists of the stage before (IndexList).
  IndexList corner_vertex;  // corner by corner, polygon by polygon: its vertex
  IndexList offsets{0};     // polygon k: corner_vertex[offsets[k] .. offsets[k+1])
  IndexList ids;            // the source polygon of each
  uint32_t fresh = 0;       // the first vertex that no polygon has taken yet (close)
  size_t size() const { return ids.size(); }
  // The values of `from`'s vertices, vertex for vertex: the world stage's still only viewed.
  template <class Other>
  void share_values(const PolygonList<Other>& from) {
    attributes = from.attributes, shared = from.shared, first_own = from.first_own;
    layout = from.layout;
  }
  // The polygons of `from`, corner for corner, id for id (each corner an index into this list's
  // vertices, which must then be `from`'s, vertex for vertex): viewed, not copied, so `from`
  // must be kept beside this list.
  template <class Other>
  void share_polygons(const PolygonList<Other>& from) {
    view_polygons(from.corner_vertex, from.offsets, from.ids);
  }
  void view_polygons(std::span<const uint32_t> corners, std::span<const uint32_t> starts,
                     std::span<const uint32_t> sources) {
    corner_vertex.view(corners), offsets.view(starts), ids.view(sources);
  }
  // Vertex v's values, layout.count of them.
  const double* attributes_of(uint32_t v) const {
    const size_t n = size_t(layout.count);
    return v < first_own ? shared.data() + v * n : attributes.data() + (v - first_own) * n;
  }
  // Polygon k's corners: each an index into vertices (and attributes_of).
  std::span<const uint32_t> corners(size_t k) const {
    return {corner_vertex.data() + offsets[k], corner_vertex.data() + offsets[k + 1]};
  }
  // Polygon `id`, whose corners are these vertices, already in the list.
  void add(uint32_t id, std::span<const uint32_t> corners) {
    corner_vertex.append(corners);
    ids.push_back(id), offsets.push_back(uint32_t(corner_vertex.size()));
  }
  // Polygon `id`, whose corners are the vertices appended since the last close, in order.
  void close(uint32_t id) {
    for (uint32_t v = fresh; v < vertices.size(); ++v) corner_vertex.push_back(v);
    fresh = uint32_t(vertices.size());
    ids.push_back(id), offsets.push_back(uint32_t(corner_vertex.size()));
  }
  void clear() {
    vertices.clear(), attributes.clear(), shared = {}, first_own = 0, layout = {};
    corner_vertex.clear(), offsets.assign(1, 0), ids.clear(), fresh = 0;
  }
};

// clip: homogeneous clip coordinates (E10) after Sutherland-Hodgman (E11-E13); a new vertex's
// attributes are interpolated with its position's t.
struct ClipVertex {
  dvec4 p;
};
// Its first vertices are the world stage's, in order: E10 done once for all the polygons that
// share one (not done for an object the plan rejects: those vertices are (0, 0, 0, 1)).
struct ClipOut : PolygonList<ClipVertex> {
  // Per vertex of the world stage, E11 done once: one bit per plane (left, right, bottom, top,
  // near, far: bit 0 to 5) set where its boundary value is negative.
  std::vector<uint8_t> outside;
  void clear() { PolygonList<ClipVertex>::clear(), outside.clear(); }
};

// screen: after the divide (E14) and the viewport (E15): pixel x, y and depth zs.
struct ScreenVertex {
  double x, y, z;
  double inv_w;  // 1/w, kept for perspective-correct interpolation (E26)
};
using ScreenOut = PolygonList<ScreenVertex>;

// raster: one x-span per polygon per scanline it covers (E16, E17). Pixels first..last of
// row y are covered; za, zb are the depths at the span's ends xa, xb (E18).
struct Span {
  uint32_t polygon;  // index into ScreenOut (not the source id)
  int32_t y, first, last;
  double xa, xb, za, zb;
};
struct RasterOut {
  std::vector<Span> spans;  // polygon by polygon, top row first
  // Per span, the attributes at xa then at xb (E20), `stride` values each. Affine: the values;
  // perspective-correct (E26): each value divided by w, then 1/w itself.
  std::vector<double> attributes;
  Attributes layout;
  bool perspective = false;
  int stride = 0;                 // layout.count, + 1 for 1/w when perspective
  std::vector<uint32_t> offsets;  // ScreenOut polygon k: spans[offsets[k] .. offsets[k+1])
  // ScreenOut polygon k's spans: each an index into spans (and, stride values apart, attributes).
  IndexRange spans_of(size_t k) const { return {offsets[k], offsets[k + 1]}; }
  void clear() {
    spans.clear(), attributes.clear(), layout = {}, perspective = false, stride = 0,
                                       offsets.clear();
  }
};

// depth: the z-buffer (E19), and which span last wrote each pixel (-1: background).
struct DepthOut {
  int width = 0, height = 0;
  std::vector<float> z;
  std::vector<int32_t> owner;
};

}  // namespace pt
