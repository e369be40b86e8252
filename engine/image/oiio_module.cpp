// The OpenImageIO side of the renderer, built as a module that oiio_library.cpp loads on first
// use: OpenImageIO pulls in some 250 shared libraries (codecs, OpenCV, ...) whose loading would
// otherwise cost every atlas-bench process half a second, rendering or not. C linkage only.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include "engine/image/oiio_module_abi.h"

namespace {

void set_error(char* error, int size, const std::string& what) {
  if (error != nullptr && size > 0) std::snprintf(error, size_t(size), "%s", what.c_str());
}

}  // namespace

extern "C" {

int atlas_oiio_abi_version() { return ATLAS_OIIO_ABI_VERSION; }

int atlas_oiio_write(const char* path, const char* tmp, int width, int height, int channels, int type,
                     const void* pixels, char* error, int error_size) {
  auto out = OIIO::ImageOutput::create(path);  // the writer for the final name's extension
  if (!out) {
    set_error(error, error_size, "no image writer for this extension (" + OIIO::geterror() + ")");
    return 0;
  }
  const OIIO::TypeDesc t = type == ATLAS_OIIO_UINT8    ? OIIO::TypeDesc::UINT8
                           : type == ATLAS_OIIO_UINT16 ? OIIO::TypeDesc::UINT16
                                                       : OIIO::TypeDesc::FLOAT;
  OIIO::ImageSpec spec(width, height, channels, t);
  if (channels == 4) spec.alpha_channel = 3;
  // Our colour is already over its background and the alpha is the coverage mask: the values
  // are stored as they are (without this, the PNG writer divides colour by alpha).
  spec.attribute("oiio:UnassociatedAlpha", 1);
  // A fixed date: the EXR writer would stamp the wall clock (capDate), and the same render must
  // give the same bytes.
  spec.attribute("DateTime", "2000:01:01 00:00:00");
  // Renders are many and their flat backgrounds compress well even at a light zlib level.
  spec.attribute("png:compressionLevel", 3);
  bool ok = out->open(tmp, spec);
  if (ok) {
    ok = out->write_image(t, pixels);
    ok = out->close() && ok;
  }
  if (!ok) set_error(error, error_size, out->geterror());
  return ok ? 1 : 0;
}

void* atlas_oiio_texture_open(const char* path, int* channels, char* error, int error_size) {
  auto* buf = new OIIO::ImageBuf(path);
  if (!buf->read(0, 0, true, OIIO::TypeDesc::FLOAT) || buf->spec().width < 1 || buf->spec().height < 1) {
    set_error(error, error_size, buf->geterror());
    delete buf;
    return nullptr;
  }
  *channels = buf->spec().nchannels;
  return buf;
}

void atlas_oiio_texture_sample(const void* texture, float s, float t, float* rgba) {
  static_cast<const OIIO::ImageBuf*>(texture)->interppixel_NDC(s, t, rgba, OIIO::ImageBuf::WrapPeriodic);
}

void atlas_oiio_texture_close(void* texture) { delete static_cast<OIIO::ImageBuf*>(texture); }

unsigned char* atlas_oiio_read_rgb8(const char* path, int* width, int* height, char* error, int error_size) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the stored colour, not colour times alpha
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    set_error(error, error_size, OIIO::geterror());
    return nullptr;
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, n = spec.nchannels;
  if (w < 1 || h < 1 || n < 1 || spec.depth > 1) {
    set_error(error, error_size, "not a 2-D image with at least one channel");
    return nullptr;
  }
  std::vector<unsigned char> all(size_t(w) * h * n);
  if (!in->read_image(0, 0, 0, n, OIIO::TypeDesc::UINT8, all.data())) {
    set_error(error, error_size, in->geterror());
    return nullptr;
  }
  in->close();
  auto* out = static_cast<unsigned char*>(std::malloc(size_t(w) * h * 3));
  if (!out) {
    set_error(error, error_size, "out of memory");
    return nullptr;
  }
  const bool grey = n < 3;
  for (size_t p = 0; p < size_t(w) * h; ++p)
    for (int c = 0; c < 3; ++c) out[3 * p + c] = all[p * n + (grey ? 0 : c)];
  *width = w, *height = h;
  return out;
}

void atlas_oiio_free(void* buffer) { std::free(buffer); }

}  // extern "C"
