// `pipetrace gen`: random scenes for hidden tests, so a submission cannot be tuned to the
// visible ones. The same seed and difficulty give the same file on every machine: the generator
// uses std::mt19937_64 (whose output the C++ standard fixes) with its own arithmetic on top (the
// standard's distributions differ between libraries), never a library's sin or cos (rotations
// are written into the scene as transform steps, for pipetrace to apply), and numbers on a grid
// of 1/64 where it can, so the file is short and exact.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "base/json.h"

namespace pt::grade {

enum class Difficulty { Easy, Medium, Hard };
std::optional<Difficulty> difficulty_from(const std::string& name);
const char* to_string(Difficulty d);

// easy: a few polygons facing the eye and a turned box, all inside the view, flat shading.
// medium: adds polygons across the side planes, back faces, an object with culling off,
//   overlaps, Gouraud, Phong and unlit objects.
// hard: adds, in every scene, a polygon with a corner behind the eye that crosses the near
//   plane, two quads whose edges run through pixel centres and share an edge (the fill rule's
//   ties), and a polygon drawn twice at the same depth (the depth test's ties); and, by chance,
//   a polygon across the far plane, slivers, a fan of triangles sharing edges, huge coordinates,
//   a zero-area polygon, a shaded box cut by the near plane, perspective-correct interpolation.
// medium and hard, always (drawn last, from a stream of their own): a corner exactly on the top
//   plane (b = 0), a polygon whose edges the left plane and then the top one cut, a corner
//   behind the eye, and a coarse Phong-shaded sphere, whose interpolated normals are well short
//   of unit length (so every part of clip and shade's Phong terms are exercised).
ojson generate_scene(uint64_t seed, Difficulty d);
// The scene as its file holds it; checked with pipetrace's own loader first (a scene the loader
// refuses is a bug here: std::logic_error).
std::string scene_text(uint64_t seed, Difficulty d);
// The file `gen --count` writes it into: "hard-7.json".
std::string scene_file_name(uint64_t seed, Difficulty d);

}  // namespace pt::grade
