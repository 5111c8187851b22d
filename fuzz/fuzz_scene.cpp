// libFuzzer target: the bytes are scene text for pt::parse_scene. Bad input must come back as
// pt::InputError; any other exception escapes (libFuzzer reports it as a crash), and so does
// every sanitizer error. A scene that parses and is small is also rendered and its frame checked.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.h"

namespace {

constexpr long long kMaxRenderPixels = 64 * 64;
constexpr size_t kMaxRenderPolygons = 2000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (fuzz::names_a_mesh(text)) return -1;  // never opens a file; -1: keep it out of the corpus
  pt::Scene scene;
  try {
    scene = pt::parse_scene(text, "fuzz.json", fuzz::kNoDir);
  } catch (const pt::InputError&) {
    return 0;
  }
  if ((long long)scene.width * scene.height <= kMaxRenderPixels &&
      scene.polygon_count() <= kMaxRenderPolygons)
    fuzz::render_checked(scene);
  return 0;
}
