// Every part is really exercised (issue 16): a part's points are shared among the scenes that
// exercise it, so a scene set that exercises none would give its points for nothing. What a
// scene exercises is read off the reference's trace alone (the reference compared with itself:
// CheckResult::exercised), before any submission runs.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "grade/config.h"

namespace pt::grade {

// Adds 1 to count[k] if `self` (a trace compared with itself) exercises a's k-th part.
void add_exercised(const Assignment& a, const SceneResult& self, std::vector<size_t>& count);

// For each part of `a`, how many of the scenes of `paths` (scene files or folders of them)
// exercise it; `scenes` is set to how many there are. `scratch` is a folder of the grader's own
// for the reference's traces.
std::vector<size_t> exercising_scenes(const Assignment& a, const std::vector<std::string>& paths,
                                      const std::string& scratch, size_t* scenes = nullptr);

// Refuses (InputError) a set that leaves a part of `a` unexercised (count[k] == 0): `set` names
// it ("course.json: assignments.clip.visible", "--scenes DIR"); says which part and how to fix it.
void refuse_unexercised(const Assignment& a, const std::vector<size_t>& count,
                        const std::string& set);

// `pipetrace config check`: each assignment of the course (or the one on `stage`), its parts,
// and how many scenes of each set exercise each; refuses as the grader would. The report's text.
std::string check_course(const Course& course, std::optional<Stage> stage,
                         const std::string& scratch);

}  // namespace pt::grade
