// `pipetrace explain TRACE_DIR --pixel I,J`: the history of one pixel, read back from a trace.
// It reads only files whose names it builds itself (never a path taken from the trace), and
// treats the trace as untrusted: every field is checked before it is used.
#include "cli/explain.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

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

// Everything the trace holds about pixel (i, j), gathered from the raster, depth and shade files.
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
  const ojson window =
      manifest.value("trace_filter", ojson::object()).value("window", ojson("all"));
  const std::string rerun = "rerun: pipetrace trace SCENE -o " + dir + " --window " +
                            std::to_string(i) + "," + std::to_string(j) + "," +
                            std::to_string(i + 1) + "," + std::to_string(j + 1);
  if (!window.is_array() || window.size() != 4)
    throw InputError(
        dir + ": this trace has no pixel window, so it holds no per-fragment detail; " + rerun);
  if (!(window[0].is_number_integer() && i >= window[0].get<int>() && j >= window[1].get<int>() &&
        i < window[2].get<int>() && j < window[3].get<int>()))
    throw InputError(dir + ": pixel (" + std::to_string(i) + ", " + std::to_string(j) +
                     ") is outside the trace's window " + window.dump() + "; " + rerun);
  ojson out = {{"pixel", {i, j}}, {"centre", {i + 0.5, j + 0.5}}, {"image", {W, H}}};
  ojson missing = ojson::array();

  ojson spans = ojson::array();
  if (traced(manifest, Stage::Raster)) {
    for (const ojson& r :
         read_trace_file(dir, stage_file(Stage::Raster)).value("records", ojson::array()))
      if (r.is_object() && r.value("scanline", -1) == j && r.value("first", 1) <= i &&
          i <= r.value("last", -1))
        spans.push_back({{"polygon", get(r, "polygon")},
                         {"xstart", get(r, "xstart")},
                         {"xend", get(r, "xend")},
                         {"first", get(r, "first")},
                         {"last", get(r, "last")}});
  } else {
    missing.push_back("raster");
  }
  out["spans"] = spans;

  // Depth gives the order and the test (E19); shade gives the values and terms of each fragment.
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
  // Object names from the world stage, where it was traced (a name is shown as text, never run).
  if (traced(manifest, Stage::World)) {
    const ojson objects = get(read_trace_file(dir, stage_file(Stage::World)), "objects");
    for (ojson& f : fragments) {
      const ojson& o = get(get(f, "shade"), "object");
      if (o.is_number_unsigned() && objects.is_array() && o.get<size_t>() < objects.size())
        f["object"] = {{"index", o}, {"name", get(objects[o.get<size_t>()], "name")}};
    }
  }
  out["fragments"] = fragments;
  ojson final = {{"colour", "background"}};
  for (const ojson& f : fragments)
    if (f.contains("shade") && get(f, "shade").value("visible", false))
      final = {{"polygon", get(f, "polygon")}, {"colour", get(get(f, "shade"), "colour")}};
  for (const ojson& f : fragments)
    if (f.value("kept", false)) final["depth"] = get(f, "z");
  out["final"] = final;
  if (!missing.empty()) out["not_traced"] = missing;
  return out;
}

void print(const ojson& h, const std::string& dir) {
  const int i = get(h, "pixel")[0], j = get(h, "pixel")[1];
  std::printf("pixel (%d, %d) of %s: centre (%g, %g)\n", i, j, dir.c_str(), i + 0.5, j + 0.5);
  if (h.contains("not_traced"))
    std::printf("(stages not in this trace: %s)\n", get(h, "not_traced").dump().c_str());
  std::printf("\nspans covering it (06-raster.json; E16, E17: xstart <= %g < xend):\n", i + 0.5);
  if (get(h, "spans").empty()) std::printf("  none\n");
  for (const ojson& s : get(h, "spans"))
    std::printf("  polygon %s: xstart %s, xend %s, pixels %s..%s\n", num(get(s, "polygon")).c_str(),
                num(get(s, "xstart")).c_str(), num(get(s, "xend")).c_str(),
                num(get(s, "first")).c_str(), num(get(s, "last")).c_str());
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
  std::printf("\nfinal: colour %s",
              fin.contains("polygon") ? num(get(fin, "colour")).c_str() : "background");
  if (fin.contains("polygon")) std::printf(" from polygon %s", num(get(fin, "polygon")).c_str());
  if (fin.contains("depth")) std::printf(", depth %s", num(get(fin, "depth")).c_str());
  std::printf("\n");
}

}  // namespace

int explain_pixel(const std::string& dir, int i, int j, bool json) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir + ": no such trace folder; give the folder written by pipetrace trace -o");
  ojson h;
  try {
    h = gather(dir, i, j);
    // a field of the wrong type: the trace was edited or broken
  } catch (const ojson::exception& e) {
    throw InputError(dir + ": a trace file does not have the shape pipetrace writes (" +
                     std::string(e.what()) + "); trace the scene again");
  }
  if (json)
    std::cout << h.dump(2) << "\n";
  else
    print(h, dir);
  return 0;
}

}  // namespace pt
