#include "scene/sphere.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "scene/scene.h"

namespace pt {
namespace {

using glm::dvec3;

// The icosahedron: 12 vertices (0, +-1, +-g) and its cyclic permutations, g the golden ratio.
std::array<dvec3, 12> ico_vertices() {
  const double g = (1 + std::sqrt(5.0)) / 2;
  return {dvec3{-1, g, 0}, {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
          {0, -1, -g},     {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
}
constexpr std::array<std::array<int, 3>, 20> kIcoFaces = {
    {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
     {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
     {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}}};

// A lattice point of a face, named by its weights on the icosahedron's vertices, sorted by
// vertex: the same point reached from two faces gets the same key, so edges share vertices.
using Key = std::array<std::pair<int, int>, 3>;
Key key_of(std::array<std::pair<int, int>, 3> w) {
  for (auto& p : w)
    if (p.second == 0) p.first = -1;  // a zero weight does not depend on which vertex it is
  std::sort(w.begin(), w.end());
  return w;
}

}  // namespace

TriMesh icosphere(double radius, int frequency) {
  const auto ico = ico_vertices();
  const int f = std::max(1, frequency);
  TriMesh m;
  std::map<Key, uint32_t> index;
  for (const auto& face : kIcoFaces) {
    auto vertex = [&](int i, int j) {  // the point i/f of the way to face[1], j/f to face[2]
      const int k = f - i - j;
      Key key = key_of({{{face[0], k}, {face[1], i}, {face[2], j}}});
      auto [it, fresh] = index.try_emplace(key, uint32_t(m.vertices.size()));
      if (fresh) {
        dvec3 p = (double(k) * ico[face[0]] + double(i) * ico[face[1]] + double(j) * ico[face[2]]) /
                  double(f);
        dvec3 n = glm::normalize(p);
        m.vertices.push_back(radius * n);
        m.normals.push_back(n);
      }
      return it->second;
    };
    auto triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
      // Wind every triangle so that it is a front face from outside (see sphere.h).
      const dvec3 &A = m.vertices[a], &B = m.vertices[b], &C = m.vertices[c];
      if (glm::dot(glm::cross(B - A, C - A), A + B + C) < 0) std::swap(b, c);
      m.corners.insert(m.corners.end(), {a, b, c});
    };
    for (int i = 0; i < f; ++i)
      for (int j = 0; i + j < f; ++j) {
        triangle(vertex(i, j), vertex(i + 1, j), vertex(i, j + 1));
        if (i + j + 2 <= f) triangle(vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1));
      }
  }
  return m;
}

int icosphere_frequency_for(double triangles) {
  return std::max(1, int(std::lround(std::sqrt(std::max(triangles, 20.0) / 20.0))));
}

void set_mesh(Object& obj, const TriMesh& mesh) {
  obj.vertices = mesh.vertices;
  obj.normals = mesh.normals;
  obj.corners = mesh.corners;
  obj.face_offsets.clear();
  for (size_t f = 0; f <= mesh.triangles(); ++f) obj.face_offsets.push_back(uint32_t(3 * f));
}

}  // namespace pt
