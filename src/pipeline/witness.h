// What a traced run saw inside a stage's loops, in plain typed fields. A stage handed a witness
// fills it as it goes (for the polygons the trace shows); its recorder (records/) turns the
// witness and the stage's output into the stage's trace records afterwards. An untraced run
// hands none, and the stage does no work for the trace.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "base/vec.h"
#include "pipeline/reflection.h"
#include "plan/attributes.h"
#include "trace/filter.h"

namespace pt {

// World (E1-E8, E23, E24): what the trace shows beyond the stage's output.
struct WorldWitness {
  explicit WorldWitness(const TraceFilter& f) : filter(f) {}
  const TraceFilter& filter;                  // which polygons (and so which vertices) to witness
  std::vector<std::vector<uint32_t>> around;  // per vertex: the polygons E23 summed
  // by vertex: E24's terms at each traced Gouraud vertex
  std::map<uint32_t, ReflectionTerms> light;
};

// Cull (E9): one entry per polygon the trace shows, in id order.
struct CullFacing {
  uint32_t id;
  bool culling_off;  // culling is off for its object: drawn from both sides, no E9
  dvec3 P0, Np, V;   // its first corner, Newell's normal (times orient), and E - P0
  double Np_dot_V;
  double orient;  // -1 where Np was turned around (a mirrored object, or front faces ccw)
  bool visible;
};
struct CullWitness {
  explicit CullWitness(const TraceFilter& f) : filter(f) {}
  const TraceFilter& filter;  // which polygons to witness
  std::vector<CullFacing> polygons;
};

// Clip (E10-E13): one entry per polygon the trace shows, in the order the stage met them.
struct ClipCrossing {  // E13: one edge cut by one plane
  uint32_t from, to;   // the edge's inside and outside corner: indices into the polygon as it
                       // entered this plane
  double b0, b1;       // E11 at the inside end and at the outside end
  double t;            // b0 / (b0 - b1)
  dvec4 vertex;        // the new corner, P0 + t (P1 - P0), put exactly on the plane
  std::vector<double> attributes;  // its attributes with the same t (the plan's layout)
};
struct ClipPlane {  // E13 against one plane
  explicit ClipPlane(int p) : plane(p) {}
  int plane;  // E11's order: left, right, bottom, top, near, far
  std::vector<ClipCrossing> crossings;
  std::vector<dvec4> after;  // the polygon's corners once clipped by this plane
};
enum class ClipVerdict { Accept, Reject, Clipped, ClippedAway };
struct ClipPolygon {
  explicit ClipPolygon(uint32_t polygon) : id(polygon) {}
  uint32_t id;
  ClipVerdict verdict = ClipVerdict::Accept;
  bool by_object = false;  // decided for the whole object by the plan (Plan::object_why says why)
  // E10: each corner's clip coordinates (none when the object is rejected)
  std::vector<dvec4> clip;
  // E12's trivial reject: the planes every corner is outside (bit per plane)
  int outside = 0;
  std::vector<ClipPlane> planes;  // E13 plane by plane, for Clipped and ClippedAway
};
struct ClipWitness {
  explicit ClipWitness(const TraceFilter& f) : filter(f) {}
  const TraceFilter& filter;  // which polygons to witness
  dmat4 P{1.0};               // E10's projection, as the stage built it
  std::vector<ClipPolygon> polygons;
};

// Raster (E16, E17): the polygons the trace shows, and their spans inside its window.
struct RasterPolygon {  // E17's corners and the winding their signed area gives
  explicit RasterPolygon(uint32_t polygon) : id(polygon) {}
  uint32_t id;
  std::vector<std::array<int64_t, 2>> snapped;  // exact arithmetic: the corners in 1/256 pixel
  std::vector<dvec2> vertices;                  // float, double: the corners as they are
  int64_t snapped_area2 = 0;  // exact: twice the signed area, in (1/256 pixel)^2; > 0 clockwise
  double area2 = 0;           // float, double: the same, in pixels^2
};
struct RasterEdge {              // E16: one edge on one scanline
  dvec2 from, to;                // its top and bottom corner, in pixels
  double x;                      // where it crosses the scanline's centre
  int64_t x_num = 0, x_den = 0;  // exact arithmetic: x = x_num / x_den, both in 1/256 pixel
};
struct RasterSpan {
  uint32_t id;                    // the source polygon
  uint32_t span;                  // its index in RasterOut::spans
  std::vector<RasterEdge> edges;  // the left edge and the right edge that bound it
};
struct RasterWitness {
  explicit RasterWitness(const TraceFilter& f) : filter(f) {}
  const TraceFilter& filter;  // which polygons and pixels to witness
  std::vector<RasterPolygon> polygons;
  std::vector<RasterSpan> spans;
};

// Depth (E18, E19): one entry per polygon the trace shows, in draw order.
struct DepthFragment {  // E19 at one pixel inside the trace's window
  int32_t i, j;
  float z, Z_before;  // the fragment's depth and the z-buffer's before it
  bool kept;
};
struct DepthPolygon {
  explicit DepthPolygon(uint32_t polygon) : id(polygon) {}
  uint32_t id;
  uint32_t fragments = 0, kept = 0;
  std::vector<DepthFragment> window;  // only when the trace has a window
  std::string snapshot;               // the z-buffer picture taken after it, if any
};
struct DepthWitness {
  explicit DepthWitness(const TraceFilter& f) : filter(f) {}
  const TraceFilter& filter;  // which polygons and pixels to witness
  // Called after each polygon shown, the k-th drawn, with the z-buffer as it is then: it may
  // take a picture and returns its name ("" if none). Unset: none.
  std::function<std::string(size_t k, const std::vector<float>& z)> after_polygon;
  std::vector<DepthPolygon> polygons;
};

// Shade (E21-E25): the polygons the trace shows, and every fragment inside its window.
struct ShadePolygon {  // what the polygon needs at every pixel
  explicit ShadePolygon(uint32_t polygon) : id(polygon) {}
  uint32_t id;
  Shading model = Shading::None;
  bool per_pixel = false;  // its colour is found pixel by pixel (else `colour` is all of it)
  ReflectionTerms flat;    // flat: E25, E24 at the centroid
  dvec3 colour{0.0};       // the one colour, when not per pixel
};
struct ShadeFragment {  // a fragment in the window, shaded as it would be had it won the pixel
  uint32_t span;
  int32_t i;  // its pixel column (the row is the span's)
  Shading model = Shading::None;
  // the attributes E21 (and E26) gave at the pixel centre, raster.layout's slots
  std::array<double, kMaxValues> values{};
  dvec3 C{0.0};  // the surface colour: the material's, or the texel's
  dvec2 uv{0.0};
  bool phong = false;  // Phong: E24 at the pixel, with these terms
  ReflectionTerms reflection;
  dvec3 N_interpolated{0.0};  // Phong: the normal as interpolated, before E22 normalised it
  dvec3 I{0.0};               // its colour
  bool visible = false;       // it won the pixel (E19)
};
struct ShadeWitness {
  explicit ShadeWitness(const TraceFilter& f) : filter(f) {}
  const TraceFilter& filter;    // which polygons and pixels to witness
  std::array<bool, 4> drawn{};  // the shading models (Shading's order) of the polygons drawn
  bool interpolated = false;    // a drawn polygon interpolates values along its spans (E21)
  std::vector<ShadePolygon> polygons;
  std::vector<ShadeFragment> fragments;
};

}  // namespace pt
