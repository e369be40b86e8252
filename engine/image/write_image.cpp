#include "engine/image/write_image.h"

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "engine/image/quantised.h"
#include "engine/io/write_atomic.h"

namespace atlas {

void write_image(const std::string& path, const Image& image, PixelFormat format) {
  if (image.width < 1 || image.height < 1 || image.channels < 1 ||
      image.pixels.size() != size_t(image.width) * image.height * image.channels)
    throw std::runtime_error(path + ": not written: the image is empty or its pixel count is wrong");
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  const std::string tmp = temporary_name_for(path);
  try {
    if (format == PixelFormat::kUint8) {
      const auto q = quantised<std::uint8_t>(image.pixels);
      oiio_write(path, tmp, image.width, image.height, image.channels, format, q.data());
    } else if (format == PixelFormat::kUint16) {
      const auto q = quantised<std::uint16_t>(image.pixels);
      oiio_write(path, tmp, image.width, image.height, image.channels, format, q.data());
    } else {
      oiio_write(path, tmp, image.width, image.height, image.channels, format, image.pixels.data());
    }
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": not written: cannot rename the temporary file into place");
  }
}

}  // namespace atlas
