// Reading a trace folder back for `explain`: only files whose names are built here (never a
// path taken from the trace), each parsed as untrusted JSON, every field checked before use.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "base/json.h"
#include "base/stage.h"

namespace pt::trace_files {

// The parsed file `name` of the trace folder `dir`; InputError naming the file when it is
// missing or not JSON.
ojson read_trace_file(const std::string& dir, const std::string& name);
// "03-cull.json"
std::string stage_file(Stage s);
// Whether the trace's manifest (trace.json) says stage s was traced.
bool traced(const ojson& manifest, Stage s);
// Whether the trace holds every polygon's every span: traced for all polygons, and with no
// window or one that is the whole W x H image (a window keeps only the spans that reach it).
bool holds_every_span(const ojson& manifest, int W, int H);
// A field of an untrusted record, or null: const operator[] on a missing key is undefined.
const ojson& get(const ojson& j, const char* key);
// A value as a person reads it: numbers to 6 significant digits, arrays of them in brackets.
std::string num(const ojson& v);

// A polygon's outline in pixels as the rasterizer snapped it (06-raster.json's "snapped", in
// 1/256 pixel); empty when it is not a list of points.
std::vector<std::pair<double, double>> snapped_outline(const ojson& snapped);
// The edge of `outline` nearest to (x, y): its index k (from corner k to corner k + 1) and how
// far (x, y) is from it, in pixels.
struct NearestEdge {
  size_t edge = 0;
  double distance = 0;
};
NearestEdge nearest_edge(const std::vector<std::pair<double, double>>& outline, double x, double y);

}  // namespace pt::trace_files
