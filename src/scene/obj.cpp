#include "scene/obj.h"

#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <tiny_obj_loader.h>

#include "scene/load.h"

namespace pt {

void load_obj(const std::string& file, const std::string& where, Object& obj) {
  auto fail = [&](const std::string& what) { throw InputError(file + " (from " + where + "): " + what); };
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) fail("is a folder, not a mesh file");
  if (!std::filesystem::is_regular_file(file, ec)) fail("no such mesh file; the path is relative to the scene file");
  {
    std::ifstream probe(file);
    if (!probe) fail("cannot be read (permissions?)");
  }
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;  // the lecture's polygons stay polygons
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  // tinyobjloader reports success on files that are not OBJ at all; the checks below do not.
  if (!reader.ParseFromFile(file, config)) fail("not a readable OBJ file: " + reader.Error());
  const auto& attrib = reader.GetAttrib();
  const auto& v = attrib.vertices;
  if (v.empty()) fail("has no vertices (\"v x y z\" lines); is it an OBJ file?");
  // tinyobjloader reads "nan" and "inf" as 0, so read each vertex line's numbers ourselves.
  {
    std::ifstream in(file);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.rfind("v ", 0) != 0) continue;
      std::istringstream words(line.substr(2));
      for (std::string w; words >> w;) {
        char* end = nullptr;
        const double x = std::strtod(w.c_str(), &end);
        if (*end != '\0' || !std::isfinite(x))
          fail("line " + std::to_string(n) + ": the vertex coordinate \"" + w + "\" is not a finite number");
      }
    }
  }
  for (size_t i = 0; i < v.size(); i += 3) obj.vertices.push_back({v[i], v[i + 1], v[i + 2]});
  for (const dvec3& p : obj.vertices)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) fail("a vertex coordinate is not finite");
  obj.face_offsets.push_back(0);
  size_t face = 0;
  for (const auto& shape : reader.GetShapes()) {
    // tinyobjloader counts a face's corners in 8 bits: a longer face would come back cut short.
    size_t corners = 0;
    for (unsigned char n : shape.mesh.num_face_vertices) corners += n;
    if (corners != shape.mesh.indices.size())
      fail("a face has more than 255 corners, more than tinyobjloader can read; split it");
    size_t k = 0;
    for (unsigned char n : shape.mesh.num_face_vertices) {
      std::vector<dvec3> corners;
      for (unsigned char c = 0; c < n; ++c, ++k) {
        int idx = shape.mesh.indices[k].vertex_index;
        if (idx < 0 || size_t(idx) >= obj.vertices.size())
          fail("face " + std::to_string(face) + " names vertex " + std::to_string(idx + 1) + ", but the file has " +
               std::to_string(obj.vertices.size()) + " vertices");
        obj.corners.push_back(uint32_t(idx));
        corners.push_back(obj.vertices[idx]);
      }
      if (n < 3) fail("face " + std::to_string(face) + " has fewer than 3 corners");
      if (std::string p = polygon_problem(corners); !p.empty()) fail("face " + std::to_string(face) + ": " + p);
      obj.face_offsets.push_back(uint32_t(obj.corners.size()));
      ++face;
    }
  }
  if (face == 0) fail("has no faces (\"f a b c\" lines)");
}

}  // namespace pt
