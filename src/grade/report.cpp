#include "grade/report.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace pt::grade {
namespace {

// Out of 10 per assignment; lessons/assignments/<stage>/README.md states the same.
const std::map<Stage, std::vector<RubricItem>> kRubrics = {
    {Stage::Cull, {{"cull.normal", 4}, {"cull.verdict", 6}}},
    {Stage::Clip, {{"clip.project", 1}, {"clip.trivial", 1}, {"clip.crossings", 4}, {"clip.attributes", 1}, {"clip.output", 3}}},
    {Stage::Screen, {{"screen.divide", 4}, {"screen.viewport", 5}, {"screen.attributes", 1}}},
    {Stage::Raster, {{"raster.coverage", 6}, {"raster.edges", 2}, {"raster.depth", 1}, {"raster.attributes", 1}}},
    {Stage::Depth, {{"depth.z", 3}, {"depth.test", 5}, {"depth.buffer", 2}}},
    {Stage::Shade, {{"shade.terms", 4}, {"shade.values", 3}, {"shade.colour", 3}}},
};

std::string points(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::round(p * 100) / 100);
  return buf;
}

const CheckResult* result_of(const SceneResult& s, const std::string& id) {
  for (const CheckResult& c : s.checks)
    if (c.id == id) return &c;
  return nullptr;
}

// Bytes that are not UTF-8 become '?': a submission's output goes into JSON and XML.
std::string clean_utf8(const std::string& s) {
  std::string o;
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    bool ok = n > 0 && i + n <= s.size();
    for (size_t k = 1; ok && k < n; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 2;
    if (ok && (c >= 0x20 || c == '\n' || c == '\t')) o.append(s, i, n), i += n;
    else o += '?', i += ok ? n : 1;
  }
  return o;
}

std::string xml(const std::string& s) {
  std::string o;
  for (unsigned char c : clean_utf8(s)) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\n': o += "&#10;"; break;
      case '\t': o += "&#9;"; break;
      default:
        // XML 1.0 has no place for other control characters (a submission's output may hold any).
        if (c < 0x20) o += '?';
        else o += char(c);
    }
  }
  return o;
}

std::string tolerance_lines_impl() {
  std::string s;
  for (const NamedTolerance& t : tolerances()) {
    s += "  " + std::string(t.quantity) + ": ";
    if (t.tol.abs == 0 && t.tol.rel == 0) s += "exact";
    else {
      char buf[96];
      if (t.tol.rel > 0) std::snprintf(buf, sizeof buf, "|got - expected| <= %g + %g |expected|", t.tol.abs, t.tol.rel);
      else std::snprintf(buf, sizeof buf, "|got - expected| <= %g", t.tol.abs);
      s += buf;
    }
    s += " (" + std::string(t.why) + ")\n";
  }
  return s;
}

// With one stage graded, the stages before it are the reference's own code in the submitted
// build, so they diverge only where the trace was tampered with (the student's stage runs in the
// traced process and can write any file): the graded stage was then compared on part of its
// inputs at most, and earns nothing for the scene. The first failing earlier check's message, or "".
std::string divergence_before(const SceneResult& s, Stage graded) {
  for (const CheckResult& c : s.checks)
    if (find_check(c.id)->stage < graded && c.status == Status::Fail) return c.message;
  return "";
}

}  // namespace

std::string tolerances_text() { return tolerance_lines_impl(); }

const std::vector<RubricItem>& rubric(Stage s) {
  static const std::vector<RubricItem> none;
  auto it = kRubrics.find(s);
  return it == kRubrics.end() ? none : it->second;
}

bool swappable(Stage s) { return kRubrics.count(s) > 0; }

Report make_report(std::vector<SceneResult> scenes, std::optional<Stage> stage) {
  Report r;
  r.stage = stage;
  r.scenes = std::move(scenes);
  std::vector<RubricItem> items;
  if (stage) items = rubric(*stage);
  else
    for (const auto& [s, list] : kRubrics) items.insert(items.end(), list.begin(), list.end());
  for (const RubricItem& item : items) {
    const CheckInfo* info = find_check(item.check);
    TestResult t;
    t.check = item.check;
    t.name = std::string(item.check) + ": " + info->title;
    t.max_score = item.points;
    for (const SceneResult& s : r.scenes) {
      const CheckResult* c = result_of(s, item.check);
      if (!c || c->status == Status::Skipped) continue;
      ++t.applicable;
      const std::string before = stage ? divergence_before(s, *stage) : "";
      if (c->status == Status::Pass && !before.empty()) {
        t.output += "scene " + s.name + ": not compared in full: the submission's trace diverged before the " + stage_name(*stage) +
                    " stage, which runs on the reference's own earlier stages (" + before + ")\n";
      } else if (c->status == Status::Pass) {
        ++t.passed;
        t.output += "scene " + s.name + ": agrees (" + std::to_string(c->compared) + " compared)\n";
      } else {
        t.output += "scene " + s.name + ": " + c->message + "\n";
        if (!s.output.empty() && !s.error.empty()) t.output += "  the submission's output:\n" + s.output + "\n";
      }
    }
    t.score = t.applicable ? item.points * double(t.passed) / double(t.applicable) : item.points;
    if (!t.applicable) t.output = "not exercised by these scenes (the reference's traces hold nothing for it), so full marks\n";
    r.score += t.score, r.max_score += t.max_score;
    r.tests.push_back(std::move(t));
  }
  return r;
}

std::string to_text(const Report& r) {
  std::string s = "pipetrace grade" + (r.stage ? std::string(": the ") + stage_name(*r.stage) + " stage" : std::string(": every stage")) + "\n";
  for (const SceneResult& sc : r.scenes) {
    s += "\nscene " + sc.name + ": " + (sc.first.empty() ? "no divergence" : "FIRST DIVERGENCE " + sc.first) + "\n";
    if (!sc.error.empty() && !sc.output.empty()) s += "  the submission's output:\n" + sc.output + "\n";
    for (const CheckResult& c : sc.checks) {
      if (r.stage && find_check(c.id)->stage != *r.stage && c.status != Status::Fail) continue;
      char line[96];
      std::snprintf(line, sizeof line, "  %-18s %-8s", c.id.c_str(), to_string(c.status));
      s += line;
      if (c.status == Status::Pass) s += std::to_string(c.compared) + " compared\n";
      else if (c.status == Status::Fail) s += c.message + (c.failed > 1 ? " (and " + std::to_string(c.failed - 1) + " more)" : "") + "\n";
      else s += c.message + "\n";
    }
    for (const std::string& n : sc.notes) s += "  note: " + n + "\n";
  }
  s += "\nscore: " + points(r.score) + " / " + points(r.max_score) + "\n";
  for (const TestResult& t : r.tests) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-18s %5s / %-3s (%zu of %zu scenes)\n", t.check.c_str(), points(t.score).c_str(),
                  points(t.max_score).c_str(), t.passed, t.applicable);
    s += line;
  }
  s += "\ntolerances:\n" + tolerances_text();
  return s;
}

ojson to_json(const Report& r) {
  ojson j;
  j["pipetrace_grade"] = 1;
  j["stage"] = r.stage ? ojson(stage_name(*r.stage)) : ojson(nullptr);
  j["score"] = r.score, j["max_score"] = r.max_score;
  ojson tests = ojson::array();
  for (const TestResult& t : r.tests)
    tests.push_back({{"check", t.check}, {"name", t.name}, {"score", t.score}, {"max_score", t.max_score}, {"passed_scenes", t.passed},
                     {"scenes", t.applicable}, {"output", clean_utf8(t.output)}});
  j["tests"] = tests;
  ojson scenes = ojson::array();
  for (const SceneResult& sc : r.scenes) {
    ojson checks = ojson::array();
    for (const CheckResult& c : sc.checks)
      checks.push_back({{"check", c.id}, {"stage", stage_name(find_check(c.id)->stage)}, {"status", to_string(c.status) == std::string("FAIL") ? "fail" : to_string(c.status)},
                        {"message", clean_utf8(c.message)}, {"compared", c.compared}, {"failed", c.failed}});
    ojson o = {{"name", sc.name}, {"first_divergence", sc.first.empty() ? ojson(nullptr) : ojson(clean_utf8(sc.first))}, {"checks", checks}};
    if (!sc.error.empty()) o["error"] = clean_utf8(sc.error);
    if (!sc.output.empty()) o["submission_output"] = clean_utf8(sc.output);
    if (!sc.notes.empty()) o["notes"] = sc.notes;
    scenes.push_back(o);
  }
  j["scenes"] = scenes;
  ojson tol = ojson::array();
  for (const NamedTolerance& t : tolerances()) tol.push_back({{"quantity", t.quantity}, {"abs", t.tol.abs}, {"rel", t.tol.rel}, {"why", t.why}});
  j["tolerances"] = tol;
  return j;
}

ojson to_gradescope(const Report& r) {
  ojson j;
  j["score"] = r.score;
  j["max_score"] = r.max_score;
  std::string summary = "pipetrace grade" + (r.stage ? std::string(": the ") + stage_name(*r.stage) + " stage" : std::string()) + "\n";
  for (const SceneResult& sc : r.scenes) summary += "scene " + sc.name + ": " + (sc.first.empty() ? "no divergence" : sc.first) + "\n";
  summary += "\ntolerances:\n" + tolerances_text();
  j["output"] = clean_utf8(summary);
  j["visibility"] = "visible";
  j["stdout_visibility"] = "hidden";
  ojson tests = ojson::array();
  for (const TestResult& t : r.tests)
    tests.push_back({{"name", t.name}, {"score", t.score}, {"max_score", t.max_score}, {"status", t.passed == t.applicable ? "passed" : "failed"},
                     {"output", clean_utf8(t.output)}, {"visibility", "visible"}});
  j["tests"] = tests;
  return j;
}

std::string to_junit(const Report& r) {
  size_t tests = 0, failures = 0, skipped = 0;
  std::string body;
  for (const SceneResult& sc : r.scenes) {
    size_t t = 0, f = 0, k = 0;
    std::string cases;
    for (const CheckResult& c : sc.checks) {
      if (r.stage && find_check(c.id)->stage != *r.stage) continue;
      ++t;
      cases += "    <testcase classname=\"pipetrace.grade." + xml(sc.name) + "\" name=\"" + xml(c.id + ": " + find_check(c.id)->title) + "\"";
      if (c.status == Status::Pass) cases += "/>\n";
      else if (c.status == Status::Skipped) cases += ">\n      <skipped message=\"" + xml(c.message) + "\"/>\n    </testcase>\n", ++k;
      else {
        ++f;
        cases += ">\n      <failure message=\"" + xml(c.message) + "\">" + xml(c.message + (sc.output.empty() ? "" : "\n" + clean_utf8(sc.output))) +
                 "</failure>\n    </testcase>\n";
      }
    }
    body += "  <testsuite name=\"" + xml(sc.name) + "\" tests=\"" + std::to_string(t) + "\" failures=\"" + std::to_string(f) +
            "\" errors=\"0\" skipped=\"" + std::to_string(k) + "\">\n" + cases + "  </testsuite>\n";
    tests += t, failures += f, skipped += k;
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"pipetrace grade\" tests=\"" + std::to_string(tests) + "\" failures=\"" +
         std::to_string(failures) + "\" errors=\"0\" skipped=\"" + std::to_string(skipped) + "\">\n" + body + "</testsuites>\n";
}

}  // namespace pt::grade
