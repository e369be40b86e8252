#include "engine/image/oiio_library.h"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include "engine/image/oiio_module_abi.h"

namespace atlas {
namespace {

/// The module's functions, resolved once per process.
struct Module {
  decltype(&atlas_oiio_write) write = nullptr;
  decltype(&atlas_oiio_texture_open) open = nullptr;
  decltype(&atlas_oiio_texture_sample) sample = nullptr;
  decltype(&atlas_oiio_texture_close) close = nullptr;
  decltype(&atlas_oiio_read_rgb8) read_rgb8 = nullptr;
  decltype(&atlas_oiio_free) free = nullptr;
  std::string error;  ///< why it could not be loaded
};

const Module& module() {
  static const Module m = [] {
    Module out;
    // $ATLAS_OIIO_MODULE, else the module this build made (its path is compiled in).
    const char* env = std::getenv("ATLAS_OIIO_MODULE");
    const std::string path = env != nullptr && *env != '\0' ? env : ATLAS_OIIO_MODULE_PATH;
    void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      out.error =
          "cannot load the OpenImageIO module " + path + " (" + dlerror() + "; rebuild, or set ATLAS_OIIO_MODULE)";
      return out;
    }
    auto version = reinterpret_cast<decltype(&atlas_oiio_abi_version)>(dlsym(lib, "atlas_oiio_abi_version"));
    out.write = reinterpret_cast<decltype(out.write)>(dlsym(lib, "atlas_oiio_write"));
    out.open = reinterpret_cast<decltype(out.open)>(dlsym(lib, "atlas_oiio_texture_open"));
    out.sample = reinterpret_cast<decltype(out.sample)>(dlsym(lib, "atlas_oiio_texture_sample"));
    out.close = reinterpret_cast<decltype(out.close)>(dlsym(lib, "atlas_oiio_texture_close"));
    out.read_rgb8 = reinterpret_cast<decltype(out.read_rgb8)>(dlsym(lib, "atlas_oiio_read_rgb8"));
    out.free = reinterpret_cast<decltype(out.free)>(dlsym(lib, "atlas_oiio_free"));
    if (version == nullptr || version() != ATLAS_OIIO_ABI_VERSION || !out.write || !out.open || !out.sample ||
        !out.close || !out.read_rgb8 || !out.free) {
      out = Module{};
      out.error = "the OpenImageIO module " + path + " is from another build (rebuild)";
    }
    return out;
  }();
  if (!m.error.empty()) throw std::runtime_error(m.error);
  return m;
}

}  // namespace

void oiio_write(const std::string& path, const std::string& tmp, int width, int height, int channels,
                PixelFormat format, const void* pixels) {
  const Module& m = module();
  const int type = format == PixelFormat::kUint8    ? ATLAS_OIIO_UINT8
                   : format == PixelFormat::kUint16 ? ATLAS_OIIO_UINT16
                                                    : ATLAS_OIIO_FLOAT;
  char error[512] = "";
  if (!m.write(path.c_str(), tmp.c_str(), width, height, channels, type, pixels, error, int(sizeof error)))
    throw std::runtime_error(path + ": not written: " + error);
}

Image8 oiio_read_rgb8(const std::string& path) {
  const Module& m = module();
  char error[512] = "";
  Image8 out;
  unsigned char* pixels = m.read_rgb8(path.c_str(), &out.width, &out.height, error, int(sizeof error));
  if (pixels == nullptr) throw std::runtime_error(path + ": cannot read the image: " + error);
  out.rgb.assign(pixels, pixels + size_t(out.width) * out.height * 3);
  m.free(pixels);
  return out;
}

OiioTexture::OiioTexture(const std::string& path) {
  const Module& m = module();
  char error[512] = "";
  handle_ = m.open(path.c_str(), &channels_, error, int(sizeof error));
  if (handle_ == nullptr) throw std::runtime_error(error);
}

OiioTexture::~OiioTexture() {
  if (handle_ != nullptr) module().close(handle_);
}

void OiioTexture::sample(float s, float t, float* rgba) const { module().sample(handle_, s, t, rgba); }

}  // namespace atlas
