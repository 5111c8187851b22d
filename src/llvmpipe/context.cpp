#include "llvmpipe/context.h"

#include <stdexcept>

namespace pt::llvmpipe {

Context::Context(int size) : rgba_(size_t(size) * size * 4) {
  ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!ctx_)
    throw std::runtime_error(
        "OSMesaCreateContextExt failed: no OSMesa context (is libosmesa6 installed, and "
        "GALLIUM_DRIVER unset or llvmpipe?)");
  if (!OSMesaMakeCurrent(ctx_, rgba_.data(), GL_UNSIGNED_BYTE, size, size))
    throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(size) + " x " +
                             std::to_string(size) + " buffer");
  // A comparison with another rasterizer (softpipe, swrast) would be a different benchmark.
  if (renderer().find("llvmpipe") == std::string::npos)
    throw std::runtime_error("the OSMesa renderer is \"" + renderer() +
                             "\", not llvmpipe: unset GALLIUM_DRIVER "
                             "or set it to llvmpipe");
}

Context::~Context() {
  if (ctx_) OSMesaDestroyContext(ctx_);
}

std::string Context::renderer() const {
  const GLubyte* r = glGetString(GL_RENDERER);
  return r ? reinterpret_cast<const char*>(r) : "(none)";
}

}  // namespace pt::llvmpipe
