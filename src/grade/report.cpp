#include "grade/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace pt::grade {
namespace {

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
    if (ok && (c >= 0x20 || c == '\n' || c == '\t'))
      o.append(s, i, n), i += n;
    else
      o += '?', i += ok ? n : 1;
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
        if (c < 0x20)
          o += '?';
        else
          o += char(c);
    }
  }
  return o;
}

std::string bound(const Tolerance& t) {
  if (t.abs == 0 && t.rel == 0) return "exact";
  char buf[96];
  if (t.rel > 0)
    std::snprintf(buf, sizeof buf, "|got - expected| <= %g + %g |expected|", t.abs, t.rel);
  else
    std::snprintf(buf, sizeof buf, "|got - expected| <= %g", t.abs);
  return buf;
}

// A tolerance the course config changed says so, with the default it replaces.
std::string tolerance_lines_impl(const std::vector<NamedTolerance>& in_force) {
  std::string s;
  for (size_t k = 0; k < in_force.size(); ++k) {
    const NamedTolerance& t = in_force[k];
    const Tolerance& d = tolerances()[k].tol;
    s += "  " + std::string(t.quantity) + ": " + bound(t.tol) + " (" + t.why + ")";
    if (t.tol.abs != d.abs || t.tol.rel != d.rel)
      s += " [the course config's \"" + std::string(t.key) + "\"; the default is " + bound(d) + "]";
    s += "\n";
  }
  return s;
}

// With one stage graded, the stages before it are the reference's own code in the submitted
// build, so they diverge only where the trace was tampered with (the student's stage runs in the
// traced process and can write any file): the graded stage was then compared on part of its
// inputs at most, and earns nothing for the scene. The first failing earlier check's message, or
// "".
std::string divergence_before(const SceneResult& s, Stage graded) {
  for (const CheckResult& c : s.checks)
    if (find_check(c.id)->stage < graded && c.status == Status::Fail) return c.message;
  return "";
}

// The test of `item` over the scenes for which `in_set` holds.
template <class InSet>
TestResult tally(const RubricItem& item, const Report& r, InSet in_set) {
  TestResult t;
  t.check = item.check;
  t.name = item.check + ": " + find_check(item.check)->title;
  for (const SceneResult& s : r.scenes) {
    const CheckResult* c = result_of(s, item.check);
    if (!in_set(s) || !c || c->status == Status::Skipped) continue;
    ++t.applicable;
    const std::string before = r.stage ? divergence_before(s, *r.stage) : "";
    if (c->status == Status::Pass && !before.empty()) {
      t.output += "scene " + s.name +
                  ": not compared in full: the submission's trace diverged before the " +
                  stage_name(*r.stage) +
                  " stage, which runs on the reference's own earlier stages (" + before + ")\n";
    } else if (c->status == Status::Pass) {
      ++t.passed;
      t.output += "scene " + s.name + ": agrees (" + std::to_string(c->compared) + " compared)\n";
    } else {
      t.output += "scene " + s.name + ": " + c->message + "\n";
      if (!s.output.empty() && !s.error.empty())
        t.output += "  the submission's output:\n" + s.output + "\n";
    }
  }
  return t;
}

// `t` scored as its share (`share` of the part's points) by the part's partial credit.
void score(TestResult& t, const RubricItem& item, double share) {
  t.max_score = share;
  if (item.credit == Credit::Fraction)
    t.score = share * double(t.passed) / double(t.applicable);
  else
    t.score = t.passed == t.applicable ? share : 0;
  if (item.credit == Credit::AllOrNothing && t.passed < t.applicable)
    t.output += "all or nothing: " + std::to_string(t.passed) + " of " +
                std::to_string(t.applicable) + " scenes agree, so 0\n";
}

// The tests of one part: one over every scene, or (`split`) one over the visible scenes and one
// over the hidden, its points shared among the exercising scenes of both.
std::vector<TestResult> tests_of(const RubricItem& item, const Report& r, bool split,
                                 Visibility hidden) {
  TestResult all = tally(item, r, [](const SceneResult&) { return true; });
  if (!all.applicable) {
    all.score = all.max_score = item.points;
    all.output =
        "not exercised by these scenes (the reference's traces hold nothing for it), so full marks\n";
    return {all};
  }
  if (!split) {
    score(all, item, item.points);
    return {all};
  }
  std::vector<TestResult> out;
  for (bool h : {false, true}) {
    TestResult t = tally(item, r, [h](const SceneResult& s) { return s.hidden == h; });
    if (!t.applicable) continue;
    t.set = h ? "hidden scenes" : "visible scenes";
    t.name += " (" + t.set + ")";
    t.visibility = h ? hidden : Visibility::Visible;
    score(t, item, item.points * double(t.applicable) / double(all.applicable));
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

std::string tolerances_text(const std::vector<NamedTolerance>& in_force) {
  return tolerance_lines_impl(in_force);
}

const std::vector<RubricItem>& rubric(Stage s) { return assignment_of(default_course(), s).parts; }

Report make_report(std::vector<SceneResult> scenes, std::optional<Stage> stage,
                   const Course& course) {
  Report r;
  r.stage = stage;
  r.scenes = std::move(scenes);
  std::vector<RubricItem> items;
  bool split = false;
  Visibility hidden = Visibility::Visible;
  if (stage) {
    const Assignment& a = assignment_of(course, *stage);
    items = a.parts;
    r.tolerances = tolerances_in_force(a.tolerances);
    hidden = r.hidden_visibility = a.hidden.visibility;
    split =
        hidden != Visibility::Visible && std::any_of(r.scenes.begin(), r.scenes.end(),
                                                     [](const SceneResult& s) { return s.hidden; });
  } else {
    for (const Assignment& a : course.assignments)
      items.insert(items.end(), a.parts.begin(), a.parts.end());
  }
  for (const RubricItem& item : items)
    for (TestResult& t : tests_of(item, r, split, hidden)) {
      r.score += t.score, r.max_score += t.max_score;
      r.tests.push_back(std::move(t));
    }
  return r;
}

std::string to_text(const Report& r) {
  std::string s = "pipetrace grade" +
                  (r.stage ? std::string(": the ") + stage_name(*r.stage) + " stage"
                           : std::string(": every stage")) +
                  "\n";
  for (const SceneResult& sc : r.scenes) {
    s += "\nscene " + sc.name + ": " +
         (sc.first.empty() ? "no divergence" : "FIRST DIVERGENCE " + sc.first) + "\n";
    if (!sc.first_view.empty())
      s += "  in the viewer (pipetrace view on the submission's trace): " + sc.first_view + "\n";
    if (!sc.error.empty() && !sc.output.empty())
      s += "  the submission's output:\n" + sc.output + "\n";
    for (const CheckResult& c : sc.checks) {
      if (r.stage && find_check(c.id)->stage != *r.stage && c.status != Status::Fail) continue;
      char line[96];
      std::snprintf(line, sizeof line, "  %-18s %-8s", c.id.c_str(), to_string(c.status));
      s += line;
      if (c.status == Status::Pass)
        s += std::to_string(c.compared) + " compared\n";
      else if (c.status == Status::Fail)
        s += c.message + (c.failed > 1 ? " (and " + std::to_string(c.failed - 1) + " more)" : "") +
             "\n";
      else
        s += c.message + "\n";
    }
    for (const std::string& n : sc.notes) s += "  note: " + n + "\n";
  }
  s += "\nscore: " + points(r.score) + " / " + points(r.max_score) + "\n";
  auto label = [](const TestResult& t) {
    return t.check + (t.set.empty() ? "" : " (" + t.set + ")");
  };
  int width = 18;
  for (const TestResult& t : r.tests) width = std::max(width, int(label(t).size()));
  for (const TestResult& t : r.tests) {
    char line[200];
    std::snprintf(line, sizeof line, "  %-*s %5s / %-3s (%zu of %zu scenes)\n", width,
                  label(t).c_str(), points(t.score).c_str(), points(t.max_score).c_str(), t.passed,
                  t.applicable);
    s += line;
  }
  s += "\ntolerances:\n" + tolerances_text(r.tolerances);
  return s;
}

ojson to_json(const Report& r) {
  ojson j;
  j["pipetrace_grade"] = 1;
  j["stage"] = r.stage ? ojson(stage_name(*r.stage)) : ojson(nullptr);
  j["score"] = r.score, j["max_score"] = r.max_score;
  ojson tests = ojson::array();
  for (const TestResult& t : r.tests) {
    tests.push_back({{"check", t.check},
                     {"name", t.name},
                     {"score", t.score},
                     {"max_score", t.max_score},
                     {"passed_scenes", t.passed},
                     {"scenes", t.applicable},
                     {"output", clean_utf8(t.output)}});
    if (!t.set.empty())
      tests.back()["set"] = t.set, tests.back()["visibility"] = to_string(t.visibility);
  }
  j["tests"] = tests;
  ojson scenes = ojson::array();
  for (const SceneResult& sc : r.scenes) {
    ojson checks = ojson::array();
    for (const CheckResult& c : sc.checks)
      checks.push_back(
          {{"check", c.id},
           {"stage", stage_name(find_check(c.id)->stage)},
           {"status", to_string(c.status) == std::string("FAIL") ? "fail" : to_string(c.status)},
           {"message", clean_utf8(c.message)},
           {"compared", c.compared},
           {"failed", c.failed}});
    ojson o = {
        {"name", sc.name},
        {"first_divergence", sc.first.empty() ? ojson(nullptr) : ojson(clean_utf8(sc.first))},
        {"first_divergence_view",
         sc.first_view.empty() ? ojson(nullptr) : ojson(clean_utf8(sc.first_view))},
        {"checks", checks}};
    if (!sc.error.empty()) o["error"] = clean_utf8(sc.error);
    if (!sc.output.empty()) o["submission_output"] = clean_utf8(sc.output);
    if (!sc.notes.empty()) o["notes"] = sc.notes;
    scenes.push_back(o);
  }
  j["scenes"] = scenes;
  ojson tol = ojson::array();
  for (const NamedTolerance& t : r.tolerances)
    tol.push_back(
        {{"quantity", t.quantity}, {"abs", t.tol.abs}, {"rel", t.tol.rel}, {"why", t.why}});
  j["tolerances"] = tol;
  return j;
}

ojson to_gradescope(const Report& r) {
  ojson j;
  j["score"] = r.score;
  j["max_score"] = r.max_score;
  std::string summary =
      "pipetrace grade" +
      (r.stage ? std::string(": the ") + stage_name(*r.stage) + " stage" : std::string()) + "\n";
  // Everyone sees this summary: hidden scenes whose tests are not visible yet are not in it.
  size_t held_back = 0;
  for (const SceneResult& sc : r.scenes) {
    if (sc.hidden && r.hidden_visibility != Visibility::Visible)
      ++held_back;
    else
      summary += "scene " + sc.name + ": " + (sc.first.empty() ? "no divergence" : sc.first) +
                 (sc.first_view.empty() ? "" : " (in the viewer: " + sc.first_view + ")") + "\n";
  }
  if (held_back)
    summary += std::to_string(held_back) + " hidden scenes: in the hidden scenes' tests (" +
               to_string(r.hidden_visibility) + ")\n";
  summary += "\ntolerances:\n" + tolerances_text(r.tolerances);
  j["output"] = clean_utf8(summary);
  j["visibility"] = "visible";
  j["stdout_visibility"] = "hidden";
  ojson tests = ojson::array();
  for (const TestResult& t : r.tests)
    tests.push_back({{"name", t.name},
                     {"score", t.score},
                     {"max_score", t.max_score},
                     {"status", t.passed == t.applicable ? "passed" : "failed"},
                     {"output", clean_utf8(t.output)},
                     {"visibility", to_string(t.visibility)}});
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
      cases += "    <testcase classname=\"pipetrace.grade." + xml(sc.name) + "\" name=\"" +
               xml(c.id + ": " + find_check(c.id)->title) + "\"";
      if (c.status == Status::Pass)
        cases += "/>\n";
      else if (c.status == Status::Skipped)
        cases += ">\n      <skipped message=\"" + xml(c.message) + "\"/>\n    </testcase>\n", ++k;
      else {
        ++f;
        cases += ">\n      <failure message=\"" + xml(c.message) + "\">" +
                 xml(c.message + (sc.output.empty() ? "" : "\n" + clean_utf8(sc.output))) +
                 "</failure>\n    </testcase>\n";
      }
    }
    body += "  <testsuite name=\"" + xml(sc.name) + "\" tests=\"" + std::to_string(t) +
            "\" failures=\"" + std::to_string(f) + "\" errors=\"0\" skipped=\"" +
            std::to_string(k) + "\">\n" + cases + "  </testsuite>\n";
    tests += t, failures += f, skipped += k;
  }
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"pipetrace grade\" tests=\"" +
         std::to_string(tests) + "\" failures=\"" + std::to_string(failures) +
         "\" errors=\"0\" skipped=\"" + std::to_string(skipped) + "\">\n" + body +
         "</testsuites>\n";
}

}  // namespace pt::grade
