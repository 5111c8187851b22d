#include "frame/image_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>
#include <system_error>

// A program that links the module's object in (a student kit's pipetrace, and every program of
// a PIPETRACE_LINK_IMAGES build) has the entry point already, and loads nothing; in any other it
// is null. Weak, it would not pull the module out of a static library: linked in, it is strong.
#if PIPETRACE_IMAGES_LINKED
extern "C" const pt::ImageModule* pipetrace_image_module();
#else
extern "C" const pt::ImageModule* pipetrace_image_module() __attribute__((weak));
#endif

namespace pt {
namespace {

#if PIPETRACE_IMAGES_LINKED
const ImageModule* load() { return pipetrace_image_module(); }
#else
constexpr const char* kModuleFile = "libpipetrace_images.so";
constexpr const char* kEntry = "pipetrace_image_module";

// Beside the program first (a copied pipetrace, a kit's reference), then where the build put it.
std::vector<std::string> places() {
  std::vector<std::string> p;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) p.push_back((self.parent_path() / kModuleFile).string());
#ifdef PIPETRACE_IMAGE_MODULE
  if (p.empty() || p[0] != PIPETRACE_IMAGE_MODULE) p.push_back(PIPETRACE_IMAGE_MODULE);
#endif
  return p;
}

const ImageModule* load() {
  if (pipetrace_image_module) return pipetrace_image_module();
  std::string tried;
  for (const std::string& path : places()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      tried += "\n  " + path + ": no such file";
      continue;
    }
    // Never closed: OpenImageIO keeps per-thread state until the process ends.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    void* entry = handle ? dlsym(handle, kEntry) : nullptr;
    if (entry) return reinterpret_cast<const ImageModule* (*)()>(entry)();
    const char* why = dlerror();
    tried += "\n  " + path + ": " + (why ? why : "no entry point");
  }
  throw std::runtime_error(
      std::string("pipetrace cannot load its image module ") + kModuleFile +
      " (OpenImageIO, for every image it reads or writes); tried:" + tried +
      "\nIt is built with pipetrace: run cmake --build build, and keep it beside "
      "the pipetrace program.");
}
#endif

}  // namespace

const ImageModule& image_module() {
  static const ImageModule* const module = load();
  return *module;
}

}  // namespace pt
