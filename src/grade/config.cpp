#include "grade/config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "grade/run.h"
#include "scene/scene.h"

namespace pt::grade {
namespace {

namespace fs = std::filesystem;

// "assignments.clip" + "clip.crossings" -> assignments.clip.parts["clip.crossings"]: a key that is
// not a plain word is quoted, so the path reads back unambiguously.
std::string child_path(const std::string& path, const std::string& key) {
  bool word = !key.empty() && !std::isdigit(static_cast<unsigned char>(key[0]));
  for (char c : key) word &= std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  if (!word) return path + "[" + ojson(key).dump() + "]";
  return path.empty() ? key : path + "." + key;
}

std::string shown(const ojson& j) {
  if (j.is_object()) return "an object";
  if (j.is_array()) return "an array";
  const std::string s = j.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// A value of the config with its JSON path, so that every complaint says where.
class Node {
 public:
  Node(const ojson& j, std::string path, const std::string& file)
      : j_(j), path_(std::move(path)), file_(file) {}
  const ojson& json() const { return j_; }
  const std::string& path() const { return path_; }
  std::string where() const { return file_ + ": " + (path_.empty() ? "(top level)" : path_); }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(where() + ": " + what); }
  bool has(const std::string& key) const { return j_.contains(key); }
  Node operator[](const std::string& key) const {
    return Node(j_.at(key), child_path(path_, key), file_);
  }
  Node at(size_t i) const { return Node(j_.at(i), path_ + "[" + std::to_string(i) + "]", file_); }

  void object() const {
    if (!j_.is_object()) fail("expected an object { ... }, got " + shown(j_));
  }
  // An object whose every key is one of `keys`: a typo is named, never ignored.
  void object(std::initializer_list<const char*> keys) const {
    object();
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool known = false;
      for (const char* k : keys) known |= it.key() == k;
      if (known) continue;
      std::vector<std::string> list(keys.begin(), keys.end());
      (*this)[it.key()].fail("unknown key; the keys here are " + joined(list) +
                             " (lessons/assignments/README.md, \"The course config\")");
    }
  }
  void array() const {
    if (!j_.is_array()) fail("expected an array [ ... ], got " + shown(j_));
  }
  double non_negative() const {
    if (!j_.is_number() || !std::isfinite(j_.get<double>()) || j_.get<double>() < 0)
      fail("expected a number >= 0, got " + shown(j_));
    return j_.get<double>();
  }
  int64_t whole(int64_t lo, int64_t hi) const {
    const double v = j_.is_number() ? j_.get<double>() : NAN;
    if (!(v == std::floor(v) && v >= double(lo) && v <= double(hi)))
      fail("expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) +
           ", got " + shown(j_));
    return j_.is_number_unsigned() ? int64_t(j_.get<uint64_t>()) : int64_t(v);
  }
  // One of `names` (the enum values in that order): its index.
  size_t choice(const std::vector<std::string>& names) const {
    for (size_t k = 0; k < names.size(); ++k)
      if (j_.is_string() && j_.get<std::string>() == names[k]) return k;
    std::vector<std::string> quoted;
    for (const std::string& n : names) quoted.push_back("\"" + n + "\"");
    fail("expected one of " + joined(quoted) + ", got " + shown(j_));
  }
  std::string string() const {
    if (!j_.is_string() || j_.get<std::string>().empty())
      fail("expected a non-empty string, got " + shown(j_));
    return j_.get<std::string>();
  }

 private:
  const ojson& j_;
  std::string path_;
  const std::string& file_;
};

std::vector<fs::path> list_scenes_or_none(const fs::path& dir) {
  try {
    return list_scenes(dir.string(), dir.string());
  } catch (const InputError&) {
    return {};
  }
}

const std::vector<std::string> kCredits = {"fraction", "all_or_nothing"};
const std::vector<std::string> kVisibilities = {"visible", "after_due_date", "after_published",
                                                "hidden"};
const std::vector<std::string> kUnexercised = {"refuse", "full_marks"};
const std::vector<Stage> kAssignments = {Stage::Cull,   Stage::Clip,  Stage::Screen,
                                         Stage::Raster, Stage::Depth, Stage::Shade};

std::vector<std::string> checks_of(Stage s) {
  std::vector<std::string> ids;
  for (const CheckInfo& c : all_checks())
    if (c.stage == s) ids.push_back(c.id);
  return ids;
}

RubricItem part(const Node& n, const std::string& check, Stage s) {
  const CheckInfo* info = find_check(check);
  if (!info || info->stage != s)
    n.fail(std::string(info ? "a part of the " + std::string(stage_name(info->stage)) +
                                  " assignment, not of " + stage_name(s)
                            : "no such part") +
           "; the parts of " + stage_name(s) + " are " + joined(checks_of(s)));
  n.object({"points", "partial_credit"});
  if (!n.has("points")) n.fail("expected \"points\": a number >= 0");
  const double points = n["points"].non_negative();
  if (points > 1000)
    n["points"].fail("expected at most 1000 points, got " + std::to_string(points));
  RubricItem item{check, points, Credit::Fraction};
  if (n.has("partial_credit")) item.credit = Credit(n["partial_credit"].choice(kCredits));
  return item;
}

Generator generator(const Node& n) {
  n.object({"seed", "count", "difficulty"});
  if (!n.has("seed") || !n.has("difficulty"))
    n.fail(
        "expected { \"seed\": N, \"count\": K, \"difficulty\": \"easy\", \"medium\" or \"hard\" } (count may be left out: 1)");
  Generator g;
  g.seed = uint64_t(n["seed"].whole(0, int64_t(1) << 53));
  if (n.has("count")) g.count = int(n["count"].whole(1, 1000));
  g.difficulty = Difficulty(n["difficulty"].choice({"easy", "medium", "hard"}));
  return g;
}

// Two generators of one difficulty whose seeds overlap would grade the same scene twice.
bool overlap(const Generator& a, const Generator& b) {
  return a.difficulty == b.difficulty && a.seed < b.seed + uint64_t(b.count) &&
         b.seed < a.seed + uint64_t(a.count);
}

void refuse_overlap(const Node& list, const std::vector<Generator>& gens) {
  for (size_t a = 0; a < gens.size(); ++a)
    for (size_t b = 0; b < a; ++b)
      if (overlap(gens[a], gens[b]))
        list.at(a).fail("its seeds overlap those of " + list.path() + "[" + std::to_string(b) +
                        "] (the same seed makes the same scene): choose seeds apart");
}

// A hidden scene that is also a visible one is not hidden: the same seeds and difficulty, or
// the same file (or folder), in both sets is refused; so are more scenes than the grader grades.
void refuse_shared(const Node& n, const Assignment& a) {
  for (size_t h = 0; h < a.hidden.generate.size(); ++h)
    for (const Generator& v : a.visible.generate)
      if (overlap(a.hidden.generate[h], v))
        n["hidden"]["generate"].at(h).fail(
            "its seeds overlap those of a visible generator (the same seed makes the same scene, which "
            "the students then see): choose hidden seeds apart from the visible ones");
  // By the scene files themselves (a folder's, or the file), so a hidden file inside a visible
  // folder is caught as the same file named twice is.
  std::set<fs::path> seen;
  std::error_code ec;
  for (const std::string& v : a.visible.files)
    for (const fs::path& f : list_scenes_or_none(v)) seen.insert(fs::weakly_canonical(f, ec));
  for (size_t h = 0; h < a.hidden.files.size(); ++h)
    for (const fs::path& f : list_scenes_or_none(a.hidden.files[h]))
      if (seen.count(fs::weakly_canonical(f, ec)))
        n["hidden"]["files"].at(h).fail(
            "holds " + f.filename().string() +
            ", which is also in the visible set, so the students see it: keep hidden scenes apart");
  size_t total = 0;
  for (const SceneSet* set : {&a.visible, &a.hidden}) {
    for (const Generator& g : set->generate) total += size_t(g.count);
    for (const std::string& f : set->files) total += list_scenes_or_none(f).size();
  }
  if (total > 1000)
    n.fail(std::to_string(total) +
           " scenes in all, more than the 1000 the grader grades: use fewer");
}

SceneSet scene_set(const Node& n, bool hidden, const std::string& base_dir) {
  SceneSet set;
  set.where = n.where();
  if (hidden)
    n.object({"generate", "files", "visibility"});
  else
    n.object({"generate", "files"});
  if (n.has("generate")) {
    const Node g = n["generate"];
    g.array();
    for (size_t k = 0; k < g.json().size(); ++k) set.generate.push_back(generator(g.at(k)));
    refuse_overlap(g, set.generate);
  }
  if (n.has("files")) {
    const Node f = n["files"];
    f.array();
    for (size_t k = 0; k < f.json().size(); ++k) {
      fs::path p = f.at(k).string();
      if (p.is_relative()) p = fs::path(base_dir) / p;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec) && !fs::is_directory(p, ec))
        f.at(k).fail("no such scene file or folder (" + p.string() +
                     "); paths are relative to the config file's folder");
      if (fs::is_directory(p, ec) && list_scenes_or_none(p).empty())
        f.at(k).fail("the folder " + p.string() + " holds no scene files (*.json)");
      set.files.push_back(p.string());
    }
  }
  if (n.has("visibility")) set.visibility = Visibility(n["visibility"].choice(kVisibilities));
  return set;
}

ToleranceOverrides tolerance_overrides(const Node& n) {
  n.object({"geometry", "depth", "colour", "png", "exact"});
  ToleranceOverrides o;
  for (auto it = n.json().begin(); it != n.json().end(); ++it) {
    const Node t = n[it.key()];
    if (it.key() == "exact")
      t.fail(
          "cannot be changed: these are decided in integers or words (pixels, verdicts, counts), so they must be the same");
    // levels of one 8-bit image: a relative part means nothing
    if (it.key() == "png")
      t.object({"abs"});
    else
      t.object({"abs", "rel"});
    if (!t.has("abs"))
      t.fail(
          "expected { \"abs\": A, \"rel\": R }: |got - expected| <= A + R |expected| (rel may be left out: 0)");
    o[it.key()] = Tolerance{t["abs"].non_negative(), t.has("rel") ? t["rel"].non_negative() : 0.0};
  }
  return o;
}

Assignment assignment(const Node& n, Stage s, const std::string& base_dir) {
  n.object({"parts", "visible", "hidden", "tolerances", "unexercised"});
  Assignment a;
  a.stage = s, a.where = n.where();
  if (!n.has("parts"))
    n.fail("expected \"parts\": { \"" + checks_of(s).front() + "\": { \"points\": 4 }, ... }");
  const Node parts = n["parts"];
  parts.object();  // (each key is checked as a part below)
  for (auto it = parts.json().begin(); it != parts.json().end(); ++it)
    a.parts.push_back(part(parts[it.key()], it.key(), s));
  if (a.parts.empty())
    parts.fail("expected at least one part; the parts of " + std::string(stage_name(s)) + " are " +
               joined(checks_of(s)));
  if (n.has("visible"))
    a.visible = scene_set(n["visible"], false, base_dir);
  else
    a.visible.where = n.where() + ".visible";
  if (n.has("hidden"))
    a.hidden = scene_set(n["hidden"], true, base_dir);
  else
    a.hidden.where = n.where() + ".hidden";
  refuse_shared(n, a);
  if (n.has("tolerances")) a.tolerances = tolerance_overrides(n["tolerances"]);
  if (n.has("unexercised")) a.unexercised = Unexercised(n["unexercised"].choice(kUnexercised));
  return a;
}

}  // namespace

const char* to_string(Credit c) { return kCredits[size_t(c)].c_str(); }
const char* to_string(Visibility v) { return kVisibilities[size_t(v)].c_str(); }

const Assignment* Course::find(Stage s) const {
  for (const Assignment& a : assignments)
    if (a.stage == s) return &a;
  return nullptr;
}

Course parse_course(const std::string& text, const std::string& file, const std::string& base_dir) {
  ojson j;
  try {
    j = ojson::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const ojson::parse_error& e) {
    const std::string what = e.what();
    const size_t at = what.find("at line ");
    throw InputError(file + ": not valid JSON " +
                     (at == std::string::npos ? what : what.substr(at)));
  }
  const Node top(j, "", file);
  top.object({"pipetrace_course", "assignments"});
  if (!top.has("pipetrace_course") || top["pipetrace_course"].json() != 1)
    top.fail(
        "expected \"pipetrace_course\": 1 (the config's format; `pipetrace config default` writes one to start from)");
  if (!top.has("assignments"))
    top.fail("expected \"assignments\": { \"clip\": { \"parts\": ... }, ... }");
  const Node list = top["assignments"];
  list.object({"cull", "clip", "screen", "raster", "depth", "shade"});
  Course c;
  c.file = file;
  for (auto it = list.json().begin(); it != list.json().end(); ++it)
    c.assignments.push_back(assignment(list[it.key()], *stage_from_name(it.key()), base_dir));
  return c;
}

Course load_course(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(
        path +
        ": cannot read this course config; give the path of a file that `pipetrace config default` wrote");
  std::ostringstream text;
  text << in.rdbuf();
  const fs::path dir = fs::path(path).parent_path();
  return parse_course(text.str(), path, dir.empty() ? "." : dir.string());
}

const Course& default_course() {
  static const Course c = parse_course(default_config_text(), "the built-in default config", ".");
  return c;
}

std::string student_config_text(const Assignment& a) {
  ojson parts = ojson::object();
  for (const RubricItem& item : a.parts)
    parts[item.check] = {{"points", item.points}, {"partial_credit", to_string(item.credit)}};
  ojson tol = ojson::object();
  for (const auto& [key, t] : a.tolerances) {
    tol[key] = {{"abs", t.abs}};
    if (key != "png") tol[key]["rel"] = t.rel;
  }
  ojson assignment = {
      {"parts", parts},
      {"unexercised", a.unexercised == Unexercised::Refuse ? "refuse" : "full_marks"}};
  if (!tol.empty()) assignment["tolerances"] = tol;
  const ojson course = {{"pipetrace_course", 1},
                        {"assignments", {{stage_name(a.stage), assignment}}}};
  return course.dump(2) + "\n";
}

const Assignment& assignment_of(const Course& c, Stage s) {
  if (const Assignment* a = c.find(s)) return *a;
  std::vector<std::string> names;
  for (const Assignment& a : c.assignments) names.push_back(stage_name(a.stage));
  throw InputError(c.file + ": assignments has no \"" + stage_name(s) + "\" (it has " +
                   (names.empty() ? "none" : joined(names)) +
                   "); add it, or grade one of those with --assignment");
}

std::vector<std::string> materialise(const SceneSet& set, const std::string& dir) {
  std::vector<std::string> paths;
  if (!set.generate.empty()) {
    fs::create_directories(dir);
    for (const Generator& g : set.generate)
      for (int k = 0; k < g.count; ++k) {
        const uint64_t seed = g.seed + uint64_t(k);
        const std::string file = dir + "/" + scene_file_name(seed, g.difficulty);
        std::ofstream out(file, std::ios::binary);
        out << scene_text(seed, g.difficulty);
        if (!out) throw std::runtime_error(file + ": cannot write a generated scene here");
      }
    paths.push_back(dir);
  }
  paths.insert(paths.end(), set.files.begin(), set.files.end());
  return paths;
}

}  // namespace pt::grade
