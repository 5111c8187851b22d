// Speed without a changed byte: the untraced stages share their work out to several threads
// (base/parallel.h) and refill the buffers of the previous run (run_pipeline with a
// RunResult). The reference for every check here is the same scene rendered on one thread into
// fresh buffers, the way the lecture's pipeline runs: every output of every stage, the frame and
// (for a trace) every file must be the same, byte for byte.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "base/parallel.h"
#include "plan/plan.h"
#include "report/trace_folder.h"
#include "run/pipeline.h"
#include "scene/sphere.h"
#include "scene/transforms.h"
#include "scratch.h"

using namespace pt;
namespace fs = std::filesystem;

namespace {

// An icosphere of radius 1 at `centre`, seen from the origin looking down +z.
Scene sphere_scene(int frequency, dvec3 centre, int w, int h) {
  Scene s;
  s.file = "test_threads";
  s.width = w, s.height = h;
  s.camera.D = 1, s.camera.F = 10, s.camera.h = 0.5;
  s.shading = Shading::Gouraud;
  s.lights = {{Light::Ambient, {0.2, 0.2, 0.2}}, {Light::Point, {1, 1, 1}, {-3, 4, -2}}};
  Object o;
  o.name = "sphere", o.path = "objects[0]";
  o.local = o.still = translation(centre);
  o.material.colour = {0.9, 0.45, 0.2};
  o.material.ks = 0.4, o.material.n = 20;
  o.shading = Shading::Gouraud;
  set_mesh(o, icosphere(1.0, frequency));
  s.objects.push_back(std::move(o));
  return s;
}

// A textured square in front of the sphere: textured Gouraud (E24's A and S per vertex, uv).
void add_textured_square(Scene& s) {
  auto t = std::make_shared<Texture>();
  t->source = "checker", t->width = t->height = 2, t->sampling = Sampling::Bilinear;
  t->rgb = {1, 1, 1, 0.2f, 0.3f, 0.4f, 0.2f, 0.3f, 0.4f, 1, 1, 1};
  Object q;
  q.name = "square", q.path = "objects[1]";
  q.vertices = {{-0.6, -0.6, 2.2}, {-0.6, 0.6, 2.2}, {0.6, 0.6, 2.2}, {0.6, -0.6, 2.2}};
  q.corners = {0, 1, 2, 3};
  q.face_offsets = {0, 4};
  q.uv = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  q.material.texture = t;
  q.shading = Shading::Gouraud;
  s.objects.push_back(std::move(q));
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_bytes(const IndexList& a, const IndexList& b) {
  return same_bytes(std::vector<uint32_t>(a.begin(), a.end()),
                    std::vector<uint32_t>(b.begin(), b.end()));
}

bool same_spans(const std::vector<Span>& a, const std::vector<Span>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const Span &p = a[i], &q = b[i];
    if (p.polygon != q.polygon || p.y != q.y || p.first != q.first || p.last != q.last ||
        std::memcmp(&p.xa, &q.xa, sizeof(double)) || std::memcmp(&p.xb, &q.xb, sizeof(double)) ||
        std::memcmp(&p.za, &q.za, sizeof(double)) || std::memcmp(&p.zb, &q.zb, sizeof(double)))
      return false;
  }
  return true;
}

// Every stage's output and the frame, byte for byte.
void check_same(const RunResult& got, const RunResult& want) {
  const StageOutputs &g = got.stages, &w = want.stages;
  CHECK(same_bytes(g.world.topology.corner_vertex, w.world.topology.corner_vertex));
  CHECK(same_bytes(g.world.topology.offsets, w.world.topology.offsets));
  CHECK(same_bytes(g.world.topology.object, w.world.topology.object));
  CHECK(same_bytes(g.world.positions, w.world.positions));
  CHECK(same_bytes(g.world.face_normals, w.world.face_normals));
  CHECK(same_bytes(g.world.centroids, w.world.centroids));
  CHECK(same_bytes(g.world.vertex_normals, w.world.vertex_normals));
  CHECK(same_bytes(g.world.attributes, w.world.attributes));
  CHECK(same_bytes(g.eye.positions, w.eye.positions));
  CHECK(same_bytes(g.cull.visible, w.cull.visible));
  CHECK(same_bytes(g.clip.vertices, w.clip.vertices));
  CHECK(same_bytes(g.clip.attributes, w.clip.attributes));
  CHECK(same_bytes(g.clip.corner_vertex, w.clip.corner_vertex));
  CHECK(same_bytes(g.clip.offsets, w.clip.offsets));
  CHECK(same_bytes(g.clip.ids, w.clip.ids));
  CHECK(same_bytes(g.screen.vertices, w.screen.vertices));
  CHECK(same_bytes(g.screen.attributes, w.screen.attributes));
  CHECK(same_bytes(g.screen.corner_vertex, w.screen.corner_vertex));
  CHECK(same_spans(g.raster.spans, w.raster.spans));
  CHECK(same_bytes(g.raster.attributes, w.raster.attributes));
  CHECK(same_bytes(g.raster.offsets, w.raster.offsets));
  CHECK(same_bytes(g.depth.z, w.depth.z));
  CHECK(same_bytes(g.depth.owner, w.depth.owner));
  CHECK(got.frame.width == want.frame.width);
  CHECK(got.frame.height == want.frame.height);
  CHECK(same_bytes(got.frame.rgb, want.frame.rgb));
  CHECK(same_bytes(got.frame.depth, want.frame.depth));
}

// Every split is made at 64 items a part (set_split_grain), so that this small scene is cut
// wherever a big one would be: every stage that can split does, on every thread given.
RunResult render(const Scene& s, const Plan& plan, int threads) {
  set_pipeline_threads(threads);
  set_split_grain(64);
  Recorder off;
  RunResult r = run_pipeline(s, plan, off);
  set_split_grain(0);
  set_pipeline_threads(0);
  return r;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE(
    "threads: splits and reused buffers give every stage's output of one thread, byte for byte") {
  // 33620 triangles and 16812 vertices, split at 64 a part (render); culling off, so that
  // every polygon goes on; the sphere crosses the left plane (x = -h z), so that clipped
  // polygons land in every range the rasterizer splits; 192 rows, 12 bands.
  Scene s = sphere_scene(41, {-1.2, 0.3, 3}, 160, 192);
  s.objects[0].cull = false;
  const Plan plan = make_plan(s);
  REQUIRE(plan.object_clip[0] == ObjectClip::Clip);
  const RunResult one = render(s, plan, 1);
  // enough on the screen for the rasterizer to split them 3 ways
  REQUIRE(one.stages.clip.size() > 3 * 64);
  // some polygons were clipped into more corners
  REQUIRE(one.stages.clip.corner_vertex.size() > 3 * one.stages.clip.size());
  for (int threads : {2, 3}) {
    CAPTURE(threads);
    const RunResult many = render(s, plan, threads);
    // The work was shared out: split at 64 polygons a part (as render() sets it), the
    // rasterizer's list makes a range for each thread, each counted and then placed.
    set_pipeline_threads(threads), set_split_grain(64);
    CHECK(split(one.stages.screen.size(), 2048).parts == threads);
    set_split_grain(0), set_pipeline_threads(0);
    check_same(many, one);
  }
}

TEST_CASE("threads: a run into the buffers of another scene's run leaves nothing of it behind") {
  // First a big sphere, lit Gouraud with the mesh's normals; then into the same RunResult a
  // smaller flat-shaded one (face normals and centroids, E25) with a textured square
  // (attributes A, S and uv, perspective-correct): everything must be as in a fresh run.
  Scene big = sphere_scene(41, {0, 0, 3}, 160, 192);
  Scene small = sphere_scene(21, {0.2, 0, 3.5}, 128, 128);
  small.objects[0].shading = Shading::Flat;
  small.interpolation = Interpolation::Perspective;
  add_textured_square(small);
  const Plan big_plan = make_plan(big), small_plan = make_plan(small);
  REQUIRE(small_plan.attributes.count > 3);
  const RunResult want = render(small, small_plan, 1);
  REQUIRE(!want.stages.world.face_normals.empty());
  const uint32_t square = uint32_t(small.objects[0].face_count());  // the square's polygon id
  REQUIRE(std::find(want.stages.screen.ids.begin(), want.stages.screen.ids.end(), square) !=
          want.stages.screen.ids.end());
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    set_pipeline_threads(threads);
    set_split_grain(64);
    Recorder off;
    RunResult reused;
    run_pipeline(big, big_plan, off, reused);
    run_pipeline(small, small_plan, off, reused);
    set_split_grain(0);
    set_pipeline_threads(0);
    check_same(reused, want);
    // And back: the big scene again, into the buffers the small one left.
    const RunResult big_fresh = render(big, big_plan, 1);
    set_pipeline_threads(threads);
    set_split_grain(64);
    run_pipeline(big, big_plan, off, reused);
    set_split_grain(0);
    set_pipeline_threads(0);
    check_same(reused, big_fresh);
  }
}

TEST_CASE(
    "threads: a trace, pictures and z-buffer snapshots included, is the same file for file on one thread or more") {
  // Traced stages run on one thread, but the pictures are drawn and the snapshots written on
  // several: every file of the folder must be the same.
  Scene s = sphere_scene(4, {0.3, 0, 3}, 96, 64);
  s.objects[0].cull = false;
  const Plan plan = make_plan(s);
  Scratch scratch("threads-trace");
  TraceFilter every;
  every.snapshot_every = 40;
  for (int threads : {1, 2}) {
    set_pipeline_threads(threads);
    fs::create_directories(scratch / std::to_string(threads));
    Recorder rec(scratch / std::to_string(threads), every);
    const RunResult r = run_pipeline(s, plan, rec);
    write_trace(s, plan, r, rec, true);
    set_pipeline_threads(0);
  }
  const fs::path a = scratch / "1", b = scratch / "2";
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    CAPTURE(rel.string());
    REQUIRE(fs::exists(b / rel));
    CHECK(bytes(e.path()) == bytes(b / rel));
    ++files;
  }
  size_t files_b = 0;
  for (const auto& e : fs::recursive_directory_iterator(b)) files_b += e.is_regular_file();
  CHECK(files == files_b);
  CHECK(fs::exists(a / "07-depth" / "after-polygon-0039.png"));  // snapshots were written
  CHECK(fs::exists(a / "03-cull" / "cull.png"));                 // and pictures drawn
}
