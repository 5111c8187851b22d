// The trace's pictures: the palette, and draw_pictures, which draws each traced stage's pictures
// (one file per group of stages, report/picture_context.h) on as many threads as there are.
#include "report/pictures.h"

#include <functional>

#include "base/parallel.h"
#include "report/picture_context.h"
#include "scene/transforms.h"

namespace pt {

Rgb object_colour(uint32_t object) {
  using namespace okabe_ito;
  const Rgb cycle[] = {orange, blue, vermillion, sky, purple, green};
  return cycle[object % 6];
}

Rgb polygon_colour(uint32_t k) {
  using namespace okabe_ito;
  const Rgb cycle[] = {blue, orange, green, vermillion, sky, purple};
  return cycle[k % 6];
}

Rgb tint(Rgb c, int percent) {
  auto t = [&](int v) { return uint8_t(255 - ((255 - v) * percent + 50) / 100); };
  return {t(c.r), t(c.g), t(c.b)};
}

// ---------------------------------------------------------------------------------- all

void draw_pictures(const Scene& scene, const Plan& plan, const RunResult& result, Recorder& rec) {
  using namespace pictures;
  const StageLog* any = nullptr;
  for (int s = 0; s < kStageCount && !any; ++s) any = rec.stage(Stage(s));
  if (!any) return;
  const Context c{scene,
                  plan,
                  result.stages,
                  result.frame,
                  any->filter(),
                  rec.dir(),
                  perspective(scene.camera, double(scene.width) / scene.height)};
  // Each stage's pictures are drawn from the stage outputs alone, into files of their own: they
  // are drawn on as many threads as there are, and named in their stage's header in order.
  struct Task {
    Stage stage;
    std::function<ojson(const std::string&)> draw;
    ojson pictures;
  };
  std::vector<Task> tasks;
  auto stage = [&](Stage s, std::function<ojson(const std::string&)> draw) {
    if (rec.stage(s)) tasks.push_back({s, std::move(draw), {}});
  };
  stage(Stage::Eye, [&](const std::string& f) {
    return ojson::array({eye_picture(c, f, EyeAxis::Top), eye_picture(c, f, EyeAxis::Side)});
  });
  stage(Stage::Cull, [&](const std::string& f) { return ojson::array({cull_picture(c, f)}); });
  stage(Stage::Clip, [&](const std::string& f) {
    return ojson::array({clip_eye_picture(c, f, EyeAxis::Top),
                         clip_eye_picture(c, f, EyeAxis::Side), clip_picture(c, f)});
  });
  stage(Stage::Screen, [&](const std::string& f) { return ojson::array({screen_picture(c, f)}); });
  stage(Stage::Raster, [&](const std::string& f) {
    ojson list = ojson::array({raster_picture(c, f)});
    Area a;
    if (window_area(c, a)) list.push_back(window_picture(c, f, a));
    return list;
  });
  stage(Stage::Depth, [&](const std::string& f) { return ojson::array({depth_picture(c, f)}); });
  stage(Stage::Shade, [&](const std::string& f) { return ojson::array({shade_picture(c, f)}); });
  for (const Task& t : tasks)
    std::filesystem::create_directories(rec.dir() + "/" + rec.stage(t.stage)->json_name());
  for_each_task(tasks.size(), false, [&](size_t i) {
    tasks[i].pictures = tasks[i].draw(rec.stage(tasks[i].stage)->json_name());
  });
  for (Task& t : tasks) rec.stage(t.stage)->set("pictures", std::move(t.pictures));
}

}  // namespace pt
