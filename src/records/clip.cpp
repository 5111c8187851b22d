// The clip stage's records, from its witness (the stage itself: pipeline/clip.cpp).
#include <vector>

#include "base/boundaries.h"
#include "records/records.h"

namespace pt {
namespace {

ojson points(const std::vector<dvec4>& p) {
  ojson r = ojson::array();
  for (const dvec4& v : p) r.push_back(arr(v));
  return r;
}

ojson crossing(const Attributes& layout, const ClipCrossing& c) {
  ojson r = {
      {"edge", {c.from, c.to}}, {"b0", c.b0}, {"b1", c.b1}, {"t", c.t}, {"vertex", arr(c.vertex)}};
  if (layout.count) r["attributes"] = layout.named(c.attributes.data());
  return r;
}

ojson planes(const Attributes& layout, const std::vector<ClipPlane>& steps) {
  ojson r = ojson::array();
  for (const ClipPlane& s : steps) {
    ojson crossings = ojson::array();
    for (const ClipCrossing& c : s.crossings) crossings.push_back(crossing(layout, c));
    r.push_back({{"plane", kPlaneNames[s.plane]},
                 {"eq", "E13"},
                 {"crossings", crossings},
                 {"after", points(s.after)}});
  }
  return r;
}

// E11's six values at each corner, computed again from the clip coordinates the stage saw.
ojson boundary_rows(const std::vector<dvec4>& clip) {
  ojson r = ojson::array();
  for (const dvec4& p : clip) {
    const Boundaries b = boundaries(p);
    r.push_back(ojson(std::vector<double>(b.b, b.b + 6)));
  }
  return r;
}

ojson polygon(const Plan& plan, const Topology& topo, const EyeOut& eye, const ClipPolygon& p) {
  if (p.verdict == ClipVerdict::Reject && p.by_object)
    return {{"polygon", p.id},
            {"eq", "E12"},
            {"verdict", "reject"},
            {"by", "object"},
            {"why", plan.object_why[topo.object[p.id]]}};
  // E10's inputs: (xe, ye, ze, 1) per corner
  ojson ids = ojson::array(), eye_rows = ojson::array();
  for (uint32_t v : topo.corners(p.id)) ids.push_back(v), eye_rows.push_back(arr(eye.positions[v]));
  ojson r = {{"polygon", p.id},
             {"eq", "E11"},
             {"vertices", ids},
             {"eye", eye_rows},
             {"eq_clip", "E10"},
             {"clip", points(p.clip)},
             {"boundaries", boundary_rows(p.clip)}};
  switch (p.verdict) {
    case ClipVerdict::Accept:
      r["verdict"] = "accept";
      if (p.by_object)
        r["by"] = "object";
      else
        r["eq_verdict"] = "E12";  // trivial accept
      break;
    case ClipVerdict::Reject: {
      ojson outside = ojson::array();
      for (int plane = 0; plane < 6; ++plane)
        if (p.outside >> plane & 1) outside.push_back(kPlaneNames[plane]);
      r["verdict"] = "reject", r["eq_verdict"] = "E12", r["outside"] = outside;
      break;
    }
    case ClipVerdict::Clipped:
    case ClipVerdict::ClippedAway:
      r["verdict"] = p.verdict == ClipVerdict::Clipped ? "clipped" : "clipped away";
      r["planes"] = planes(plan.attributes, p.planes);
      break;
  }
  return r;
}

}  // namespace

void record_clip(const Plan& plan, const WorldOut& world, const EyeOut& eye,
                 const ClipWitness& witness, StageLog& log) {
  log.set("eq", ojson::array({"E10", "E11", "E12", "E13"}));
  log.set("P", rows(witness.P));
  log.set("planes", {"left: w+x", "right: w-x", "bottom: w+y", "top: w-y", "near: z", "far: w-z"});
  for (const ClipPolygon& p : witness.polygons) log.add(polygon(plan, world.topology, eye, p));
}

}  // namespace pt
