// `pipetrace diff A B`. Both folders are read as the grader reads a submission's (grade/folder.h:
// bounded, no symlinks, only file names it builds itself), and compared with the grader's
// tolerances (grade/tolerances.h): first the grader's own comparison, A in the reference's
// place, for where the two part; then every stage's records matched by what they are about (the
// object, vertex, polygon and scanline they name); then the final image and depth buffer pixel
// by pixel.
#include "cli/diff.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "frame/image_io.h"
#include "grade/compare.h"
#include "grade/comparer.h"
#include "grade/folder.h"
#include "grade/json_diff.h"
#include "grade/run.h"
#include "scene/scene.h"

namespace pt {
namespace {

using grade::Json;
namespace fs = std::filesystem;

constexpr size_t kShown = 3;  // differing records shown per stage

// What a record is about: the values of the keys that name it, e.g. {"polygon": 4,
// "scanline": 17}. Records of A and B with the same identity are compared.
std::string identity(const Json& r) {
  Json id = Json::object();
  for (const char* k : {"object", "vertex", "polygon", "scanline"})
    if (const Json* v = grade::field(&r, k)) id[k] = *v;
  return id.dump();
}

// The grader's tolerance for a key of a stage's record.
grade::TolFn tolerance_of(Stage s) {
  if (s == Stage::Depth)
    return [](const std::string& k) {
      return k == "z" || k == "Z_before" ? grade::depth_tol(k) : grade::geom_tol(k);
    };
  return s == Stage::Shade ? grade::shade_tol : grade::geom_tol;
}

const Json* records_of(const grade::TraceFolder& f, Stage s, std::string& error) {
  const Json* file = f.json(grade::stage_file(s), error);
  const Json* r = grade::field(file, "records");
  if (file && (!r || !r->is_array())) error = f.where(grade::stage_file(s)) + ": no records list";
  return r && r->is_array() ? r : nullptr;
}

Json stage_diff(const grade::TraceFolder& A, const grade::TraceFolder& B, Stage s) {
  Json out = {{"stage", stage_name(s)}};
  std::string ea, eb;
  const Json *ra = records_of(A, s, ea), *rb = records_of(B, s, eb);
  if (!ra || !rb) {
    out["not_compared"] =
        !ra ? (ea.empty() ? "not in trace A" : ea) : (eb.empty() ? "not in trace B" : eb);
    return out;
  }
  std::map<std::string, const Json*> in_b;
  for (const Json& r : *rb) in_b.emplace(identity(r), &r);
  size_t same = 0, differing = 0, only_a = 0;
  Json shown = Json::array();
  auto show = [&](const std::string& what) {
    if (shown.size() < kShown) shown.push_back(what);
  };
  for (const Json& r : *ra) {
    const std::string id = identity(r);
    const auto it = in_b.find(id);
    if (it == in_b.end()) {
      ++only_a, show(id + ": only in A");
      continue;
    }
    // The grader's comparison reads the reference's fields only; a field only B has differs too.
    grade::Diff d;
    if (grade::differ(r, *it->second, "", tolerance_of(s), "", d)) {
      ++differing;
      const auto [va, vb] = grade::show_pair(*d.expected, d.got ? *d.got : Json());
      show(id + ": " + d.path + " is " + va + " in A, " + (d.got ? vb : "missing") + " in B");
    } else if (grade::differ(*it->second, r, "", tolerance_of(s), "", d)) {
      ++differing;
      show(id + ": " + d.path + " is missing in A, " + grade::show(*d.expected, 6) + " in B");
    } else {
      ++same;
    }
    in_b.erase(it);
  }
  for (const auto& [id, r] : in_b) show(id + ": only in B");
  out.update({{"records_a", ra->size()},
              {"records_b", rb->size()},
              {"same", same},
              {"differing", differing},
              {"only_in_a", only_a},
              {"only_in_b", in_b.size()},
              {"first", shown}});
  return out;
}

// The pixels of `name` (colour.png or depth.exr) that differ beyond `tol` (colour: in 8-bit
// levels, as the grader compares colour.png; depth: in z), with a picture of them: black where
// the two agree; colour: |A - B| times 4; depth: red, brighter the larger |A - B| (at least a
// quarter, so that any difference shows).
Json image_diff(const grade::TraceFolder& A, const grade::TraceFolder& B, const std::string& name,
                grade::Tolerance tol, bool depth, const std::string& scratch,
                std::vector<float>& picture, int& W, int& H) {
  grade::Image a, b;
  std::string e = grade::read_image(A, name, scratch, 0, 1 << 26, a);
  if (e.empty()) e = grade::read_image(B, name, scratch, a.width, a.height, b);
  if (!e.empty()) return {{"image", name}, {"not_compared", e}};
  W = a.width, H = a.height;
  const size_t n = size_t(W) * H;
  picture.assign(3 * n, 0.0f);
  // In colour.png's levels (0 to 255) for the colour, as the grader compares it.
  const float scale = depth ? 1.0f : 255.0f;
  size_t differing = 0;
  double largest = 0;
  Json first = Json::array();
  for (size_t p = 0; p < n; ++p) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(double(a.pixels[3 * p + c]) - double(b.pixels[3 * p + c]));
      if (!grade::close(a.pixels[3 * p + c] * scale, b.pixels[3 * p + c] * scale, tol))
        worst = std::max(worst, d * scale);
      if (!depth) picture[3 * p + c] = std::min(1.0f, 4.0f * float(d));
    }
    if (worst == 0) continue;
    ++differing, largest = std::max(largest, worst);
    if (first.size() < kShown) first.push_back({p % W, p / W});
  }
  if (depth && largest > 0)
    for (size_t p = 0; p < n; ++p) {
      const double d = std::abs(double(a.pixels[3 * p]) - double(b.pixels[3 * p]));
      if (!grade::close(a.pixels[3 * p], b.pixels[3 * p], tol))
        picture[3 * p] = float(0.25 + 0.75 * d / largest);  // largest: in z, as d
    }
  return {{"image", name},
          {"pixels", n},
          {"differing", differing},
          {"largest", largest},
          {"first_pixels", first}};
}

void print(const Json& r) {
  std::printf("A: %s\nB: %s\n", r["a"].get<std::string>().c_str(),
              r["b"].get<std::string>().c_str());
  std::printf("the same scene: %s; overrides A %s, B %s\n",
              r["scene_file"].get<std::string>().c_str(), r["overrides_a"].dump().c_str(),
              r["overrides_b"].dump().c_str());
  const std::string first = r["where_they_part"].get<std::string>();
  if (r.contains("grader_not_used"))
    std::printf(
        "\nwhere they part (the first record that differs, in pipeline order; the "
        "grader's own comparison does not apply: %s):\n  %s\n",
        r["grader_not_used"].get<std::string>().c_str(),
        first.empty() ? "nowhere: every record agrees" : first.c_str());
  else
    std::printf(
        "\nwhere they part (the grader's first divergence, A as the reference, B as the "
        "submission: \"expected\" is A's value, \"got\" B's):\n  %s\n",
        first.empty() ? "nowhere: every check the grader makes agrees" : first.c_str());
  if (!r["view"].get<std::string>().empty())
    std::printf("  in the viewer (pipetrace view B): %s\n", r["view"].get<std::string>().c_str());
  std::printf("\nrecords by stage (the grader's tolerances):\n");
  for (const Json& s : r["stages"]) {
    std::printf("  %-7s", s["stage"].get<std::string>().c_str());
    if (s.contains("not_compared")) {
      std::printf("not compared: %s\n", s["not_compared"].get<std::string>().c_str());
      continue;
    }
    std::printf("%zu in A, %zu in B: %zu differ, %zu only in A, %zu only in B\n",
                s["records_a"].get<size_t>(), s["records_b"].get<size_t>(),
                s["differing"].get<size_t>(), s["only_in_a"].get<size_t>(),
                s["only_in_b"].get<size_t>());
    for (const Json& f : s["first"]) std::printf("           %s\n", f.get<std::string>().c_str());
  }
  std::printf("\nfinal images:\n");
  for (const Json& i : r["images"]) {
    std::printf("  %-11s", i["image"].get<std::string>().c_str());
    if (i.contains("not_compared")) {
      std::printf("not compared: %s\n", i["not_compared"].get<std::string>().c_str());
      continue;
    }
    std::printf("%zu of %zu pixels differ", i["differing"].get<size_t>(),
                i["pixels"].get<size_t>());
    if (i["differing"].get<size_t>())
      std::printf(" (largest difference %s, first at %s)",
                  grade::num(i["largest"].get<double>()).c_str(), i["first_pixels"].dump().c_str());
    if (i.contains("picture"))
      std::printf("; picture: %s", i["picture"].get<std::string>().c_str());
    std::printf("\n");
  }
  std::printf("\n%s\n", r["same"].get<bool>() ? "no differences" : "the traces differ");
}

int compare(const std::string& a, const std::string& b, const std::string& pictures, bool json) {
  const grade::TraceFolder A(a, "trace A"), B(b, "trace B");
  for (const grade::TraceFolder* f : {&A, &B})
    if (const std::string why = f->check(); !why.empty())
      throw InputError(f->dir() + ": " + why + "; give two folders written by pipetrace trace -o");
  std::string ea, eb;
  const Json *ma = A.json("trace.json", ea), *mb = B.json("trace.json", eb);
  if (!ma || !mb) throw InputError(!ma ? ea : eb);
  const Json *sa = grade::field(ma, "scene"), *sb = grade::field(mb, "scene");
  if (!sa || !sb || *sa != *sb)
    throw InputError(a + " and " + b +
                     " are traces of different scenes (their trace.json \"scene\" differ): diff "
                     "compares two traces of one scene, made with other settings or builds");
  const grade::ScratchDir scratch("");
  const grade::SceneResult graded = grade::compare_traces(A, B, "diff", scratch.path);
  Json r = {
      {"a", a},
      {"b", b},
      {"scene_file", grade::as_str(grade::field(ma, "scene_file"))},
      {"overrides_a", grade::field(ma, "overrides") ? *grade::field(ma, "overrides") : Json()},
      {"overrides_b", grade::field(mb, "overrides") ? *grade::field(mb, "overrides") : Json()},
      {"where_they_part", graded.error.empty() ? graded.first : ""},
      {"view", graded.error.empty() ? graded.first_view : ""}};
  bool same = !graded.error.empty() || graded.first.empty();
  r["stages"] = Json::array();
  for (int s = 0; s < kStageCount; ++s) {
    Json d = stage_diff(A, B, Stage(s));
    const bool agree = !d.contains("differing") ||
                       (d["differing"] == 0 && d["only_in_a"] == 0 && d["only_in_b"] == 0);
    // The grader compares only traces made with the same options (its error says why not):
    // then they part at the first stage whose records differ.
    if (!graded.error.empty() && !agree && same)
      r["where_they_part"] =
          std::string(stage_name(Stage(s))) + ": " + d["first"][0].get<std::string>();
    same &= agree;
    r["stages"].push_back(d);
  }
  if (!graded.error.empty()) r["grader_not_used"] = graded.error;
  r["images"] = Json::array();
  if (!pictures.empty()) fs::create_directories(pictures);
  for (const bool depth : {false, true}) {
    const std::string name = depth ? "depth.exr" : "colour.png";
    std::vector<float> picture;
    int W = 0, H = 0;
    const grade::Tolerance tol =
        depth ? grade::in_force(grade::kDepthId) : grade::in_force(grade::kPngId);
    Json d = image_diff(A, B, name, tol, depth, scratch.path, picture, W, H);
    same &= d.value("differing", size_t(0)) == 0;
    if (!pictures.empty() && W) {
      const std::string file = pictures + (depth ? "/depth-diff.png" : "/colour-diff.png");
      write_rgb_png(file, W, H, picture);
      d["picture"] = file;
    }
    r["images"].push_back(d);
  }
  // Every record agrees but an image does not: they part there.
  for (const Json& d : r["images"])
    if (r["where_they_part"] == "" && d.value("differing", size_t(0)) > 0)
      r["where_they_part"] = "the final " + d["image"].get<std::string>() + ": " +
                             std::to_string(d["differing"].get<size_t>()) +
                             " pixels differ, the first at " + d["first_pixels"][0].dump();
  r["same"] = same;
  if (json)
    std::cout << r.dump(2) << "\n";
  else
    print(r);
  return same ? 0 : 1;
}

}  // namespace

// As diff(1): 0 the same, 1 they differ, 2 they could not be compared (the error on stderr).
int diff_traces(const std::string& a, const std::string& b, const std::string& pictures,
                bool json) {
  try {
    return compare(a, b, pictures, json);
  } catch (const InputError& e) {
    std::cerr << "pipetrace: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace pt
