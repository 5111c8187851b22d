// The trace's pictures: each is checked for what it must show, at picture pixels worked out
// here from the documented mappings (report/pictures.h) and from values computed independently
// (the camera's numbers, the stage files' records), never from an earlier run's pictures.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_helpers.h"
#include "grade/gen.h"
#include "images.h"
#include "plan/plan.h"
#include "report/pictures.h"
#include "report/trace_folder.h"
#include "run/pipeline.h"
#include "scene/load.h"

using nlohmann::json;
using pt::dvec2;
using pt::Rgb;

namespace {

const std::string kLessons = std::string(PIPETRACE_SOURCE_DIR) + "/lessons/";
const std::string kLesson1 = kLessons + "01-pipeline/scene.json";

// A trace drawn in process, with what the pictures were drawn from.
struct Traced {
  pt::Scene scene;
  pt::Plan plan;
  pt::TraceFilter filter;
  pt::RunResult run;
};

Traced trace_with_pictures(const std::string& scene_file, const std::string& dir,
                           pt::TraceFilter filter = {}) {
  Traced t{pt::load_scene(scene_file), {}, filter, {}};
  t.plan = pt::make_plan(t.scene);
  fs::create_directories(dir);
  pt::Recorder rec(dir, filter);
  t.run = pt::run_pipeline(t.scene, t.plan, rec);
  pt::write_trace(t.scene, t.plan, t.run, rec, true);
  return t;
}

struct Picture {
  int w = 0, h = 0;
  std::vector<unsigned char> px;
  Rgb at(int x, int y) const {
    if (x < 0 || y < 0 || x >= w || y >= h) return {1, 2, 3};  // no colour a picture uses
    const unsigned char* p = &px[(size_t(y) * w + x) * 3];
    return {p[0], p[1], p[2]};
  }
  Rgb at(dvec2 p) const { return at(int(std::floor(p.x)), int(std::floor(p.y))); }
  // Some pixel within r pixels of p has colour c.
  bool near(dvec2 p, Rgb c, int r = 1) const {
    const int x = int(std::floor(p.x)), y = int(std::floor(p.y));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (at(x + dx, y + dy) == c) return true;
    return false;
  }
};

Picture read_picture(const std::string& path) {
  pt::ImageFormat f;
  Picture p;
  p.px = pt::test::read_image<unsigned char>(path, f);
  p.w = f.width, p.h = f.height;
  REQUIRE(f.channels == 3);
  return p;
}

std::string show(Rgb c) {
  return std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b);
}

// E10, E14, E15 by hand: x_c = x / a, y_c = y, w = (h / D) z; pixel x = (x_c / w + 1) W / 2,
// y = (1 - y_c / w) H / 2.
dvec2 pixel_of(const pt::Scene& s, double x, double y, double z) {
  const double a = double(s.width) / s.height, w = s.camera.h / s.camera.D * z;
  return {(x / a / w + 1) / 2 * s.width, (1 - y / w) / 2 * s.height};
}

// The same in reverse, from clip coordinates back to eye space.
pt::dvec3 eye_of(const pt::Scene& s, const json& clip) {
  const double a = double(s.width) / s.height, w = clip[3].get<double>();
  return {clip[0].get<double>() * a, clip[1].get<double>(), w * s.camera.D / s.camera.h};
}

}  // namespace

TEST_CASE("pictures: the frustum's edges, the view plane and the far plane are drawn to scale") {
  Scratch s("pictures-frustum");
  const Traced t = trace_with_pictures(kLesson1, s / "out");
  const pt::Camera& cam = t.scene.camera;
  const double a = double(t.scene.width) / t.scene.height;
  for (pt::EyeAxis axis : {pt::EyeAxis::Top, pt::EyeAxis::Side}) {
    const bool top = axis == pt::EyeAxis::Top;
    CAPTURE(top);
    const Picture p = read_picture(s / (top ? "out/02-eye/top.png" : "out/02-eye/side.png"));
    const pt::Mapping map = pt::eye_mapping(t.scene, t.run.stages, t.filter, axis);
    // A point (lateral, z) of eye space in this view.
    auto at = [&](double lateral, double z) { return top ? map(lateral, z) : map(z, lateral); };
    const double slope = cam.h / cam.D * (top ? a : 1.0);  // x = h a z / D, y = h z / D
    int on = 0, samples = 0;
    for (double z = 0.1 * cam.F; z <= 0.95 * cam.F; z += 0.05 * cam.F)
      for (double side : {-1.0, 1.0}) {
        ++samples;
        on += p.near(at(side * slope * z, z), pt::kFrustum);
      }
    CHECK(on >= samples - 2);  // a polygon's outline may cross an edge here and there
    CHECK(p.near(at(0.5 * slope * cam.D, cam.D), pt::kViewPlane));
    CHECK(p.near(at(-0.5 * slope * cam.F, cam.F), pt::kFarPlane));
    CHECK(p.near(at(0, 0), pt::okabe_ito::black));  // the eye
    // Off the edges, halfway to the axis, there is no frustum colour.
    CHECK_FALSE(p.near(at(0.5 * slope * 0.6 * cam.F, 0.6 * cam.F), pt::kFrustum, 0));
  }
}

TEST_CASE(
    "pictures: a culled polygon's outline carries the culled colour, a kept one the kept colour") {
  Scratch s("pictures-cull");
  const Traced t = trace_with_pictures(kLesson1, s / "out");
  const Picture p = read_picture(s / "out/03-cull/cull.png");
  const pt::Mapping map = pt::screen_mapping(t.scene);
  // The verdicts from 03-cull.json, the corners from 02-eye.json, the topology from the scene.
  const json cull = read_json(s / "out/03-cull.json"), eye = read_json(s / "out/02-eye.json");
  const pt::Topology& topo = t.run.stages.world.topology;
  // one record per vertex, in order
  for (size_t v = 0; v < eye["records"].size(); ++v) REQUIRE(eye["records"][v]["vertex"] == v);
  int culled = 0;
  for (const auto& rec : cull["records"]) {
    const uint32_t id = rec["polygon"];
    const bool is_culled = rec["verdict"] == "culled";
    culled += is_culled;
    const Rgb want = is_culled ? pt::kCulled : pt::kFront;
    int hits = 0, samples = 0;
    const auto corners = topo.corners(id);
    const size_t n = corners.size();
    for (size_t k = 0; k < n; ++k) {
      const json& e0 = eye["records"][corners[k]]["eye"];
      const json& e1 = eye["records"][corners[(k + 1) % n]]["eye"];
      // near or behind the eye: cut there
      if (e0[2].get<double>() <= 0.5 || e1[2].get<double>() <= 0.5) continue;
      const dvec2 a = pixel_of(t.scene, e0[0], e0[1], e0[2]),
                  b = pixel_of(t.scene, e1[0], e1[1], e1[2]);
      for (double u = 0.05; u < 1; u += 0.05) {
        const dvec2 q = a + u * (b - a);
        if (q.x < -t.scene.width / 4.0 || q.x > 1.25 * t.scene.width ||
            q.y < -t.scene.height / 4.0 || q.y > 1.25 * t.scene.height)
          continue;
        ++samples;
        hits += p.near(map(q.x, q.y), want, 2);
      }
    }
    CAPTURE(id);
    CAPTURE(samples);
    // Dashes leave gaps, and kept faces are drawn over culled ones where they share an edge.
    if (samples) CHECK(hits >= (is_culled ? 0.3 : 0.8) * samples);
  }
  CHECK(culled == 4);  // the cube's back faces
}

TEST_CASE("pictures: each span bar starts and ends at the pixel columns of its xstart and xend") {
  Scratch s("pictures-bars");
  pt::TraceFilter f;
  f.polygons = std::set<uint32_t>{1};  // one polygon: no other bar meets its bars
  const Traced t = trace_with_pictures(kLesson1, s / "out", f);
  const Picture p = read_picture(s / "out/06-raster/raster.png");
  const pt::Mapping map = pt::raster_mapping(t.scene);
  const int m = int(map.sx);
  REQUIRE(m >= 8);
  uint32_t k = 0;  // polygon 1's place in draw order, which chooses its colour
  while (t.run.stages.screen.ids[k] != 1) ++k;
  const Rgb colour = pt::polygon_colour(k);
  const json raster = read_json(s / "out/06-raster.json");
  REQUIRE(raster["records"].size() > 5);
  for (const auto& span : raster["records"]) {
    CAPTURE(span.dump());
    const int row = int(std::floor(map.oy + m * span["y"].get<double>()));  // y = j + 1/2
    const int ca = int(std::floor(map.ox + m * span["xstart"].get<double>()));
    const int cb = int(std::floor(map.ox + m * span["xend"].get<double>()));
    // The end ticks stand above the bar; the pixel-centre dots are on it.
    CHECK(p.at(ca, row - 2) == colour);
    CHECK(p.at(cb, row - 2) == colour);
    CHECK_FALSE(p.at(ca - 1, row - 2) == colour);
    CHECK_FALSE(p.at(cb + 2, row - 2) == colour);
    // Along the bar, just right of the first covered pixel's centre dot.
    if (span["last"] > span["first"])
      CHECK(p.at(int(std::floor(map.ox + m * (span["first"].get<double>() + 0.5))) + 2, row) ==
            colour);
  }
}

// A cell's colour: the first of four spots near its corners that has `want`, else the first.
Rgb cell_colour(const Picture& p, const pt::Mapping& map, int i, int j, Rgb want) {
  const double m = map.sx;
  const dvec2 spots[4] = {{2, 2}, {m - 3, 2}, {2, m - 3}, {m - 3, m - 3}};
  for (const dvec2& o : spots)
    if (p.at(map(i, j) + o) == want) return want;
  return p.at(map(i, j) + spots[0]);
}

TEST_CASE("pictures: the raster picture's filled cells are the covered pixels") {
  Scratch s("pictures-cells");
  const Traced t = trace_with_pictures(kLesson1, s / "out");
  const Picture p = read_picture(s / "out/06-raster/raster.png");
  const pt::Mapping map = pt::raster_mapping(t.scene);
  // Coverage from 06-raster.json: each span covers pixels first..last of its row; the header
  // lists the polygons in draw order (their place chooses the colour); later ones are on top.
  const json raster = read_json(s / "out/06-raster.json");
  std::map<uint32_t, uint32_t> place;
  for (const auto& poly : raster["polygons"]) place[poly["polygon"]] = uint32_t(place.size());
  const int W = t.scene.width, H = t.scene.height;
  std::vector<int> last(size_t(W) * H, -1);
  for (const auto& span : raster["records"])
    for (int i = span["first"]; i <= span["last"].get<int>(); ++i)
      last[size_t(span["scanline"].get<int>()) * W + i] = int(place.at(span["polygon"]));
  int wrong = 0, covered = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const int k = last[size_t(j) * W + i];
      const Rgb want = k < 0 ? pt::kWhite : pt::tint(pt::polygon_colour(uint32_t(k)), 45);
      covered += k >= 0;
      const Rgb got = cell_colour(p, map, i, j, want);
      if (!(got == want)) {
        ++wrong;
        if (wrong <= 5)
          MESSAGE("pixel " << i << "," << j << ": " << show(got) << ", expected " << show(want));
      }
    }
  CHECK(covered > 500);
  CHECK(wrong == 0);
}

TEST_CASE(
    "pictures: the depth picture colours each pixel by its owner and marks the fragments that lost") {
  Scratch s("pictures-depth");
  const Traced t = trace_with_pictures(kLesson1, s / "out");
  const Picture p = read_picture(s / "out/07-depth/depth-test.png");
  const pt::Mapping map = pt::raster_mapping(t.scene);
  const pt::DepthOut& d = t.run.stages.depth;
  const pt::RasterOut& r = t.run.stages.raster;
  const int W = t.scene.width;
  // Which span came after the owner at each pixel: those fragments were rejected (E19).
  std::vector<bool> rejected(d.owner.size());
  for (uint32_t si = 0; si < r.spans.size(); ++si)
    for (int i = r.spans[si].first; i <= r.spans[si].last; ++i) {
      const size_t q = size_t(r.spans[si].y) * W + i;
      if (d.owner[q] >= 0 && uint32_t(d.owner[q]) < si) rejected[q] = true;
    }
  int wrong = 0, marked = 0;
  for (size_t q = 0; q < d.owner.size(); ++q) {
    const int i = int(q % W), j = int(q / W);
    const Rgb want = d.owner[q] < 0
                         ? pt::kWhite
                         : pt::tint(pt::polygon_colour(r.spans[size_t(d.owner[q])].polygon), 75);
    // Spots at the middles of the cell's sides: the marks run corner to corner.
    const double m = map.sx;
    bool ok = false;
    for (dvec2 o : {dvec2(m / 2, 2), dvec2(2, m / 2), dvec2(m - 3, m / 2), dvec2(m / 2, m - 3)})
      ok |= p.at(map(i, j) + o) == want;
    wrong += !ok;
    if (rejected[q]) {
      ++marked;
      // "\" from corner to corner: two spots on it, one of which a polygon's id label may cover.
      CHECK_MESSAGE((p.near(map(i + 0.2, j + 0.2), pt::okabe_ito::black) ||
                     p.near(map(i + 0.8, j + 0.8), pt::okabe_ito::black)),
                    "pixel " << i << "," << j);
    }
  }
  CHECK(wrong == 0);
  CHECK(marked > 0);
}

TEST_CASE("pictures: the clip pictures mark every vertex the clipper made") {
  Scratch s("pictures-clip");
  const Traced t = trace_with_pictures(kLesson1, s / "out");
  const Picture screen = read_picture(s / "out/04-clip/clip.png"),
                top = read_picture(s / "out/04-clip/top.png");
  const pt::Mapping smap = pt::screen_mapping(t.scene),
                    tmap = pt::eye_mapping(t.scene, t.run.stages, t.filter, pt::EyeAxis::Top);
  const json clip = read_json(s / "out/04-clip.json");
  int made = 0;
  for (const auto& rec : clip["records"]) {
    if (rec["verdict"] != "clipped") continue;
    std::set<std::string> original;
    for (const auto& v : rec["clip"]) original.insert(v.dump());
    for (const auto& v : rec["planes"].back()["after"]) {
      if (original.count(v.dump())) continue;
      ++made;
      CAPTURE(v.dump());
      // E14, E15 by hand, and the hollow square around the vertex (half side 4 pixels).
      const double w = v[3];
      const dvec2 px = {(v[0].get<double>() / w + 1) / 2 * t.scene.width,
                        (1 - v[1].get<double>() / w) / 2 * t.scene.height};
      const dvec2 c = smap(px.x, px.y);
      CHECK(screen.near(c + dvec2(-4, 0), pt::okabe_ito::black, 0));
      CHECK(screen.near(c + dvec2(4, 0), pt::okabe_ito::black, 0));
      const pt::dvec3 e = eye_of(t.scene, v);
      const dvec2 q = tmap(e.x, e.z);
      CHECK(top.near(q + dvec2(0, -4), pt::okabe_ito::black, 0));
      CHECK(top.near(q + dvec2(0, 4), pt::okabe_ito::black, 0));
    }
  }
  CHECK(made == 4);  // the floor, cut by the near, left and right planes into a quadrilateral
}

TEST_CASE(
    "pictures: the shade picture's Gouraud terms add up to the frame, and ambient is ka I_amb") {
  Scratch s("pictures-shade");
  const Traced t = trace_with_pictures(kLessons + "09-gouraud/scene.json", s / "out");
  const Picture p = read_picture(s / "out/08-shade/terms.png");
  pt::Mapping panel[4];
  for (int k = 0; k < 4; ++k)
    panel[k] = pt::shade_mapping(t.scene, t.plan, t.run.stages, t.filter, k);
  const pt::DepthOut& d = t.run.stages.depth;
  const int W = t.scene.width;
  int checked = 0, wrong = 0;
  for (size_t q = 0; q < d.owner.size(); q += 7) {
    if (d.owner[q] < 0) continue;
    const uint32_t id =
        t.run.stages.screen.ids[t.run.stages.raster.spans[size_t(d.owner[q])].polygon];
    const pt::Object& obj = t.scene.objects[t.run.stages.world.topology.object[id]];
    const int i = int(q % W), j = int(q / W);
    auto value = [&](int k, int ch) {
      const Rgb c = p.at(panel[k](i + 0.5, j + 0.5));
      return (ch == 0 ? c.r : ch == 1 ? c.g : c.b) / 255.0;
    };
    // the scene's ambient light is 0.15
    CHECK(std::abs(value(0, 0) - obj.material.ka * 0.15) < 1.0 / 255);
    if (obj.shading != pt::Shading::Gouraud) continue;
    for (int ch = 0; ch < 3; ++ch) {
      // E24: I = C A + S
      const double sum = obj.material.colour[ch] * (value(0, ch) + value(1, ch)) + value(2, ch);
      if (sum >= 0.99 || value(1, ch) >= 0.99) continue;  // clamped
      ++checked;
      wrong += std::abs(sum - value(3, ch)) > 3.0 / 255;
    }
  }
  CHECK(checked > 500);
  CHECK(wrong == 0);
}

TEST_CASE("pictures: --window draws the close-up, with its bars at the window's columns") {
  Scratch s("pictures-window");
  pt::TraceFilter f;
  f.window = std::array<int, 4>{20, 30, 30, 34};
  f.polygons = std::set<uint32_t>{0};  // the floor's spans only
  const Traced t = trace_with_pictures(kLesson1, s / "out", f);
  const Picture p = read_picture(s / "out/06-raster/window.png");
  const pt::Mapping map = pt::window_mapping(*f.window);
  CHECK(map.sx >= 24);
  const json raster = read_json(s / "out/06-raster.json");
  int bars = 0;
  for (const auto& span : raster["records"]) {
    const int y = span["scanline"];
    if (y < 30 || y >= 34) continue;
    ++bars;
    // a bar point inside the window
    const double x = std::max(20.0, span["xstart"].get<double>()) + 0.25;
    CHECK(p.near(map(x, span["y"].get<double>()), pt::polygon_colour(0), 1));
  }
  CHECK(bars > 0);
}

TEST_CASE("pictures: every picture a stage names exists, and the stage folders hold nothing else") {
  Scratch s("pictures-named");
  trace_with_pictures(kLesson1, s / "out");
  std::set<std::string> named;
  for (const char* stage :
       {"02-eye", "03-cull", "04-clip", "05-screen", "06-raster", "07-depth", "08-shade"}) {
    const json j = read_json(s / ("out/" + std::string(stage) + ".json"));
    REQUIRE_MESSAGE(j.contains("pictures"), stage);
    for (const auto& pic : j["pictures"]) {
      const std::string f = pic["file"];
      CHECK(f.rfind(std::string(stage) + "/", 0) == 0);
      CHECK(!pic["shows"].get<std::string>().empty());
      CHECK_MESSAGE(fs::is_regular_file(s / ("out/" + f)), f);
      named.insert(f);
    }
    if (std::string(stage) == "07-depth") {
      named.insert(j["final"]["png"].get<std::string>()),
          named.insert(j["final"]["exr"].get<std::string>());
      for (const auto& r : j["records"])
        if (r.contains("snapshot"))
          named.insert(r["snapshot"]["png"].get<std::string>()),
              named.insert(r["snapshot"]["exr"].get<std::string>());
    }
  }
  CHECK_FALSE(read_json(s / "out/01-world.json").contains("pictures"));
  for (const auto& e : fs::recursive_directory_iterator(s.dir / "out"))
    if (e.is_regular_file() && e.path().parent_path() != s.dir / "out")
      CHECK_MESSAGE(named.count(fs::relative(e.path(), s.dir / "out").generic_string()), e.path());
  CHECK(named.size() >= 11);
}

// gen's medium scene of seed 2 puts a polygon's id label beside the title, wholly outside the
// drawing area: OIIO's render_box aborted the whole process on the label's background box.
TEST_CASE(
    "pictures: a label whose box falls outside the drawing area is left out, and the picture is still drawn") {
  Scratch s("pictures-label-outside");
  const std::string scene = s / "scene.json";
  std::ofstream(scene) << pt::grade::scene_text(2, pt::grade::Difficulty::Medium);
  trace_with_pictures(scene, s / "out");
  const json cull = read_json(s / "out/03-cull.json");
  REQUIRE(cull.contains("pictures"));
  CHECK(fs::is_regular_file(s / ("out/" + cull["pictures"][0]["file"].get<std::string>())));
}

TEST_CASE("pictures: two traces of the same scene draw the same bytes") {
  Scratch s("pictures-bytes");
  const std::string args = " --window 20,30,30,34";
  REQUIRE(pipetrace("trace " + quote(kLesson1) + " -o " + quote(s / "one") + args, s).code == 0);
  REQUIRE(
      pipetrace("trace " + quote(kLessons + "09-gouraud/scene.json") + " -o " + quote(s / "g1"), s)
          .code == 0);
  REQUIRE(pipetrace("trace " + quote(kLesson1) + " -o " + quote(s / "two") + args, s).code == 0);
  REQUIRE(
      pipetrace("trace " + quote(kLessons + "09-gouraud/scene.json") + " -o " + quote(s / "g2"), s)
          .code == 0);
  for (auto [a, b] : {std::pair<std::string, std::string>{"one", "two"}, {"g1", "g2"}}) {
    int pictures = 0;
    for (const auto& e : fs::recursive_directory_iterator(s.dir / a)) {
      if (e.path().extension() != ".png") continue;
      const fs::path rel = fs::relative(e.path(), s.dir / a);
      CAPTURE(rel);
      ++pictures;
      CHECK(slurp(e.path()) == slurp(s.dir / b / rel));
    }
    CHECK(pictures >= 12);
  }
}

TEST_CASE("pictures: --stages cull draws the cull picture and no eye pictures") {
  Scratch s("pictures-stages");
  Run r = pipetrace("trace " + quote(kLesson1) + " -o " + quote(s / "out") + " --stages cull", s);
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  CHECK(fs::is_regular_file(s / "out/03-cull/cull.png"));
  for (const char* gone : {"02-eye", "04-clip", "05-screen", "06-raster", "07-depth", "08-shade"})
    CHECK_FALSE_MESSAGE(fs::exists(s / ("out/" + std::string(gone))), gone);
  const json cull = read_json(s / "out/03-cull.json");
  REQUIRE(cull["pictures"].size() == 1);
  CHECK(cull["pictures"][0]["file"] == "03-cull/cull.png");
}

TEST_CASE("pictures: --no-pictures draws none, and --polygons narrows what is drawn") {
  Scratch s("pictures-off");
  REQUIRE(pipetrace("trace " + quote(kLesson1) + " -o " + quote(s / "off") + " --no-pictures", s)
              .code == 0);
  for (const auto& e : fs::recursive_directory_iterator(s.dir / "off"))
    if (e.path().extension() == ".png")
      CHECK_MESSAGE((e.path().parent_path() == s.dir / "off" ||
                     e.path().parent_path().filename() == "07-depth"),
                    e.path());
  CHECK_FALSE(fs::exists(s / "off/02-eye"));
  CHECK_FALSE(read_json(s / "off/03-cull.json").contains("pictures"));
  CHECK_FALSE(fs::exists(s / "off/07-depth/depth-test.png"));

  // Only polygon 1 (a cube face, kept): the cull picture has no culled colour at all.
  REQUIRE(
      pipetrace("trace " + quote(kLesson1) + " -o " + quote(s / "one") + " --polygons 1", s).code ==
      0);
  const Picture p = read_picture(s / "one/03-cull/cull.png");
  int culled = 0, kept = 0;
  const int legend = p.h - 140;  // the legend, below the drawing, shows both colours
  for (int y = 0; y < legend; ++y)
    for (int x = 0; x < p.w; ++x)
      culled += p.at(x, y) == pt::kCulled, kept += p.at(x, y) == pt::kFront;
  CHECK(culled == 0);
  CHECK(kept > 100);
}
