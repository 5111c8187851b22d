// The depth stage's records, from its witness (the stage itself: pipeline/depth.cpp).
#include <algorithm>
#include <cstdio>

#include "records/records.h"

namespace pt {
namespace {

// One grey scale for every snapshot, from all spans' ends: zlo white, zhi dark.
struct GreyScale {
  double zlo = 1.0, zhi = 0.0;
};
GreyScale grey_scale(const RasterOut& raster) {
  GreyScale g;
  for (const Span& s : raster.spans)
    g.zlo = std::min({g.zlo, s.za, s.zb}), g.zhi = std::max({g.zhi, s.za, s.zb});
  return g;
}

}  // namespace

void watch_depth(const Scene& scene, const ScreenOut& screen, const RasterOut& raster,
                 StageLog& log, DepthWitness& witness) {
  const int every = log.filter().snapshot_every;
  if (every <= 0) return;  // only the final picture
  const GreyScale g = grey_scale(raster);
  const size_t polygons = screen.size();
  const int w = scene.width, h = scene.height;
  witness.after_polygon = [&screen, &log, every, polygons, g, w, h](size_t k,
                                                                    const std::vector<float>& z) {
    if ((k + 1) % every != 0 || k + 1 >= polygons) return std::string();
    char name[40];
    std::snprintf(name, sizeof name, "after-polygon-%04u", screen.ids[k]);
    return log.depth_snapshot(name, w, h, z, g.zlo, g.zhi);
  };
}

void record_depth(const Scene& scene, const Plan& plan, const RasterOut& raster,
                  const DepthOut& depth, const DepthWitness& witness, StageLog& log) {
  const bool test = plan.depth_test;
  const GreyScale g = grey_scale(raster);
  log.set("eq", test ? ojson::array({"E18", "E19"}) : ojson::array({"E18"}));
  log.set("depth_test", test);
  log.set("format", to_string(scene.depth_format));
  log.set("grey_scale", {{"white", g.zlo}, {"dark", g.zhi}, {"black", "empty (z = 1)"}});
  const bool window = log.filter().window.has_value();
  for (const DepthPolygon& p : witness.polygons) {
    ojson rec = {{"polygon", p.id},
                 {"eq", test ? "E19" : "E18"},
                 {"fragments", p.fragments},
                 {"kept", p.kept},
                 {"rejected", p.fragments - p.kept}};
    if (window) {
      ojson frags = ojson::array();
      for (const DepthFragment& f : p.window)
        frags.push_back(
            {{"pixel", {f.i, f.j}}, {"z", f.z}, {"Z_before", f.Z_before}, {"kept", f.kept}});
      log.count(frags.size());
      rec["window_fragments"] = std::move(frags);
    }
    if (!p.snapshot.empty()) rec["snapshot"] = snapshot_json(p.snapshot);
    log.add(rec);
  }
  log.set("final", snapshot_json(log.depth_snapshot("final", depth.width, depth.height, depth.z,
                                                    g.zlo, g.zhi)));
}

}  // namespace pt
