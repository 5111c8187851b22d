// The grader (issue 5): the comparison on small hand-made traces, whose first divergences are
// worked out by hand below; the rubric's arithmetic; the reports' formats; a submission that
// crashes, hangs or writes garbage; and `gen`.
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <random>
#include <set>

#include "cli_helpers.h"
#include "frame/image_io.h"
#include "grade/compare.h"
#include "grade/gen.h"
#include "grade/report.h"
#include "grade/run.h"
#include "scene/load.h"

using namespace pt;
using namespace pt::grade;
using oj = nlohmann::ordered_json;

namespace {

void write_file(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A trace folder with the given stage files (stage name -> its records, or a whole file when it
// has "records"); the other stages are marked untraced, so the grader leaves them out.
void write_trace(const std::string& dir, const std::map<std::string, oj>& stages, int W = 8,
                 int H = 8) {
  fs::create_directories(dir);
  oj list = oj::array();
  const char* names[] = {"world", "eye", "cull", "clip", "screen", "raster", "depth", "shade"};
  for (int i = 0; i < 8; ++i) {
    const bool traced = stages.count(names[i]) > 0;
    char file[32];
    std::snprintf(file, sizeof file, "%02d-%s.json", i + 1, names[i]);
    list.push_back({{"stage", names[i]}, {"work", "full"}, {"traced", traced}, {"file", file}});
    if (!traced) continue;
    oj body = stages.at(names[i]);
    if (!body.is_object()) body = {{"records", body}};
    body["pipetrace_trace"] = 1, body["stage"] = names[i];
    write_file(dir + "/" + file, body.dump());
  }
  oj m = {{"pipetrace_trace", 1},
          {"scene", {{"hand", "made"}}},
          {"image", {{"width", W}, {"height", H}}},
          {"conventions", {{"c", 1}}},
          {"overrides", oj::object()},
          {"trace_filter", {{"window", {0, 0, W, H}}}},
          {"plan", {{"full", true}}},
          {"stages", list}};
  write_file(dir + "/trace.json", m.dump());
}

SceneResult compare(const Scratch& s, const std::string& ref = "ref",
                    const std::string& sub = "sub") {
  return compare_traces(TraceFolder(s / ref, "reference"), TraceFolder(s / sub, "submission"),
                        "hand", s.str());
}

const CheckResult& check(const SceneResult& r, const std::string& id) {
  for (const CheckResult& c : r.checks)
    if (c.id == id) return c;
  FAIL("no check " << id);
  return r.checks.front();
}

// A clip record of polygon p: a triangle, already in clip coordinates.
//   A = (0, 0, 0.5, 1), B = (3, 0, 0.5, 1), C = (0, 1, 0.5, 1).
// Right plane, b = w - x: A 1, B -2, C 1. Edge A -> B crosses with the inside end A:
// t = 1 / (1 - -2) = 1/3, P = A + (B - A)/3 = (1, 0, 0.5, 1). Edge B -> C: inside end C,
// t = 1/3 again, P = C + (B - C)/3 = (1, 2/3, 0.5, 1). So the polygon after it is A, (1, 0),
// (1, 2/3), C.
oj clip_record(int p, double t0) {
  const oj A = {0, 0, 0.5, 1}, B = {3, 0, 0.5, 1}, C = {0, 1, 0.5, 1};
  const oj P1 = {3 * t0, 0, 0.5, 1}, P2 = {1, 2.0 / 3, 0.5, 1};
  return {{"polygon", p},
          {"eq", "E11"},
          {"vertices", {0, 1, 2}},
          {"clip", {A, B, C}},
          {"boundaries", {{1, 1, 1, 1, 0.5, 0.5}, {4, -2, 1, 1, 0.5, 0.5}, {1, 1, 2, 0, 0.5, 0.5}}},
          {"verdict", "clipped"},
          {"planes",
           {{{"plane", "right"},
             {"eq", "E13"},
             {"crossings",
              {{{"edge", {0, 1}}, {"b0", 1}, {"b1", -2}, {"t", t0}, {"vertex", P1}},
               {{"edge", {2, 1}}, {"b0", 1}, {"b1", -2}, {"t", 1.0 / 3}, {"vertex", P2}}}},
             {"after", {A, P1, P2, C}}}}}};
}

}  // namespace

TEST_CASE(
    "grade: a wrong t is the first divergence, named by polygon, plane, edge and both values") {
  Scratch s("grade-t");
  write_trace(s / "ref", {{"clip", oj::array({clip_record(4, 1.0 / 3)})}});
  // The submission measured t from the outside end: 2/3, so its first new vertex is (2, 0, 0.5, 1).
  write_trace(s / "sub", {{"clip", oj::array({clip_record(4, 2.0 / 3)})}});
  const SceneResult r = compare(s);
  CHECK(
      r.first ==
      "clip: polygon 4, plane right (w-x), edge [0, 1]: expected t = 0.3333, got 0.6667 \u2014 t = 1 - 0.3333: measured from the "
      "edge's outside end; E13's t = b0 / (b0 - b1) runs from the inside end, where b0 = 1 > 0");
  CHECK(check(r, "clip.crossings").status == Status::Fail);
  CHECK(check(r, "clip.project").status == Status::Pass);
  // The polygon after the plane was never compared: it is failed as not reached, not reported.
  CHECK(check(r, "clip.output").status == Status::Fail);
  CHECK(check(r, "clip.output").message.find("not compared") != std::string::npos);

  SUBCASE("the same crossings walked in another order still agree") {
    oj rec = clip_record(4, 1.0 / 3);
    oj& c = rec["planes"][0]["crossings"];
    std::swap(c[0], c[1]);
    write_trace(s / "sub", {{"clip", oj::array({rec})}});
    CHECK(compare(s).first == "");
  }
  SUBCASE("t off by rounding only (1e-12) agrees") {
    write_trace(s / "sub", {{"clip", oj::array({clip_record(4, 1.0 / 3 + 1e-12)})}});
    CHECK(compare(s).first == "");
  }
  SUBCASE("t right, the vertex from the outside end: B + t (A - B) = (2, 0, 0.5, 1)") {
    oj rec = clip_record(4, 1.0 / 3);
    rec["planes"][0]["crossings"][0]["vertex"] = {2, 0, 0.5, 1};
    write_trace(s / "sub", {{"clip", oj::array({rec})}});
    CHECK(
        compare(s).first ==
        "clip: polygon 4, plane right (w-x), edge [0, 1]: vertex: expected [1, 0, 0.5, 1], got [2, 0, 0.5, 1] \u2014 t agrees, yet "
        "the new vertex is P1 + t (P0 - P1), from the outside end: E13's vertex is P0 + t (P1 - P0), P0 the inside end");
  }
  SUBCASE("a crossing left out") {
    oj rec = clip_record(4, 1.0 / 3);
    rec["planes"][0]["crossings"].erase(1);
    write_trace(s / "sub", {{"clip", oj::array({rec})}});
    CHECK(
        compare(s).first ==
        "clip: polygon 4, plane right (w-x): expected a crossing on edge [2, 1] (t = 0.333333), got none");
  }
}

TEST_CASE("grade: raster names the scanline, the polygon and the pixels missing and extra") {
  Scratch s("grade-raster");
  auto span = [](int p, int y, int first, int last) {
    return oj{{"polygon", p},        {"scanline", y},  {"y", y + 0.5}, {"xstart", first + 0.25},
              {"xend", last + 0.75}, {"first", first}, {"last", last}, {"z", {0.5, 0.5}}};
  };
  // The reference covers 12..18 on scanline 17 of polygon 2; the submission 13..19: pixel 12 is
  // missing and 19 extra. Scanline 16 agrees, so it is not the one reported.
  write_trace(s / "ref", {{"raster", oj::array({span(2, 16, 12, 18), span(2, 17, 12, 18)})}}, 32,
              32);
  oj sub17 = span(2, 17, 13, 19);
  sub17["xstart"] = 12.25, sub17["xend"] = 18.75;  // the same ends: the pixels alone differ
  write_trace(s / "sub", {{"raster", oj::array({span(2, 16, 12, 18), sub17})}}, 32, 32);
  SceneResult r = compare(s);
  // E17 with the reference's ends, [12.25, 18.75): centre 12.5 is in it, 19.5 is not.
  CHECK(
      r.first ==
      "raster: scanline 17 of polygon 2: pixel 12 MISSING, pixel 19 EXTRA \u2014 pixel 12's centre 12.5 is in [xstart, xend) = "
      "[12.25, 18.75); pixel 19's centre 19.5 is right of xend = 18.75: E17 holds pixel i iff xstart <= i + 1/2 < xend");
  CHECK(check(r, "raster.coverage").compared == 1);        // scanline 16
  CHECK(check(r, "raster.edges").status == Status::Fail);  // not reached on scanline 17

  SUBCASE("a whole span missing, and the first of two missing pixels") {
    write_trace(s / "sub", {{"raster", oj::array({span(2, 16, 14, 18)})}}, 32, 32);
    CHECK(
        compare(s).first ==
        "raster: scanline 16 of polygon 2: pixels 12 to 13 MISSING \u2014 pixels 12 to 13 (centres 12.5 to 13.5) are in "
        "[xstart, xend) = [12.25, 18.75): E17 holds pixel i iff xstart <= i + 1/2 < xend");
    // A whole span missing: E17 says no more than the message does.
    write_trace(s / "sub", {{"raster", oj::array({span(2, 16, 12, 18)})}}, 32, 32);
    CHECK(compare(s).first ==
          "raster: scanline 17 of polygon 2: pixels 12 to 18 MISSING (no span in the submission)");
  }
  SUBCASE("the same pixels but xend off by 1/256 pixel") {
    oj sub = span(2, 17, 12, 18);
    sub["xend"] = 18.75 + 1.0 / 256;
    write_trace(s / "sub", {{"raster", oj::array({span(2, 16, 12, 18), sub})}}, 32, 32);
    CHECK(compare(s).first ==
          "raster: scanline 17 of polygon 2: xend: expected 18.75, got 18.754 (E16)");
  }
}

TEST_CASE(
    "grade: a polygon that diverged is left out of every later stage, and so are its pixels") {
  Scratch s("grade-mask");
  // Polygon 1 is clipped differently (t = 0.5 instead of 1/3); screen, raster and depth then
  // differ for it too, as a consequence: none of that may be reported. Polygon 0 agrees in clip
  // and screen; in raster it differs at scanline 3, which must be reported at raster.
  auto screen = [](int p, double px) {
    return oj{
        {"polygon", p},
        {"vertices",
         {{{"clip", {0, 0, 0.5, 1}}, {"ndc", {0, 0, 0.5}}, {"pixel", {px, 4}}, {"inv_w", 1}}}}};
  };
  auto span = [](int p, int y, int first, int last) {
    return oj{{"polygon", p},   {"scanline", y}, {"xstart", first + 0.5}, {"xend", last + 1.5},
              {"first", first}, {"last", last},  {"z", {0.5, 0.5}}};
  };
  auto clip0 = clip_record(0, 1.0 / 3);
  write_trace(s / "ref",
              {{"clip", oj::array({clip0, clip_record(1, 1.0 / 3)})},
               {"screen", oj::array({screen(0, 4), screen(1, 4)})},
               {"raster", oj::array({span(0, 2, 1, 5), span(0, 3, 1, 5), span(1, 4, 1, 5)})}});
  write_trace(s / "sub",
              {{"clip", oj::array({clip0, clip_record(1, 0.5)})},
               {"screen", oj::array({screen(0, 4), screen(1, 5)})},
               {"raster", oj::array({span(0, 2, 1, 5), span(0, 3, 1, 6), span(1, 4, 2, 6)})}});
  const SceneResult r = compare(s);
  CHECK(r.first == "clip: polygon 1, plane right (w-x), edge [0, 1]: expected t = 0.3333, got 0.5");
  // polygon 0 only: polygon 1's pixel 5 is not reported
  CHECK(check(r, "screen.viewport").status == Status::Pass);
  CHECK(check(r, "screen.viewport").compared == 1);
  // The reference's span on scanline 3 is [1.5, 6.5): pixel 6's centre is exactly on xend.
  CHECK(
      check(r, "raster.coverage").message ==
      "raster: scanline 3 of polygon 0: pixel 6 EXTRA \u2014 pixel 6's centre 6.5 is exactly on xend: E17 holds pixel i iff xstart <= i + 1/2 < xend "
      "(the top-left rule: a centre on the left edge is in, one on the right edge out)");
  CHECK(check(r, "raster.coverage").failed == 1);  // polygon 1's scanline 4 is not counted
}

TEST_CASE(
    "grade: depth reports the z-buffer cleared wrong and the tie E19 breaks, then leaves those pixels out") {
  Scratch s("grade-depth");
  auto frag = [](int i, int j, double z, double Z, bool kept) {
    return oj{{"pixel", {i, j}}, {"z", z}, {"Z_before", Z}, {"kept", kept}};
  };
  auto rec = [](int p, oj frags) {
    int kept = 0;
    for (const oj& f : frags) kept += f["kept"].get<bool>();
    return oj{{"polygon", p},
              {"eq", "E19"},
              {"fragments", frags.size()},
              {"kept", kept},
              {"rejected", int(frags.size()) - kept},
              {"window_fragments", frags}};
  };
  // Polygon 0 covers (1, 2) and (2, 2) at z = 0.5; polygon 1 is the same polygon again, so at both
  // pixels z = Z = 0.5 and E19 (z < Z) rejects it.
  write_trace(
      s / "ref",
      {{"depth", oj::array({rec(0, {frag(1, 2, 0.5, 1, true), frag(2, 2, 0.5, 1, true)}),
                            rec(1, {frag(1, 2, 0.5, 0.5, false), frag(2, 2, 0.5, 0.5, false)})})}});
  SUBCASE("cleared to 0: nothing is ever kept") {
    write_trace(
        s / "sub",
        {{"depth", oj::array({rec(0, {frag(1, 2, 0.5, 0, false), frag(2, 2, 0.5, 0, false)}),
                              rec(1, {frag(1, 2, 0.5, 0, false), frag(2, 2, 0.5, 0, false)})})}});
    const SceneResult r = compare(s);
    CHECK(
        r.first ==
        "depth: polygon 0, pixel (1, 2): the z-buffer before this fragment: expected 1, got 0 \u2014 nothing was kept at this pixel yet "
        "(the reference's Z is 1): E19 clears the z-buffer to 1, the far plane, not 0");
    // Both pixels diverged at polygon 0, so polygon 1's fragments there are not compared at all.
    CHECK(check(r, "depth.test").failed == 2);
    CHECK(check(r, "depth.z").compared == 2);
  }
  SUBCASE("z <= Z: the second polygon wins the tie") {
    write_trace(
        s / "sub",
        {{"depth", oj::array({rec(0, {frag(1, 2, 0.5, 1, true), frag(2, 2, 0.5, 1, true)}),
                              rec(1, {frag(1, 2, 0.5, 0.5, true), frag(2, 2, 0.5, 0.5, true)})})}});
    const SceneResult r = compare(s);
    CHECK(
        r.first ==
        "depth: polygon 1, pixel (1, 2): z = 0.5 against Z = 0.5: expected rejected, got kept (E19: kept iff z < Z) \u2014 z = Z: on a tie "
        "E19 keeps the fragment already there (kept iff z < Z, strictly; z <= Z lets the later polygon win)");
    CHECK(check(r, "depth.test").compared == 2);  // polygon 0's two fragments
  }
  SUBCASE("a depth off by 2e-7 (three float steps) is rounding, one off by 1e-5 is not") {
    write_trace(
        s / "sub",
        {{"depth",
          oj::array({rec(0, {frag(1, 2, 0.5 + 2e-7, 1, true), frag(2, 2, 0.5, 1, true)}),
                     rec(1, {frag(1, 2, 0.5, 0.5 + 2e-7, false), frag(2, 2, 0.5, 0.5, false)})})}});
    CHECK(compare(s).first == "");
    write_trace(
        s / "sub",
        {{"depth",
          oj::array({rec(0, {frag(1, 2, 0.5, 1, true), frag(2, 2, 0.50001, 1, true)}),
                     rec(1, {frag(1, 2, 0.5, 0.5, false), frag(2, 2, 0.5, 0.50001, false)})})}});
    CHECK(
        compare(s).first ==
        "depth: polygon 0, pixel (2, 2): z: expected 0.5, got 0.50001 (E18: z interpolated linearly in screen space)");
  }
}

TEST_CASE(
    "grade: cull reports the verdict against Np . V, and an edge-on polygon may go either way") {
  Scratch s("grade-cull");
  auto rec = [](double dot, const char* verdict) {
    return oj{{"polygon", 0},    {"P0", {0, 0, 2}}, {"Np", {0, 0, -1}},
              {"V", {0, 0, -2}}, {"Np_dot_V", dot}, {"verdict", verdict}};
  };
  write_trace(s / "ref", {{"cull", oj::array({rec(2, "visible")})}});
  write_trace(s / "sub", {{"cull", oj::array({rec(2, "culled")})}});
  SceneResult r = compare(s);
  CHECK(
      r.first ==
      "cull: polygon 0: expected verdict visible (Np . V = 2 > 0), got culled \u2014 your own Np . V = 2 is > 0, yet culled: E9's polygon is visible iff Np . V > 0");
  CHECK(check(r, "cull.normal").status == Status::Pass);
  // Np . V = 1e-12 with |Np| |V| = 2: within 1e-9 of edge-on, so either verdict is accepted.
  write_trace(s / "ref", {{"cull", oj::array({rec(1e-12, "visible")})}});
  write_trace(s / "sub", {{"cull", oj::array({rec(1e-12, "culled")})}});
  r = compare(s);
  CHECK(r.first == "");
  CHECK(r.notes.size() == 1);
}

TEST_CASE(
    "grade: a broken submission trace is a failing result that names the file, never a crash") {
  Scratch s("grade-broken");
  write_trace(s / "ref", {{"clip", oj::array({clip_record(0, 1.0 / 3)})}, {"screen", oj::array()}});
  write_trace(s / "sub", {{"clip", oj::array({clip_record(0, 1.0 / 3)})}, {"screen", oj::array()}});
  SUBCASE("malformed JSON") {
    write_file(s / "sub/04-clip.json", "{\"records\": [ {\"polygon\": 0, ");
    const SceneResult r = compare(s);
    // The text is 29 characters long: the key it lacks would start at column 30.
    CHECK(r.first.find(
              "clip: the submission's 04-clip.json is not valid JSON at line 1, column 30: ") == 0);
    CHECK(check(r, "clip.crossings").status == Status::Fail);
    CHECK(check(r, "screen.divide").status == Status::Skipped);  // nothing later is compared
  }
  SUBCASE("nested too deep") {
    write_file(s / "sub/04-clip.json",
               "{\"records\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
    CHECK(compare(s).first.find("nested deeper than 64 levels") != std::string::npos);
  }
  SUBCASE("the right keys with the wrong types") {
    write_file(
        s / "sub/04-clip.json",
        R"({"pipetrace_trace": 1, "stage": "clip", "records": [{"polygon": 0, "vertices": [0, 1, 2], "clip": "x", "planes": 7, "verdict": [1]}, 5, null]})");
    CHECK(
        compare(s).first ==
        "clip: polygon 0: clip: expected [[0, 0, 0.5, 1], [3, 0, 0.5, 1], [0, 1, 0.5, 1]], got \"x\" (clip coordinates, E10)");
  }
  SUBCASE("a symlink out of the folder") {
    write_file(s / "outside.json", R"({"pipetrace_trace": 1, "stage": "clip", "records": []})");
    fs::remove(s / "sub/04-clip.json");
    fs::create_symlink(s / "outside.json", s / "sub/04-clip.json");
    CHECK(compare(s).first.find("04-clip.json: is a symlink") != std::string::npos);
  }
  SUBCASE("a file larger than the grader reads") {
    FolderLimits small;
    small.max_json_bytes = 100;
    const SceneResult r =
        compare_traces(TraceFolder(s / "ref", "reference"),
                       TraceFolder(s / "sub", "submission", small), "hand", s.str());
    CHECK(r.first.find("more than the grader reads (100 bytes)") != std::string::npos);
  }
  SUBCASE("no trace.json: not a finished trace") {
    fs::remove(s / "sub/trace.json");
    const SceneResult r = grade_folders(s / "ref", s / "sub", s.str());
    CHECK(r.error.find("has no trace.json") != std::string::npos);
    CHECK(check(r, "cull.normal").status == Status::Fail);
  }
  SUBCASE("another scene") {
    oj m = read_json(s / "sub/trace.json");
    m["scene"] = {{"other", 1}};
    write_file(s / "sub/trace.json", m.dump());
    CHECK(compare(s).error.find("its \"scene\" differs from the reference's") != std::string::npos);
  }
}

// Issue 16: a part earns points only for what was compared. "Nothing of this kind" is read off
// the reference's trace alone; a part the reference exercises that the grader could not compare
// fails, saying why, and with one stage graded, a divergence before it costs that stage the scene.
TEST_CASE("grade: a part the grader could not compare scores nothing and says why") {
  Scratch s("grade-not-compared");
  auto cull = [](int p, const char* verdict) {
    return oj{{"polygon", p},    {"P0", {0, 0, 2}}, {"Np", {0, 0, -1}},
              {"V", {0, 0, -2}}, {"Np_dot_V", 2},   {"verdict", verdict}};
  };
  write_trace(s / "ref", {{"cull", oj::array({cull(0, "visible")})},
                          {"clip", oj::array({clip_record(0, 1.0 / 3)})}});
  write_trace(s / "sub", {{"cull", oj::array({cull(0, "visible")})},
                          {"clip", oj::array({clip_record(0, 1.0 / 3)})}});
  REQUIRE(compare(s).first == "");

  SUBCASE("the upstream file is not JSON") {
    write_file(s / "sub/03-cull.json", "not json");
    const SceneResult r = compare(s);
    // "not json": 'n' starts the literal null, and 'o' (line 1, column 2) ends it.
    CHECK(r.first.find(
              "cull: the submission's 03-cull.json is not valid JSON at line 1, column 2: ") == 0);
    const CheckResult& crossings = check(r, "clip.crossings");
    CHECK(crossings.status == Status::Fail);
    CHECK(crossings.exercised == 2);  // the reference's two crossings
    CHECK(
        crossings.message.find(
            "not compared: the submission's 03-cull.json is not valid JSON at line 1, column 2") ==
        0);
    // the reference has no trivial verdict: owed nothing
    CHECK(check(r, "clip.trivial").status == Status::Skipped);
    const Report rep = make_report({r}, Stage::Clip);
    // project 1, crossings 4, output 3 fail; trivial 1 and attributes 1 are not exercised: 2 of 10.
    CHECK(rep.score == doctest::Approx(2));
  }
  SUBCASE("every polygon diverged upstream") {
    write_trace(s / "sub", {{"cull", oj::array({cull(0, "culled")})},
                            {"clip", oj::array({clip_record(0, 1.0 / 3)})}});
    const SceneResult r = compare(s);
    CHECK(
        r.first ==
        "cull: polygon 0: expected verdict visible (Np . V = 2 > 0), got culled \u2014 your own Np . V = 2 is > 0, yet culled: E9's polygon is visible iff Np . V > 0");
    const CheckResult& crossings = check(r, "clip.crossings");
    CHECK(crossings.status == Status::Fail);
    CHECK(
        crossings.message ==
        "not compared: each of the reference's 2 items for it diverged in an earlier stage (first: " +
            r.first + ")");
    CHECK(make_report({r}, Stage::Clip).score == doctest::Approx(2));
  }
  SUBCASE(
      "graded on one stage, a divergence before it costs the scene, even where the stage compared something") {
    // Two polygons; polygon 1's cull verdict is tampered with, polygon 0 agrees everywhere: clip
    // compared polygon 0 and passed, yet its inputs did not all agree.
    write_trace(s / "ref",
                {{"cull", oj::array({cull(0, "visible"), cull(1, "visible")})},
                 {"clip", oj::array({clip_record(0, 1.0 / 3), clip_record(1, 1.0 / 3)})}});
    write_trace(s / "sub",
                {{"cull", oj::array({cull(0, "visible"), cull(1, "culled")})},
                 {"clip", oj::array({clip_record(0, 1.0 / 3), clip_record(1, 1.0 / 3)})}});
    const SceneResult r = compare(s);
    CHECK(check(r, "clip.crossings").status == Status::Pass);
    const Report rep = make_report({r}, Stage::Clip);
    CHECK(rep.score == doctest::Approx(2));
    CHECK(rep.tests[2].output.find(
              "not compared in full: the submission's trace diverged before the clip stage") !=
          std::string::npos);
    // Graded on every stage, the bug is counted once, where it starts: clip keeps its points.
    const Report all = make_report({r}, std::nullopt);
    for (const TestResult& t : all.tests)
      if (t.check.rfind("clip.", 0) == 0) CHECK(t.score == t.max_score);
  }
}

TEST_CASE(
    "grade: messages name the trace's files, never the grader's scratch folders, and a wrong type is a type error") {
  Scratch s("grade-messages");
  auto span = [](int y, oj first, oj last) {
    return oj{{"polygon", 0},   {"scanline", y}, {"xstart", 35.5}, {"xend", 38.5},
              {"first", first}, {"last", last},  {"z", {0.5, 0.5}}};
  };
  write_trace(s / "ref", {{"raster", oj::array({span(3, 35, 37)})}}, 64, 8);
  write_trace(s / "sub", {{"raster", oj::array({span(3, "35", "37")})}}, 64, 8);
  CHECK(
      compare(s).first ==
      "raster: scanline 3 of polygon 0: type error: \"first\" is \"35\" (JSON string), not a whole number");

  // A depth.exr that is not an image: read through the grader's private copy in its scratch
  // folder, yet reported as the submission's depth.exr.
  oj depth = oj{{"records", oj::array()}, {"final", {{"depth", "depth.exr"}}}};
  write_trace(s / "ref", {{"depth", depth}});
  write_trace(s / "sub", {{"depth", depth}});
  std::vector<float> z(64, 1.0f);
  write_depth_exr(s / "ref/depth.exr", 8, 8, z);
  write_file(s / "sub/depth.exr", "this is not an EXR file");
  const Scratch scratch("grade-messages-scratch");
  const SceneResult r = compare_traces(TraceFolder(s / "ref", "reference"),
                                       TraceFolder(s / "sub", "submission"), "hand", scratch.str());
  const CheckResult& buffer = check(r, "depth.buffer");
  CHECK(buffer.status == Status::Fail);
  CHECK(buffer.message.find("the submission's depth.exr: not an image") != std::string::npos);
  for (const CheckResult& c : r.checks) {
    CHECK(c.message.find(scratch.str()) == std::string::npos);
    CHECK(c.message.find(s.str()) == std::string::npos);
  }
}

TEST_CASE("grade: the rubric scores each part by the scenes that exercise it") {
  // Two clip scenes: the first agrees everywhere (crossings and output compared); in the second a
  // crossing's t is wrong, so crossings fails and output is not reached. clip.project and
  // clip.output are exercised by both, clip.trivial and clip.attributes by neither.
  Scratch s("grade-rubric");
  write_trace(s / "ref", {{"clip", oj::array({clip_record(4, 1.0 / 3)})}});
  write_trace(s / "sub", {{"clip", oj::array({clip_record(4, 2.0 / 3)})}});
  std::vector<SceneResult> scenes = {compare(s, "ref", "ref"), compare(s)};
  const Report r = make_report(scenes, Stage::Clip);
  // project 1 (2 of 2) + trivial 1 (not exercised: full) + crossings 4 * 1/2 + attributes 1
  // (not exercised) + output 3 * 1/2 = 1 + 1 + 2 + 1 + 1.5 = 6.5 of 10.
  CHECK(r.max_score == 10);
  CHECK(r.score == doctest::Approx(6.5));
  const oj gs = to_gradescope(r);
  REQUIRE(gs["tests"].size() == 5);
  for (const auto& t : gs["tests"]) {
    CHECK(t.contains("name"));
    CHECK(t.contains("output"));
    CHECK(t["visibility"] == "visible");
  }
  CHECK(gs["tests"][2]["status"] == "failed");
  CHECK(gs["tests"][2]["score"] == doctest::Approx(2));
  const std::string xml = to_junit(r);
  CHECK(xml.find("<testsuites name=\"pipetrace grade\" tests=\"10\" failures=\"2\"") !=
        std::string::npos);
  CHECK(to_text(r).find("score: 6.5 / 10") != std::string::npos);
}

namespace {

// A one-triangle scene (the reference traces it in-process), and a "submission binary" that is
// a shell script with `body`, graded on it.
SceneResult grade_script(const Scratch& s, const std::string& name, const std::string& body,
                         double timeout = 60) {
  fs::create_directories(s / "scenes");
  write_file(s / "scenes/one.json", R"({"pipetrace": 1, "image": {"width": 8, "height": 8},
    "objects": [{"vertices": [[-1, -1, 3], [0, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2]]}]})");
  const std::string path = s / name;
  write_file(path, "#!/bin/sh\n" + body + "\n");
  ::chmod(path.c_str(), 0755);
  BinaryOptions o;
  o.scenes = s / "scenes", o.binary = path, o.timeout = timeout, o.work = s.str();
  const auto r = grade_binary(o);
  REQUIRE(r.size() == 1);
  return r[0];
}

}  // namespace

TEST_CASE(
    "grade: the real pipetrace, run as a submission binary, agrees with the reference in every stage") {
  Scratch s("grade-binary-good");
  const SceneResult r = grade_script(s, "good.sh", "exec " + quote(kBinary) + " \"$@\"");
  CHECK(r.first == "");
  CHECK(check(r, "raster.coverage").status == Status::Pass);
  CHECK(check(r, "shade.colour").status == Status::Pass);
}

TEST_CASE(
    "grade: a submission binary that crashes, hangs, writes garbage or floods its output gets a failing result") {
  Scratch s("grade-binary");
  SceneResult r = grade_script(s, "crash.sh", "echo boom before the crash; kill -SEGV $$");
  CHECK(r.error.find("crashed with signal 11") != std::string::npos);
  CHECK(r.output.find("boom before the crash") != std::string::npos);
  // A hang is stopped at the timeout, with the processes it started.
  const auto t0 = std::chrono::steady_clock::now();
  r = grade_script(s, "hang.sh", "sleep 30 & sleep 30", 0.3);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 5);
  CHECK(r.error == "the submission did not finish within 0.3 s and was stopped");
  // Garbage in trace.json (not even UTF-8), exit 0.
  r = grade_script(s, "garbage.sh",
                   "mkdir -p \"$4\"; printf 'garbage\\377' > \"$4/trace.json\"; echo \"$@\"");
  CHECK(r.first.find("the submission's trace.json is not valid JSON at line") != std::string::npos);
  CHECK_NOTHROW(to_json(make_report({r}, std::nullopt)).dump());
  // A flood of output, bounded.
  r = grade_script(s, "flood.sh", "yes 'flood' | head -c 1000000; exit 3");
  CHECK(r.error.find("exited with code 3") != std::string::npos);
  CHECK(r.output.size() < 9000);
  CHECK(r.output.find("[... cut") != std::string::npos);
  // Its trace.json a symlink out of its folder.
  r = grade_script(s, "link.sh", "mkdir -p \"$4\"; ln -s /etc/passwd \"$4/trace.json\"");
  CHECK(r.error.find("no finished trace") != std::string::npos);
}

// A student's stage runs inside the traced process, so it can write any file of the trace: here
// the build traces correctly, then spoils the cull stage's file before the clip stage is graded.
TEST_CASE(
    "grade: a submitted build that writes a broken upstream file earns nothing for the stage after it") {
  Scratch s("grade-binary-upstream");
  const SceneResult r = grade_script(
      s, "spoil.sh",
      "" + quote(kBinary) + " \"$@\" || exit $?\necho 'not json' > \"$4/03-cull.json\"");
  CHECK(r.first.find("cull: the submission's 03-cull.json is not valid JSON at line 1, column 2") ==
        0);
  CHECK(check(r, "clip.project").status == Status::Fail);
  CHECK(check(r, "clip.project")
            .message.find("not compared: the submission's 03-cull.json is not valid JSON") == 0);
  // The triangle lies inside the view (x, y within +-1/3 of ze = 3 against h / D = 1): trivially
  // accepted, so the reference owes clip.project, clip.trivial and clip.output (1 + 1 + 3), and
  // nothing for crossings and their attributes (4 + 1, full marks for want of a case).
  CHECK(check(r, "clip.crossings").status == Status::Skipped);
  const Report rep = make_report({r}, Stage::Clip);
  CHECK(rep.score == doctest::Approx(5));
}

TEST_CASE("grade: hidden scenes go by neutral names and show no numbers, records or output") {
  Scratch s("grade-hidden");
  const std::string triangle = R"({"pipetrace": 1, "image": {"width": 8, "height": 8},
    "objects": [{"vertices": [[-1, -1, 3], [0, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2]]}]})";
  fs::create_directories(s / "visible");
  fs::create_directories(s / "hidden");
  write_file(s / "visible/lesson.json", triangle);
  write_file(s / "hidden/hard-425242.json", triangle);
  // Where a grader running as root wants them: in a folder only root may enter. The build notes
  // what it was given in a file every user may write (it runs as nobody there).
  ::chmod((s / "hidden").c_str(), 0700);
  write_file(s / "args.txt", "");
  ::chmod((s / "args.txt").c_str(), 0666);
  // The build traces correctly, prints the scene it was given, notes its path, then turns the
  // cull verdict round: a divergence with numbers (Np . V) in it.
  const std::string script = s / "leak.sh";
  write_file(
      script,
      "#!/bin/sh\n" + quote(kBinary) + " \"$@\" || exit $?\necho \"$2\" >> " +
          quote(s / "args.txt") +
          "\necho SCENE; cat \"$2\"\nsed -i 's/\"visible\"/\"culled\"/' \"$4/03-cull.json\"\n");
  ::chmod(script.c_str(), 0755);
  BinaryOptions o;
  o.scenes = s / "visible", o.hidden = s / "hidden", o.binary = script, o.work = s.str();
  std::vector<SceneResult> r = grade_binary(o);
  REQUIRE(r.size() == 2);
  CHECK(r[0].name == "lesson");
  CHECK(r[0].first.find("cull: polygon 0: expected verdict visible (Np . V = ") == 0);
  CHECK(r[1].name == "hidden-1");
  CHECK(r[1].first == "cull: cull.verdict diverges (a hidden scene: its details are not shown)");
  CHECK(r[1].output.empty());
  for (const CheckResult& c : r[1].checks) CHECK(c.message.find("Np") == std::string::npos);
  const std::string args = slurp(s / "args.txt");
  CHECK(args.find("425242") == std::string::npos);
  CHECK(args.find("/hidden-1.json\n") != std::string::npos);
  const std::string report = to_text(make_report(r, Stage::Cull));
  CHECK(report.find("425242") == std::string::npos);
  // the visible scene's output is shown only where it failed outright
  CHECK(report.find("SCENE") == std::string::npos);
  // The instructor may show them.
  o.show_hidden = true;
  r = grade_binary(o);
  CHECK(r[1].first.find("cull: polygon 0: expected verdict visible (Np . V = ") == 0);
}

TEST_CASE(
    "gen: the same seed makes the same scene, every difficulty loads, hard has its hard cases") {
  // std::mt19937_64's 10000th output from the default seed is fixed by the C++ standard
  // ([rand.predef]): the generator's portability rests on it.
  std::mt19937_64 e;
  e.discard(9999);
  CHECK(e() == 9981545732273789042ull);
  CHECK(scene_text(7, Difficulty::Hard) == scene_text(7, Difficulty::Hard));
  CHECK(scene_text(7, Difficulty::Hard) != scene_text(8, Difficulty::Hard));
  for (Difficulty d : {Difficulty::Easy, Difficulty::Medium, Difficulty::Hard})
    for (uint64_t seed = 0; seed < 12; ++seed) {
      const Scene scene = parse_scene(scene_text(seed, d), "gen.json", ".");  // throws if refused
      CHECK(scene.objects.size() >= 3);
    }
  const auto names = [](uint64_t seed) {
    const oj scene = generate_scene(seed, Difficulty::Hard);
    std::set<std::string> n;
    for (const auto& o : scene["objects"]) {
      const std::string name = o["name"];
      n.insert(name.substr(0, name.rfind('-')));
    }
    return n;
  };
  for (uint64_t seed : {1, 2, 3})
    for (const std::string piece : {"behind-eye", "near-plane", "aligned-left", "aligned-right",
                                    "duplicate-first", "duplicate-second"})
      CHECK_MESSAGE(names(seed).count(piece), "hard seed " << seed << " lacks " << piece);
}

TEST_CASE(
    "gen: a hard scene's aligned quads put their edges exactly on pixel centres after snapping") {
  // E10, E14, E15 by hand for a corner the generator placed at pixel centre (i + 1/2, j + 1/2):
  // px = (xe D / (a h ze) + 1) W / 2 with a = W / H; snapped to 1/256 pixel it is 256 i + 128.
  const oj scene = generate_scene(3, Difficulty::Hard);
  const double W = scene["image"]["width"], H = scene["image"]["height"], D = scene["camera"]["D"],
               h = scene["camera"]["h"];
  int corners = 0;
  for (const auto& o : scene["objects"]) {
    if (o["name"].get<std::string>().rfind("aligned", 0) != 0) continue;
    for (const auto& v : o["vertices"]) {
      const double xe = v[0], ye = v[1], ze = v[2];
      const double px = (xe * D / (W / H * h * ze) + 1) * W / 2,
                   py = (1 - ye * D / (h * ze)) * H / 2;
      const long sx = std::lround(px * 256), sy = std::lround(py * 256);
      CHECK(sx % 256 == 128);
      CHECK(sy % 256 == 128);
      ++corners;
    }
  }
  CHECK(corners == 8);
}

TEST_CASE(
    "grade: the assignments' READMEs state the rubric's points and the grader's tolerances as the code has them") {
  const std::string dir = std::string(PIPETRACE_SOURCE_DIR) + "/lessons/assignments/";
  for (Stage s :
       {Stage::Cull, Stage::Clip, Stage::Screen, Stage::Raster, Stage::Depth, Stage::Shade}) {
    const std::string readme = slurp(dir + stage_name(s) + "/README.md");
    REQUIRE_MESSAGE(!readme.empty(), stage_name(s) << "/README.md is missing");
    double total = 0;
    for (const RubricItem& item : rubric(s)) {
      // The table row naming the check ends with its points: "| `clip.crossings` | ... | 4 |".
      const size_t at = readme.find(std::string("| `") + item.check + "` |");
      REQUIRE_MESSAGE(at != std::string::npos, stage_name(s)
                                                   << "/README.md has no row for " << item.check);
      const std::string row = readme.substr(at, readme.find('\n', at) - at);
      CHECK_MESSAGE(row.size() >= 4, row);
      char points[16];
      std::snprintf(points, sizeof points, "| %g |", item.points);
      CHECK_MESSAGE(row.substr(row.rfind("| ", row.size() - 3)) == points, stage_name(s)
                                                                               << ": " << row);
      total += item.points;
    }
    CHECK(total == 10);
  }
  CHECK(slurp(dir + "README.md").find("```\n" + tolerances_text() + "```") != std::string::npos);
}

TEST_CASE(
    "grade: a course config's tolerance flips a check next to the boundary, and only while it is in force") {
  // The submission's first crossing has t = 1/3 + 5e-9, so its new vertex's x = 3t is off by
  // 1.5e-8. The default geometry tolerance on t is 1e-9 + 1e-9 * 1/3 = 1.33e-9 < 5e-9: it diverges.
  // With "geometry": {"abs": 2e-8, "rel": 0} both 5e-9 and 1.5e-8 are within: it agrees.
  Scratch s("grade-tolerance-config");
  write_trace(s / "ref", {{"clip", oj::array({clip_record(4, 1.0 / 3)})}});
  write_trace(s / "sub", {{"clip", oj::array({clip_record(4, 1.0 / 3 + 5e-9)})}});
  CHECK(check(compare(s), "clip.crossings").status == Status::Fail);
  const Course course = parse_course(R"({"pipetrace_course": 1, "assignments": {"clip": {
      "parts": {"clip.crossings": {"points": 4}}, "tolerances": {"geometry": {"abs": 2e-8, "rel": 0}}}}})",
                                     "course.json", ".");
  const Assignment& clip = assignment_of(course, Stage::Clip);
  const SceneResult loose =
      compare_traces(TraceFolder(s / "ref", "reference"), TraceFolder(s / "sub", "submission"),
                     "hand", s.str(), clip.tolerances);
  CHECK(check(loose, "clip.crossings").status == Status::Pass);
  CHECK(check(loose, "clip.output").status == Status::Pass);
  // 2e-8 is not enough for a t off by 3e-8.
  write_trace(s / "far", {{"clip", oj::array({clip_record(4, 1.0 / 3 + 3e-8)})}});
  CHECK(
      check(compare_traces(TraceFolder(s / "ref", "reference"),
                           TraceFolder(s / "far", "submission"), "hand", s.str(), clip.tolerances),
            "clip.crossings")
          .status == Status::Fail);
  // The defaults are back once that comparison is over.
  CHECK(check(compare(s), "clip.crossings").status == Status::Fail);
  // The report states the tolerance in force and the default it replaced.
  const std::string text = to_text(make_report({loose}, Stage::Clip, course));
  CHECK(text.find("|got - expected| <= 2e-08 (rounding only") != std::string::npos);
  CHECK(
      text.find(
          "[the course config's \"geometry\"; the default is |got - expected| <= 1e-09 + 1e-09 |expected|]") !=
      std::string::npos);
}
