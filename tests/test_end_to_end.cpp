// End to end: the real `pipetrace` binary on the lesson scene and on bad input.
//
// Trace records are checked against values recomputed here from the record's own inputs by a
// second method (Newell's normal from the eye stage's vertices, Sutherland-Hodgman redone plane
// by plane), never against numbers copied from an earlier run.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cli_helpers.h"
#include "frame/image_io.h"
#include "images.h"
#include "plan/plan.h"
#include "run/pipeline.h"
#include "scene/load.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kLesson = std::string(PIPETRACE_SOURCE_DIR) + "/lessons/01-pipeline/scene.json";
const char* const kStageFiles[8] = {"01-world.json", "02-eye.json",    "03-cull.json",
                                    "04-clip.json",  "05-screen.json", "06-raster.json",
                                    "07-depth.json", "08-shade.json"};

// Every regular file under dir, as paths relative to it.
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).generic_string());
  return out;
}

template <class T>
std::vector<T> read_image(const std::string& path, int& w, int& h, int& nch,
                          std::string* names = nullptr) {
  pt::ImageFormat f;
  std::vector<T> px = pt::test::read_image<T>(path, f);
  w = f.width, h = f.height, nch = f.channels;
  if (names)
    for (const auto& n : f.channel_names) *names += n;
  return px;
}

using V3 = std::array<double, 3>;
using V4 = std::array<double, 4>;
V3 v3(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }
V4 v4(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>(), j[3].get<double>()};
}
V3 sub(V3 a, V3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V3 cross(V3 a, V3 b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(V3 a, V3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// E11's boundary values, in the lecture's order left, right, bottom, top, near, far.
double boundary(const V4& p, int plane) {
  switch (plane) {
    case 0: return p[3] + p[0];
    case 1: return p[3] - p[0];
    case 2: return p[3] + p[1];
    case 3: return p[3] - p[1];
    case 4: return p[2];
    default: return p[3] - p[2];
  }
}
int plane_index(const std::string& name) {
  const char* names[6] = {"left", "right", "bottom", "top", "near", "far"};
  for (int i = 0; i < 6; ++i)
    if (name == names[i]) return i;
  FAIL("unknown plane " << name);
  return -1;
}

bool near_eq(double a, double b, double scale) {
  return std::abs(a - b) <= 1e-12 * std::max(1.0, scale);
}

// One trace of the lesson scene, shared by the checks of (a).
const fs::path& lesson_trace() {
  static Scratch s("lesson-trace");
  static bool done = false;
  if (!done) {
    Run r = pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "out"), s);
    INFO("stderr: " << r.err);
    REQUIRE(r.code == 0);
    done = true;
  }
  static fs::path out = s.dir / "out";
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------- (a)

TEST_CASE("e2e: trace of the lesson scene writes every file") {
  const fs::path& out = lesson_trace();
  for (const char* f : kStageFiles) CHECK_MESSAGE(fs::is_regular_file(out / f), f);
  for (const char* f : {"trace.json", "colour.png", "depth.exr", "depth.png"})
    CHECK_MESSAGE(fs::is_regular_file(out / f), f);

  json m = read_json((out / "trace.json").string());
  CHECK(m["pipetrace_trace"] == 1);
  CHECK(m["scene_file"] == "scene.json");
  CHECK(m["image"]["width"] == 64);
  CHECK(m["image"]["height"] == 48);
  REQUIRE(m["stages"].size() == 8);
  for (int i = 0; i < 8; ++i) {
    CHECK(m["stages"][i]["file"] == kStageFiles[i]);
    CHECK(m["stages"][i]["traced"] == true);
    // The records count in the manifest is the length of the stage file's record list.
    json st = read_json((out / kStageFiles[i]).string());
    CHECK(st["records"].size() == m["stages"][i]["records"].get<size_t>());
  }

  // The depth stage's snapshots: every file it names exists, and it names every file it wrote.
  json depth = read_json((out / "07-depth.json").string());
  std::set<std::string> named;
  auto name = [&](const json& snap) {
    named.insert(snap["exr"].get<std::string>());
    named.insert(snap["png"].get<std::string>());
  };
  REQUIRE(depth.contains("final"));
  name(depth["final"]);
  for (const auto& r : depth["records"])
    if (r.contains("snapshot")) name(r["snapshot"]);
  // report/pictures.h
  for (const auto& pic : depth["pictures"]) named.insert(pic["file"].get<std::string>());
  CHECK(named.size() >= 4);  // the final buffer and at least one snapshot, each as EXR and PNG
  for (const std::string& f : named) CHECK_MESSAGE(fs::is_regular_file(out / f), f);
  std::set<std::string> written;
  for (const std::string& f : files_under(out))
    if (f.rfind("07-depth/", 0) == 0) written.insert(f);
  CHECK(written == named);

  // The final snapshot is the z-buffer, which is also the frame's depth.exr.
  int w1, h1, c1, w2, h2, c2;
  std::string names;
  auto a = read_image<float>((out / depth["final"]["exr"].get<std::string>()).string(), w1, h1, c1);
  auto b = read_image<float>((out / "depth.exr").string(), w2, h2, c2, &names);
  CHECK(w1 == 64);
  CHECK(h1 == 48);
  CHECK(c1 == 1);
  CHECK(names == "Z");
  CHECK(a == b);
}

TEST_CASE("e2e: the cull stage's records satisfy E9, recomputed from the eye stage") {
  const fs::path& out = lesson_trace();
  json scene = read_json(kLesson);
  json eye = read_json((out / "02-eye.json").string());
  json cull = read_json((out / "03-cull.json").string());

  // Eye-space positions by global vertex index, and each object's first vertex.
  std::map<int, V3> P;
  for (const auto& r : eye["records"]) P[r["vertex"].get<int>()] = v3(r["eye"]);
  std::vector<int> first;
  int n = 0;
  for (const auto& o : scene["objects"]) first.push_back(n), n += int(o["vertices"].size());
  CHECK(P.size() == size_t(n));

  int culled = 0, visible = 0, kept = 0;
  REQUIRE(cull["records"].size() == 8);  // 1 floor + 6 cube faces + 1 sail
  for (const auto& r : cull["records"]) {
    CAPTURE(r.dump());
    const int o = r["object"], f = r["face"];
    if (!scene["objects"][o].value("cull", true)) {
      CHECK(r["verdict"] == "kept");
      ++kept;
      continue;
    }
    const V3 Np = v3(r["Np"]), V = v3(r["V"]), P0 = v3(r["P0"]);
    const double d = r["Np_dot_V"];
    // The record's own arithmetic: Np . V, and V = E - P0 with E = 0 in eye space.
    CHECK(near_eq(d, dot(Np, V), std::abs(d) + 1));
    for (int k = 0; k < 3; ++k) CHECK(V[k] == -P0[k]);
    // A second method: Newell's normal from the eye stage's vertices and the scene's face.
    std::vector<V3> c;
    for (const auto& i : scene["objects"][o]["faces"][f])
      c.push_back(P.at(first[o] + i.get<int>()));
    CHECK(P0 == c[0]);
    V3 nw{0, 0, 0};
    for (size_t i = 0; i < c.size(); ++i) {
      V3 t = cross(sub(c[i], c[0]), sub(c[(i + 1) % c.size()], c[0]));
      for (int k = 0; k < 3; ++k) nw[k] += t[k];
    }
    for (int k = 0; k < 3; ++k) CHECK(nw[k] == doctest::Approx(Np[k]).epsilon(1e-9).scale(1));
    CHECK(r["verdict"] == (d > 0 ? "visible" : "culled"));
    if (r["verdict"] == "culled") {
      CHECK(d <= 0);
      ++culled;
    } else {
      ++visible;
    }
  }
  CHECK(culled >= 1);
  CHECK(visible >= 1);
  CHECK(kept == 1);  // the sail has "cull": false
}

namespace {

struct ClipCounts {
  int near_listed = 0;   // clipped polygons that went through the near plane
  int near_crossed = 0;  // ... and had an edge cut by it
  int crossings = 0;
};

// Checks every clip record against its own inputs: the boundaries of its clip vertices (E11),
// and for each plane, Sutherland-Hodgman (E13) redone here from the previous vertices.
ClipCounts check_clip_records(const json& clip) {
  ClipCounts n;
  for (const auto& rec : clip["records"]) {
    CAPTURE(rec["polygon"]);
    if (!rec.contains("clip")) continue;  // rejected by object: no vertices
    std::vector<V4> prev;
    for (const auto& v : rec["clip"]) prev.push_back(v4(v));
    for (size_t i = 0; i < prev.size(); ++i)
      for (int p = 0; p < 6; ++p)
        CHECK(rec["boundaries"][i][p].get<double>() == boundary(prev[i], p));
    if (!rec.contains("planes")) continue;
    CHECK(rec["verdict"].get<std::string>().rfind("clipped", 0) == 0);
    for (const auto& pl : rec["planes"]) {
      const int plane = plane_index(pl["plane"]);
      CAPTURE(pl["plane"]);
      const size_t sz = prev.size();
      std::vector<V4> mine;
      std::vector<std::array<size_t, 2>> edges;
      for (size_t i = 0; i < sz; ++i) {
        const V4 &a = prev[i], &b = prev[(i + 1) % sz];
        const double b0 = boundary(a, plane), b1 = boundary(b, plane);
        if (b0 >= 0) mine.push_back(a);
        if ((b0 > 0 && b1 < 0) || (b0 < 0 && b1 > 0)) {
          // E13 from the edge's inside end (the trace's convention, so that two polygons
          // sharing the edge compute the same vertex).
          const bool fwd = b0 > 0;
          const V4 &f = fwd ? a : b, &g = fwd ? b : a;
          const double bf = fwd ? b0 : b1, bg = fwd ? b1 : b0;
          const double t = bf / (bf - bg);
          mine.push_back({f[0] + t * (g[0] - f[0]), f[1] + t * (g[1] - f[1]),
                          f[2] + t * (g[2] - f[2]), f[3] + t * (g[3] - f[3])});
          edges.push_back(fwd ? std::array<size_t, 2>{i, (i + 1) % sz}
                              : std::array<size_t, 2>{(i + 1) % sz, i});
        }
      }
      // Each recorded crossing: its edge, b0, b1 from the previous vertices; t = b0/(b0-b1);
      // the vertex P0 + t (P1 - P0), which lies on the plane.
      REQUIRE(pl["crossings"].size() == edges.size());
      for (size_t k = 0; k < edges.size(); ++k) {
        const json& x = pl["crossings"][k];
        CHECK(x["edge"][0] == edges[k][0]);
        CHECK(x["edge"][1] == edges[k][1]);
        const V4 &P0 = prev[x["edge"][0].get<size_t>()], &P1 = prev[x["edge"][1].get<size_t>()];
        const double b0 = x["b0"], b1 = x["b1"], t = x["t"];
        CHECK(b0 == boundary(P0, plane));
        CHECK(b1 == boundary(P1, plane));
        CHECK(t == doctest::Approx(b0 / (b0 - b1)).epsilon(1e-14));
        CHECK(t > 0);
        CHECK(t < 1);
        const V4 v = v4(x["vertex"]);
        double scale = 0;
        for (int c = 0; c < 4; ++c) scale = std::max({scale, std::abs(P0[c]), std::abs(P1[c])});
        for (int c = 0; c < 4; ++c) CHECK(near_eq(v[c], P0[c] + t * (P1[c] - P0[c]), scale));
        CHECK(std::abs(boundary(v, plane)) <= 1e-12 * std::max(1.0, scale));
        ++n.crossings;
      }
      std::vector<V4> after;
      for (const auto& v : pl["after"]) after.push_back(v4(v));
      REQUIRE(after.size() == mine.size());
      for (size_t i = 0; i < after.size(); ++i)
        for (int c = 0; c < 4; ++c) CHECK(near_eq(after[i][c], mine[i][c], std::abs(mine[i][c])));
      if (plane == 4) ++n.near_listed, n.near_crossed += !edges.empty();
      prev = after;
    }
  }
  return n;
}

}  // namespace

TEST_CASE("e2e: the clip stage's records satisfy E10-E13, redone plane by plane") {
  const fs::path& out = lesson_trace();
  json clip = read_json((out / "04-clip.json").string());

  // E10 with the lesson camera D = 1, F = 20, h = 0.5 and a = 64/48: rows
  // [1/a, 0, 0, 0], [0, 1, 0, 0], [0, 0, hF/(D(F-D)), -hF/(F-D)], [0, 0, h/D, 0].
  const double expect_P[4][4] = {
      {0.75, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 10.0 / 19, -10.0 / 19}, {0, 0, 0.5, 0}};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      CHECK(clip["P"][r][c].get<double>() == doctest::Approx(expect_P[r][c]).epsilon(1e-15));

  ClipCounts n = check_clip_records(clip);
  // The floor runs from behind the eye (world z = -10, the eye at z = -5) to beyond it: it has
  // corners outside the near plane, so it goes through the near plane. (In this scene the left,
  // right and bottom planes, applied first, already cut away everything with w < D h / D: the
  // near plane is listed but finds no edge left to cut; see the next test for a real cut.)
  CHECK(n.near_listed >= 1);
  CHECK(n.crossings >= 2);
}

TEST_CASE("e2e: a polygon cut by the near plane, with t worked out by hand") {
  // tests/scenes/near_cut.json: eye at the origin, D = 1, F = 10, h = 1, so (E10) the clip z
  // is (10/9)(ze - 1) and w = ze. The ramp runs from ze = 0.5 (z = -5/9, outside near) to
  // ze = 3 (z = 20/9), |x|, |y| <= 0.2 < w everywhere: only the near plane cuts. Edge 1 -> 2:
  // walked from its inside end 2 (the trace's convention), t = (20/9)/(20/9 + 5/9) = 0.8;
  // edge 3 -> 0: t = (20/9)/(20/9 + 5/9) = 0.8; both new vertices at ze = 3 - 0.8 * 2.5 = 1 = D:
  // w = 1, z = 0.
  Scratch s("near-cut");
  Run r = pipetrace("trace " +
                        quote(std::string(PIPETRACE_SOURCE_DIR) + "/tests/scenes/near_cut.json") +
                        " -o " + quote(s / "out"),
                    s);
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  json clip = read_json(s / "out/04-clip.json");
  ClipCounts n = check_clip_records(clip);
  CHECK(n.near_crossed == 1);
  REQUIRE(clip["records"].size() == 1);
  const json& rec = clip["records"][0];
  CHECK(rec["verdict"] == "clipped");
  REQUIRE(rec["planes"].size() == 1);
  const json& near = rec["planes"][0];
  CHECK(near["plane"] == "near");
  REQUIRE(near["crossings"].size() == 2);
  CHECK(near["crossings"][0]["edge"] == json::array({2, 1}));
  CHECK(near["crossings"][0]["t"].get<double>() == doctest::Approx(0.8).epsilon(1e-12));
  CHECK(near["crossings"][1]["edge"] == json::array({3, 0}));
  CHECK(near["crossings"][1]["t"].get<double>() == doctest::Approx(0.8).epsilon(1e-12));
  for (const auto& x : near["crossings"]) {
    CHECK(x["vertex"][3].get<double>() == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(x["vertex"][2].get<double>()) < 1e-12);
  }
  // Kept in order: new vertex (edge 1-2), corners 2 and 3, new vertex (edge 3-0).
  CHECK(near["after"].size() == 4);
}

TEST_CASE("e2e: the depth stage rejects fragments where polygons overlap in depth") {
  const fs::path& out = lesson_trace();
  json depth = read_json((out / "07-depth.json").string());
  CHECK(depth["depth_test"] == true);  // three objects
  unsigned rejected = 0;
  for (const auto& r : depth["records"]) {
    CHECK(r["fragments"].get<unsigned>() ==
          r["kept"].get<unsigned>() + r["rejected"].get<unsigned>());
    rejected += r["rejected"].get<unsigned>();
  }
  CHECK(rejected >= 1);
}

// ---------------------------------------------------------------------------------- (b)

TEST_CASE("e2e: two traces of the same scene are byte for byte identical") {
  Scratch s("determinism");
  Run a = pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "one"), s);
  // Apart by more than a second, so anything that depends on the clock shows.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  Run b = pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "two"), s);
  REQUIRE(a.code == 0);
  REQUIRE(b.code == 0);
  const auto fa = files_under(s.dir / "one"), fb = files_under(s.dir / "two");
  CHECK(fa == fb);
  CHECK(fa.size() >= 13);
  for (const std::string& f : fa) {
    CAPTURE(f);
    CHECK(slurp(s / ("one/" + f)) == slurp(s / ("two/" + f)));
  }
}

// ---------------------------------------------------------------------------------- (c)

TEST_CASE("e2e: a malformed scene is refused, naming the file, and no trace is written") {
  Scratch s("malformed");
  const std::string scene = s / "broken-scene.json";
  std::ofstream(scene) << "{ \"pipetrace\": 1, \"objects\": [ }\n";
  Run r = pipetrace("trace " + quote(scene) + " -o " + quote(s / "out"), s);
  CHECK(r.code != 0);
  INFO("stderr: " << r.err);
  CHECK(r.err.find("broken-scene.json") != std::string::npos);
  CHECK(r.err.find("line 1") != std::string::npos);
  CHECK_FALSE(fs::exists(s.dir / "out" / "trace.json"));
}

TEST_CASE(
    "e2e: a triangle 2e14 across seen from 5 away covers the half of the view worked out by hand, and at 2e16 it is refused") {
  // Corners at +-1e14 in x and y, z = 5. The edge from (-1e14, 1e14) to (1e14, -1e14) is the
  // line x + y = 0, so the triangle covers the view where x + y < 0. At pixel centre
  // (i + 1/2, j + 1/2), E15 undone gives xs = (2i + 1 - W) / W and ys = (H - 2j - 1) / H, and on
  // the view plane x = xs a h, y = ys h with a = W / H: x + y < 0 iff 2 (i - j) < W - H.
  // W - H odd: no centre on the edge. Clipping cuts corners 1e14 away down to ones near the
  // view: a rounding step of 1e14 is 0.016, a third of a pixel here after E14 and E15.
  Scratch s("huge-triangle");
  const int W = 32, H = 23;
  auto write = [&](const std::string& name, const std::string& f) {
    std::ofstream(s / name)
        << R"({"pipetrace": 1, "image": {"width": 32, "height": 23}, "camera": {"D": 1, "F": 10, "h": 1},
      "shading": "none", "objects": [{"faces": [[0, 1, 2]], "vertices": [[-)" +
               f + ", -" + f + ", 5], [-" + f + ", " + f + ", 5], [" + f + ", -" + f + ", 5]]}]}";
  };
  write("huge.json", "1e14");
  Run r = pipetrace("trace " + quote(s / "huge.json") + " -o " + quote(s / "out"), s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  int w = 0, h = 0, nch = 0;
  auto z = read_image<float>(s / "out/depth.exr", w, h, nch);
  REQUIRE((w == W && h == H && nch == 1));
  long wrong = 0, covered = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const bool in = 2 * (i - j) < W - H, drawn = z[size_t(j) * W + i] < 1.0f;
      wrong += in != drawn, covered += drawn;
    }
  CHECK(wrong == 0);
  CHECK(covered > W * H / 3);
  // At 1e16 a rounding step is 2: the clipped corners land pixels away (whole rows came out
  // wrong before this was refused).
  write("huger.json", "1e16");
  for (const char* command : {"trace", "render"}) {
    Run bad = pipetrace(
        std::string(command) + " " + quote(s / "huger.json") + " -o " + quote(s / "out2"), s);
    INFO(command << ": " << bad.err);
    CHECK(bad.code == 1);
    for (const char* part : {"huger.json: objects[0], face 0", "E13", "pixels", "split it"})
      CHECK(bad.err.find(part) != std::string::npos);
    CHECK_FALSE(fs::exists(s.dir / "out2" / "trace.json"));
  }
}

TEST_CASE("e2e: coordinates past 1e150 are refused before any stage runs, naming the vertex") {
  // 1e307 is a finite double, but its cross products (1e614) are not: the trace of such a
  // scene used to stop at the cull stage with a non-finite value.
  Scratch s("past-1e150");
  std::ofstream(s / "far.json")
      << R"({"pipetrace": 1, "image": {"width": 8, "height": 8}, "camera": {"D": 1, "F": 10, "h": 1},
    "objects": [{"vertices": [[-1, -1, 5], [-1, 1e307, 5], [1, -1, 5]], "faces": [[0, 1, 2]]}]})";
  for (const char* command : {"trace", "render"}) {
    Run r = pipetrace(
        std::string(command) + " " + quote(s / "far.json") + " -o " + quote(s / "out"), s);
    INFO(command << ": " << r.err);
    CHECK(r.code == 1);
    CHECK(r.err.find("far.json: objects[0].vertices[1]") != std::string::npos);
    CHECK(r.err.find("1e150") != std::string::npos);
    CHECK_FALSE(fs::exists(s.dir / "out" / "trace.json"));
  }
}

TEST_CASE("e2e: a missing scene file is refused") {
  Scratch s("missing");
  Run r = pipetrace("trace " + quote(s / "no-such-scene.json") + " -o " + quote(s / "out"), s);
  CHECK(r.code != 0);
  INFO("stderr: " << r.err);
  CHECK(r.err.find("no-such-scene.json") != std::string::npos);
  CHECK_FALSE(fs::exists(s.dir / "out" / "trace.json"));
}

TEST_CASE("e2e: a non-empty folder that is not pipetrace output is refused and left untouched") {
  Scratch s("foreign");
  fs::create_directories(s.dir / "mine" / "sub");
  std::ofstream(s / "mine/notes.txt") << "keep me\n";
  std::ofstream(s / "mine/sub/data.csv") << "1,2,3\n";
  const auto before = files_under(s.dir / "mine");
  for (const char* cmd : {"trace", "render"}) {
    CAPTURE(cmd);
    Run r = pipetrace(std::string(cmd) + " " + quote(kLesson) + " -o " + quote(s / "mine"), s);
    CHECK(r.code != 0);
    INFO("stderr: " << r.err);
    CHECK(r.err.find(s / "mine") != std::string::npos);
    CHECK(files_under(s.dir / "mine") == before);
    CHECK(slurp(s / "mine/notes.txt") == "keep me\n");
    CHECK(slurp(s / "mine/sub/data.csv") == "1,2,3\n");
  }
}

TEST_CASE(
    "e2e: a folder holding someone's colour.png among other files is not taken for pipetrace output") {
  // A pipetrace folder holds only what pipetrace writes; a folder with other files in it is the
  // user's, even if one of them happens to be called colour.png. Refuse it, delete nothing.
  Scratch s("colour-png");
  fs::create_directories(s.dir / "photos");
  std::ofstream(s / "photos/colour.png") << "not even a PNG\n";
  std::ofstream(s / "photos/holiday.txt") << "precious\n";
  const auto before = files_under(s.dir / "photos");
  Run r = pipetrace("render " + quote(kLesson) + " -o " + quote(s / "photos"), s);
  INFO("exit " << r.code << ", stderr: " << r.err);
  CHECK(r.code != 0);
  CHECK(fs::exists(s.dir / "photos" / "holiday.txt"));
  CHECK(files_under(s.dir / "photos") == before);
}

TEST_CASE("e2e: an earlier pipetrace output folder may be written again") {
  Scratch s("again");
  REQUIRE(pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "out"), s).code == 0);
  Run r = pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "out"), s);
  CHECK(r.code == 0);
  CHECK(fs::exists(s.dir / "out" / "trace.json"));
  // A render into a former trace folder leaves no stale trace behind.
  Run r2 = pipetrace("render " + quote(kLesson) + " -o " + quote(s / "out"), s);
  CHECK(r2.code == 0);
  CHECK_FALSE(fs::exists(s.dir / "out" / "trace.json"));
  CHECK_FALSE(fs::exists(s.dir / "out" / "03-cull.json"));
}

// ---------------------------------------------------------------------------------- (d)

TEST_CASE(
    "e2e: render writes the images only, and colour.png and depth.exr are the rendered frame") {
  Scratch s("render");
  Run r = pipetrace("render " + quote(kLesson) + " -o " + quote(s / "out"), s);
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  const auto files = files_under(s.dir / "out");
  CHECK(files.count("colour.png") == 1);
  CHECK(files.count("depth.exr") == 1);
  CHECK(files.count("trace.json") == 0);
  for (const std::string& f : files)
    CHECK_MESSAGE((f == "colour.png" || f == "depth.exr" || f == "depth.png"), f);

  // The same scene rendered here, in process.
  pt::Scene scene = pt::load_scene(kLesson);
  pt::Recorder off;
  pt::Frame frame = pt::run_pipeline(scene, pt::make_plan(scene), off).frame;

  int w, h, nch;
  auto png = read_image<unsigned char>(s / "out/colour.png", w, h, nch);
  REQUIRE(w == frame.width);
  REQUIRE(h == frame.height);
  REQUIRE(nch == 3);
  int wrong = 0;
  for (size_t i = 0; i < png.size(); ++i) {
    // Linear RGB clamped to [0, 1] and rounded to 8 bits, no gamma (the trace's conventions).
    const long want = std::lround(std::clamp(double(frame.rgb[i]), 0.0, 1.0) * 255.0);
    wrong += long(png[i]) != want;
  }
  CHECK(wrong == 0);

  std::string names;
  auto z = read_image<float>(s / "out/depth.exr", w, h, nch, &names);
  CHECK(nch == 1);
  CHECK(names == "Z");
  CHECK(z == frame.depth);
}

// ---------------------------------------------------------------------------------- (e)

TEST_CASE("e2e: --stages cull writes only the cull stage's file") {
  Scratch s("stages");
  Run r = pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "out") + " --stages cull", s);
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  for (const char* f : kStageFiles)
    CHECK_MESSAGE(fs::exists(s.dir / "out" / f) == (std::string(f) == "03-cull.json"), f);
  CHECK_FALSE(fs::exists(s.dir / "out" / "07-depth"));
  CHECK(fs::exists(s.dir / "out" / "trace.json"));
  json m = read_json(s / "out/trace.json");
  for (const auto& st : m["stages"]) CHECK(st["traced"] == (st["stage"] == "cull"));
  CHECK(read_json(s / "out/03-cull.json")["records"].size() == 8);
}

TEST_CASE("e2e: --polygons 1 leaves only polygon 1's records") {
  Scratch s("polygons");
  Run r = pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "out") + " --polygons 1", s);
  INFO("stderr: " << r.err);
  REQUIRE(r.code == 0);
  json cull = read_json(s / "out/03-cull.json");
  REQUIRE(cull["records"].size() == 1);  // one record per polygon, and only polygon 1's
  CHECK(cull["records"][0]["polygon"] == 1);
  CHECK(cull["records"][0]["object"] == 1);  // the floor is polygon 0; the cube's first face is 1
  CHECK(cull["records"][0]["face"] == 0);
  for (const char* f :
       {"04-clip.json", "05-screen.json", "06-raster.json", "07-depth.json", "08-shade.json"}) {
    CAPTURE(f);
    // kept alive while we loop over it
    const json stage = read_json(s / ("out/" + std::string(f)));
    for (const auto& rec : stage["records"]) CHECK(rec["polygon"] == 1);
  }
}

TEST_CASE("e2e: bad filter options are refused") {
  Scratch s("bad-filters");
  Run a = pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "out") + " --stages cul", s);
  CHECK(a.code != 0);
  CHECK(a.err.find("cul") != std::string::npos);
  Run b = pipetrace("trace " + quote(kLesson) + " -o " + quote(s / "out") + " --polygons one", s);
  CHECK(b.code != 0);
  CHECK(b.err.find("--polygons") != std::string::npos);
  CHECK_FALSE(fs::exists(s.dir / "out" / "trace.json"));
}

namespace {
bool oiio_loaded() {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);)
    if (line.find("libOpenImageIO.so") != std::string::npos) return true;
  return false;
}
}  // namespace

// frame/image_module.h: OpenImageIO's libraries cost a process about 0.3 s and 116 MB when they
// load, so only a run that reads or writes an image loads them. Checked in a child process, which
// starts without them unless this process already has them (the whole suite run in one process).
TEST_CASE("e2e: an untraced render loads no OpenImageIO, and writing its colour PNG then does") {
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    if (oiio_loaded()) _exit(2);
    pt::Scene scene = pt::load_scene(kLesson);
    pt::Recorder off;
    const pt::Frame frame = pt::run_pipeline(scene, pt::make_plan(scene), off).frame;
    if (oiio_loaded()) _exit(3);
    Scratch s("e2e-no-oiio");
    pt::write_rgb_png((s.dir / "colour.png").string(), frame.width, frame.height, frame.rgb);
    _exit(oiio_loaded() ? 0 : 4);
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 2) {
    MESSAGE(
        "not checked: this process had loaded OpenImageIO before the test began (run it alone, as ctest does)");
    return;
  }
  CHECK_MESSAGE(WEXITSTATUS(status) != 3, "the untraced render loaded OpenImageIO");
  CHECK_MESSAGE(
      WEXITSTATUS(status) != 4,
      "writing the PNG did not load OpenImageIO (is the check looking for the right library?)");
  CHECK(WEXITSTATUS(status) == 0);
}
