// Image files through OpenImageIO, each written whole (temporary name, then rename).
#pragma once

#include <string>

#include "engine/image/image.h"
#include "engine/image/oiio_library.h"

namespace atlas {

/// Writes `image` to `path`; the file format follows the extension (.png, .exr, ...). Creates the
/// folder. The same image gives the same bytes. Throws std::runtime_error naming the file when
/// it cannot be written; nothing is left at `path` or beside it then.
void write_image(const std::string& path, const Image& image, PixelFormat format = PixelFormat::kUint8);

}  // namespace atlas
