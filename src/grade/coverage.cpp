#include "grade/coverage.h"

#include <cstdio>
#include <filesystem>

#include "grade/run.h"
#include "scene/scene.h"

namespace pt::grade {

namespace fs = std::filesystem;

void add_exercised(const Assignment& a, const SceneResult& self, std::vector<size_t>& count) {
  for (size_t k = 0; k < a.parts.size(); ++k)
    for (const CheckResult& c : self.checks)
      if (c.id == a.parts[k].check && c.exercised > 0) ++count[k];
}

std::vector<size_t> exercising_scenes(const Assignment& a, const std::vector<std::string>& paths,
                                      const std::string& scratch, size_t* scenes) {
  std::vector<size_t> count(a.parts.size(), 0);
  const std::string dir = scratch + "/coverage";
  if (scenes) *scenes = 0;
  for (const std::string& where : paths)
    for (const fs::path& scene : list_scenes(where, where)) {
      std::error_code ec;
      fs::remove_all(dir, ec);
      try {
        reference_trace(scene.string(), dir);
      } catch (const InputError& e) {
        throw InputError(
            scene.string() +
            ": the reference refuses this scene, so it cannot grade with it: " + e.what());
      }
      const TraceFolder R(dir, "reference");
      add_exercised(a, compare_traces(R, R, scene.stem().string(), scratch), count);
      if (scenes) ++*scenes;
      fs::remove_all(dir, ec);
    }
  return count;
}

void refuse_unexercised(const Assignment& a, const std::vector<size_t>& count,
                        const std::string& set) {
  for (size_t k = 0; k < a.parts.size(); ++k) {
    if (count[k] > 0) continue;
    const std::string& id = a.parts[k].check;
    throw InputError(
        set + ": no scene of this set exercises " + id + " (" + find_check(id)->title +
        "): the reference's traces of its scenes hold nothing for it, so its points would be given for nothing. "
        "Add scenes that exercise it (a generator of difficulty \"hard\", or a scene file with such a case), or remove \"" +
        id + "\" from " + a.where + ".parts");
  }
}

std::string check_course(const Course& course, std::optional<Stage> stage,
                         const std::string& scratch) {
  std::string text = course.file + ": valid\n";
  for (const Assignment& a : course.assignments) {
    if (stage && a.stage != *stage) continue;
    double total = 0;
    for (const RubricItem& p : a.parts) total += p.points;
    char head[160];
    std::snprintf(head, sizeof head, "\n%s: %g points; unexercised parts: %s; hidden tests: %s\n",
                  stage_name(a.stage), total,
                  a.unexercised == Unexercised::Refuse ? "refused" : "full marks",
                  to_string(a.hidden.visibility));
    text += head;
    std::vector<std::vector<size_t>> counts;
    std::vector<size_t> sizes;
    for (const SceneSet* set : {&a.visible, &a.hidden}) {
      size_t n = 0;
      counts.push_back(
          exercising_scenes(a,
                            materialise(*set, scratch + "/" + stage_name(a.stage) +
                                                  (set == &a.hidden ? "-hidden" : "-visible")),
                            scratch, &n));
      sizes.push_back(n);
    }
    for (size_t k = 0; k < a.parts.size(); ++k) {
      char line[200];
      std::snprintf(
          line, sizeof line,
          "  %-18s %5g  %-15s exercised by %zu of %zu visible, %zu of %zu hidden scenes\n",
          a.parts[k].check.c_str(), a.parts[k].points, to_string(a.parts[k].credit), counts[0][k],
          sizes[0], counts[1][k], sizes[1]);
      text += line;
    }
    if (a.unexercised == Unexercised::Refuse) {
      if (sizes[0]) refuse_unexercised(a, counts[0], a.visible.where);
      if (sizes[1]) refuse_unexercised(a, counts[1], a.hidden.where);
    }
  }
  return text;
}

}  // namespace pt::grade
