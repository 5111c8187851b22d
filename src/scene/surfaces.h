// Curved surfaces (a sphere, Bezier patches, the Utah teapot) tessellated into the triangles
// the pipeline draws, at a chosen level.
//
// Convention for patches: the 16 control points P[4 i + j] run with u along i and v along j
// (scene/bezier.h); cross(dS/du, dS/dv) must point out of the surface, towards a viewer who is
// to see its front. Every triangle made is then a front face from outside (E9: with corners
// a, b, c, cross(b - a, c - a) points out of the surface).
#pragma once
#include <string>

#include "scene/scene.h"

namespace pt {

constexpr int kMaxSphereTessellation = 1024;           // icosphere frequency
constexpr int kMaxPatchTessellation = 256;             // quads along each side of a patch
constexpr long long kMaxSurfaceTriangles = 4'000'000;  // for one object

// How many triangles `s` makes at `level` before the zero-area ones are dropped: 20 f^2 for a
// sphere, 2 f^2 per patch.
long long surface_triangles(const Surface& s, long long level);

// Why `level` cannot tessellate `s` (out of range, or too many triangles), or "" if it can.
std::string tessellation_problem(const Surface& s, long long level);

// (Re)builds obj.vertices, corners, face_offsets and surface->face_patch from obj.surface at
// surface->tessellation, and obj.normals from the surface itself when surface->exact_normals
// (else none, so the world stage averages them, E23). Vertices where patches meet are welded
// (one index, one position), and triangles of zero area are left out. An object whose front
// faces run counter-clockwise gets its triangles reversed, so its outside stays its outside.
void tessellate(Object& obj);

// The --tessellation knob: every surface of the scene re-tessellated at `level`, written down
// as an override of each one's "tessellation". Throws InputError if the scene has no surface
// or the level does not suit one of them.
void set_tessellation(Scene& scene, int level);

// For the world stage's trace: per surface object, what it is, how finely it was tessellated
// and where its vertex normals come from. Empty when the scene has no surface.
ojson surfaces_json(const Scene& scene);

}  // namespace pt
