#include "llvmpipe/draw.h"

#include <GL/glext.h>  // the buffer-object calls (GL 1.5): GL_GLEXT_PROTOTYPES is set in CMake

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace pt::llvmpipe {
namespace {

template <class T>
void upload(GLenum target, GLuint buffer, const std::vector<T>& data) {
  glBindBuffer(target, buffer);
  glBufferData(target, GLsizeiptr(data.size() * sizeof(T)), data.data(), GL_STATIC_DRAW);
}

// GL's vertex arrays are floats: llvmpipe computes in floats (pipetrace in doubles); both snap
// the projected corners to 1/256 pixel before deciding coverage.
std::vector<GLfloat> floats(const std::vector<dvec3>& v) {
  std::vector<GLfloat> f;
  f.reserve(3 * v.size());
  for (const dvec3& p : v) f.insert(f.end(), {GLfloat(p.x), GLfloat(p.y), GLfloat(p.z)});
  return f;
}

}  // namespace

Mesh::Mesh(const Object& object) {
  for (size_t f = 0; f < object.face_count(); ++f)
    if (object.face_offsets[f + 1] - object.face_offsets[f] != 3)
      throw std::runtime_error("object \"" + object.name + "\": face " + std::to_string(f) +
                               " is not a triangle");
  if (object.normals.size() != object.vertices.size())
    throw std::runtime_error("object \"" + object.name +
                             "\" has no vertex normals (set_mesh gives them)");
  glGenBuffers(3, buffers_);
  upload(GL_ARRAY_BUFFER, buffers_[0], floats(object.vertices));
  glVertexPointer(3, GL_FLOAT, 0, nullptr);
  upload(GL_ARRAY_BUFFER, buffers_[1], floats(object.normals));
  glNormalPointer(GL_FLOAT, 0, nullptr);
  upload(GL_ELEMENT_ARRAY_BUFFER, buffers_[2], object.corners);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  count_ = GLsizei(object.corners.size());
}

Mesh::~Mesh() { glDeleteBuffers(3, buffers_); }

void Mesh::draw() const { glDrawElements(GL_TRIANGLES, count_, GL_UNSIGNED_INT, nullptr); }

DrawTimes time_draws(const Mesh& mesh, int runs) {
  std::vector<double> ms;
  for (int r = 0; r <= runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    mesh.draw();
    glFinish();  // llvmpipe rasterizes on its own threads: wait until the frame is done
    const double t =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (r > 0) ms.push_back(t);  // draw 0 is the warm-up
  }
  return spread_of(ms);
}

long covered_pixels(int width, int height) {
  std::vector<GLfloat> depth(size_t(width) * height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  return long(std::count_if(depth.begin(), depth.end(), [](GLfloat z) { return z < 1.0f; }));
}

}  // namespace pt::llvmpipe
