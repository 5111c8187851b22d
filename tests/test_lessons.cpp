// The lessons (lessons/NN-*/README.md, the gallery and the index): each README's commands run,
// every number it quotes carries a marker and equals its trace value to the printed precision
// (tests/lessons/markers.h), the three questions have their answers, and each lesson's own claims
// hold. Those claims are worked out here from the equations and the scene files (by a second
// method: E2-E6 and E9-E26 written out again below), never copied from a trace.
//
// One case per lesson, each tracing only that lesson's scenes (with --no-pictures and
// --snapshot-every 0: the records are the same).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "cli_helpers.h"
#include "lessons/markers.h"

namespace {

namespace lm = lesson_markers;
using glm::dmat3;
using glm::dmat4;
using glm::dvec3;
using glm::dvec4;
using nlohmann::json;

const fs::path kSource = PIPETRACE_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A lesson's README, run and checked. `out` holds what its commands wrote (out/NN/...).
struct Lesson {
  std::unique_ptr<Scratch> scratch;
  lm::Readme readme;
  fs::path out;
  json file(const std::string& rel) const { return read_json((out / rel).string()); }
  json scene(const std::string& rel) const {
    return read_json((kSource / "lessons" / rel).string());
  }
};

// The lesson's README: every command runs, every marker holds (a failure names the README, the
// line and both values), and the README has the parts every lesson has.
Lesson check_readme(const std::string& folder, bool gallery = false,
                    std::vector<std::string> only = {}, int min_checked = 10) {
  Lesson l;
  l.scratch = std::make_unique<Scratch>("lesson-" + folder);
  l.out = l.scratch->dir;
  const std::string name = "lessons/" + folder + "/README.md";
  l.readme = lm::parse_readme((kSource / name).string(), name);
  for (const std::string& p : l.readme.problems) FAIL_CHECK(p);
  lm::RunOptions o{kSource, l.out, {{"build/pipetrace", kBinary}}, false, only};
  std::vector<std::string> unmapped;
  for (const std::string& p : lm::run_commands(l.readme, o, unmapped)) FAIL_CHECK(p);
  if (!gallery)
    for (const std::string& u : unmapped)
      FAIL_CHECK(name << ": a command writing " << u << " does not use build/pipetrace");
  int checked = 0;
  for (const std::string& p : lm::check_claims(l.readme, l.out, unmapped, &checked)) FAIL_CHECK(p);
  CHECK_MESSAGE(checked >= min_checked, name << ": only " << checked << " markers checked");
  CHECK_MESSAGE(!l.readme.commands.empty(), name << ": no command to run");
  return l;
}

// Three questions, then their answers in a collapsed <details> block, each answer quoting the
// trace (at least one marker per answer).
void check_questions(const Lesson& l) {
  const std::string text = read_text(kSource / l.readme.name);
  const size_t q = text.find("\n## Questions\n");
  REQUIRE_MESSAGE(q != std::string::npos, l.readme.name << ": no \"## Questions\" section");
  for (const char* n : {"\n1. ", "\n2. ", "\n3. "})
    CHECK_MESSAGE(text.find(n, q) != std::string::npos, l.readme.name << ": question " << n);
  const size_t d = text.find("<details><summary>Answers</summary>", q);
  REQUIRE_MESSAGE(d != std::string::npos,
                  l.readme.name << ": the answers are not in a <details> block");
  const int line = int(std::count(text.begin(), text.begin() + long(d), '\n')) + 1;
  std::set<int> answer_lines;
  for (const lm::Claim& c : l.readme.claims)
    if (c.line > line) answer_lines.insert(c.line);
  CHECK_MESSAGE(answer_lines.size() >= 3, l.readme.name << ": the answers quote the trace on only "
                                                        << answer_lines.size() << " lines");
}

// The exercise: an assignment for the stages a student implements, by hand for the others.
void check_exercise(const Lesson& l, const std::string& assignment) {
  const std::string text = read_text(kSource / l.readme.name);
  if (assignment.empty())
    CHECK_MESSAGE(text.find("## Exercise (by hand)") != std::string::npos, l.readme.name);
  else
    CHECK_MESSAGE(text.find("](../assignments/" + assignment + "/)") != std::string::npos,
                  l.readme.name << ": no link to the assignment");
}

// ---- the equations, written out again ------------------------------------------------------

dmat4 from_rows(const std::vector<std::vector<double>>& r) {
  dmat4 m(0.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m[j][i] = r[i][j];
  return m;
}

// E2
dmat4 translation(dvec3 t) {
  return from_rows({{1, 0, 0, t.x}, {0, 1, 0, t.y}, {0, 0, 1, t.z}, {0, 0, 0, 1}});
}
// E3
dmat4 scaling(dvec3 s) {
  return from_rows({{s.x, 0, 0, 0}, {0, s.y, 0, 0}, {0, 0, s.z, 0}, {0, 0, 0, 1}});
}
// E4
dmat4 rotation(char axis, double degrees) {
  const double c = std::cos(degrees * kPi / 180), s = std::sin(degrees * kPi / 180);
  if (axis == 'x') return from_rows({{1, 0, 0, 0}, {0, c, -s, 0}, {0, s, c, 0}, {0, 0, 0, 1}});
  if (axis == 'y') return from_rows({{c, 0, s, 0}, {0, 1, 0, 0}, {-s, 0, c, 0}, {0, 0, 0, 1}});
  return from_rows({{c, -s, 0, 0}, {s, c, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}});
}

dvec3 v3(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

// E5: M = Mn ... M1 for a scene object's "transform" list.
dmat4 local_by_hand(const json& object) {
  dmat4 m(1.0);
  if (!object.contains("transform")) return m;
  for (const json& step : object["transform"]) {
    // One key per step; copied out, since the items() proxy is a temporary.
    const std::string kind = step.begin().key();
    const json v = step.begin().value();
    dmat4 s(1.0);
    if (kind == "translate")
      s = translation(v3(v));
    else if (kind == "scale")
      s = v.is_number() ? scaling(dvec3(v.get<double>())) : scaling(v3(v));
    else if (kind.rfind("rotate_", 0) == 0)
      s = rotation(kind.back(), v.get<double>());
    else
      FAIL("a lesson scene uses a step this test does not know: " << kind);
    m = s * m;
  }
  return m;
}

void check_matrix(const json& rows, const dmat4& m, double tol = 1e-12) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      CHECK_MESSAGE(std::abs(rows[i][j].get<double>() - m[j][i]) <= tol,
                    "row " << i << " column " << j);
}

void check_vec(const json& a, dvec3 b, double tol = 1e-12) {
  for (int k = 0; k < 3; ++k)
    CHECK_MESSAGE(
        std::abs(a[k].get<double>() - b[k]) <= tol,
        "component " << k << ": " << a << " against (" << b.x << ", " << b.y << ", " << b.z << ")");
}

// E6: the camera's frame, rows U, V, N with -C.U, -C.V, -C.N.
dmat4 view_by_hand(const json& camera) {
  const dvec3 C = v3(camera["eye"]), target = v3(camera["target"]), up = v3(camera["up"]);
  const dvec3 N = glm::normalize(target - C), U = glm::normalize(glm::cross(up, N)),
              V = glm::cross(N, U);
  return from_rows({{U.x, U.y, U.z, -glm::dot(C, U)},
                    {V.x, V.y, V.z, -glm::dot(C, V)},
                    {N.x, N.y, N.z, -glm::dot(C, N)},
                    {0, 0, 0, 1}});
}

// E9's Newell sum.
dvec3 newell(const std::vector<dvec3>& p) {
  dvec3 n(0.0);
  for (size_t i = 1; i + 1 < p.size(); ++i) n += glm::cross(p[i] - p[0], p[i + 1] - p[0]);
  return n;
}

// The record of `records` whose field matches (a copy: the file it came from may be a temporary).
json record(const json& stage, const std::string& key, int value) {
  for (const json& r : stage["records"])
    if (r.contains(key) && r[key] == value) return r;
  FAIL("no record with " << key << " = " << value);
  return {};
}
json fragment(const json& list, int i, int j) {
  for (const json& f : list)
    if (f["pixel"][0] == i && f["pixel"][1] == j) return f;
  FAIL("no fragment at pixel (" << i << ", " << j << ")");
  return {};
}
json span(const json& raster, int polygon, int scanline) {
  for (const json& r : raster["records"])
    if (r["polygon"] == polygon && r["scanline"] == scanline) return r;
  FAIL("no span of polygon " << polygon << " on scanline " << scanline);
  return {};
}

}  // namespace

TEST_CASE(
    "lessons: 01 transforms: M_world is T R S by E2-E5, order and hierarchy as the README says") {
  const Lesson l = check_readme("01-pipeline");
  check_questions(l);
  check_exercise(l, "");
  const json scene = l.scene("01-pipeline/scene.json"), world = l.file("out/01/01-world.json");
  const json& cube = scene["objects"][1];
  const dmat4 M = local_by_hand(cube);
  check_matrix(world["objects"][1]["M_world"], M);
  // The order matters: S R T is another matrix (the translation scaled and turned).
  const dmat4 wrong = scaling(dvec3(0.8)) * rotation('y', 30) * translation({0, -0.2, 2});
  CHECK(std::abs(wrong[3][2] - M[3][2]) > 0.1);
  CHECK(world["objects"][1]["det"].get<double>() ==
        doctest::Approx(0.8 * 0.8 * 0.8).epsilon(1e-12));
  check_vec(record(world, "vertex", 4)["world"], dvec3(M * dvec4(-1, -1, -1, 1)));
  check_vec(record(world, "vertex", 10)["world"], dvec3(M * dvec4(1, 1, 1, 1)));
  // Polygons 2, 3, 5, 6 of the cube face away (the README's "the other four faces are culled").
  const json cull = l.file("out/01/03-cull.json");
  for (int p : {2, 3, 5, 6}) CHECK(record(cull, "polygon", p)["verdict"] == "culled");
  for (int p : {1, 4}) CHECK(record(cull, "polygon", p)["verdict"] == "visible");

  // order.json: A = T R, B = R T, C = B T(1.2, 0, 0) (E5's hierarchy).
  const json order = l.file("out/01-order/01-world.json");
  const dmat4 R = rotation('z', 90), T = translation({1.5, 0, 6});
  check_matrix(order["objects"][1]["M_world"], T * R);
  check_matrix(order["objects"][2]["M_world"], R * T);
  check_matrix(order["objects"][3]["M_world"], R * T * translation({1.2, 0, 0}));
  check_vec(record(order, "vertex", 4)["world"], dvec3(T * R * dvec4(0, 1, 0, 1)));
  check_vec(record(order, "vertex", 7)["world"], dvec3(R * T * dvec4(0, 1, 0, 1)));
}

TEST_CASE("lessons: 02 camera: U, V, N and every vertex's eye position by E6") {
  const Lesson l = check_readme("02-camera");
  check_questions(l);
  check_exercise(l, "");
  for (const std::string name : {"scene", "raised"}) {
    CAPTURE(name);
    const json scene = l.scene("02-camera/" + name + ".json");
    const json eye = l.file(name == "scene" ? "out/02/02-eye.json" : "out/02-raised/02-eye.json");
    const dmat4 Mv = view_by_hand(scene["camera"]);
    check_matrix(eye["camera"]["M_view"], Mv);
    for (const json& r : eye["records"]) check_vec(r["eye"], dvec3(Mv * dvec4(v3(r["world"]), 1)));
  }
  // The README: the world's origin is straight ahead at |C| (= 4 sqrt 2), the corner (1, -1, -1)
  // nearest, and the raised camera's V is not the scene's up.
  const json eye = l.file("out/02/02-eye.json");
  CHECK(eye["camera"]["M_view"][2][3].get<double>() ==
        doctest::Approx(4 * std::sqrt(2.0)).epsilon(1e-12));
  double nearest = 1e300;
  int which = -1;
  for (const json& r : eye["records"])  // the cube's corners are vertices 0-7
    if (r["vertex"] < 8 && r["eye"][2].get<double>() < nearest - 1e-9)
      nearest = r["eye"][2].get<double>(), which = r["vertex"].get<int>();
  CHECK(which == 1);
  check_vec(l.file("out/02-raised/02-eye.json")["camera"]["V"],
            dvec3(0, std::sqrt(0.5), std::sqrt(0.5)));
}

TEST_CASE(
    "lessons: 03 normals: (M3^-1)^T keeps the squashed roof's normals perpendicular, M3 does not") {
  const Lesson l = check_readme("03-normals");
  check_questions(l);
  check_exercise(l, "");
  const json world = l.file("out/03/01-world.json"), shade = l.file("out/03/08-shade.json");
  // E7 by hand: the squashed roof's M3 = diag(1, 1/2, 1), so (M3^-1)^T = diag(1, 2, 1).
  const dmat3 M3 = dmat3(local_by_hand(l.scene("03-normals/scene.json")["objects"][1]));
  const dmat3 nm = glm::transpose(glm::inverse(M3));
  CHECK(nm[1][1] == doctest::Approx(2.0));
  auto normal_of = [&](int polygon) {
    for (const json& f : world["face_normals"])
      if (f["polygon"] == polygon) return v3(f["normal"]);
    FAIL("no face normal for polygon " << polygon);
    return dvec3(0.0);
  };
  // The front slope (polygon 5, model normal along (0, 1, -1)) and the back one (6, (0, 1, 1)).
  for (const auto& slope :
       {std::tuple{5, dvec3(0, 1, -1), 6, 10}, std::tuple{6, dvec3(0, 1, 1), 8, 11}}) {
    const int polygon = std::get<0>(slope), eaves = std::get<2>(slope), ridge = std::get<3>(slope);
    const dvec3 model = std::get<1>(slope);
    CAPTURE(polygon);
    const dvec3 right = glm::normalize(nm * model), wrong = glm::normalize(M3 * model);
    const dvec3 n = normal_of(polygon);
    for (int k = 0; k < 3; ++k) CHECK(n[k] == doctest::Approx(right[k]).epsilon(1e-12));
    const dvec3 t =
        v3(record(world, "vertex", ridge)["world"]) - v3(record(world, "vertex", eaves)["world"]);
    CHECK(std::abs(glm::dot(n, t)) < 1e-12);    // E7: still perpendicular
    CHECK(std::abs(glm::dot(wrong, t)) > 0.3);  // M3 alone: not
  }
  // Flat shading, light from straight above: I = C (ka I_amb + kd N.L), brighter for the flatter
  // slope.
  const json scene = l.scene("03-normals/scene.json");
  const double kd = scene["objects"][1]["material"]["kd"], amb = scene["lights"][0]["intensity"][0],
               red = scene["objects"][1]["material"]["color"][0];
  for (int p : {0, 5}) {
    const double nl = normal_of(p).y;  // L = (0, 1, 0)
    CHECK(record(shade, "polygon", p)["I"][0].get<double>() ==
          doctest::Approx(red * (amb + kd * nl)).epsilon(1e-12));
  }
  CHECK(record(shade, "polygon", 5)["I"][0].get<double>() >
        record(shade, "polygon", 0)["I"][0].get<double>());
}

TEST_CASE("lessons: 04 culling: the polygons E9 culls, found from the scene by hand") {
  const Lesson l = check_readme("04-culling");
  check_questions(l);
  check_exercise(l, "cull");
  const json scene = l.scene("04-culling/scene.json"), cull = l.file("out/04/03-cull.json");
  // E9 in world space (the view transform is a rotation and a translation: it keeps the sign),
  // on corners placed by E2-E5 here.
  const dvec3 E = v3(scene["camera"]["eye"]);
  int polygon = 0, culled = 0;
  for (const json& object : scene["objects"]) {
    const dmat4 M = local_by_hand(object);
    const bool cull_on = !object.contains("cull") || object["cull"].get<bool>();
    for (const json& face : object["faces"]) {
      std::vector<dvec3> p;
      for (const json& k : face)
        p.push_back(dvec3(M * dvec4(v3(object["vertices"][k.get<int>()]), 1)));
      const std::string expected = !cull_on                            ? "kept"
                                   : glm::dot(newell(p), E - p[0]) > 0 ? "visible"
                                                                       : "culled";
      CAPTURE(polygon);
      CHECK(record(cull, "polygon", polygon)["verdict"] == expected);
      culled += expected == "culled";
      ++polygon;
    }
  }
  CHECK(culled == 8);
  // The square-on cube's left face: perpendicular to the view direction, and still visible.
  const json& left = record(cull, "polygon", 8);
  CHECK(std::abs(glm::dot(v3(left["Np"]), dvec3(0, 0, 1))) < 1e-12);
  CHECK(left["verdict"] == "visible");
  CHECK(l.file("out/04/04-clip.json")["records"].size() == 6);
}

TEST_CASE("lessons: 05 clipping: boundaries by E10-E11, t by E13, new vertices on their planes") {
  const Lesson l = check_readme("05-clipping");
  check_questions(l);
  check_exercise(l, "clip");
  const json clip = l.file("out/05/04-clip.json");
  const double a = 64.0 / 48.0, h = 1, D = 1, F = 10;
  auto E10 = [&](dvec3 e) {
    return dvec4(e.x / a, e.y, h * F * e.z / (D * (F - D)) - h * F / (F - D), h * e.z / D);
  };
  // E11
  auto boundaries = [](dvec4 p) {
    return std::vector<double>{p.w + p.x, p.w - p.x, p.w + p.y, p.w - p.y, p.z, p.w - p.z};
  };
  // The floor's tip behind the eye: outside five planes, inside the far one.
  const std::vector<double> b = boundaries(E10({0, -0.5, -1}));
  const json& floor = record(clip, "polygon", 0);
  for (int k = 0; k < 6; ++k)
    CHECK(floor["boundaries"][0][k].get<double>() == doctest::Approx(b[k]).epsilon(1e-12));
  CHECK(std::count_if(b.begin(), b.begin() + 5, [](double v) { return v < 0; }) == 5);
  CHECK(b[5] > 0);
  // The sign: w - x = 4 - 4 (3/4) = 1 at xe = 4 and 4 - 8 (3/4) = -2 at xe = 8, so t = 1/3.
  const json sign = record(clip, "polygon", 1)["planes"][0];
  CHECK(sign["plane"] == "right");
  for (const json& c : sign["crossings"]) {
    CHECK(c["t"].get<double>() == doctest::Approx(1.0 / 3).epsilon(1e-15));
    CHECK(c["vertex"][0] == c["vertex"][3]);  // x = w: on the plane
  }
  // Every vertex the near plane makes has z = 0 exactly and w > 0; every polygon that comes out
  // is inside all six planes.
  int near_vertices = 0;
  for (const json& r : clip["records"]) {
    if (!r.contains("planes")) continue;
    for (const json& pl : r["planes"]) {
      if (pl["plane"] != "near") continue;
      for (const json& c : pl["crossings"]) {
        CHECK(c["vertex"][2].get<double>() == 0.0);
        CHECK(c["vertex"][3].get<double>() > 0);
        ++near_vertices;
      }
    }
    for (const json& v : r["planes"].back()["after"])
      for (double bv : boundaries(
               {v[0].get<double>(), v[1].get<double>(), v[2].get<double>(), v[3].get<double>()}))
        CHECK(bv >= -1e-12);
  }
  CHECK(near_vertices == 2);
  // The corner triangle: no plane has all three corners outside (E12 cannot reject it)...
  const std::vector<dvec3> corner = {{-8, 2, 4}, {-8, 6, 4}, {-4, 6, 4}};
  for (int plane = 0; plane < 6; ++plane) {
    int outside = 0;
    for (const dvec3& e : corner) outside += boundaries(E10(e))[plane] < 0;
    CHECK(outside < 3);
  }
  // ... and nothing of it is inside: clipped away.
  CHECK(record(clip, "polygon", 2)["verdict"] == "clipped away");
}

TEST_CASE("lessons: 06 screen: E14 and E15 by hand for every post, and zs steps shrink ten times") {
  const Lesson l = check_readme("06-screen");
  check_questions(l);
  check_exercise(l, "screen");
  const json scene = l.scene("06-screen/scene.json"), screen = l.file("out/06/05-screen.json");
  const double W = 96, H = 48, a = W / H, h = 1, D = 1, F = 20;
  std::vector<double> zs;
  for (int k = 0; k < 5; ++k) {
    const json& post = scene["objects"][k];
    const json& rec = record(screen, "polygon", k);
    for (int c = 0; c < 4; ++c) {
      const dvec3 e = v3(post["vertices"][c]);  // the camera is the default one: eye = world
      const double w = h * e.z / D;
      const double xs = e.x / a / w, ys = e.y / w, z = F * (1 - D / e.z) / (F - D);  // E10, E14
      const json& v = rec["vertices"][c];
      CHECK(v["ndc"][2].get<double>() == doctest::Approx(z).epsilon(1e-12));
      // E15
      CHECK(v["pixel"][0].get<double>() == doctest::Approx((xs + 1) / 2 * W).epsilon(1e-12));
      CHECK(v["pixel"][1].get<double>() == doctest::Approx((1 - ys) / 2 * H).epsilon(1e-12));
    }
    zs.push_back(rec["vertices"][0]["ndc"][2].get<double>());
  }
  // "ten times closer together"
  CHECK((zs[1] - zs[0]) / (zs[4] - zs[3]) == doctest::Approx(10.0).epsilon(1e-9));
  // "more than half the depth range"
  CHECK(zs[0] > 0.5);
}

TEST_CASE(
    "lessons: 07 raster: every span of the shared-edge triangles by E16 and E17, and the split square once") {
  const Lesson l = check_readme("07-raster");
  check_questions(l);
  check_exercise(l, "raster");
  const json raster = l.file("out/07/06-raster.json");
  // The corners as designed, in pixels: (2, 2.5), (10.5, 2.5), (10.5, 20.5) and
  // (10.5, 2.5), (19, 11.5), (10.5, 20.5). E16 for x, E17 for the pixels.
  auto x_at = [](double x1, double y1, double x2, double y2, double y) {
    return x1 + (y - y1) * (x2 - x1) / (y2 - y1);
  };
  auto first_of = [](double xstart) { return int(std::ceil(xstart - 0.5)); };  // xstart <= i + 1/2
  auto last_of = [](double xend) { return int(std::ceil(xend - 0.5)) - 1; };   // i + 1/2 < xend
  std::set<std::pair<int, int>> expected, found;
  for (int j = 0; j < 24; ++j) {
    const double y = j + 0.5;
    if (y < 2.5 || y >= 20.5) continue;  // the edges own y1 <= y < y2
    const int f0 = first_of(x_at(2, 2.5, 10.5, 20.5, y)), l0 = last_of(10.5);
    if (f0 <= l0) {
      expected.insert({0, j});
      CHECK(span(raster, 0, j)["first"] == f0);
      CHECK(span(raster, 0, j)["last"] == l0);
    }
    const double xr = y < 11.5 ? x_at(10.5, 2.5, 19, 11.5, y) : x_at(19, 11.5, 10.5, 20.5, y);
    const int f1 = first_of(10.5), l1 = last_of(xr);
    if (f1 <= l1) {
      expected.insert({1, j});
      CHECK(span(raster, 1, j)["first"] == f1);
      CHECK(span(raster, 1, j)["last"] == l1);
    }
  }
  for (const json& r : raster["records"])
    if (r["polygon"] <= 1) found.insert({r["polygon"].get<int>(), r["scanline"].get<int>()});
  CHECK(found == expected);  // no other spans: none on scanline 20, none on the empty rows
  // The square (21, 3)-(30, 21) cut along its diagonal: its 9 x 18 pixel centres, each once.
  std::multiset<std::pair<int, int>> covered;
  for (const json& r : raster["records"])
    if (r["polygon"] >= 2)
      for (int i = r["first"]; i <= r["last"]; ++i) covered.insert({i, r["scanline"].get<int>()});
  std::multiset<std::pair<int, int>> square;
  for (int j = 3; j <= 20; ++j)
    for (int i = 21; i <= 29; ++i) square.insert({i, j});
  CHECK(covered == square);
}

TEST_CASE(
    "lessons: 08 z-buffer: the board meets the wall where the pixel rays say, and ties keep the first") {
  const Lesson l = check_readme("08-zbuffer");
  check_questions(l);
  check_exercise(l, "depth");
  const json depth = l.file("out/08/07-depth.json");
  const double D = 1, F = 10;
  auto zs = [&](double ze) { return F * (1 - D / ze) / (F - D); };  // E14
  // Pixel centre px sees xe / ze = (px - 32) / 24; the board is (-2 + 6 s, y, 4 + 4 s).
  for (int i : {34, 35, 36, 37}) {
    const double k = (i + 0.5 - 32) / 24, s = (2 + 4 * k) / (6 - 4 * k), ze = 4 + 4 * s;
    const json& f = fragment(record(depth, "polygon", 1)["window_fragments"], i, 23);
    CAPTURE(i);
    CHECK(f["z"].get<double>() == doctest::Approx(zs(ze)).epsilon(1e-6));
    // the wall's, as a float
    CHECK(f["Z_before"].get<double>() == doctest::Approx(zs(6)).epsilon(1e-7));
    CHECK(f["kept"].get<bool>() == (ze < 6));  // E19
  }
  // Counts from the designed pixel rectangles: the wall [16, 48) x [12, 36), square A
  // [8, 20) x [30, 42), square B [14, 26) x [36, 46), overlapping in [14, 20) x [36, 42).
  CHECK(record(depth, "polygon", 0)["fragments"] == 32 * 24);
  CHECK(record(depth, "polygon", 2)["kept"] == 12 * 12);
  CHECK(record(depth, "polygon", 3)["fragments"] == 12 * 10);
  CHECK(record(depth, "polygon", 3)["rejected"] == 6 * 6);
  const json tie = record(l.file("out/08-tie/07-depth.json"), "polygon", 3);
  REQUIRE(tie["window_fragments"].size() == 4);
  for (const json& f : tie["window_fragments"]) {
    CHECK(f["z"] == f["Z_before"]);
    CHECK(f["kept"] == false);
  }
}

TEST_CASE(
    "lessons: 09 Gouraud: E24 at the corners, E20 down the edge, E21 along the span, by hand") {
  const Lesson l = check_readme("09-gouraud");
  check_questions(l);
  check_exercise(l, "shade");
  const json scene = l.scene("09-gouraud/triangle.json"), world = l.file("out/09/01-world.json");
  const json& obj = scene["objects"][0];
  const double ka = obj["material"]["ka"], kd = obj["material"]["kd"],
               amb = scene["lights"][0]["intensity"][0];
  const dvec3 L = -v3(scene["lights"][1]["direction"]);
  std::vector<double> I;
  for (int v = 0; v < 3; ++v) {
    const dvec3 N = glm::normalize(v3(obj["normals"][v]));
    I.push_back(ka * amb + kd * std::max(0.0, glm::dot(N, L)));  // E24, C = 1, no specular
    CHECK(record(world, "vertex", v)["light"]["I"][0].get<double>() ==
          doctest::Approx(I[v]).epsilon(1e-12));
  }
  // Scanline 21 (ys = 21.5): the left edge from corner 0 (8, 6) to corner 2 (24, 42) by E20.
  const json& s = span(l.file("out/09/06-raster.json"), 0, 21);
  const double ys = 21.5, Ia = (I[0] * (ys - 42) + I[2] * (6 - ys)) / (6 - 42);
  CHECK(s["at_xstart"]["I"][0].get<double>() == doctest::Approx(Ia).epsilon(1e-12));
  // ... and the right edge, corner 1 (56, 14) to corner 2.
  const double Ib = (I[1] * (ys - 42) + I[2] * (14 - ys)) / (14 - 42);
  CHECK(s["at_xend"]["I"][0].get<double>() == doctest::Approx(Ib).epsilon(1e-12));
  // E21 at pixel (31, 21) between the span's ends.
  const double xa = s["xstart"], xb = s["xend"], xs = 31.5;
  const json& f = fragment(l.file("out/09/08-shade.json")["window_fragments"], 31, 21);
  CHECK(f["values"]["I"][0].get<double>() ==
        doctest::Approx((Ia * (xb - xs) + Ib * (xs - xa)) / (xb - xa)).epsilon(1e-12));
  // The sphere: vertex 198 averages its polygons' unit normals (E23).
  const json spheres = l.file("out/09-spheres/01-world.json");
  const json& v = record(spheres, "vertex", 198);
  dvec3 sum(0.0);
  for (const json& p : v["normal_from"]["polygons"])
    for (const json& fn : spheres["face_normals"])
      if (fn["polygon"] == p) sum += v3(fn["normal"]);
  check_vec(v["normal"], glm::normalize(sum), 1e-12);
}

TEST_CASE(
    "lessons: 10 Phong: E24 at the highlight by hand, and Gouraud's corners have none to give") {
  const Lesson l = check_readme("10-phong");
  check_questions(l);
  check_exercise(l, "shade");
  const json scene = l.scene("10-phong/scene.json");
  const json& m = scene["objects"][0]["material"];
  const dvec3 eye = v3(scene["camera"]["eye"]), light = v3(scene["lights"][1]["position"]);
  const json& f = fragment(l.file("out/10/08-shade.json")["window_fragments"], 79, 92);
  const dvec3 P = v3(f["values"]["P"]), N = glm::normalize(v3(f["values"]["N"]));
  // E24
  const dvec3 L = glm::normalize(light - P), V = glm::normalize(eye - P),
              R = 2 * glm::dot(N, L) * N - L;
  const double spec =
      m["ks"].get<double>() * std::pow(std::max(0.0, glm::dot(R, V)), m["n"].get<double>());
  const double A = m["ka"].get<double>() * scene["lights"][0]["intensity"][0].get<double>() +
                   m["kd"].get<double>() * glm::dot(N, L);
  CHECK(f["reflection"]["lights"][0]["specular"][0].get<double>() ==
        doctest::Approx(spec).epsilon(1e-12));
  for (int c = 0; c < 3; ++c)
    CHECK(f["colour"][c].get<double>() ==
          doctest::Approx(m["color"][c].get<double>() * A + spec).epsilon(1e-12));
  // Gouraud: every corner has the same intensity and no highlight, so every pixel has it too.
  const json gw = l.file("out/10-gouraud/01-world.json");
  for (const json& v : gw["records"]) CHECK(v["light"]["S"][0].get<double>() < 1e-15);
  const json& g = fragment(l.file("out/10-gouraud/08-shade.json")["window_fragments"], 79, 92);
  for (int c = 0; c < 3; ++c)
    CHECK(g["colour"][c].get<double>() ==
          doctest::Approx(gw["records"][0]["light"]["I"][c].get<double>()).epsilon(1e-12));
  // The sphere: an interpolated normal is shorter than 1 between vertices, and E22 normalises it.
  const json& sf = fragment(l.file("out/10-sphere/08-shade.json")["window_fragments"], 28, 18);
  const dvec3 Ni = v3(sf["reflection"]["N_interpolated"]);
  CHECK(sf["reflection"]["N_length"].get<double>() ==
        doctest::Approx(glm::length(Ni)).epsilon(1e-12));
  CHECK(glm::length(Ni) < 0.95);
  check_vec(sf["reflection"]["N"], glm::normalize(Ni), 1e-12);
}

TEST_CASE(
    "lessons: 11 perspective: E26 and the affine form at one pixel by hand, and depth the same in both") {
  const Lesson l = check_readme("11-perspective");
  check_questions(l);
  check_exercise(l, "");
  const json& pa = span(l.file("out/11p/06-raster.json"), 1, 60);
  const json& aa = span(l.file("out/11/06-raster.json"), 1, 60);
  const double xs = 80.5, lam = (xs - pa["xstart"].get<double>()) /
                                (pa["xend"].get<double>() - pa["xstart"].get<double>());
  auto lerp = [&](double a, double b) { return a + lam * (b - a); };
  const json& fp = fragment(l.file("out/11p/08-shade.json")["window_fragments"], 80, 60);
  const json& fa = fragment(l.file("out/11/08-shade.json")["window_fragments"], 80, 60);
  const double inv_w = lerp(pa["at_xstart"]["1/w"], pa["at_xend"]["1/w"]);
  for (int k = 0; k < 2; ++k) {
    const double uv_w = lerp(pa["at_xstart"]["uv/w"][k], pa["at_xend"]["uv/w"][k]);
    // E26
    CHECK(fp["uv"][k].get<double>() == doctest::Approx(uv_w / inv_w).epsilon(1e-12));
    // E21
    CHECK(fa["uv"][k].get<double>() ==
          doctest::Approx(lerp(aa["at_xstart"]["uv"][k], aa["at_xend"]["uv"][k])).epsilon(1e-12));
    // At the span's left end, on the diagonal, the true value is under half the affine one.
    CHECK(pa["at_xstart"]["uv/w"][k].get<double>() / pa["at_xstart"]["1/w"].get<double>() <
          0.5 * aa["at_xstart"]["uv"][k].get<double>());
  }
  // The two land in different squares of the 8 x 8 board, of different colours.
  auto square = [](const json& uv) {
    return (int(std::floor(8 * uv[0].get<double>())) + int(std::floor(8 * uv[1].get<double>()))) %
           2;
  };
  CHECK(square(fp["uv"]) != square(fa["uv"]));
  // E18: depth is interpolated linearly either way, so it is the same number in both traces.
  const json da = record(l.file("out/11/07-depth.json"), "polygon", 1)["window_fragments"];
  const json dp = record(l.file("out/11p/07-depth.json"), "polygon", 1)["window_fragments"];
  REQUIRE(da.size() == dp.size());
  for (size_t k = 0; k < da.size(); ++k) CHECK(da[k]["z"] == dp[k]["z"]);
}

// The gallery's numbers from the reference build, in three parts to keep each case short (its
// wrong builds' numbers are checked by tools/gallery, which has them).
const std::vector<std::vector<std::string>> kGalleryParts = {
    {"out/gallery/normals-right", "out/gallery/clip-right", "out/gallery/winding-right"},
    {"out/gallery/depth-right", "out/gallery/span-right"},
    {"out/gallery/swim-wrong", "out/gallery/swim-right"}};

TEST_CASE("lessons: gallery, normals, clipping and winding: the reference build's numbers") {
  check_readme("gallery", true, kGalleryParts[0], 7);
}

TEST_CASE("lessons: gallery, z-buffer, depth and spans: the reference build's numbers") {
  check_readme("gallery", true, kGalleryParts[1], 7);
}

TEST_CASE("lessons: gallery, texture swim: the reference build's numbers") {
  check_readme("gallery", true, kGalleryParts[2], 7);
}

TEST_CASE(
    "lessons: the gallery shows its pictures, its parts cover every reference trace, the index links every lesson") {
  const lm::Readme r = lm::parse_readme((kSource / "lessons/gallery/README.md").string(),
                                        "lessons/gallery/README.md");
  for (const lm::Command& c : r.commands) {
    if (c.binary != "build/pipetrace") continue;
    bool covered = false;
    for (const auto& part : kGalleryParts)
      covered = covered || std::find(part.begin(), part.end(), lm::output_of(c)) != part.end();
    CHECK_MESSAGE(covered, "lessons/gallery/README.md:"
                               << c.line << ": no gallery test case runs the command writing "
                               << lm::output_of(c));
  }
  const std::string text = read_text(kSource / "lessons/gallery/README.md");
  int pictures = 0;
  for (size_t at = text.find("]("); at != std::string::npos; at = text.find("](", at + 2)) {
    const std::string target = text.substr(at + 2, text.find(')', at) - at - 2);
    if (target.size() > 4 && target.substr(target.size() - 4) == ".png") {
      ++pictures;
      CHECK_MESSAGE(fs::is_regular_file(kSource / "lessons/gallery" / target),
                    "lessons/gallery/README.md shows " << target << ", which is missing");
    }
  }
  CHECK(pictures == 14);  // seven mistakes, wrong and right
  const std::string index = read_text(kSource / "lessons/README.md");
  for (const char* lesson : {"01-pipeline", "02-camera", "03-normals", "04-culling", "05-clipping",
                             "06-screen", "07-raster", "08-zbuffer", "09-gouraud", "10-phong",
                             "11-perspective", "12-animation", "13-accuracy", "gallery"})
    CHECK_MESSAGE(index.find("(" + std::string(lesson) + "/") != std::string::npos,
                  "lessons/README.md does not link " << std::string(lesson));
}
