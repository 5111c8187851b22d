#include "cli/frames.h"

#include <cstdio>
#include <filesystem>

#include "frame/image_io.h"
#include "report/trace_folder.h"
#include "run/pipeline.h"
#include "scene/animation.h"

namespace pt {
namespace {

std::string frame_name(int f) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "frame-%04d", f);
  return buf;
}

int whole(const std::string& s, const std::string& text) {
  size_t used = 0;
  int v = -1;
  try {
    v = std::stoi(s, &used);
  } catch (...) {
    used = 0;
  }
  if (used != s.size() || s.empty() || v < 0)
    throw InputError("--frames " + text + ": \"" + s + "\" is not a frame number (0 or more)");
  return v;
}

}  // namespace

FrameRange parse_frames(const std::string& text, const Scene& scene, int most) {
  FrameRange r{scene.first_frame, scene.last_frame};
  if (text != "all") {
    const size_t colon = text.find(':');
    if (colon == std::string::npos)
      throw InputError("--frames " + text + ": expected A:B (frames A to B, both included) or all");
    r = {whole(text.substr(0, colon), text), whole(text.substr(colon + 1), text)};
  }
  if (r.last < r.first)
    throw InputError("--frames " + text + ": the last frame comes before the first");
  const long long count = (long long)r.last - r.first + 1;  // no overflow for 0:2147483647
  if (count > most)
    throw InputError("--frames " + text + ": " + std::to_string(count) + " frames is more than " +
                     std::to_string(most) + " at once; draw fewer");
  if (!scene.animated())
    throw InputError(
        scene.file +
        ": --frames: the scene has nothing animated (no \"animate\" keys); render it without --frames");
  return r;
}

void render_frames(const Scene& scene, const PlanOptions& options, FrameRange range,
                   const std::string& dir) {
  std::vector<std::vector<float>> images;
  ojson list = ojson::array();
  for (int f = range.first; f <= range.last; ++f) {
    const Scene at = scene_at_frame(scene, f);
    Recorder off;
    const RunResult r = run_pipeline(at, make_plan(at, options), off);
    const std::string name = frame_name(f) + ".png";
    const Frame& image = r.output();
    write_rgb_png(dir + "/" + name, image.width, image.height, image.rgb);
    images.push_back(image.rgb);
    list.push_back({{"frame", f}, {"t", f / scene.fps}, {"image", name}});
  }
  write_rgb_gif(dir + "/animation.gif", scene.image_width(), scene.image_height(), images,
                scene.fps);
  write_json(dir + "/frames.json",
             {{"pipetrace_frames", 1},
              {"fps", scene.fps},
              {"frames", list},
              {"animation", "animation.gif"}},
             true);
}

void trace_frames(const Scene& scene, const PlanOptions& options, FrameRange range,
                  const std::string& dir, const TraceFilter& filter, bool pictures) {
  ojson list = ojson::array();
  for (int f = range.first; f <= range.last; ++f) {
    const Scene at = scene_at_frame(scene, f);
    // afresh: an object may leave the frustum in this frame only
    const Plan plan = make_plan(at, options);
    const std::string sub = frame_name(f);
    std::filesystem::create_directories(dir + "/" + sub);
    Recorder rec(dir + "/" + sub, filter);
    const RunResult r = run_pipeline(at, plan, rec);
    write_trace(at, plan, r, rec, pictures);
    ojson clipped = ojson::array();
    for (size_t o = 0; o < plan.object_clip.size(); ++o)
      clipped.push_back(plan.object_clip[o] == ObjectClip::Accept   ? "accept"
                        : plan.object_clip[o] == ObjectClip::Reject ? "reject"
                                                                    : "clip");
    list.push_back({{"frame", f}, {"t", f / scene.fps}, {"trace", sub}, {"objects", clipped}});
  }
  // Written last, like trace.json: a folder with animation.json holds every frame's trace.
  write_json(dir + "/animation.json",
             {{"pipetrace_animation", 1},
              {"scene_file", std::filesystem::path(scene.file).filename().string()},
              {"fps", scene.fps},
              {"frames", list}},
             true);
}

}  // namespace pt
