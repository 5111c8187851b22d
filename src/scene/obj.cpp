#include "scene/obj.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <tiny_obj_loader.h>

#include "scene/load.h"

namespace pt {

void load_obj(const std::string& file, const std::string& where, Object& obj) {
  auto fail = [&](const std::string& what) {
    throw InputError(file + " (from " + where + "): " + what);
  };
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) fail("is a folder, not a mesh file");
  if (!std::filesystem::is_regular_file(file, ec))
    fail("no such mesh file; the path is relative to the scene file");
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
  // tinyobjloader reads "nan" and "inf" as 0, so read each v, vn and vt line's numbers
  // ourselves, split at any blank as tinyobjloader splits them (tabs, leading blanks); and it
  // drops a face of fewer than 3 corners without a word, so count each f line's corners too.
  {
    std::ifstream in(file);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::istringstream words(line);
      std::string keyword;
      words >> keyword;
      if (keyword == "f") {
        size_t corners = 0;
        for (std::string w; words >> w;) ++corners;
        if (corners < 3)
          fail(
              "line " + std::to_string(n) + ": a face (\"f\") of " + std::to_string(corners) +
              " corner" + (corners == 1 ? "" : "s") +
              "; a polygon needs at least 3 (an edge alone is an \"l\" line, which pipetrace does not draw)");
        continue;
      }
      if (keyword != "v" && keyword != "vn" && keyword != "vt") continue;
      for (std::string w; words >> w;) {
        char* end = nullptr;
        const double x = std::strtod(w.c_str(), &end);
        if (*end != '\0' || !std::isfinite(x))
          fail("line " + std::to_string(n) + ": the number \"" + w + "\" is not a finite number");
      }
    }
  }
  std::vector<dvec3> positions;
  for (size_t i = 0; i < v.size(); i += 3) positions.push_back({v[i], v[i + 1], v[i + 2]});
  // A corner is a position with, optionally, a normal (vn) and texture coordinates (vt). Each
  // distinct combination becomes one vertex; without vn and vt the positions are the vertices.
  // A file's normals (or texture coordinates) are used only if every corner names one; a file
  // that gives them for some faces only is read as if it gave none (E23 averages instead).
  auto every_corner = [&](auto index_of) {
    for (const auto& shape : reader.GetShapes())
      for (const tinyobj::index_t& ix : shape.mesh.indices)
        if (index_of(ix) < 0) return false;
    return true;
  };
  const bool has_vn = !attrib.normals.empty() &&
                      every_corner([](const tinyobj::index_t& ix) { return ix.normal_index; });
  const bool has_vt = !attrib.texcoords.empty() &&
                      every_corner([](const tinyobj::index_t& ix) { return ix.texcoord_index; });
  std::map<std::array<int, 3>, uint32_t> vertex_of;
  auto vertex = [&](const tinyobj::index_t& ix, size_t face) -> uint32_t {
    auto bad = [&](const char* what, const char* many, int idx, size_t count) {
      fail("face " + std::to_string(face) + " (counting faces from 0) names " + what + " " +
           std::to_string(idx + 1) + ", but the file has " +
           (count == 0 ? "no " : "only " + std::to_string(count) + " ") + many);
    };
    if (ix.vertex_index < 0 || size_t(ix.vertex_index) >= positions.size())
      bad("vertex", "vertices", ix.vertex_index, positions.size());
    // A corner naming a normal or texture coordinate the file does not have at all.
    if (ix.normal_index >= 0 && attrib.normals.empty())
      bad("normal", "normals (\"vn\" lines)", ix.normal_index, 0);
    if (ix.texcoord_index >= 0 && attrib.texcoords.empty())
      bad("texture coordinate", "texture coordinates (\"vt\" lines)", ix.texcoord_index, 0);
    if (!has_vn && !has_vt) return uint32_t(ix.vertex_index);
    const int vn = has_vn ? ix.normal_index : -1, vt = has_vt ? ix.texcoord_index : -1;
    if (has_vn && size_t(vn) * 3 >= attrib.normals.size())
      bad("normal", "normals (\"vn\" lines)", vn, attrib.normals.size() / 3);
    if (has_vt && size_t(vt) * 2 >= attrib.texcoords.size())
      bad("texture coordinate", "texture coordinates (\"vt\" lines)", vt,
          attrib.texcoords.size() / 2);
    auto [it, fresh] =
        vertex_of.try_emplace({ix.vertex_index, vn, vt}, uint32_t(obj.vertices.size()));
    if (fresh) {
      obj.vertices.push_back(positions[ix.vertex_index]);
      if (has_vn) {
        const dvec3 n(attrib.normals[3 * vn], attrib.normals[3 * vn + 1],
                      attrib.normals[3 * vn + 2]);
        if (glm::length(n) < 1e-12)
          fail("normal " + std::to_string(vn + 1) + " is the zero vector");
        obj.normals.push_back(n);
      }
      if (has_vt) obj.uv.push_back({attrib.texcoords[2 * vt], attrib.texcoords[2 * vt + 1]});
    }
    return it->second;
  };
  if (!has_vn && !has_vt) obj.vertices = positions;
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
        const uint32_t idx = vertex(shape.mesh.indices[k], face);
        obj.corners.push_back(idx);
        corners.push_back(obj.vertices[idx]);
      }
      if (n < 3) fail("face " + std::to_string(face) + " has fewer than 3 corners");
      if (std::string p = polygon_problem(corners); !p.empty())
        fail("face " + std::to_string(face) + ": " + p);
      obj.face_offsets.push_back(uint32_t(obj.corners.size()));
      ++face;
    }
  }
  if (face == 0) fail("has no faces (\"f a b c\" lines)");
}

}  // namespace pt
