// The planner: from the scene alone, decide which stages and effects are needed, and say why.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "base/stage.h"
#include "plan/attributes.h"
#include "scene/scene.h"

namespace pt {

// E12 applied to a whole object through the corners of its model-space bounding box: if they
// are all inside the clip volume the object is too; if all are outside one plane, so is it.
enum class ObjectClip { Accept, Reject, Clip };

struct Plan {
  // Every stage runs; the plan may reduce the work inside one. Per stage: why it does what it
  // does, and the work left out (empty: none), e.g. the clipping itself (E13) when every object
  // was trivially accepted or rejected (E12).
  std::array<std::string, kStageCount> why;
  std::array<std::string, kStageCount> left_out;
  bool reduced(Stage s) const { return !left_out[int(s)].empty(); }
  bool depth_test = true;        // E19; false only where culling alone solves visibility
  bool lighting = true;          // E24; false for an unlit scene: colours are shown as they are
  bool vertex_normals = false;   // E23 (or the mesh's): a Gouraud or Phong object is lit
  bool vertex_lighting = false;  // E24 at the vertices: a Gouraud object is lit
  Attributes attributes;
  std::vector<std::string> attribute_why;
  std::vector<ObjectClip> object_clip;
  std::vector<std::string> object_why;
  bool full = false;  // made with PlanOptions::full
  ojson to_json() const;
};

struct PlanOptions {
  bool full = false;  // run every stage on everything (the reference a reduced plan must match)
};

Plan make_plan(const Scene& scene, const PlanOptions& options = {});

// Is this object's polygon set closed (every edge shared by exactly two faces, in opposite
// directions) and convex (no vertex in front of any face's plane)? Gives the reason if not.
bool closed_convex(const Object& obj, std::string& why);

}  // namespace pt
