// `pipetrace trace --batch` and `grade --batch` (issue 16): one run of the submitted build for
// every scene, the same traces as one run per scene, and a scene it crashes on costs only that
// scene.
#include <doctest/doctest.h>
#include <sys/stat.h>

#include <fstream>

#include "cli_helpers.h"
#include "grade/gen.h"
#include "grade/run.h"
#include "scene/load.h"

using namespace pt::grade;

namespace {

void put(const std::string& path, const std::string& text, mode_t mode = 0644) {
  std::ofstream(path, std::ios::binary) << text;
  ::chmod(path.c_str(), mode);
}

// Every file of `dir`, by its path inside it, with its bytes.
std::map<std::string, std::string> files_of(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = slurp(e.path().string());
  return out;
}

}  // namespace

TEST_CASE("grade: trace --batch writes the same traces as one trace per scene") {
  Scratch s("grade-batch-same");
  // A lesson scene with a mesh beside it, a generated one and a one-triangle scene of its own size.
  const std::string gouraud = std::string(PIPETRACE_SOURCE_DIR) + "/lessons/09-gouraud/scene.json";
  put(s / "medium.json", scene_text(7, Difficulty::Medium));
  put(s / "small.json", R"({"pipetrace": 1, "image": {"width": 5, "height": 3},
    "objects": [{"vertices": [[-1, -1, 3], [0, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2]]}]})");
  const std::vector<std::string> scenes = {gouraud, s / "medium.json", s / "small.json"};
  std::string list;
  for (size_t k = 0; k < scenes.size(); ++k) {
    list += scenes[k] + "\t" + s / ("batch-" + std::to_string(k)) + "\n";
    const pt::Scene scene = pt::load_scene(scenes[k]);
    const Run one =
        pipetrace("trace " + quote(scenes[k]) + " -o " + quote(s / ("one-" + std::to_string(k))) +
                      " --full-plan --window 0,0," + std::to_string(scene.width) + "," +
                      std::to_string(scene.height) + " --snapshot-every 0 --no-pictures",
                  s);
    REQUIRE_MESSAGE(one.code == 0, one.err);
  }
  put(s / "list.txt", list);
  const Run batch = pipetrace("trace --batch " + quote(s / "list.txt") +
                                  " --full-plan --window all --snapshot-every 0 --no-pictures",
                              s);
  REQUIRE_MESSAGE(batch.code == 0, batch.err);
  CHECK(batch.out.find("batch: 3 of 3 scenes traced") != std::string::npos);
  for (size_t k = 0; k < scenes.size(); ++k) {
    const auto one = files_of(s / ("one-" + std::to_string(k))),
               many = files_of(s / ("batch-" + std::to_string(k)));
    CHECK(one.count("trace.json") == 1);
    CHECK(one.size() > 8);  // trace.json, 8 stage files, the frame's images
    CHECK_MESSAGE(one == many, "scene " << scenes[k]);
  }
  // A line that is not SCENE<TAB>OUTDIR is refused, naming the file and line.
  put(s / "bad.txt", scenes[2] + " " + s / "x\n");
  const Run bad = pipetrace("trace --batch " + quote(s / "bad.txt"), s);
  CHECK(bad.code == 1);
  CHECK(bad.err.find("bad.txt, line 1: expected SCENE<TAB>OUTDIR") != std::string::npos);
}

TEST_CASE(
    "grade: --batch runs the submitted build once, and a scene it crashes on costs only that scene") {
  Scratch s("grade-batch-crash");
  fs::create_directories(s / "scenes");
  const std::string triangle = R"({"pipetrace": 1, "image": {"width": 8, "height": 8},
    "objects": [{"vertices": [[-1, -1, 3], [0, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2]]}]})";
  for (const char* name : {"a-good", "b-bad", "c-good"})
    put(s / ("scenes/" + std::string(name) + ".json"), triangle);
  fs::create_directories(s / "open");
  ::chmod((s / "open").c_str(), 0777);
  put(s / "open/calls.txt", "", 0666);
  // A build that crashes on b-bad: in a batch it traces the scenes before it, then crashes; alone,
  // it crashes on it.
  const std::string script = s / "crashes-on-b.sh";
  put(script,
      "#!/bin/sh\necho \"$2\" >> " + quote(s / "open/calls.txt") +
          "\nif [ \"$2\" = --batch ]; then\n  list=$3; shift 3\n  sed '/b-bad/,$d' \"$list\" > before-b.txt\n  " +
          quote(kBinary) +
          " trace --batch before-b.txt \"$@\"\n  kill -SEGV $$\nfi\ncase \"$2\" in *b-bad.json) kill -SEGV $$ ;; esac\nexec " +
          quote(kBinary) + " \"$@\"\n",
      0755);
  BinaryOptions o;
  o.scenes = s / "scenes", o.binary = script, o.work = s.str(), o.batch = true;
  const auto r = grade_binary(o);
  REQUIRE(r.size() == 3);
  CHECK(r[0].first == "");
  CHECK(r[1].error.find("crashed with signal 11") != std::string::npos);
  CHECK(r[2].first == "");
  // One batch, then b-bad and c-good (no trace from the batch) again alone; a-good not again.
  std::istringstream calls(slurp(s / "open/calls.txt"));
  std::vector<std::string> got;
  for (std::string line; std::getline(calls, line);)
    got.push_back(fs::path(line).filename().string());
  CHECK(got == std::vector<std::string>{"--batch", "b-bad.json", "c-good.json"});
}

TEST_CASE(
    "grade: --batch traces the hidden scenes in a batch of their own, after every visible scene is done") {
  Scratch s("grade-batch-hidden");
  fs::create_directories(s / "scenes");
  fs::create_directories(s / "hidden");
  ::chmod((s / "hidden").c_str(), 0700);
  const std::string triangle = R"({"pipetrace": 1, "image": {"width": 8, "height": 8},
    "objects": [{"vertices": [[-1, -1, 3], [0, 1, 3], [1, -1, 3]], "faces": [[0, 1, 2]]}]})";
  for (const char* name : {"scenes/a.json", "scenes/b.json", "hidden/h1.json", "hidden/h2.json"})
    put(s / name, triangle);
  fs::create_directories(s / "open");
  ::chmod((s / "open").c_str(), 0777);
  put(s / "open/calls.txt", "", 0666);
  // Each run logs the scenes it was given (a batch: its list's scene names).
  const std::string script = s / "logs.sh";
  put(script,
      "#!/bin/sh\nif [ \"$2\" = --batch ]; then\n  names=$(cut -f1 \"$3\" | xargs -n1 basename | tr '\\n' ' ')\n  echo \"batch: $names\" >> " +
          quote(s / "open/calls.txt") + "\nfi\nexec " + quote(kBinary) + " \"$@\"\n",
      0755);
  BinaryOptions o;
  o.scenes = s / "scenes", o.hidden = s / "hidden", o.binary = script, o.work = s.str(),
  o.batch = true;
  const auto r = grade_binary(o);
  REQUIRE(r.size() == 4);
  for (const SceneResult& x : r) CHECK(x.first == "");
  CHECK(r[2].hidden);
  CHECK(slurp(s / "open/calls.txt") ==
        "batch: a.json b.json \nbatch: hidden-1.json hidden-2.json \n");
}
