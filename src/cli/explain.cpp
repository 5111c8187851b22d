// `pipetrace explain TRACE_DIR --pixel I,J`: what one pixel shows and why, read back from a trace.
// It reads only files whose names it builds itself (never a path taken from the trace), and
// treats the trace as untrusted: every field is checked before it is used.
#include "cli/explain.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "cli/depth_replay.h"
#include "cli/trace_files.h"
#include "scene/scene.h"
#include "trace/recorder.h"

namespace pt {
namespace {

namespace fs = std::filesystem;
using namespace trace_files;

bool at_pixel(const ojson& rec, int i, int j) {
  const ojson* p = rec.contains("pixel") ? &rec["pixel"] : nullptr;
  return p && p->is_array() && p->size() == 2 && (*p)[0] == i && (*p)[1] == j;
}

// The spans of row j that cover pixel i's centre (E17: xstart <= i + 0.5 < xend).
ojson covering_spans(const ojson& raster, int i, int j) {
  ojson spans = ojson::array();
  for (const ojson& r : raster.value("records", ojson::array()))
    if (r.is_object() && r.value("scanline", -1) == j && r.value("first", 1) <= i &&
        i <= r.value("last", -1))
      spans.push_back({{"polygon", get(r, "polygon")},
                       {"xstart", get(r, "xstart")},
                       {"xend", get(r, "xend")},
                       {"first", get(r, "first")},
                       {"last", get(r, "last")}});
  return spans;
}

// How far a near miss may be and still be worth naming, in pixels, and how many are named.
constexpr double kNear = 1.5;
constexpr size_t kMostNear = 6;

// E17's reason a span of row j does not cover the centre x = xc: it starts after it, or ends
// on or before it.
std::string span_reason(const ojson& r, int j, double xc) {
  const std::string rule = " (E17: covered iff xstart <= x < xend)";
  const double xs = get(r, "xstart").get<double>(), xe = get(r, "xend").get<double>();
  const std::string row = "its span on row " + std::to_string(j);
  if (xc < xs)
    return row + " starts at xstart = " + num(get(r, "xstart")) +
           ", right of the centre x = " + num(ojson(xc)) + rule;
  return row + " ends at xend = " + num(get(r, "xend")) +
         (xc == xe ? ", and a centre on xend is outside" + rule
                   : ", left of the centre x = " + num(ojson(xc)) + rule);
}

// The polygons whose outline comes within kNear pixels of the centre (xc, yc) without covering
// it, nearest first, each with why (E17): its span of row j that starts after the centre or
// ends on or before it; or, with no span there, how far its nearest edge passes (and, when the
// trace holds every span, that it covers no centre of the row: a sliver).
ojson near_misses(const ojson& raster, int i, int j, const ojson& covering, bool every_span) {
  const double xc = i + 0.5, yc = j + 0.5;
  std::set<int64_t> covers;
  for (const ojson& s : covering) covers.insert(s["polygon"].get<int64_t>());
  std::map<int64_t, const ojson*> span_of;  // each polygon's span on row j, in `raster`
  const ojson& records = get(raster, "records");
  if (records.is_array())
    for (const ojson& r : records)
      if (r.is_object() && r.value("scanline", -1) == j && get(r, "polygon").is_number_integer() &&
          get(r, "xstart").is_number() && get(r, "xend").is_number())
        span_of.emplace(get(r, "polygon").get<int64_t>(), &r);
  std::vector<std::pair<double, ojson>> near;
  for (const ojson& e : raster.value("polygons", ojson::array())) {
    if (!e.is_object() || !get(e, "polygon").is_number_integer()) continue;
    const int64_t p = get(e, "polygon").get<int64_t>();
    const auto outline = snapped_outline(get(e, "snapped"));
    if (covers.count(p) || outline.size() < 2) continue;
    const NearestEdge edge = nearest_edge(outline, xc, yc);
    if (edge.distance > kNear) continue;
    const auto [ax, ay] = outline[edge.edge];
    const auto [bx, by] = outline[(edge.edge + 1) % outline.size()];
    const std::string passes = "its edge from (" + num(ojson(ax)) + ", " + num(ojson(ay)) +
                               ") to (" + num(ojson(bx)) + ", " + num(ojson(by)) + ") passes " +
                               num(ojson(edge.distance)) + " pixels from the centre";
    ojson n = {
        {"polygon", p}, {"eq", "E17"}, {"distance", edge.distance}, {"edge", {{ax, ay}, {bx, by}}}};
    if (const auto it = span_of.find(p); it != span_of.end()) {
      n["scanline"] = j, n["xstart"] = get(*it->second, "xstart"),
      n["xend"] = get(*it->second, "xend");
      n["why"] = span_reason(*it->second, j, xc);
    } else {
      n["why"] = every_span
                     ? "it covers no pixel centre on row " + std::to_string(j) + "; " + passes
                     : passes + ", which it does not cover";
    }
    near.push_back({edge.distance, n});
  }
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  ojson out = ojson::array();
  for (size_t k = 0; k < near.size() && k < kMostNear; ++k) out.push_back(near[k].second);
  return out;
}

// The fragments the trace holds at (i, j) in its window: depth gives the order and the test
// (E19), shade the values and terms of each.
ojson window_fragments(const std::string& dir, const ojson& manifest, int i, int j,
                       ojson& missing) {
  ojson fragments = ojson::array();
  if (traced(manifest, Stage::Depth)) {
    for (const ojson& r :
         read_trace_file(dir, stage_file(Stage::Depth)).value("records", ojson::array()))
      for (const ojson& f :
           r.is_object() ? r.value("window_fragments", ojson::array()) : ojson::array())
        if (at_pixel(f, i, j))
          fragments.push_back({{"polygon", get(r, "polygon")},
                               {"eq", r.value("eq", "E19")},
                               {"z", get(f, "z")},
                               {"Z_before", get(f, "Z_before")},
                               {"kept", get(f, "kept")}});
  } else {
    missing.push_back("depth");
  }
  if (traced(manifest, Stage::Shade)) {
    const ojson shade = read_trace_file(dir, stage_file(Stage::Shade));
    for (const ojson& f : shade.value("window_fragments", ojson::array())) {
      if (!at_pixel(f, i, j)) continue;
      ojson* match = nullptr;
      for (ojson& d : fragments)
        if (d["polygon"] == get(f, "polygon") && !d.contains("shade")) match = &d;
      ojson s = f;
      s.erase("pixel");
      if (match)
        (*match)["shade"] = s;
      else
        fragments.push_back({{"polygon", get(f, "polygon")}, {"shade", s}});
    }
  } else {
    missing.push_back("shade");
  }
  return fragments;
}

// Without a window: the fragments at (i, j) from the depth test replayed over every span, used
// only when the replay reproduces the depth stage's counts for each polygon that reaches it.
ojson replayed_fragments(const std::string& dir, const ojson& manifest, const ojson& raster, int i,
                         int j, const std::string& rerun) {
  const auto [W, H] = replay_image_size(manifest, dir);
  const ojson depth = read_trace_file(dir, stage_file(Stage::Depth));
  const DepthReplay r =
      replay_depth(raster.value("records", ojson::array()), depth, W, H, ReplayFocus{-1, i, j});
  // Without a depth test (the plan left it out, E18 only) every fragment is drawn.
  const char* eq = depth.value("depth_test", true) ? "E19" : "E18";
  ojson fragments = ojson::array();
  for (const ReplayedFragment& f : r.at_pixel) {
    if (!reproduces(r, depth, f.polygon))
      throw InputError(dir +
                       ": replaying the depth test from the trace's spans does not give "
                       "polygon " +
                       std::to_string(f.polygon) +
                       " the fragments its depth record counts (an edited trace?); " + rerun);
    fragments.push_back({{"polygon", f.polygon},
                         {"eq", eq},
                         {"z", f.z},
                         {"Z_before", f.Z_before},
                         {"kept", f.kept}});
  }
  return fragments;
}

// Object names from the world stage, where it was traced (a name is shown as text, never run):
// through each fragment's shade record, else through the cull stage's record of its polygon.
void name_objects(const std::string& dir, const ojson& manifest, ojson& fragments) {
  if (!traced(manifest, Stage::World)) return;
  const ojson objects = get(read_trace_file(dir, stage_file(Stage::World)), "objects");
  const ojson cull = traced(manifest, Stage::Cull) ? read_trace_file(dir, stage_file(Stage::Cull))
                                                   : ojson::object();
  for (ojson& f : fragments) {
    ojson o = get(get(f, "shade"), "object");
    if (!o.is_number_unsigned())
      for (const ojson& c : cull.value("records", ojson::array()))
        if (get(c, "polygon") == get(f, "polygon")) o = get(c, "object");
    if (o.is_number_unsigned() && objects.is_array() && o.get<size_t>() < objects.size())
      f["object"] = {{"index", o}, {"name", get(objects[o.get<size_t>()], "name")}};
  }
}

// The one line a student acts on first: what the pixel shows and why.
std::string pixel_verdict(const ojson& h, int i, int j) {
  const std::string p = "pixel (" + std::to_string(i) + ", " + std::to_string(j) + ")";
  const ojson& fin = get(h, "final");
  std::string lost;
  for (const ojson& f : get(h, "fragments"))
    if (get(f, "kept") == false && get(f, "z").is_number())
      lost += (lost.empty() ? "" : ", ") + std::string("polygon ") + num(get(f, "polygon")) +
              " (z = " + num(get(f, "z")) + " >= Z = " + num(get(f, "Z_before")) +
              (get(f, "Z_before").is_number()
                   ? ", farther by " +
                         num(ojson(get(f, "z").get<double>() - get(f, "Z_before").get<double>()))
                   : "") +
              ")";
  bool tested = true;  // false where the plan left the depth test out (the fragments say E18)
  for (const ojson& f : get(h, "fragments")) tested = tested && get(f, "eq") != "E18";
  if (fin.contains("polygon"))
    return p + " shows polygon " + num(get(fin, "polygon")) +
           (!get(fin, "depth").is_number() ? ""
            : tested ? ", its fragment kept by the depth test at z = " + num(get(fin, "depth")) +
                           " (E19)"
                     : ", drawn last, at z = " + num(get(fin, "depth")) +
                           " (the plan left the depth test out: E18 only)") +
           (lost.empty() ? "" : "; lost the depth test there: " + lost);
  if (!get(h, "fragments").empty())
    return p + " shows the background: no fragment there passed the depth test (E19)" +
           (lost.empty() ? "" : ": " + lost);
  const ojson& near = get(h, "near");
  return p + " shows the background: no span covers its centre (" + num(ojson(i + 0.5)) + ", " +
         num(ojson(j + 0.5)) + ") (E17)" +
         (near.is_array() && !near.empty()
              ? "; nearest, polygon " + num(get(near[0], "polygon")) + ": " +
                    get(near[0], "why").get<std::string>()
              : "; no polygon of the raster stage comes within 1.5 pixels of it (one culled or "
                "clipped away never reaches it: explain --polygon N says why)");
}

// Everything the trace holds about pixel (i, j): the spans that cover it and those that nearly
// do, and its fragments, from the window when the trace has one there, else replayed.
ojson gather(const std::string& dir, int i, int j) {
  const ojson manifest = read_trace_file(dir, "trace.json");
  if (!manifest.is_object() || manifest.value("pipetrace_trace", 0) != 1)
    throw InputError(dir + "/trace.json: not a pipetrace trace (version 1)");
  const ojson image = manifest.value("image", ojson::object());
  const int W = image.value("width", 0), H = image.value("height", 0);
  if (i < 0 || j < 0 || i >= W || j >= H)
    throw InputError("--pixel " + std::to_string(i) + "," + std::to_string(j) + ": outside the " +
                     std::to_string(W) + " x " + std::to_string(H) + " image (pixels 0.." +
                     std::to_string(W - 1) + ", rows 0.." + std::to_string(H - 1) + ")");
  const ojson filter = manifest.value("trace_filter", ojson::object());
  const ojson window = filter.value("window", ojson("all"));
  const std::string rerun = "rerun: pipetrace trace SCENE -o " + dir + " --window " +
                            std::to_string(i) + "," + std::to_string(j) + "," +
                            std::to_string(i + 1) + "," + std::to_string(j + 1);
  const bool in_window = window.is_array() && window.size() == 4 && window[0].is_number_integer() &&
                         i >= window[0].get<int>() && j >= window[1].get<int>() &&
                         i < window[2].get<int>() && j < window[3].get<int>();
  if (!in_window && window != "all")
    throw InputError(dir + ": pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                     ") is outside the trace's window " + window.dump() + "; " + rerun);
  const bool whole = filter.value("polygons", ojson("all")) == "all";
  if (!in_window && !(whole && traced(manifest, Stage::Raster) && traced(manifest, Stage::Depth)))
    throw InputError(dir + ": this trace has no pixel window, and without one explain replays " +
                     "the depth test from every span, which needs the raster and depth stages " +
                     "of every polygon (it was traced with --stages or --polygons); " + rerun);
  ojson out = {{"pixel", {i, j}}, {"centre", {i + 0.5, j + 0.5}}, {"image", {W, H}}};
  ojson missing = ojson::array();
  const ojson raster = traced(manifest, Stage::Raster)
                           ? read_trace_file(dir, stage_file(Stage::Raster))
                           : ojson::object();
  if (!traced(manifest, Stage::Raster)) missing.push_back("raster");
  out["spans"] = covering_spans(raster, i, j);
  out["near"] = near_misses(raster, i, j, out["spans"], holds_every_span(manifest, W, H));
  if (!in_window)
    out["replayed"] =
        "no --window here: the depth test replayed from every span (E18, E19); for the shading of each fragment, " +
        rerun;
  ojson fragments = in_window ? window_fragments(dir, manifest, i, j, missing)
                              : replayed_fragments(dir, manifest, raster, i, j, rerun);
  name_objects(dir, manifest, fragments);
  out["fragments"] = fragments;
  ojson final = {{"colour", "background"}};
  for (const ojson& f : fragments)
    if (f.contains("shade") && get(f, "shade").value("visible", false))
      final = {{"polygon", get(f, "polygon")}, {"colour", get(get(f, "shade"), "colour")}};
  // Without the shade stage's fragments (replayed, or not traced), the last kept one shows.
  const bool shaded = final.contains("polygon");
  for (const ojson& f : fragments)
    if (f.value("kept", false)) {
      if (!shaded) final = {{"polygon", get(f, "polygon")}};
      final["depth"] = get(f, "z");
    }
  out["final"] = final;
  if (!missing.empty()) out["not_traced"] = missing;
  out["verdict"] = pixel_verdict(out, i, j);
  return out;
}

void print(const ojson& h, const std::string& dir) {
  const int i = get(h, "pixel")[0], j = get(h, "pixel")[1];
  std::printf("%s\n\n", get(h, "verdict").get<std::string>().c_str());
  std::printf("pixel (%d, %d) of %s: centre (%g, %g)\n", i, j, dir.c_str(), i + 0.5, j + 0.5);
  if (h.contains("replayed")) std::printf("(%s)\n", get(h, "replayed").get<std::string>().c_str());
  if (h.contains("not_traced"))
    std::printf("(stages not in this trace: %s)\n", get(h, "not_traced").dump().c_str());
  std::printf("\nspans covering it (06-raster.json; E16, E17: xstart <= %g < xend):\n", i + 0.5);
  if (get(h, "spans").empty()) std::printf("  none\n");
  for (const ojson& s : get(h, "spans"))
    std::printf("  polygon %s: xstart %s, xend %s, pixels %s..%s\n", num(get(s, "polygon")).c_str(),
                num(get(s, "xstart")).c_str(), num(get(s, "xend")).c_str(),
                num(get(s, "first")).c_str(), num(get(s, "last")).c_str());
  std::printf("\npolygons near it that do not cover its centre (E17):\n");
  if (get(h, "near").empty()) std::printf("  none within 1.5 pixels\n");
  for (const ojson& n : get(h, "near"))
    std::printf("  polygon %s: %s\n", num(get(n, "polygon")).c_str(),
                get(n, "why").get<std::string>().c_str());
  std::printf("\nfragments in draw order (07-depth.json: E19, kept iff z < Z; 08-shade.json):\n");
  if (get(h, "fragments").empty()) std::printf("  none: the pixel shows the background\n");
  int n = 0;
  for (const ojson& f : get(h, "fragments")) {
    std::printf("  %d. polygon %s", ++n, num(get(f, "polygon")).c_str());
    if (f.contains("object"))
      std::printf(" of object %s", get(get(f, "object"), "name").dump().c_str());
    if (f.contains("z")) {
      const bool kept = f.value("kept", false);
      std::printf(": z = %s %s Z = %s -> %s (%s)", num(get(f, "z")).c_str(),
                  kept ? "<" : ">=", num(get(f, "Z_before")).c_str(), kept ? "kept" : "rejected",
                  f.value("eq", "E19").c_str());
    }
    std::printf("\n");
    if (!f.contains("shade")) continue;
    const ojson& s = get(f, "shade");
    std::printf("       %s shading (%s)", s.value("shading", "?").c_str(),
                s.value("eq", "?").c_str());
    if (s.contains("values"))
      std::printf(", interpolated (%s) at xs = %s between xa = %s and xb = %s:",
                  s.value("eq_interpolation", "").c_str(), num(get(s, "xs")).c_str(),
                  num(get(s, "xa")).c_str(), num(get(s, "xb")).c_str());
    std::printf("\n");
    if (s.contains("values"))
      for (auto it = get(s, "values").begin(); it != get(s, "values").end(); ++it)
        std::printf("         %s = %s\n", it.key().c_str(), num(it.value()).c_str());
    if (s.contains("uv"))
      std::printf("         texture at uv %s: texel %s\n", num(get(s, "uv")).c_str(),
                  num(get(s, "texel")).c_str());
    if (s.contains("reflection")) {
      const ojson& r = get(s, "reflection");
      std::printf("         E24 at P = %s: N = %s, V = %s, ka I_amb = %s\n",
                  num(get(r, "P")).c_str(), num(get(r, "N")).c_str(), num(get(r, "V")).c_str(),
                  num(get(r, "ka_I_amb")).c_str());
      for (const ojson& l : r.value("lights", ojson::array()))
        std::printf("           light: L = %s, N.L = %s, R.V = %s, diffuse %s, specular %s\n",
                    num(get(l, "L")).c_str(), num(get(l, "N_dot_L")).c_str(),
                    num(get(l, "R_dot_V")).c_str(), num(get(l, "kd_Ii_max0_NL")).c_str(),
                    num(get(l, "specular")).c_str());
    }
    std::printf(
        "         colour %s%s\n", num(get(s, "colour")).c_str(),
        s.value("visible", false) ? " (shown)" : " (not shown: another fragment is in front)");
  }
  const ojson& fin = get(h, "final");
  if (!fin.contains("polygon"))
    std::printf("\nfinal: colour background");
  else if (fin.contains("colour"))
    std::printf("\nfinal: colour %s from polygon %s", num(get(fin, "colour")).c_str(),
                num(get(fin, "polygon")).c_str());
  else
    std::printf("\nfinal: polygon %s", num(get(fin, "polygon")).c_str());
  if (fin.contains("depth")) std::printf(", depth %s", num(get(fin, "depth")).c_str());
  std::printf("\n");
}

}  // namespace

ojson explain_pixel_json(const std::string& dir, int i, int j) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir + ": no such trace folder; give the folder written by pipetrace trace -o");
  try {
    return gather(dir, i, j);
    // a field of the wrong type: the trace was edited or broken
  } catch (const ojson::exception& e) {
    throw InputError(dir + ": a trace file does not have the shape pipetrace writes (" +
                     std::string(e.what()) + "); trace the scene again");
  }
}

int explain_pixel(const std::string& dir, int i, int j, bool json) {
  const ojson h = explain_pixel_json(dir, i, j);
  if (json) {
    std::cout << h.dump(2, ' ', false, ojson::error_handler_t::replace) << "\n";
    return 0;
  }
  try {
    print(h, dir);
  } catch (const ojson::exception& e) {  // a field the print reads has another type
    throw InputError(dir + ": a trace file does not have the shape pipetrace writes (" +
                     std::string(e.what()) + "); trace the scene again");
  }
  return 0;
}

}  // namespace pt
