// An analytic sphere tessellated into triangles: the curved surface the tessellation knob and
// the speed benchmark draw, and that the accuracy reference ray-casts exactly.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace pt {

// Triangles sharing vertices; every triangle is a front face seen from outside (E9: with the
// corners a, b, c, cross(b - a, c - a) points out of the surface).
struct TriMesh {
  std::vector<glm::dvec3> vertices;
  std::vector<glm::dvec3> normals;  // the surface's exact unit normal at each vertex
  std::vector<uint32_t> corners;    // three per triangle
  size_t triangles() const { return corners.size() / 3; }
};

// A geodesic sphere centred at the origin: each of the icosahedron's 20 faces split into
// frequency^2 triangles, every vertex pushed out to the sphere. 20 f^2 triangles, 10 f^2 + 2
// vertices; frequency 1 is the icosahedron itself.
TriMesh icosphere(double radius, int frequency);

struct Object;  // scene/scene.h
// The mesh as an object's polygons: its vertices, exact normals and triangles, one face each
// (bench --scaling's sphere, and the tests'); the rest of the object is left as it was.
void set_mesh(Object& obj, const TriMesh& mesh);

// The frequency whose icosphere has about `triangles` triangles (20 f^2 closest to it).
int icosphere_frequency_for(double triangles);

}  // namespace pt
