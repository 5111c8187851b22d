#include "report/trace_folder.h"

#include <filesystem>

#include "frame/image_io.h"
#include "report/pictures.h"

namespace pt {

ojson conventions(const Scene& scene) {
  const std::string arithmetic =
      scene.arithmetic == Arithmetic::Exact
          ? "exact: vertices snapped to 1/256 pixel, coverage decided in 64-bit integers"
          : std::string(to_string(scene.arithmetic)) +
                ": the lecture's incremental x += dx/dy per scanline, unsnapped";
  return {{"eye", "left-handed: x right, y up, looking down +z"},
          {"matrices", "column vectors p' = M p; written row by row"},
          {"clip", "-w<=x<=w, -w<=y<=w, 0<=z<=w; boundaries w+x, w-x, w+y, w-y, z, w-z"},
          {"screen", "xs, ys in [-1, 1], zs in [0, 1]"},
          {"pixel",
           "pixel (i, j) covers [i, i+1) x [j, j+1), sampled at its centre (i + 1/2, j + 1/2)"},
          {"rows", "row 0 at the top"},
          {"front_faces", "clockwise as the viewer sees them (E9), unless front_face is ccw"},
          {"fill", "top-left: a span is [xstart, xend); an edge owns scanlines y1 <= y < y2 (E17)"},
          {"arithmetic", arithmetic},
          {"depth_buffer", std::string(to_string(scene.depth_format)) +
                               ", cleared to 1; a fragment is kept iff z < Z (E19)"},
          {"colour", "linear RGB, clamped to [0, 1] and rounded to 8 bits in PNGs; no gamma"}};
}

ojson write_frame(const Frame& f, const std::string& dir) {
  std::filesystem::create_directories(dir);
  write_rgb_png(dir + "/colour.png", f.width, f.height, f.rgb);
  write_depth_exr(dir + "/depth.exr", f.width, f.height, f.depth);
  double lo = 1.0, hi = 0.0;
  for (float z : f.depth)
    if (z < 1.0f) lo = std::min(lo, double(z)), hi = std::max(hi, double(z));
  write_depth_png(dir + "/depth.png", f.width, f.height, f.depth, lo, hi);
  return {{"colour", "colour.png"}, {"depth", "depth.exr"}, {"depth_picture", "depth.png"}};
}

void write_trace(const Scene& scene, const Plan& plan, const RunResult& result, Recorder& rec,
                 bool pictures) {
  const std::string& dir = rec.dir();
  // before the stage files: their headers name the pictures
  if (pictures) draw_pictures(scene, plan, result, rec);
  std::array<bool, kStageCount> reduced{};
  for (int i = 0; i < kStageCount; ++i) reduced[i] = plan.reduced(Stage(i));
  ojson stages = rec.write_stages(reduced);
  ojson frame = write_frame(result.frame, dir);  // the sample grid, whose pixels every stage names
  if (result.image.width) {
    write_rgb_png(dir + "/resolved.png", result.image.width, result.image.height, result.image.rgb);
    frame["resolved"] = "resolved.png";
  }
  ojson m;
  m["pipetrace_trace"] = 1;
  m["scene_file"] = std::filesystem::path(scene.file).filename().string();
  m["scene"] = scene.source;
  m["image"] = {{"width", scene.width}, {"height", scene.height}};
  if (scene.samples > 1)  // the stages' pixels are samples; the picture is resolved.png
    m["image"]["samples"] = {
        {"per_pixel", scene.samples},
        {"resolved", {{"width", scene.image_width()}, {"height", scene.image_height()}}},
        {"how",
         "each image pixel is the mean of its sample grid's " + std::to_string(scene.samples) +
             " samples (each clamped to [0, 1]), sample (a, b) of pixel (i, j) being grid pixel (" +
             std::to_string(scene.sample_side()) + " i + a, " +
             std::to_string(scene.sample_side()) + " j + b)"}};
  m["conventions"] = conventions(scene);
  m["defaults_applied"] = scene.defaults_applied;
  m["overrides"] = scene.overrides;
  m["plan"] = plan.to_json();
  m["trace_filter"] = rec.filter_json();
  m["stages"] = stages;
  m["frame"] = frame;
  write_json(dir + "/trace.json", m, true);  // last: a folder with trace.json is a complete trace
}

}  // namespace pt
