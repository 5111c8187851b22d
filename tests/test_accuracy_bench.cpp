// `pipetrace bench --accuracy`: the settings it tries, an exact answer where the reference and
// the pipeline must agree, and the Pareto flags checked against the table by a second method.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <sstream>

#include "cli_helpers.h"

namespace {

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST_CASE("bench --accuracy: an unlit square filling the view has no error in any setting") {
  Scratch s("accuracy-square");
  // The square reaches past the frustum on every side (|x|, |y| <= 2 ze h / D = 4 at ze = 2), so
  // every pixel sees it: colour (0.25, 0.5, 0.75) everywhere in the reference and in each setting.
  write(
      s / "square.json",
      R"({"pipetrace": 1, "image": {"width": 16, "height": 12}, "camera": {"D": 1, "F": 10, "h": 1},
    "shading": "none", "objects": [{"vertices": [[-9, -9, 2], [-9, 9, 2], [9, 9, 2], [9, -9, 2]], "faces": [[0, 1, 2, 3]],
    "material": {"color": [0.25, 0.5, 0.75]}}]})");
  Run r = pipetrace("bench --accuracy " + quote(s / "square.json") + " -o " + quote(s / "out") +
                        " --runs 1 --reference-rays 2",
                    s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  auto j = read_json(s / "out/accuracy.json");
  // The baseline, then every other value of each knob but tessellation (no curved surface).
  std::vector<std::string> ids;
  for (auto& set : j["settings"]) ids.push_back(set["id"]);
  CHECK(ids == std::vector<std::string>{"baseline", "shading-flat", "shading-gouraud",
                                        "shading-phong", "interpolation-perspective",
                                        "arithmetic-float", "arithmetic-double", "samples-4",
                                        "samples-16", "depth-unorm16", "depth-unorm24"});
  CHECK(j["left_out"][0].get<std::string>().find("tessellation") == 0);
  CHECK(j["reference"]["rays_per_pixel"] == 4);
  for (auto& set : j["settings"]) {
    INFO(set["id"]);
    CHECK(set["error"]["rmse_mean"] == 0.0);
    CHECK(set["error"]["max_mean"] == 0.0);
    CHECK(set["error"]["coverage_wrong"] == 0);
    CHECK(set["error"]["depth_order_wrong"] == 0);
    CHECK(fs::exists(s / ("out/" + set["image"].get<std::string>())));
  }
  CHECK(fs::exists(s / "out/reference.png"));
  CHECK(slurp(s / "out/accuracy.svg").find("<svg") == 0);
}

TEST_CASE("bench --accuracy: 9 timed runs per setting, as every bench, unless --runs says") {
  Scratch s("accuracy-runs");
  write(s / "tiny.json",
        R"({"pipetrace": 1, "image": {"width": 4, "height": 4}, "camera": {"D": 1, "F": 10, "h": 1},
    "shading": "none", "objects": [{"vertices": [[-9, -9, 2], [-9, 9, 2], [9, 9, 2]], "faces": [[0, 1, 2]]}]})");
  // No structured binding: the fuzz and sanitizer builds' clang 14 cannot capture one in CAPTURE.
  for (const auto& run :
       std::vector<std::pair<std::string, int>>{{"", 9}, {" --runs 5", 5}, {" --runs 2", 2}}) {
    const std::string& given = run.first;
    const int expected = run.second;
    CAPTURE(given);
    Run r = pipetrace("bench --accuracy " + quote(s / "tiny.json") + " -o " + quote(s / "out") +
                          " --reference-rays 1" + given,
                      s);
    REQUIRE_MESSAGE(r.code == 0, r.err);
    auto j = read_json(s / "out/accuracy.json");
    CHECK(j["runs"] == expected);
    CHECK(j["timing"]["runs"] == expected);
    CHECK(j["timing"]["threads"] == 1);
    CHECK(r.out.find("of " + std::to_string(expected) + " timed runs") != std::string::npos);
  }
}

TEST_CASE("bench --accuracy: a lit sphere, its tessellation and the Pareto front") {
  Scratch s("accuracy-sphere");
  write(
      s / "sphere.json",
      R"({"pipetrace": 1, "image": {"width": 48, "height": 36}, "camera": {"D": 1, "F": 10, "h": 0.5},
    "shading": "gouraud", "lights": [{"type": "ambient", "intensity": [0.1, 0.1, 0.1]}, {"type": "point", "position": [-2, 3, -1]}],
    "objects": [{"surface": {"kind": "sphere", "radius": 1, "tessellation": 4}, "transform": [{"translate": [0, 0, 3]}],
                 "material": {"color": [0.9, 0.5, 0.2], "ks": 0.5, "n": 20}}]})");
  Run r = pipetrace("bench --accuracy " + quote(s / "sphere.json") + " -o " + quote(s / "out") +
                        " --runs 1 --reference-rays 2",
                    s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  auto j = read_json(s / "out/accuracy.json");
  std::map<std::string, nlohmann::json> by_id;
  for (auto& set : j["settings"]) by_id[set["id"]] = set;
  // A coarse icosphere's silhouette lies inside the true circle: more pixels on the wrong side,
  // and a larger error, than a fine one. (The baseline is tessellation 4, so 4 is not repeated.)
  REQUIRE(by_id.count("tessellation-2"));
  REQUIRE(by_id.count("tessellation-32"));
  CHECK(!by_id.count("tessellation-4"));
  CHECK(by_id["tessellation-2"]["error"]["coverage_wrong"] >
        by_id["tessellation-32"]["error"]["coverage_wrong"]);
  CHECK(by_id["tessellation-2"]["error"]["rmse_mean"] >
        by_id["tessellation-32"]["error"]["rmse_mean"]);
  CHECK(by_id["tessellation-2"]["polygons"] == 80);  // 20 f^2
  CHECK(by_id["tessellation-32"]["polygons"] == 20480);
  // Pareto: a setting is on the front iff no other is as fast and as right, and better in one;
  // as fast: their ranges of run times meet; faster: its slowest run beat the other's fastest.
  // Recomputed here from the table.
  for (auto& a : j["settings"]) {
    bool beaten = false;
    const double amin = a["time_range_ms"]["total"][0], amax = a["time_range_ms"]["total"][1],
                 ea = a["error"]["rmse_mean"];
    for (auto& b : j["settings"]) {
      if (a["id"] == b["id"]) continue;
      const double bmin = b["time_range_ms"]["total"][0], bmax = b["time_range_ms"]["total"][1],
                   eb = b["error"]["rmse_mean"];
      const bool faster = bmax < amin, as_fast = faster || (bmin <= amax && amin <= bmax);
      beaten = beaten || (as_fast && eb <= ea && (faster || eb < ea));
    }
    INFO(a["id"]);
    CHECK(a["pareto"] == !beaten);
  }
}

TEST_CASE("bench --accuracy: the table names the baseline's knobs and times it first and last") {
  Scratch s("accuracy-baseline");
  write(
      s / "sphere.json",
      R"({"pipetrace": 1, "image": {"width": 24, "height": 18}, "camera": {"D": 1, "F": 10, "h": 0.5},
    "shading": "gouraud", "objects": [{"surface": {"kind": "sphere", "radius": 1, "tessellation": 3},
    "transform": [{"translate": [0, 0, 3]}]}]})");
  Run r = pipetrace("bench --accuracy " + quote(s / "sphere.json") + " -o " + quote(s / "out") +
                        " --runs 3 --reference-rays 1",
                    s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  // The scene says gouraud and tessellation 3; the rest are the scene format's defaults (affine is
  // the lecture's interpolation, E20).
  CHECK(
      r.out.find(
          "baseline: shading gouraud, interpolation affine, arithmetic exact, samples 1, tessellation 3, "
          "depth float32") != std::string::npos);
  CHECK(r.out.find("baseline       timed first") != std::string::npos);
  CHECK(r.out.find("baseline       timed last") != std::string::npos);
  auto j = read_json(s / "out/accuracy.json");
  CHECK(j["pipetrace_accuracy"] == 2);
  CHECK(j["timing"]["order"].get<std::string>().find("interleaved") == 0);
  const auto& last = j["baseline_timed_last"];
  CHECK(last["time_ms"]["total"].get<double>() > 0);
  for (const auto& set : j["settings"])
    for (const auto& item : set["time_ms"].items()) {
      const std::string stage = item.key();
      const auto& ms = item.value();
      INFO(set["id"] << " " << stage);
      const auto& range = set["time_range_ms"][stage];
      CHECK(range[0].get<double>() <= ms.get<double>());
      CHECK(ms.get<double>() <= range[1].get<double>());
    }
}

TEST_CASE("bench --accuracy: needs an output folder") {
  Scratch s("accuracy-noout");
  Run r = pipetrace("bench --accuracy " + quote(std::string(PIPETRACE_SOURCE_DIR) +
                                                "/lessons/01-pipeline/scene.json"),
                    s);
  CHECK(r.code == 1);
  CHECK(r.err.find("-o DIR") != std::string::npos);
}

// Lesson 13 quotes numbers from `bench --accuracy` on its scene, each followed by a marker
// <!-- accuracy: SETTING.path.to.value --> (a leading "-" negates). Every one must equal the
// bench's value at the precision it is printed with.
TEST_CASE("lesson 13: every number its README quotes is what bench --accuracy measures") {
  Scratch s("accuracy-lesson13");
  const std::string lesson = std::string(PIPETRACE_SOURCE_DIR) + "/lessons/13-accuracy/";
  Run r = pipetrace(
      "bench --accuracy " + quote(lesson + "scene.json") + " -o " + quote(s / "out") + " --runs 1",
      s);
  REQUIRE_MESSAGE(r.code == 0, r.err);
  auto j = read_json(s / "out/accuracy.json");
  std::map<std::string, nlohmann::json> by_id;
  for (auto& set : j["settings"]) by_id[set["id"]] = set;
  const std::string text = slurp(lesson + "README.md");
  const std::regex marker(R"(([0-9][0-9.]*)<!-- accuracy: (-?)([a-z0-9-]+)\.([a-z_.]+) -->)");
  int checked = 0;
  for (std::sregex_iterator it(text.begin(), text.end(), marker), end; it != end; ++it, ++checked) {
    const std::string quoted = (*it)[1], id = (*it)[3], path = (*it)[4];
    INFO("README quotes " << quoted << " for " << id << "." << path);
    REQUIRE(by_id.count(id));
    nlohmann::json v = by_id[id];
    std::stringstream parts(path);
    for (std::string key; std::getline(parts, key, '.');) v = v.at(key);
    const double value = ((*it)[2] == "-" ? -1.0 : 1.0) * v.get<double>();
    // The printed precision: the last quoted digit's place.
    const size_t dot = quoted.find('.');
    const double ulp =
        dot == std::string::npos ? 1.0 : std::pow(10.0, -double(quoted.size() - dot - 1));
    CHECK(std::abs(value - std::stod(quoted)) <= ulp / 2 + 1e-12);
  }
  CHECK(checked >= 15);

  // The quoted table (tools/lesson13-numbers writes it): a row per setting, and the baseline timed
  // last. Its errors and polygon counts are every machine's; its times are not checked.
  const size_t from = text.find("<!-- accuracy table -->"),
               to = text.find("<!-- end of accuracy table -->");
  REQUIRE(from != std::string::npos);
  REQUIRE(to > from);
  std::istringstream table(text.substr(from, to - from));
  int rows = 0;
  struct Quoted {
    std::string id;
    double low, high, rmse;
    bool pareto;
  };
  std::vector<Quoted> quoted;
  for (std::string line; std::getline(table, line);) {
    std::vector<std::string> cell;
    std::stringstream parts(line);
    for (std::string c; std::getline(parts, c, '|');) {
      const size_t a = c.find_first_not_of(' ');
      cell.push_back(a == std::string::npos ? "" : c.substr(a, c.find_last_not_of(' ') - a + 1));
    }
    if (cell.size() < 11 || cell[1] == "knob" || cell[1].find("---") == 0) continue;
    INFO("table row: " << line);
    if (cell[2] == "timed last") {
      CHECK(cell[1] == "baseline");
      continue;
    }
    const std::string id = cell[2] == "timed first" ? "baseline" : cell[1] + "-" + cell[2];
    REQUIRE(by_id.count(id));
    const auto& e = by_id[id]["error"];
    CHECK(std::stol(cell[3]) == by_id[id]["polygons"].get<long>());
    CHECK(std::abs(std::stod(cell[5]) - e["rmse_mean"].get<double>()) <= 0.5e-5 + 1e-12);
    CHECK(std::abs(std::stod(cell[6]) - e["max_mean"].get<double>()) <= 0.5e-4 + 1e-12);
    CHECK(std::stol(cell[7]) == e["coverage_wrong"].get<long>());
    CHECK(std::stol(cell[8]) == e["depth_order_wrong"].get<long>());
    CHECK(std::abs(std::stod(cell[9]) - e["highlight"]["difference"].get<double>()) <=
          0.5e-4 + 1e-12);
    double median = 0, low = 0, high = 0;
    REQUIRE(std::sscanf(cell[4].c_str(), "%lf (%lf-%lf)", &median, &low, &high) == 3);
    quoted.push_back({id, low, high, e["rmse_mean"].get<double>(), cell[10] == "*"});
    ++rows;
  }
  CHECK(rows == int(by_id.size()));
  // The table's pareto column follows from its own spreads and the errors (which are every
  // machine's): no other row as fast (spreads meet) or faster (wholly below), as right, and
  // better in one.
  for (const Quoted& a : quoted) {
    bool beaten = false;
    for (const Quoted& b : quoted) {
      const bool faster = b.high < a.low, as_fast = faster || (b.low <= a.high && a.low <= b.high);
      beaten = beaten || (&a != &b && as_fast && b.rmse <= a.rmse && (faster || b.rmse < a.rmse));
    }
    INFO(a.id);
    CHECK(a.pareto == !beaten);
  }
}
