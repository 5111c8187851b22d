// Reading a scene file: parse, validate every key, resolve mesh files, flatten the hierarchy.
#pragma once
#include <string>

#include "scene/scene.h"

namespace pt {

// Throws InputError naming the file, the JSON path and the fix.
Scene load_scene(const std::string& path);
// The same, from text already in memory (`file` only names it in messages).
Scene parse_scene(const std::string& text, const std::string& file, const std::string& base_dir);

}  // namespace pt

namespace pt {
// Refuses a scene whose world matrices are not finite or have no inverse (E8), or whose world
// positions, eye or point lights lie beyond 1e150 of the origin (where the stages' products
// overflow); the loader calls it, and so does every animated frame.
void check_world_finite(const Scene& scene);
// Why a polygon cannot be drawn as one convex planar polygon, or "" if it can (E9's faces).
std::string polygon_problem(const std::vector<dvec3>& corners);
}  // namespace pt
