// `pipetrace explain TRACE_DIR --polygon N`: one polygon's path through the pipeline, read back
// from a trace, as a chain of verdicts, each with its equation and numbers: the backface test
// (E9), trivial accept and reject and the clipper's planes (E12, E13), the pixel centres it
// covers (E16, E17; for a sliver that covers none, the nearest centre), the depth test (E19),
// and how many pixels show it at the end. The depth test is replayed from the trace's spans
// (depth_replay.h) to say which polygon each lost fragment lost to.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>

#include "cli/depth_replay.h"
#include "cli/explain.h"
#include "cli/trace_files.h"
#include "scene/scene.h"

namespace pt {
namespace {

using namespace trace_files;

bool is_polygon(const ojson& r, int64_t n) {
  const ojson& p = get(r, "polygon");
  return p.is_number_integer() && p.get<int64_t>() == n;
}

const ojson* record_of(const ojson& file, int64_t n) {
  const ojson& records = get(file, "records");
  if (records.is_array())
    for (const ojson& r : records)
      if (is_polygon(r, n)) return &r;
  return nullptr;
}

// E9, as the cull stage recorded it.
ojson cull_step(const ojson& r) {
  ojson s = {{"stage", "cull"}, {"eq", "E9"}, {"verdict", get(r, "verdict")}};
  for (const char* k : {"Np", "V", "Np_dot_V", "why"})
    if (!get(r, k).is_null()) s[k] = get(r, k);
  return s;
}

// E12 and E13, as the clip stage recorded them: for a reject by planes, each such plane's
// boundary values at the vertices (all negative); for a clipped polygon, each plane's t.
ojson clip_step(const ojson& r) {
  const ojson& v = get(r, "verdict");
  ojson s = {{"stage", "clip"},
             {"eq", v == "clipped" || v == "clipped away" ? "E13" : "E12"},
             {"verdict", v}};
  for (const char* k : {"by", "why", "outside"})
    if (!get(r, k).is_null()) s[k] = get(r, k);
  static const char* kNames[6] = {"left", "right", "bottom", "top", "near", "far"};
  if (get(r, "outside").is_array() && get(r, "boundaries").is_array()) {
    ojson b = ojson::object();
    for (int k = 0; k < 6; ++k)
      for (const ojson& o : get(r, "outside"))
        if (o == kNames[k]) {
          b[kNames[k]] = ojson::array();
          for (const ojson& v : get(r, "boundaries"))
            b[kNames[k]].push_back(v.is_array() && v.size() == 6 ? v[k] : ojson());
        }
    s["boundary_values"] = b;
  }
  if (get(r, "planes").is_array()) {
    s["planes"] = ojson::array();
    for (const ojson& p : get(r, "planes")) {
      ojson t = ojson::array();
      for (const ojson& c : p.value("crossings", ojson::array())) t.push_back(get(c, "t"));
      s["planes"].push_back({{"plane", get(p, "plane")}, {"eq", "E13"}, {"t", t}});
    }
  }
  return s;
}

// For a polygon that covers no pixel centre: the centre nearest to it, and how far outside
// which edge (the rasterizer's own corners, snapped to 1/256 pixel).
ojson nearest_centre(const ojson& snapped, int W, int H) {
  const auto v = snapped_outline(snapped);
  if (v.size() < 2) return nullptr;
  double x0 = v[0].first, x1 = x0, y0 = v[0].second, y1 = y0;
  for (auto [x, y] : v)
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  const int i0 = std::max(0, int(std::floor(x0)) - 1), i1 = std::min(W - 1, int(std::ceil(x1)));
  const int j0 = std::max(0, int(std::floor(y0)) - 1), j1 = std::min(H - 1, int(std::ceil(y1)));
  if (i1 < i0 || j1 < j0 || double(i1 - i0) * (j1 - j0) > 1e6) return nullptr;
  double best = std::numeric_limits<double>::infinity();
  ojson out;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const NearestEdge e = nearest_edge(v, i + 0.5, j + 0.5);
      if (e.distance >= best) continue;
      best = e.distance;
      const auto [ax, ay] = v[e.edge];
      const auto [bx, by] = v[(e.edge + 1) % v.size()];
      out = {{"pixel", {i, j}},
             {"centre", {i + 0.5, j + 0.5}},
             {"distance", e.distance},
             {"edge", {{ax, ay}, {bx, by}}}};
    }
  return out;
}

ojson counts(const std::map<int64_t, int64_t>& m) {
  ojson out = ojson::array();
  for (auto [p, k] : m) out.push_back({{"polygon", p}, {"fragments", k}});
  return out;
}

std::string lost_text(const std::map<int64_t, int64_t>& m) {
  std::string s;
  for (auto [p, k] : m)
    s += (s.empty() ? "" : ", ") + (p < 0 ? "the far plane" : "polygon " + std::to_string(p)) +
         " (" + std::to_string(k) + ")";
  return s;
}

ojson explain_polygon_chain(const std::string& dir, int64_t n) {
  const ojson manifest = read_trace_file(dir, "trace.json");
  if (!manifest.is_object() || manifest.value("pipetrace_trace", 0) != 1)
    throw InputError(dir + "/trace.json: not a pipetrace trace (version 1)");
  const auto [W, H] = replay_image_size(manifest, dir);
  const ojson filter = manifest.value("trace_filter", ojson::object());
  const std::string rerun =
      "rerun: pipetrace trace SCENE -o " + dir + " (without --stages, --polygons or --window)";
  for (Stage s : {Stage::Cull, Stage::Clip, Stage::Raster, Stage::Depth})
    if (!traced(manifest, s))
      throw InputError(dir + ": the " + stage_name(s) + " stage is not in this trace; " + rerun);
  const ojson cull = read_trace_file(dir, stage_file(Stage::Cull));
  const ojson* c = record_of(cull, n);
  if (!c) {
    const size_t count = cull.value("records", ojson::array()).size();
    throw InputError(dir + ": no polygon " + std::to_string(n) + " in this trace (" +
                     (filter.value("polygons", ojson("all")) == "all"
                          ? "the scene has " + std::to_string(count) + " polygons, 0 to " +
                                std::to_string(count ? count - 1 : 0)
                          : "it traced only polygons " + filter["polygons"].dump() + "; " + rerun) +
                     ")");
  }
  ojson out = {{"polygon", n}, {"object", get(*c, "object")}, {"face", get(*c, "face")}};
  ojson steps = ojson::array();
  steps.push_back(cull_step(*c));
  std::string verdict;
  const std::string p = "polygon " + std::to_string(n);
  if (get(*c, "verdict") == "culled")
    verdict = p + " is not drawn: it faces away (Np . V = " + num(get(*c, "Np_dot_V")) +
              " <= 0, E9); with its object's front_face the other way round, or culling off, it "
              "would be";
  const ojson clip = verdict.empty() ? read_trace_file(dir, stage_file(Stage::Clip)) : ojson();
  const ojson* k = verdict.empty() ? record_of(clip, n) : nullptr;
  if (k) {
    steps.push_back(clip_step(*k));
    const ojson& v = get(*k, "verdict");
    if (v == "reject" && get(*k, "by") == "object")
      verdict = p + " is not drawn: its object lies outside the view volume (E12, " +
                get(*k, "why").dump() + ")";
    else if (v == "reject")
      verdict = p + " is not drawn: every vertex is outside the " + get(*k, "outside").dump() +
                " plane(s) (E12: each boundary value there is negative)";
    else if (v == "clipped away")
      verdict = p + " is not drawn: clipping it (E13) leaves fewer than 3 vertices";
  }
  if (verdict.empty()) {
    const ojson raster = read_trace_file(dir, stage_file(Stage::Raster));
    const ojson spans = raster.value("records", ojson::array());
    int64_t nspans = 0, pixels = 0;
    for (const ojson& s : spans)
      if (is_polygon(s, n) && get(s, "first").is_number_integer() &&
          get(s, "last").is_number_integer())
        ++nspans, pixels += get(s, "last").get<int64_t>() - get(s, "first").get<int64_t>() + 1;
    ojson r = {{"stage", "raster"}, {"eq", {"E16", "E17"}}, {"spans", nspans}, {"pixels", pixels}};
    if (pixels == 0) {
      ojson near;
      for (const ojson& e : raster.value("polygons", ojson::array()))
        if (is_polygon(e, n)) near = nearest_centre(get(e, "snapped"), W, H);
      r["nearest_centre"] = near;
      verdict = p + " is drawn but covers no pixel centre (E17)";
      if (near.is_object())
        verdict += ": the nearest, (" + num(near["centre"][0]) + ", " + num(near["centre"][1]) +
                   ") of pixel " + near["pixel"].dump() + ", is " + num(near["distance"]) +
                   " pixels from its edge " + near["edge"].dump();
    }
    steps.push_back(r);
    const bool complete = holds_every_span(manifest, W, H);
    const ojson depth = read_trace_file(dir, stage_file(Stage::Depth));
    const ojson* d = record_of(depth, n);
    ojson ds = {{"stage", "depth"}, {"eq", "E19"}};
    for (const char* key : {"fragments", "kept", "rejected"})
      if (d && !get(*d, key).is_null()) ds[key] = get(*d, key);
    if (pixels > 0 && complete) {
      const DepthReplay rp = replay_depth(spans, depth, W, H, ReplayFocus{n});
      const auto [fragments, kept] =
          rp.counts.count(n) ? rp.counts.at(n) : std::pair<int64_t, int64_t>{};
      // Used only where it reproduces the depth stage's own counts.
      if (d && reproduces(rp, depth, n)) {
        ds["lost_to"] = counts(rp.lost_to);
        ds["drawn_over_by"] = counts(rp.drawn_over_by);
        ds["pixels_shown"] = rp.shown;
        const int64_t lost = fragments - kept;
        if (rp.shown == 0)
          verdict =
              p + " is hidden: " +
              (kept == 0
                   ? "each of its " + std::to_string(fragments) +
                         " fragments loses the depth test (E19: kept iff z < Z) to " +
                         lost_text(rp.lost_to)
                   : "the pixels it won are drawn over later by " + lost_text(rp.drawn_over_by) +
                         (lost ? "; the rest lose the depth test to " + lost_text(rp.lost_to)
                               : ""));
        else
          verdict = p + " shows at " + std::to_string(rp.shown) + " of the " +
                    std::to_string(pixels) + " pixel centres it covers" +
                    (lost ? "; " + std::to_string(lost) +
                                " fragments lose the depth test (E19) to " + lost_text(rp.lost_to)
                          : "") +
                    (rp.drawn_over_by.empty()
                         ? ""
                         : "; later polygons draw over " + lost_text(rp.drawn_over_by));
      } else {
        ds["not_replayed"] = "the replayed depth test does not reproduce this trace's counts";
      }
    } else if (pixels > 0) {
      ds["not_replayed"] = "the trace holds only some spans (--polygons or --window); " + rerun;
    }
    steps.push_back(ds);
    if (verdict.empty())
      verdict = p + " covers " + std::to_string(pixels) +
                " pixel centres (the trace's depth test: " + ds.dump() + ")";
  }
  out["verdict"] = verdict;
  out["steps"] = steps;
  return out;
}

}  // namespace

ojson explain_polygon_json(const std::string& dir, int64_t n) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(dir + ": no such trace folder; give the folder written by pipetrace trace -o");
  try {
    return explain_polygon_chain(dir, n);
  } catch (const ojson::exception& e) {
    throw InputError(dir + ": a trace file does not have the shape pipetrace writes (" +
                     std::string(e.what()) + "); trace the scene again");
  }
}

int explain_polygon(const std::string& dir, int64_t n, bool json) {
  const ojson h = explain_polygon_json(dir, n);
  if (json) {
    std::cout << h.dump(2, ' ', false, ojson::error_handler_t::replace) << "\n";
    return 0;
  }
  std::printf("%s\n\n", h["verdict"].get<std::string>().c_str());
  for (const ojson& s : h["steps"]) {
    std::printf("%s (%s):", s["stage"].get<std::string>().c_str(), num(s["eq"]).c_str());
    for (auto it = s.begin(); it != s.end(); ++it)
      if (it.key() != "stage" && it.key() != "eq")
        std::printf(" %s %s;", it.key().c_str(), num(it.value()).c_str());
    std::printf("\n");
  }
  return 0;
}

}  // namespace pt
