// The layers of src/ (issue 18): the README's layers block lists the folders top to bottom, and
// a folder may include only its own headers and those of the layers below it. This test reads
// that block and every quoted #include in src/, and reports each include that points up or
// sideways, each include that names no file, each folder left out of the block, and any cycle
// of folders. It is checked on a small tree made here (where it must find what was planted)
// before it is run on pipetrace's own.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "scratch.h"

namespace fs = std::filesystem;

namespace {

constexpr const char* kBegin = "<!-- layers: top to bottom -->";
constexpr const char* kEnd = "<!-- end of layers -->";

// Folder -> its layer, 0 the bottom. Each line of the block is "folder folder ... | what".
std::map<std::string, int> read_layers(const fs::path& readme) {
  std::ifstream in(readme);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t a = text.find(kBegin), b = text.find(kEnd);
  REQUIRE_MESSAGE((a != std::string::npos && b != std::string::npos && a < b),
                  readme.string() << " has no layers block");
  std::vector<std::vector<std::string>> rows;  // top first
  std::istringstream block(text.substr(a, b - a));
  for (std::string line; std::getline(block, line);) {
    const size_t bar = line.find('|');
    if (bar == std::string::npos) continue;  // the marker and the ``` fences
    std::istringstream words(line.substr(0, bar));
    rows.emplace_back();
    for (std::string w; words >> w;) rows.back().push_back(w);
  }
  std::map<std::string, int> level;
  for (size_t k = 0; k < rows.size(); ++k)
    for (const std::string& f : rows[k]) {
      CHECK_MESSAGE(!level.count(f), f << " is in two layers");
      level[f] = int(rows.size() - 1 - k);
    }
  return level;
}

struct Include {
  std::string from;  // src-relative file, "pipeline/clip.cpp"
  std::string path;  // as written, "base/boundaries.h"
};

std::vector<Include> quoted_includes(const fs::path& src) {
  static const std::regex quoted(R"re(^\s*#\s*include\s*"([^"]+)")re");
  std::vector<Include> out;
  for (const auto& e : fs::recursive_directory_iterator(src)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
    std::ifstream in(e.path());
    std::smatch m;
    for (std::string line; std::getline(in, line);)
      if (std::regex_search(line, m, quoted))
        out.push_back({fs::relative(e.path(), src).generic_string(), m[1]});
  }
  return out;
}

std::string folder_of(const std::string& rel) { return rel.substr(0, rel.find('/')); }

// A cycle among the folders, as "a -> b -> a", or "" if there is none.
std::string folder_cycle(const std::map<std::string, std::set<std::string>>& edges) {
  std::map<std::string, int> state;  // 1: on the path, 2: done
  std::vector<std::string> path;
  std::string found;
  std::function<void(const std::string&)> visit = [&](const std::string& f) {
    state[f] = 1, path.push_back(f);
    if (auto it = edges.find(f); it != edges.end())
      for (const std::string& g : it->second) {
        if (!found.empty()) break;
        if (state[g] == 1) {
          for (auto p = std::find(path.begin(), path.end(), g); p != path.end(); ++p)
            found += *p + " -> ";
          found += g;
        } else if (state[g] == 0) {
          visit(g);
        }
      }
    state[f] = 2, path.pop_back();
  };
  for (const auto& [f, _] : edges)
    if (found.empty() && state[f] == 0) visit(f);
  return found;
}

// Everything wrong with src/'s includes against the layers, one line each.
std::vector<std::string> layer_problems(const fs::path& src,
                                        const std::map<std::string, int>& level) {
  std::vector<std::string> problems;
  std::set<std::string> folders;
  for (const auto& e : fs::directory_iterator(src))
    if (e.is_directory()) folders.insert(e.path().filename().string());
  for (const std::string& f : folders)
    if (!level.count(f))
      problems.push_back("src/" + f + " is in no layer: add it to the README's layers block");
  for (const auto& [f, _] : level)
    if (!folders.count(f))
      problems.push_back("the layers block names " + f + ", which is not a folder of src/");
  std::map<std::string, std::set<std::string>> edges;
  for (const Include& inc : quoted_includes(src)) {
    const std::string from = folder_of(inc.from),
                      where = "src/" + inc.from + ": #include \"" + inc.path + "\"";
    const bool nested = inc.path.find('/') != std::string::npos;
    if (!fs::exists(nested ? src / inc.path : src / from / inc.path)) {
      problems.push_back(where + " names no file of src/ (write the folder: \"" + from + "/...\")");
      continue;
    }
    const std::string to = nested ? folder_of(inc.path) : from;
    if (to == from) continue;
    edges[from].insert(to);
    if (!level.count(from) || !level.count(to)) continue;  // reported above
    if (level.at(to) > level.at(from))
      problems.push_back(where + " points up, from " + from + " to " + to);
    if (level.at(to) == level.at(from))
      problems.push_back(where + " points sideways, between " + from + " and " + to +
                         " (one layer)");
  }
  if (const std::string c = folder_cycle(edges); !c.empty())
    problems.push_back("a cycle of folders: " + c);
  return problems;
}

bool has(const std::vector<std::string>& problems, const std::string& part) {
  for (const std::string& p : problems)
    if (p.find(part) != std::string::npos) return true;
  return false;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

}  // namespace

TEST_CASE(
    "layers: the checker finds an upward include, a sideways one, a cycle, a missing file and a folder in no layer") {
  Scratch s("layers");
  write(
      s.dir / "README.md",
      std::string(kBegin) + "\n```\ntop     | a\nleft  right | b\nbottom | c\n```\n" + kEnd + "\n");
  const fs::path src = s.dir / "src";
  write(src / "top/t.h", "#include \"left/l.h\"\n#include \"bottom/b.h\"\n");  // down: allowed
  write(src / "left/l.h", "#include \"right/r.h\"\n#include \"bottom/b.h\"\n");
  write(src / "right/r.h", "// nothing\n");
  write(src / "bottom/b.h", "#include \"b2.h\"\n");  // its own folder, by its own name
  write(src / "bottom/b2.h", "// nothing\n");
  const auto level = read_layers(s.dir / "README.md");
  CHECK(level.at("top") == 2);
  CHECK(level.at("left") == 1);
  CHECK(level.at("right") == 1);
  CHECK(level.at("bottom") == 0);
  const std::vector<std::string> clean = layer_problems(src, level);
  CHECK_MESSAGE(clean.size() == 1, clean.size());  // only the sideways include left -> right
  CHECK(has(clean, "src/left/l.h: #include \"right/r.h\" points sideways, between left and right"));

  write(src / "bottom/up.cpp", "#include \"top/t.h\"\n#include \"bottom/gone.h\"\n");
  write(src / "extra/e.h", "// nothing\n");
  const std::vector<std::string> bad = layer_problems(src, level);
  CHECK(has(bad, "src/bottom/up.cpp: #include \"top/t.h\" points up, from bottom to top"));
  CHECK(has(bad, "src/bottom/up.cpp: #include \"bottom/gone.h\" names no file of src/"));
  CHECK(has(bad, "src/extra is in no layer"));
  CHECK(has(bad, "a cycle of folders: bottom -> top -> bottom"));
}

TEST_CASE(
    "layers: every include in src/ points down the README's layers, and no folders form a cycle") {
  const fs::path root = PIPETRACE_SOURCE_DIR;
  const auto level = read_layers(root / "README.md");
  CHECK(level.at("base") == 0);
  CHECK(level.at("cli") > level.at("pipeline"));
  CHECK(level.at("report") > level.at("pipeline"));
  CHECK(level.at("trace") < level.at("pipeline"));
  for (const std::string& p : layer_problems(root / "src", level)) FAIL_CHECK(p);
}

namespace {

// Each line of the files in `dir` (not below it) that writes JSON or trace records: an include
// of the JSON library or of the recorder, or a use of ojson or StageLog. Issue 18: a stage
// computes and fills its witness; records/ writes its records.
std::vector<std::string> json_lines(const fs::path& dir) {
  static const std::regex writes(
      R"re(#\s*include\s*[<"](nlohmann/|base/json\.h|trace/recorder\.h)|\bojson\b|\bStageLog\b)re");
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".h" && ext != ".cpp")) continue;
    std::ifstream in(e.path());
    int n = 0;
    for (std::string line; std::getline(in, line);)
      if (++n, std::regex_search(line, writes))
        out.push_back(e.path().filename().string() + ":" + std::to_string(n) + ": " + line);
  }
  return out;
}

}  // namespace

TEST_CASE(
    "layers: the JSON checker finds the JSON library, the recorder, ojson and StageLog, and nothing in plain code") {
  Scratch s("layers-json");
  write(s.dir / "a.cpp", "#include <nlohmann/json.hpp>\nint x;\n");
  write(s.dir / "b.h", "#include \"trace/recorder.h\"\n");
  write(s.dir / "c.cpp", "void f(StageLog* log);\nojson j;\n");
  write(s.dir / "d.cpp",
        "#include \"base/jsonish.h\"\n// a plain ojsonic word, and a StageLogger\n");
  const std::vector<std::string> found = json_lines(s.dir);
  CHECK_MESSAGE(found.size() == 4, found.size());
  CHECK(has(found, "a.cpp:1: #include <nlohmann/json.hpp>"));
  CHECK(has(found, "b.h:1:"));
  CHECK(has(found, "c.cpp:1: void f(StageLog* log);"));
  CHECK(has(found, "c.cpp:2: ojson j;"));
}

TEST_CASE(
    "layers: no stage in src/pipeline and no assignment starter writes JSON or a trace record") {
  const fs::path root = PIPETRACE_SOURCE_DIR;
  for (const std::string& p : json_lines(root / "src/pipeline")) FAIL_CHECK("src/pipeline/" << p);
  for (const char* stage : {"cull", "clip", "screen", "raster", "depth", "shade"})
    for (const std::string& p : json_lines(root / "lessons/assignments" / stage))
      FAIL_CHECK("lessons/assignments/" << stage << "/" << p);
}
