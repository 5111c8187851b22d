// The raster stage's records, from its witness (the stage itself: pipeline/raster.cpp).
#include "records/records.h"

namespace pt {
namespace {

const char* winding(double a2) { return a2 > 0 ? "cw" : a2 < 0 ? "ccw" : "zero area"; }

ojson polygon_json(const RasterPolygon& p, bool exact) {
  ojson corners = ojson::array();
  if (exact)
    for (const auto& c : p.snapped) corners.push_back({c[0], c[1]});
  else
    for (const dvec2& c : p.vertices) corners.push_back({c.x, c.y});
  ojson rec = {{"polygon", p.id}, {"eq", "E17"}, {exact ? "snapped" : "vertices", corners}};
  if (exact)
    rec["area2"] = p.snapped_area2;
  else
    rec["area2"] = p.area2;
  rec["winding"] = winding(exact ? double(p.snapped_area2) : p.area2);
  return rec;
}

ojson edge_json(const RasterEdge& e, bool exact) {
  ojson r = {{"from", {e.from.x, e.from.y}}, {"to", {e.to.x, e.to.y}}, {"x", e.x}};
  if (exact) r["x_num"] = e.x_num, r["x_den"] = e.x_den;
  return r;
}

ojson span_json(const RasterOut& raster, const RasterSpan& w, bool exact) {
  const Span& s = raster.spans[w.span];
  ojson edges = ojson::array();
  for (const RasterEdge& e : w.edges) edges.push_back(edge_json(e, exact));
  ojson rec = {{"polygon", w.id}, {"scanline", s.y}, {"y", double(s.y) + 0.5}, {"eq", "E16"},
               {"edges", edges},  {"xstart", s.xa},  {"xend", s.xb},           {"first", s.first},
               {"last", s.last},  {"fill", "E17"},   {"z", {s.za, s.zb}},      {"eq_z", "E18"}};
  if (const int n = raster.stride) {
    const double* ends = &raster.attributes[size_t(w.span) * 2 * n];
    // E26: on a/w and 1/w
    rec["eq_attributes"] =
        raster.perspective ? ojson::array({"E20", "E26"}) : ojson::array({"E20"});
    rec["at_xstart"] = raster.layout.named(ends, raster.perspective);
    rec["at_xend"] = raster.layout.named(ends + n, raster.perspective);
  }
  return rec;
}

}  // namespace

void record_raster(const Scene& scene, const RasterOut& raster, const RasterWitness& witness,
                   StageLog& log) {
  const bool exact = scene.arithmetic == Arithmetic::Exact;
  for (const RasterSpan& s : witness.spans) log.add(span_json(raster, s, exact));
  log.set("eq", ojson::array({"E16", "E17"}));
  if (exact)
    log.set("arithmetic",
            {{"mode", "exact"},
             {"subpixel_bits", 8},
             {"snap", "nearest 1/256 pixel, ties to even"},
             {"coverage", "64-bit integers: pixel i in span iff xstart <= i + 1/2 < xend"}});
  else
    log.set(
        "arithmetic",
        {{"mode", to_string(scene.arithmetic)},
         {"snap", "none"},
         {"coverage",
          "incremental: x += dx/dy per scanline, pixel i in span iff xstart <= i + 1/2 < xend"}});
  ojson polys = ojson::array();
  for (const RasterPolygon& p : witness.polygons) polys.push_back(polygon_json(p, exact));
  log.set("polygons", polys);
  if (raster.stride)
    log.set("attributes",
            {{"slots", raster.layout.to_json()},
             {"interpolation", to_string(scene.interpolation)},
             {"eq", raster.perspective ? ojson::array({"E20", "E26"}) : ojson::array({"E20"})},
             {"along_edges",
              raster.perspective ? "E20 applied to each value divided by w, and to 1/w" : "E20"}});
}

}  // namespace pt
