// One object's triangles in GL buffers, drawn and timed, and the pixels they covered.
#pragma once
#include <GL/gl.h>

#include "bench/spread.h"
#include "scene/scene.h"

namespace pt::llvmpipe {

// An object's vertices, normals and triangle corners, uploaded once into buffer objects (VBOs),
// so that a draw reads them from llvmpipe's memory as pipetrace's run reads its loaded scene.
class Mesh {
 public:
  explicit Mesh(const Object& object);  // std::runtime_error if a face is not a triangle
  ~Mesh();
  Mesh(const Mesh&) = delete;
  Mesh& operator=(const Mesh&) = delete;
  void draw() const;  // glDrawElements of every triangle
  size_t triangles() const { return size_t(count_) / 3; }

 private:
  GLuint buffers_[3] = {0, 0, 0};  // positions, normals, corners
  GLsizei count_ = 0;
};

using DrawTimes = Spread;  // milliseconds; the spread of bench/spread.h, as for pipetrace's runs

// glClear + draw + glFinish, once untimed (warm-up: llvmpipe compiles its shaders then) and
// then `runs` times, each timed on its own.
DrawTimes time_draws(const Mesh& mesh, int runs);

// The pixels whose depth is nearer than the cleared far plane (1), read back after a draw.
long covered_pixels(int width, int height);

}  // namespace pt::llvmpipe
