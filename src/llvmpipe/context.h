// An OSMesa context drawing into memory with Mesa's llvmpipe rasterizer, made current.
#pragma once
#include <GL/osmesa.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pt::llvmpipe {

class Context {
 public:
  // RGBA8 colour, a 24-bit depth buffer, size x size; std::runtime_error naming the fix if
  // OSMesa cannot make it or the renderer is not llvmpipe.
  explicit Context(int size);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<uint8_t> rgba_;  // the colour buffer OSMesa draws into
};

}  // namespace pt::llvmpipe
