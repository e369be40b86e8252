#include "render/write_image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "io/write_atomic.h"

namespace atlas {
namespace {

/// The image's values quantised to unsigned integers of `max` levels.
template <class T>
std::vector<T> quantised(const Image& image, double max) {
  std::vector<T> out(image.pixels.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const double v = std::isfinite(image.pixels[i]) ? std::clamp(double(image.pixels[i]), 0.0, 1.0) : 0.0;
    out[i] = T(std::lround(v * max));
  }
  return out;
}

}  // namespace

void write_image(const std::string& path, const Image& image, PixelFormat format) {
  if (image.width < 1 || image.height < 1 || image.channels < 1 ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels)
    throw std::runtime_error(path + ": not written: the image is empty or its pixel count is wrong");
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  auto out = OIIO::ImageOutput::create(path);  // the writer for the final name's extension
  if (!out) throw std::runtime_error(path + ": not written: no image writer for this extension (" + OIIO::geterror() + ")");
  const OIIO::TypeDesc type = format == PixelFormat::kUint8    ? OIIO::TypeDesc::UINT8
                              : format == PixelFormat::kUint16 ? OIIO::TypeDesc::UINT16
                                                               : OIIO::TypeDesc::FLOAT;
  OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
  if (image.channels == 4) spec.alpha_channel = 3;
  // Renders are many and their flat backgrounds compress well even at a light zlib level.
  spec.attribute("png:compressionLevel", 3);
  const std::string tmp = temporary_name_for(path);
  bool ok = out->open(tmp, spec);
  if (ok) {
    if (format == PixelFormat::kUint8) {
      const auto q = quantised<std::uint8_t>(image, 255);
      ok = out->write_image(OIIO::TypeDesc::UINT8, q.data());
    } else if (format == PixelFormat::kUint16) {
      const auto q = quantised<std::uint16_t>(image, 65535);
      ok = out->write_image(OIIO::TypeDesc::UINT16, q.data());
    } else {
      ok = out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data());
    }
    ok = out->close() && ok;
  }
  if (!ok) {
    const std::string why = out->geterror();
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": not written: " + why);
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": not written: cannot rename the temporary file into place");
  }
}

}  // namespace atlas
