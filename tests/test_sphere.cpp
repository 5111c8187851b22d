// The icosphere's counts, that it is closed and consistently wound, and on the sphere.
#include <doctest/doctest.h>

#include <map>

#include "scene/sphere.h"

using namespace pt;

TEST_CASE(
    "icosphere: 20 f^2 triangles, 10 f^2 + 2 vertices, closed, wound outward, on the sphere") {
  for (int f : {1, 2, 3, 7}) {
    TriMesh m = icosphere(2.5, f);
    CHECK(m.triangles() == size_t(20 * f * f));
    CHECK(m.vertices.size() == size_t(10 * f * f + 2));
    // Each directed edge once, and its reverse once: a closed surface wound one way throughout.
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (size_t t = 0; t < m.triangles(); ++t)
      for (int k = 0; k < 3; ++k) ++edges[{m.corners[3 * t + k], m.corners[3 * t + (k + 1) % 3]}];
    bool closed = true;
    for (auto& [e, n] : edges) closed = closed && n == 1 && edges.count({e.second, e.first}) == 1;
    CHECK(closed);
    for (size_t i = 0; i < m.vertices.size(); ++i) {
      CHECK(glm::length(m.vertices[i]) == doctest::Approx(2.5).epsilon(1e-12));
      CHECK(glm::length(m.normals[i] * 2.5 - m.vertices[i]) < 1e-12);
    }
    for (size_t t = 0; t < m.triangles(); ++t) {
      glm::dvec3 a = m.vertices[m.corners[3 * t]], b = m.vertices[m.corners[3 * t + 1]],
                 c = m.vertices[m.corners[3 * t + 2]];
      CHECK(glm::dot(glm::cross(b - a, c - a), a + b + c) > 0);
    }
  }
  CHECK(icosphere_frequency_for(1000) == 7);   // 980 triangles
  CHECK(icosphere_frequency_for(1e6) == 224);  // 1 003 520
}
