// pipetrace-llvmpipe: bench --scaling's comparator. Draws the very scene of one bench row
// (pt::bench_sphere_scene) with Mesa's llvmpipe through OSMesa, times the draws and counts the
// pixels covered; prints one line of JSON. LP_NUM_THREADS (read by llvmpipe when it starts)
// sets its rasterizer threads; the caller sets it.
//   pipetrace-llvmpipe --frequency F --cull on|off --size N --runs R
// Exit codes: 0 done, 1 OSMesa or llvmpipe failed, 2 a bad command line.
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include <nlohmann/json.hpp>

#include "bench/memory.h"
#include "llvmpipe/camera.h"
#include "llvmpipe/context.h"
#include "llvmpipe/draw.h"
#include "llvmpipe/lighting.h"
#include "llvmpipe/options.h"
#include "scene/bench_sphere.h"

namespace {

using namespace pt::llvmpipe;

// The fixed-function state of one object: camera (E6, E10, E15), lighting (E24), depth test
// (E19) and culling (E9).
void set_state(const pt::Scene& scene, size_t object) {
  glViewport(0, 0, scene.width, scene.height);
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(&gl_projection(scene.camera, double(scene.width) / scene.height)[0][0]);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  set_lighting(scene, object);  // lights in eye space: with the identity loaded
  glLoadMatrixd(&gl_modelview(scene, object)[0][0]);
  const pt::dvec3 bg = scene.background;
  glClearColor(GLfloat(bg.r), GLfloat(bg.g), GLfloat(bg.b), 1);
  glClearDepth(1.0);  // the far plane, as E19 clears to
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);  // E19: a fragment wins when strictly nearer
  glFrontFace(gl_front_face(scene, object));
  glCullFace(GL_BACK);
  if (scene.objects[object].cull)
    glEnable(GL_CULL_FACE);
  else
    glDisable(GL_CULL_FACE);
}

nlohmann::json run(const Options& o) {
  const pt::Scene scene = pt::bench_sphere_scene(o.frequency, o.cull, o.size);
  Context gl(o.size);
  set_state(scene, 0);
  // uploaded before the clock starts, as pipetrace's scene is built
  const Mesh mesh(scene.objects[0]);
  const DrawTimes t = time_draws(mesh, o.runs);
  const char* threads = std::getenv("LP_NUM_THREADS");
  nlohmann::json out = {{"renderer", gl.renderer()},
                        {"threads", nullptr},
                        {"triangles", mesh.triangles()},
                        {"ms", {{"median", t.median}, {"low", t.low}, {"high", t.high}}},
                        {"runs", o.runs},
                        {"covered_pixels", covered_pixels(scene.width, scene.height)},
                        // Its own peak, read here: getrusage in the parent would not do, since
                        // posix_spawn's child starts on the parent's memory, and Linux carries
                        // that high-water mark into the child's ru_maxrss across exec.
                        {"peak_rss_mib", pt::peak_rss_mib()}};
  if (threads && *threads) out["threads"] = std::atoi(threads);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse_options(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "pipetrace-llvmpipe: %s\n", e.what());
    return 2;
  }
  try {
    std::cout << run(options).dump() << "\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pipetrace-llvmpipe: %s\n", e.what());
    return 1;
  }
  return 0;
}
