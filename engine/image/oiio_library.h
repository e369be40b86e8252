// OpenImageIO for the renderer, through a module loaded on first use (see oiio_module.cpp):
// image files written whole, read as 8-bit RGB, and textures sampled bilinearly.
#pragma once

#include <memory>
#include <string>

#include "engine/image/image.h"

namespace atlas {

/// How the floats of an image are stored.
enum class PixelFormat {
  kUint8,   ///< PNG: values in [0, 1] rounded to 0..255
  kUint16,  ///< PNG: values in [0, 1] rounded to 0..65535
  kFloat    ///< EXR: values as they are (depth in metres, inf for background)
};

/// Writes pixels (unsigned 8 or 16 bit, or float, as `format` says) to the file `tmp` in the
/// format of `path`'s extension. Throws std::runtime_error naming `path` when the module cannot
/// be loaded or the file cannot be written.
void oiio_write(const std::string& path, const std::string& tmp, int width, int height, int channels,
                PixelFormat format, const void* pixels);

/// The colour of an image file as 8-bit RGB, as stored: grey repeated, alpha dropped (not
/// applied), 16-bit values converted to 8. Throws std::runtime_error naming `path` when it
/// cannot be read.
Image8 oiio_read_rgb8(const std::string& path);

/// An image read whole into memory, for bilinear lookups.
class OiioTexture {
 public:
  /// Reads `path`; throws std::runtime_error with OpenImageIO's reason when it cannot.
  explicit OiioTexture(const std::string& path);
  ~OiioTexture();
  OiioTexture(const OiioTexture&) = delete;
  OiioTexture& operator=(const OiioTexture&) = delete;

  /// Its channel count.
  int channels() const { return channels_; }
  /// The bilinearly filtered value at NDC (s, t), t down from the top row, periodic wrap: up to 4
  /// channels into rgba. Thread-safe.
  void sample(float s, float t, float* rgba) const;

 private:
  void* handle_ = nullptr;
  int channels_ = 0;
};

}  // namespace atlas
